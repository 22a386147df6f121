// An outsider on the run's domain (issue 19): written with the project's own DDS wrapper,
// it sends forged run commands (a second START that swaps the admitted participants, a
// STOP with an early final instant, an ABORT) in the middle of an unsecured run. The
// participants take commands from the run's orchestrator only: the run completes with
// every step recorded, and each participant says whose commands it ignored.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fstream>
#include <string>
#include <thread>

#include "bench/flooder.hpp"
#include "cosim/dds.hpp"
#include "cosim/discovery.hpp"
#include "cosim/host.hpp"
#include "cosim/topics.hpp"
#include "process.hpp"
#include "status_report.hpp"

namespace cosim::testing {
namespace {

TEST(Outsider, ForgedRunCommandsAreIgnoredAndNoRecordedStepIsLost) {
  const std::string dir = fresh_dir("outsider");
  // Every role at 10 ms for 100 s: long enough to be under way when the outsider speaks,
  // short enough for a loaded machine (10 001 steps).
  const std::string scenario = dir + "/outsider.yaml";
  std::ofstream(scenario)
      << "scenario: outsider-run\n"
         "motor: { period_ms: 10, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }\n"
         "vehicle: { period_ms: 10 }\nterrain: { period_ms: 10 }\ndrive: { cutoff_s: 80 }\n"
         "end: { max_time_s: 100, stop_when_at_rest: false }\n";
  // Paced at 20 x: it lasts 5 s on any machine, so the outsider speaks while it runs.
  BackgroundProcess run = start_process(COSIM_BINARY, {"run", scenario, "--out", dir + "/out",
                                                       "--domain", "63", "--run-id", "besieged",
                                                       "--realtime-factor", "20"});
  ASSERT_GT(wait_until_under_way(run, scenario, "cosim-vehicle", dir + "/out/run.db", 200), 0);

  // In the run's partition (its run id): an outsider that knows which run to attack.
  DdsParticipant outsider(63, "outsider", {}, {}, run_partitions("besieged", false));
  auto commands = outsider.writer<RunControl>(QosKind::status, kRunControlTopic);
  // Until every participant's command reader has matched it (bounded: discovery).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (commands->matched_readers() < 4 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::yield();
  ASSERT_GE(commands->matched_readers(), 4) << "the run's participants never matched";
  auto send = [&](RunCommand command, SimTimeNs final_time_ns, const std::string& admitted) {
    RunControl c;
    c.run_id("besieged");
    c.command(static_cast<std::int32_t>(command));
    c.final_time_ns(final_time_ns);
    c.reason("forged by an outsider");
    c.admitted(admitted);
    commands->write(c);
  };
  send(RunCommand::start, -1, "0102030405060708090a0b0c");  // "admit me instead"
  send(RunCommand::stop, 1'000'000'000, "");                // "the run ends at 1 s"
  send(RunCommand::abort, -1, "");
  ASSERT_TRUE(commands->wait_for_acknowledgments(std::chrono::seconds(5)));

  const ProcessResult r = run.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ignored run commands from participant"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("forged by an outsider"), std::string::npos) << r.err;
  // Every step of the 100 s at 10 ms is there, and the recording says it completed.
  EXPECT_EQ(recorded_rows(dir + "/out/run.db", "vehicle_state"), 10001);
  EXPECT_EQ(query_integer(
                dir + "/out/run.db",
                "SELECT COUNT(*) FROM metadata WHERE key = 'outcome' AND value = 'completed'", -1),
            1);
}

TEST(StaleParticipant, OfAnEarlierRunWithTheSameRunIdIsNotAdmitted) {
  const std::string dir = fresh_dir("stale");
  // A terrain left over from a killed run with run id "reused", still reporting its step
  // 3800 (its status is durable: the orchestrator reads it as soon as it joins).
  DdsParticipant stale(65, "terrain", {}, {}, run_partitions("reused", false));
  const auto status =
      report_status(stale, "reused", "terrain", ParticipantState::running, 3800, 200'000'000);
  // Paced to 2 s of wall time: unpaced the floor's 50 steps can be over before discovery
  // has brought the leftover's status to the orchestrator (seen once on a loaded machine).
  const ProcessResult r =
      run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", dir + "/out", "--domain",
                 "65", "--run-id", "reused", "--realtime-factor", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Refused and named: as a leftover of an earlier run when its status is seen first, else
  // because the run's own terrain already holds the role.
  const std::string named = "participant terrain (role terrain) from " + stale.guid_prefix() + " refused: ";
  EXPECT_TRUE(r.err.find(named + "it reports step 3800 before the run has started") != std::string::npos ||
              r.err.find(named + "that role is already taken") != std::string::npos)
      << r.err;
  // The run's own terrain was admitted: the floor's tables as ever.
  expect_tables_identical(dir + "/out/run.db", flat_reference_db(), 50);
}

TEST(KilledOrchestrator, IsNoticedByAnExternalParticipantWithinItsLease) {
  const std::string dir = fresh_dir("killed-orchestrator");
  const std::string scenario =
      long_run_scenario(dir, "orphaned", "", ", implementation: external");
  BackgroundProcess terrain = start_process(
      service_binary("cosim-terrain"),
      {"--scenario", scenario, "--domain", "74", "--run-id", "orphaned"});
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir + "/out", "--domain", "74", "--run-id", "orphaned"});
  const int orchestrator =
      wait_until_under_way(run, scenario, "cosim-orchestrator", dir + "/out/run.db", 200);
  ASSERT_GT(orchestrator, 0);
  ASSERT_EQ(kill(orchestrator, SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  const ProcessResult t = terrain.wait();
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_EQ(t.exit_code, 4) << t.err;  // aborted
  EXPECT_NE(t.err.find("run aborted: the orchestrator (participant "), std::string::npos) << t.err;
  EXPECT_NE(t.err.find(") was lost: it left or stopped answering within its lease"),
            std::string::npos)
      << t.err;
  // Its lease is 0.6 s; the step timeout it used to wait for is 21 s.
  EXPECT_LT(after_s, 3.0) << t.err;
  EXPECT_EQ(run.wait().exit_code, 1);
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

/// Busy loops, one per core, stopped when it goes out of scope.
class BusyLoops {
 public:
  explicit BusyLoops(unsigned count) {
    for (unsigned i = 0; i < count; ++i)
      hogs_.push_back(start_process("/bin/sh", {"-c", "while :; do :; done"}));
  }
  ~BusyLoops() {
    for (BackgroundProcess& h : hogs_) {
      kill(h.pid, SIGKILL);
      h.wait();
    }
  }
  BusyLoops(const BusyLoops&) = delete;
  BusyLoops& operator=(const BusyLoops&) = delete;

 private:
  std::vector<BackgroundProcess> hogs_;
};

TEST(CpuHog, APacedRunKeepsGoingAndStaysBitIdentical) {
  const std::string dir = fresh_dir("cpu-hog");
  const std::string scenario = source_path("configs/examples/flat_1ms.yaml");
  const std::string reference = dir + "/reference";
  ASSERT_EQ(run_cosim({"run", scenario, "--out", reference, "--mode", "in-process"}).exit_code, 0);
  ProcessResult r;
  {
    // As many busy loops as cores, at the same priority as the run.
    const BusyLoops hog(std::max(1u, std::thread::hardware_concurrency()));
    r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "75", "--realtime-factor",
                   "4"});
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_tables_identical(dir + "/out/run.db", reference + "/run.db", 10000);
}

TEST(CopiedGuidPrefix, ThatLeavesIsNamedWhenThePeersDropTheRealParticipant) {
  const std::string dir = fresh_dir("copied-prefix");
  const std::string scenario = long_run_scenario(dir, "impostor");
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir + "/out", "--domain", "76", "--run-id", "copied"});
  ASSERT_GT(wait_until_under_way(run, scenario, "cosim-terrain", dir + "/out/run.db", 200), 0);
  // The terrain's GUID prefix, as anyone on the domain sees it.
  std::string terrain;
  {
    const DomainObserver observer(76);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (terrain.empty() && std::chrono::steady_clock::now() < deadline) {
      for (const ParticipantSeen& p : observer.participants())
        if (p.name == "terrain") terrain = p.guid_prefix;
      if (terrain.empty()) observer.wait_for_change(std::chrono::milliseconds(200));
    }
  }
  ASSERT_EQ(terrain.size(), 24u) << "the terrain was never seen";
  // A participant with the terrain's GUID prefix joins and leaves (its goodbye names the
  // prefix, so every peer drops the real terrain).
  {
    namespace fdds = eprosima::fastdds::dds;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
    qos.name("impostor");
    for (int i = 0; i < 12; ++i)
      qos.wire_protocol().prefix.value[i] =
          static_cast<unsigned char>(std::stoi(terrain.substr(2 * i, 2), nullptr, 16));
    fdds::DomainParticipant* impostor = factory->create_participant(76, qos);
    ASSERT_NE(impostor, nullptr);
    factory->delete_participant(impostor);
  }
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // The peers drop the real terrain; what follows depends on timing (it is lost, or found
  // again and its old samples sent again), but the failure names the copied prefix.
  const bool lost =
      r.err.find("participant terrain (role terrain) was lost ") != std::string::npos &&
      r.err.find(": its DDS participant " + terrain +
                 " said goodbye without reporting an end (its process ended, or "
                 "another participant with its GUID prefix left the domain)") != std::string::npos;
  const bool noted = r.err.find("discovery saw participant terrain (" + terrain +
                                ") leave while it was running: another participant with its GUID "
                                "prefix left the domain, and every peer dropped it") !=
                         std::string::npos &&
                     r.err.find(" failed (after terrain's GUID prefix left the domain): ") !=
                         std::string::npos;
  EXPECT_TRUE(lost || noted) << r.err;
  // The orchestrator ends the run, not the launcher's interrupt: the recording says why.
  const std::string outcome = recorded_metadata(dir + "/out/run.db", "outcome");
  EXPECT_TRUE(outcome.find("terrain's GUID prefix left the domain") != std::string::npos ||
              outcome.find(terrain + " said goodbye") != std::string::npos)
      << outcome;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(Flood, OfForeignSamplesLeavesTheRunBitIdentical) {
  const std::string dir = fresh_dir("flood");
  const std::string scenario = source_path("configs/paper/flat.yaml");
  const std::string reference = dir + "/reference";
  ASSERT_EQ(run_cosim({"run", scenario, "--out", reference, "--mode", "in-process"}).exit_code, 0);
  // An outsider writing vehicle_kinematics for ev1, at about 10 000 samples/s, for the
  // whole run.
  ProcessResult r;
  long long written = 0;
  std::string prefix;
  {
    const Flooder outsider(78, /*pause_every=*/10, run_partitions("flooded", false));
    prefix = outsider.guid_prefix();
    r = run_cosim(
        {"run", scenario, "--out", dir + "/out", "--domain", "78", "--run-id", "flooded"});
    written = outsider.written();
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(written, 1000);
  // Each reader names the outsider once, and refuses all it sent.
  EXPECT_NE(r.err.find("rejected samples on vehicle_kinematics from writer " + prefix.substr(0, 8) +
                       "." + prefix.substr(8, 8) + "." + prefix.substr(16, 8) + "|"),
            std::string::npos)
      << r.err;
  expect_tables_identical(dir + "/out/run.db", reference + "/run.db", 40);
}

TEST(DeletedRecording, FailsTheRunAtTheNextCommitNamingTheFile) {
  const std::string dir = fresh_dir("deleted-recording");
  const std::string scenario =
      long_run_scenario(dir, "deleted", "logger: { commit_interval_s: 0.1 }\n");
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", scenario, "--out", dir + "/out", "--domain", "69"});
  ASSERT_GT(wait_until_under_way(run, scenario, "cosim-logger", dir + "/out/run.db", 100), 0);
  ASSERT_EQ(std::remove((dir + "/out/run.db").c_str()), 0);
  const auto removed_at = std::chrono::steady_clock::now();
  const ProcessResult r = run.wait();
  const double after_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - removed_at).count();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find(dir + "/out/run.db: the recording was deleted or replaced while the run "
                             "was writing it"),
            std::string::npos)
      << r.err;
  // At once, not after the run's 600 s of simulated time.
  EXPECT_LT(after_s, 5.0) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

}  // namespace
}  // namespace cosim::testing
