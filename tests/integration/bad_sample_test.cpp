// Samples that must not enter a run: from a writer that was not admitted, or with a bad
// stamp from an admitted one. Each is rejected with one log line naming topic, writer and
// reason; the scenario's faults.bad_sample says whether the run then aborts or goes on.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "cosim/dds.hpp"
#include "process.hpp"

namespace cosim::testing {
namespace {

/// The paper's flat floor with the terrain replayed from a recording whose terrain_state
/// step 7 carries a wrong time stamp; `extra` is appended to the scenario.
std::string corrupted_replay(const std::string& dir, const std::string& extra) {
  const ProcessResult original = run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out",
                                            dir + "/original", "--mode", "in-process"});
  EXPECT_EQ(original.exit_code, 0) << original.err;
  sqlite3* db = nullptr;
  sqlite3_open((dir + "/original/run.db").c_str(), &db);
  sqlite3_exec(db, "UPDATE terrain_state SET sim_time_ns = sim_time_ns + 1 WHERE step = 7", nullptr,
               nullptr, nullptr);
  sqlite3_close(db);
  std::string scenario = read_text(source_path("tests/fixtures/role_form/flat.yaml"));
  scenario.replace(scenario.find("terrain:\n"), 9,
                   "terrain:\n  replay: " + dir + "/original/run.db\n");
  const std::string path = dir + "/corrupted.yaml";
  std::ofstream(path) << scenario << extra;
  return path;
}

TEST(BadSample, AWrongStampFromAnAdmittedWriterAbortsTheRunByDefault) {
  const std::string dir = fresh_dir("bad-stamp-abort");
  const std::string scenario = corrupted_replay(dir, "");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir, "--domain", "140"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("rejected sample on terrain_state from writer"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stamp sim_time_ns 1400000001 is not step 7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("faults.bad_sample: abort"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(BadSample, IgnoredBadStampsLeaveTheRunWaitingUntilTheOrchestratorNamesTheWriter) {
  const std::string dir = fresh_dir("bad-stamp-ignore");
  const std::string scenario =
      corrupted_replay(dir, "faults: { bad_sample: ignore }\ntimeouts: { step_s: 1 }\n");
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir, "--domain", "141"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("rejected sample on terrain_state from writer"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("terrain (role terrain) has not delivered terrain_state step 7"),
            std::string::npos)
      << r.err;
}

TEST(BadSample, AWriterThatWasNotAdmittedIsIgnoredAndTheRunIsUndisturbed) {
  const std::string dir = fresh_dir("intruder");
  const std::string reference = flat_reference_db();
  // An intruder in the run's domain floods terrain_state with NaN, unknown vehicles and
  // stamps from the future before and during the run.
  // It knows the run id, so it is in the run's partition.
  DdsParticipant intruder(142, "intruder", {}, {}, run_partitions("intruded", false));
  auto writer = intruder.writer<TerrainState>(QosKind::step_data);
  BackgroundProcess run = start_process(
      COSIM_BINARY, {"run", source_path("configs/paper/flat.yaml"), "--out", dir, "--domain", "142",
                     "--run-id", "intruded", "--service-log-level", "warn"});
  TerrainState bad;
  for (int i = 0; i < 400 && writer->matched_readers() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));  // wait for readers, bounded
  }
  for (Step n = 0; n < 60; ++n) {
    bad.vehicle_id(n % 3 == 0 ? "ghost" : "ev1");
    bad.step(static_cast<std::uint64_t>(n % 2 == 0 ? n : n + 1000000));
    bad.sim_time_ns(static_cast<SimTimeNs>(bad.step()) * 200'000'000);
    bad.slope_rad(std::numeric_limits<double>::quiet_NaN());
    bad.rolling_coefficient(n % 5 == 0 ? std::numeric_limits<double>::infinity() : 0.9);
    writer->write(bad);
  }
  const ProcessResult r = run.wait();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(table_bits(dir + "/run.db", "vehicle_state"), table_bits(reference, "vehicle_state"));
  EXPECT_EQ(table_bits(dir + "/run.db", "terrain_state"), table_bits(reference, "terrain_state"));
  if (writer->matched_readers() >= 2) {
    EXPECT_NE(r.err.find("from writer"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not an admitted participant"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace cosim::testing
