// Runs that share a DDS domain (issue 16): each run's participants meet in the partition
// named by its run id, so any number of runs share one domain without seeing each other;
// `--default-partition` keeps a run in DDS's default partition for participants written
// before partitions.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

/// The GUID prefixes of the participants a recording names (its `participants` metadata).
std::set<std::string> recorded_prefixes(const std::string& db) {
  std::set<std::string> prefixes;
  const auto participants = nlohmann::json::parse(recorded_metadata(db, "participants"), nullptr,
                                                  /*allow_exceptions=*/false);
  if (!participants.is_array()) return prefixes;
  for (const auto& p : participants)
    if (p.contains("guid_prefix")) prefixes.insert(p.at("guid_prefix").get<std::string>());
  return prefixes;
}

struct SharedRun {
  std::string scenario;
  std::vector<std::string> extra_tables;  ///< tables beyond the paper's four
  std::string run_id;
  std::string out;
  BackgroundProcess process;
};

TEST(Isolation, FourRunsOfDifferentScenariosOnOneDomainMatchEachRunAlone) {
  const std::string dir = fresh_dir("isolation-four");
  std::vector<SharedRun> runs;  // one by one: a run owns its process, which is not copied
  runs.push_back({source_path("configs/paper/flat.yaml"), {}, "shared-flat", "", {}});
  runs.push_back({source_path("configs/paper/upslope.yaml"), {}, "shared-upslope", "", {}});
  runs.push_back({source_path("configs/paper/downslope.yaml"), {}, "shared-downslope", "", {}});
  runs.push_back(
      {source_path("tests/fixtures/camera_flat.yaml"), {"camera_state"}, "shared-camera", "", {}});
  // All at once, on one domain: some 20 participants on few cores, for which announcements
  // grow as the square of their count. Each run gets the longer lease and join time such a
  // domain needs (docs/scenario.md, `timeouts`); tables do not depend on either.
  for (SharedRun& run : runs) {
    const std::string text = read_text(run.scenario);
    const std::string copy = dir + "/" + run.run_id + ".yaml";
    std::ofstream(copy) << text << "\ntimeouts: { liveliness_s: 3, join_s: 60 }\n";
    run.scenario = copy;
  }
  for (SharedRun& run : runs) {
    run.out = dir + "/" + run.run_id;
    run.process = start_process(COSIM_BINARY, {"run", run.scenario, "--out", run.out, "--domain",
                                               "79", "--run-id", run.run_id});
  }
  std::set<std::string> seen_prefixes;
  for (SharedRun& run : runs) {
    const ProcessResult r = run.process.wait();
    SCOPED_TRACE(run.run_id);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // No participant received another run's samples: nothing was rejected, nobody refused.
    EXPECT_EQ(r.err.find("rejected sample"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("refused"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("is not part of this run"), std::string::npos) << r.err;
    // Its admitted participants are its own: no GUID prefix is in two runs' recordings.
    const std::set<std::string> prefixes = recorded_prefixes(run.out + "/run.db");
    EXPECT_GE(prefixes.size(), 4u) << "the recording names too few participants";
    for (const std::string& prefix : prefixes)
      EXPECT_TRUE(seen_prefixes.insert(prefix).second) << prefix << " is in two runs";
  }
  // Each run's tables are those of the same scenario run alone.
  for (const SharedRun& run : runs) {
    SCOPED_TRACE(run.run_id);
    const std::string alone = dir + "/" + run.run_id + "-alone";
    ASSERT_EQ(run_cosim({"run", run.scenario, "--out", alone, "--mode", "in-process"}).exit_code,
              0);
    expect_tables_identical(run.out + "/run.db", alone + "/run.db", 10);
    if (!run.extra_tables.empty())
      expect_tables_identical(run.out + "/run.db", alone + "/run.db", 10, run.extra_tables);
  }
}

TEST(Isolation, AParticipantStartedForAnotherRunIsNotAdmitted) {
  const std::string dir = fresh_dir("isolation-wrong-run");
  const std::string scenario =
      flat_with_terrain(dir, "  implementation: external\n", "timeouts: { join_s: 3 }\n");
  // A terrain for run B, on the domain where run A waits for its terrain.
  BackgroundProcess stray =
      start_process(service_binary("cosim-terrain"),
                    {"--scenario", scenario, "--domain", "80", "--run-id", "run-b"});
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "80", "--run-id", "run-a"});
  ASSERT_EQ(kill(stray.pid, SIGTERM), 0);
  stray.wait();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("participant terrain (role terrain) never joined within 3 s"),
            std::string::npos)
      << r.err;
  // It was never seen: no hint of a participant in the default partition either.
  EXPECT_EQ(r.err.find("default partition"), std::string::npos) << r.err;
}

TEST(Isolation, AParticipantInTheDefaultPartitionIsNamedWhenItNeverJoins) {
  // A terrain written before runs had partitions announces itself in DDS's default one.
  const std::string dir = fresh_dir("isolation-legacy-hint");
  const std::string scenario =
      flat_with_terrain(dir, "  implementation: external\n", "timeouts: { join_s: 3 }\n");
  BackgroundProcess legacy = start_process(
      service_binary("cosim-terrain"),
      {"--scenario", scenario, "--domain", "81", "--run-id", "legacy", "--default-partition"});
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "81", "--run-id", "legacy"});
  ASSERT_EQ(kill(legacy.pid, SIGTERM), 0);
  legacy.wait();
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("participant terrain (role terrain) never joined (a participant terrain "
                       "announced itself for this run in DDS's default partition: it must join "
                       "the run's partition \"legacy\""),
            std::string::npos)
      << r.err;
}

TEST(Isolation, ARunWithDefaultPartitionKeepsParticipantsWrittenBeforePartitions) {
  const std::string dir = fresh_dir("isolation-default-partition");
  const std::string scenario = flat_with_terrain(dir, "  implementation: external\n");
  BackgroundProcess legacy = start_process(
      service_binary("cosim-terrain"),
      {"--scenario", scenario, "--domain", "82", "--run-id", "old-style", "--default-partition"});
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "82",
                                     "--run-id", "old-style", "--default-partition"});
  EXPECT_EQ(legacy.wait().exit_code, 0);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("--default-partition (DDS's default partition)"), std::string::npos)
      << r.err;
  expect_tables_identical(dir + "/out/run.db", flat_reference_db(), 10);
}

TEST(Isolation, ARunIdWithAPartitionWildcardIsRefusedNamingTheOption) {
  const ProcessResult r = run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out",
                                     fresh_dir("isolation-bad-id"), "--run-id", "run*"});
  EXPECT_EQ(r.exit_code, 2);
  // The first line names the option and why (CLI11 adds its "Run with --help" line).
  EXPECT_EQ(r.err.substr(0, r.err.find('\n')),
            "--run-id: a run id cannot hold any of * ? [ ] \\ (it names the run's DDS partition, "
            "where they are wildcards)")
      << r.err;
  EXPECT_TRUE(processes_matching("isolation-bad-id").empty());
}

}  // namespace
}  // namespace cosim::testing
