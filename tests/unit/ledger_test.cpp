// The logger's bookkeeping (services/logger/ledger.hpp): which steps each topic holds, when
// the recording is complete, and how a received sample is checked and recorded.
#include "logger/ledger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cosim/recording.hpp"
#include "test_helpers.hpp"

namespace cosim {
namespace {

TEST(Completeness, CountsStepsInAnyOrderPerVehicle) {
  Completeness c(1'000'000, {"ev1", "ev2"});
  EXPECT_EQ(c.complete_through_ns(), -1);
  c.note("ev1", 1);  // ahead of step 0: held, not yet counted
  c.note("ev2", 0);
  EXPECT_EQ(c.complete_through_ns(), -1);
  c.note("ev1", 0);
  EXPECT_EQ(c.complete_through_ns(), 0);  // step 0 of both
  c.note("ev2", 1);
  EXPECT_EQ(c.complete_through_ns(), 1'000'000);
  c.note("intruder", 5);  // not a vehicle of the run
  EXPECT_EQ(c.missing("motor_state", 1'000'000), "");
  EXPECT_EQ(c.missing("motor_state", 3'500'000), "motor_state step 2 for ev1");
}

TEST(Completeness, AFinalTimeBetweenStepsNeedsTheStepHeldAtIt) {
  Completeness c(50'000'000, {"ev1"});  // a 50 ms producer
  for (Step n = 0; n <= 3; ++n) c.note("ev1", n);
  EXPECT_EQ(c.missing("camera_state", 199'000'000), "");  // step 3 is held at 199 ms
  EXPECT_EQ(c.missing("camera_state", 200'000'000), "camera_state step 4 for ev1");
}

class LedgerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario_ = load_scenario(test::source_path("configs/examples/observed_flat.yaml"));
    path_ = (std::filesystem::temp_directory_path() /
             ("cosim-ledger-" + std::to_string(::getpid()) + ".db"))
                .string();
    recorder_ = std::make_unique<Recorder>(path_, scenario_, "test");
    ledger_ =
        std::make_unique<Ledger>(Recorder::topics_of(scenario_), *recorder_, scenario_.vehicle_ids);
  }
  void TearDown() override {
    recorder_.reset();
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
  }
  LedgerEntry& entry(const std::string& topic) {
    for (LedgerEntry& e : ledger_->entries())
      if (e.topic == topic) return e;
    throw std::logic_error("no entry " + topic);
  }
  static SignalSample camera_sample(Step n, std::vector<double> values) {
    SignalSample s;
    s.vehicle_id("ev1");
    s.step(static_cast<std::uint64_t>(n));
    s.sim_time_ns(n * 50'000'000);
    s.values(std::move(values));
    return s;
  }

  Scenario scenario_;
  std::string path_;
  std::unique_ptr<Recorder> recorder_;
  std::unique_ptr<Ledger> ledger_;
};

TEST_F(LedgerTest, HasAnEntryPerRecordedTopicWithItsProducersPeriod) {
  const auto& entries = ledger_->entries();
  ASSERT_EQ(entries.size(), 7u);  // the paper's four and the three components'
  EXPECT_EQ(entry("camera_state").completeness.period_ns(), 50'000'000);
  EXPECT_EQ(entry("camera_state").values, 2u);
  EXPECT_EQ(entry("vehicle_state").completeness.period_ns(), 200'000'000);
  EXPECT_EQ(ledger_->complete_through_ns(), -1);
  EXPECT_EQ(ledger_->missing(0), "vehicle_kinematics step 0 for ev1");
}

TEST_F(LedgerTest, TakesAGoodSampleAndRefusesBadStampsValuesCountsAndDuplicates) {
  LedgerEntry& camera = entry("camera_state");
  EXPECT_EQ(take_sample(*recorder_, camera, camera_sample(0, {0.0, 0.0})), "");
  EXPECT_EQ(take_sample(*recorder_, camera, camera_sample(0, {0.0, 0.0})), "duplicate step");
  SignalSample late = camera_sample(1, {0.1, 0.2});
  late.sim_time_ns(60'000'000);
  EXPECT_EQ(take_sample(*recorder_, camera, late),
            "stamp sim_time_ns 60000000 is not step 1 x period 50000000");
  EXPECT_EQ(take_sample(*recorder_, camera, camera_sample(1, {0.1})),
            "carries 1 values, expected 2");
  const std::string nan = take_sample(*recorder_, camera, camera_sample(1, {NAN, 0.0}));
  EXPECT_NE(nan.find("is not finite"), std::string::npos) << nan;
  EXPECT_EQ(take_sample(*recorder_, camera, camera_sample(1, {0.1, 0.2})), "");
  EXPECT_EQ(camera.completeness.complete_through_ns(), 50'000'000);
  recorder_->finish(50'000'000, "completed");
  const Recording recording(path_);
  EXPECT_EQ(recording.stats("camera_state").rows, 2);
}

}  // namespace
}  // namespace cosim
