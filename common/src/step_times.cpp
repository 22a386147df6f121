#include "cosim/step_times.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace cosim {

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Forwards every call to the participant and stamps step 0's start and each completion.
class StepTimes::Recorder final : public SteppedParticipant {
 public:
  Recorder(SteppedParticipant& inner, Step last_step, std::string path)
      : inner_(inner), path_(std::move(path)) {
    completed_ns_.reserve(static_cast<std::size_t>(last_step) + 1);
  }
  ~Recorder() override { write(); }

  const std::string& role() const override { return inner_.role(); }
  const std::string& name() const override { return inner_.name(); }
  SimTimeNs period_ns() const override { return inner_.period_ns(); }
  void publish_state_outputs(Step n, SimTimeNs time_ns) override {
    if (n == 0) begin_ns_ = wall_clock_ns();
    inner_.publish_state_outputs(n, time_ns);
  }
  std::string missing_inputs(SimTimeNs time_ns) const override {
    return inner_.missing_inputs(time_ns);
  }
  StepResult step(Step n, SimTimeNs time_ns) override {
    const StepResult result = inner_.step(n, time_ns);
    completed_ns_.push_back(wall_clock_ns());
    return result;
  }

 private:
  void write() const {
    std::FILE* out = std::fopen(path_.c_str(), "w");
    if (out == nullptr) return;  // a benchmark aid: never fail a run over it
    std::fprintf(out, "cosim-step-times 1 %s %s %lld %lld\n", inner_.role().c_str(),
                 inner_.name().c_str(), static_cast<long long>(inner_.period_ns()),
                 static_cast<long long>(begin_ns_));
    for (std::size_t n = 0; n < completed_ns_.size(); ++n) {
      std::fprintf(out, "%zu %lld\n", n, static_cast<long long>(completed_ns_[n]));
    }
    std::fclose(out);
  }

  SteppedParticipant& inner_;
  std::string path_;
  std::int64_t begin_ns_ = 0;
  std::vector<std::int64_t> completed_ns_;
};

StepTimes::StepTimes(SteppedParticipant& participant, Step last_step, const char* path)
    : participant_(participant) {
  if (path == nullptr) path = std::getenv(kEnvironmentVariable);
  if (path != nullptr && *path != '\0') {
    recorder_ = std::make_unique<Recorder>(participant, last_step, path);
  }
}

StepTimes::~StepTimes() = default;

SteppedParticipant& StepTimes::participant() {
  return recorder_ ? static_cast<SteppedParticipant&>(*recorder_) : participant_;
}

StepTimesRecord read_step_times(const std::string& path) {
  std::ifstream in(path);
  std::string magic;
  int version = 0;
  StepTimesRecord record;
  if (!(in >> magic >> version >> record.role >> record.name >> record.period_ns >>
        record.begin_ns) ||
      magic != "cosim-step-times" || version != 1) {
    throw std::runtime_error(path + ": not a step-times file (COSIM_STEP_TIMES)");
  }
  std::size_t n = 0;
  long long completed = 0;
  while (in >> n >> completed) {
    if (n != record.completed_ns.size()) throw std::runtime_error(path + ": steps out of order");
    record.completed_ns.push_back(completed);
  }
  return record;
}

}  // namespace cosim
