// StepTimes: the benchmark's opt-in record of step completions around a participant.
#include "cosim/step_times.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace cosim {
namespace {

/// Counts its calls; finishes at step `finish_at`.
class CountingParticipant final : public SteppedParticipant {
 public:
  const std::string& role() const override { return role_; }
  const std::string& name() const override { return name_; }
  SimTimeNs period_ns() const override { return 1000; }
  void publish_state_outputs(Step, SimTimeNs) override { ++published; }
  std::string missing_inputs(SimTimeNs) const override { return {}; }
  StepResult step(Step n, SimTimeNs) override {
    ++stepped;
    return n == 4 ? StepResult::finished : StepResult::running;
  }
  int published = 0;
  int stepped = 0;

 private:
  const std::string role_ = "vehicle";
  const std::string name_ = "car";
};

std::string temp_file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()))).string();
}

TEST(StepTimes, RecordsEveryCompletedStepAndWritesItWhenDestroyed) {
  const std::string path = temp_file("step-times-");
  CountingParticipant inner;
  const std::int64_t before_ns = wall_clock_ns();
  {
    StepTimes timed(inner, 10, path.c_str());
    ASSERT_TRUE(timed.recording());
    EXPECT_EQ(timed.participant().name(), "car");
    EXPECT_EQ(timed.participant().period_ns(), 1000);
    LockstepRunner runner(timed.participant(), 10);
    runner.advance();
    EXPECT_TRUE(runner.finished_early());
  }
  EXPECT_EQ(inner.stepped, 5);
  EXPECT_EQ(inner.published, 5);
  const StepTimesRecord record = read_step_times(path);
  EXPECT_EQ(record.role, "vehicle");
  EXPECT_EQ(record.name, "car");
  EXPECT_EQ(record.period_ns, 1000);
  ASSERT_EQ(record.completed_ns.size(), 5u);
  EXPECT_GE(record.begin_ns, before_ns);
  EXPECT_GE(record.completed_ns.front(), record.begin_ns);
  for (std::size_t n = 1; n < record.completed_ns.size(); ++n)
    EXPECT_GE(record.completed_ns[n], record.completed_ns[n - 1]);
  std::remove(path.c_str());
}

TEST(StepTimes, WithoutAFileIsTheParticipantItself) {
  CountingParticipant inner;
  StepTimes timed(inner, 10, "");
  EXPECT_FALSE(timed.recording());
  EXPECT_EQ(&timed.participant(), &inner);
}

TEST(StepTimes, RefusesAFileItDidNotWrite) {
  const std::string path = temp_file("not-step-times-");
  std::ofstream(path) << "step,time\n";
  EXPECT_THROW(read_step_times(path), std::runtime_error);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace cosim
