// Back-pressure: a reader that falls behind holds its writers back, and nothing is lost.
// Steps are taken on Fast DDS's receive threads, which must never wait; a sample that finds
// its writer's history full is kept and written by the participant's main thread.
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cosim/dds.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

using Clock = std::chrono::steady_clock;

TEST(BackPressure, ADeferringWriterKeepsWhatFindsNoRoomAndWritesItInOrder) {
  // Writer and reader in one process, as they never are in a run: make Fast DDS deliver
  // through its transport rather than straight into the reader's history.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  DdsParticipant writing(230, "bp-writer");
  DdsParticipant reading(230, "bp-reader");
  DeferringWriter<VehicleKinematics> writer(writing.writer<VehicleKinematics>(QosKind::step_data));
  auto reader = reading.reader<VehicleKinematics>(QosKind::step_data);
  WaitSet waitset;
  waitset.attach(*reader);
  const auto match_deadline = Clock::now() + std::chrono::seconds(20);
  while (writer.base().matched_readers() < 1 || reader->matched_writers() < 1) {
    ASSERT_LT(Clock::now(), match_deadline) << "writer and reader never matched";
    waitset.wait(std::chrono::milliseconds(10));
  }

  // Nobody takes: the reader's history (256 samples of the vehicle) and then the writer's
  // fill, and write() keeps the rest instead of waiting.
  constexpr std::uint64_t kSamples = 2000;
  VehicleKinematics sample;
  sample.vehicle_id("ev1");
  for (std::uint64_t step = 0; step < kSamples; ++step) {
    sample.step(step);
    sample.sim_time_ns(static_cast<std::int64_t>(step) * 1'000'000);
    writer.write(sample);
  }
  EXPECT_GT(writer.pending(), 0u) << "every write found room: nothing was kept";
  EXPECT_LT(writer.pending(), kSamples) << "nothing was written at once";

  // The reader catches up; flush() waits for room and writes the kept samples behind the
  // others: every step arrives once, in order.
  std::thread flushing([&] { writer.flush(); });
  std::vector<std::uint64_t> received;
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (received.size() < kSamples && Clock::now() < deadline) {
    reader->take_all(
        [&](const VehicleKinematics& s, const SampleOrigin&) { received.push_back(s.step()); });
    waitset.wait(std::chrono::milliseconds(50));
  }
  flushing.join();
  EXPECT_EQ(writer.pending(), 0u);
  ASSERT_EQ(received.size(), kSamples);
  for (std::uint64_t step = 0; step < kSamples; ++step) ASSERT_EQ(received[step], step);
}

TEST(HeldWriter, WritesNothingUntilSealedThenEverythingInOrderAlsoAsOneBatch) {
  DdsParticipant writing(108, "held-writer");
  DdsParticipant reading(108, "held-reader");
  HeldWriter<VehicleState, DeferringWriter<VehicleState>> held(
      std::make_unique<DeferringWriter<VehicleState>>(
          writing.writer<VehicleState>(QosKind::step_data)));
  HeldWriter<VehicleState, BatchingWriter<VehicleState>> held_batches(
      std::make_unique<BatchingWriter<VehicleState>>(
          writing.writer<VehicleStateBatch>(QosKind::step_batch)));
  auto reader = reading.reader<VehicleState>(QosKind::step_data);
  auto batch_reader = reading.reader<VehicleStateBatch>(QosKind::step_batch);
  WaitSet waitset;
  waitset.attach(*reader);
  const auto match_deadline = Clock::now() + std::chrono::seconds(20);
  while (held.base().matched_readers() < 1 || reader->matched_writers() < 1 ||
         held_batches.base().matched_readers() < 1 || batch_reader->matched_writers() < 1) {
    ASSERT_LT(Clock::now(), match_deadline) << "writers and readers never matched";
    waitset.wait(std::chrono::milliseconds(10));
  }
  VehicleState sample;
  sample.vehicle_id("ev1");
  for (std::uint64_t step : {0, 1, 2}) {
    sample.step(step);
    held.write(sample);
    held_batches.write(sample);
  }
  // Whatever was written is acknowledged, i.e. in the readers' histories, once these return.
  auto delivered = [&] {
    EXPECT_TRUE(held.base().wait_for_acknowledgments(std::chrono::seconds(10)));
    EXPECT_TRUE(held_batches.base().wait_for_acknowledgments(std::chrono::seconds(10)));
    std::vector<std::uint64_t> steps, batched_steps;
    reader->take_all(
        [&](const VehicleState& s, const SampleOrigin&) { steps.push_back(s.step()); });
    std::size_t batches = 0;
    batch_reader->take_all([&](const VehicleStateBatch& b, const SampleOrigin&) {
      ++batches;
      for (const VehicleState& s : b.items()) batched_steps.push_back(s.step());
    });
    EXPECT_EQ(steps, batched_steps);
    return std::make_pair(steps, batches);
  };
  const auto before = delivered();
  EXPECT_TRUE(before.first.empty()) << "a held sample went out before seal()";
  EXPECT_EQ(before.second, 0u) << "a held batch went out before seal()";
  held.seal();
  held_batches.seal();
  const auto after = delivered();
  EXPECT_EQ(after.first, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(after.second, 1u) << "three samples sealed together are one batch";
}

/// 4000 steps of 1 ms in DIR/frozen-logger.yaml; a frozen process must not count as lost
/// (liveliness_s) nor as hanging (step_s) while a test holds it.
std::string frozen_logger_scenario(const std::string& dir) {
  const std::string scenario = dir + "/frozen-logger.yaml";
  std::ofstream(scenario) << R"(scenario: frozen-logger
motor: { period_ms: 1, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
vehicle: { period_ms: 1 }
terrain: { period_ms: 1 }
drive: { cutoff_s: 3 }
end: { max_time_s: 4, stop_when_at_rest: false }
timeouts: { step_s: 120, liveliness_s: 120 }
)";
  return scenario;
}

/// Starts the run, freezes its logger once under way, and waits (polling the launcher's
/// log, bounded) until a writer reports that stepping waits for room. Returns the logger's
/// pid, or -1 after a failed assertion.
int freeze_logger_until_held(BackgroundProcess& run, const std::string& scenario,
                             const std::string& db_path) {
  const int logger = wait_until_under_way(run, scenario, "cosim-logger", db_path, 1);
  EXPECT_GT(logger, 0);
  if (logger <= 0) return -1;
  EXPECT_EQ(kill(logger, SIGSTOP), 0);
  const std::string held = "is behind and the history is full: stepping waits for room";
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  while (run.running() && Clock::now() < deadline) {
    std::ifstream err(run.err_path);
    const std::string text((std::istreambuf_iterator<char>(err)), {});
    if (text.find(held) != std::string::npos) return logger;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // poll the log
  }
  ADD_FAILURE() << "no writer ever waited for the frozen logger";
  kill(logger, SIGCONT);
  return -1;
}

TEST(BackPressure, AFrozenLoggerHoldsTheRunBackAndLosesNothing) {
  const std::string dir = fresh_dir("backpressure");
  const std::string scenario = frozen_logger_scenario(dir);
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir + "/distributed", "--domain",
                                   "231", "--service-log-level", "info"});
  const int logger = freeze_logger_until_held(run, scenario, dir + "/distributed/run.db");
  if (logger > 0) {
    ASSERT_EQ(kill(logger, SIGCONT), 0);
  }
  const ProcessResult r = run.wait();
  ASSERT_GT(logger, 0) << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("stepping waited"), std::string::npos) << r.err;

  const ProcessResult reference =
      run_cosim({"run", scenario, "--out", dir + "/in-process", "--mode", "in-process"});
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  expect_tables_identical(dir + "/distributed/run.db", dir + "/in-process/run.db", 4000);
  EXPECT_EQ(integrity_check(dir + "/distributed/run.db"), "ok");
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(BackPressure, AnInterruptReachesModelsHeldByAFrozenLogger) {
  const std::string dir = fresh_dir("backpressure-interrupt");
  const std::string scenario = frozen_logger_scenario(dir);
  BackgroundProcess run = start_process(COSIM_BINARY, {"run", scenario, "--out", dir, "--domain",
                                                       "232", "--service-log-level", "info"});
  const int logger = freeze_logger_until_held(run, scenario, dir + "/run.db");
  ASSERT_GT(logger, 0);
  ASSERT_EQ(kill(run.pid, SIGINT), 0);
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  // The models, held waiting for room, still see the interrupt and leave (before, they sat
  // in a write that waited up to 30 s, and the launcher had to kill them). How long Fast DDS
  // then takes to delete a participant whose peer is frozen is not this test's business: the
  // launcher kills whatever outlives its grace period.
  for (const char* model : {"[motor/motor]", "[terrain/terrain]", "[vehicle/vehicle]"}) {
    EXPECT_NE(r.err.find(std::string(model) + " interrupted at step"), std::string::npos)
        << model << " did not see the interrupt:\n"
        << r.err;
  }
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

}  // namespace
}  // namespace cosim::testing
