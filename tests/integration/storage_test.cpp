// Storage faults (issue 19): a file system that fills up, an output folder made read-only,
// a logger killed mid-run. Whatever happens, run.db alone holds every step committed
// before the fault, bit-identical to an undisturbed run, its outcome says how the run
// ended, and the run's exit code and last line say what went wrong and what is kept.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "process.hpp"

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

/// The files of `dir`, by name.
std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

std::string outcome_of(const std::string& db) { return recorded_metadata(db, "outcome"); }

/// Every recorded row of `table` in `db` is the same, bit for bit, as that row of the
/// undisturbed `reference`, and there are more than `at_least` of them, from step 0 on.
void expect_prefix_of(const std::string& db, const std::string& reference, const std::string& table,
                      std::size_t at_least) {
  const auto rows = table_bits(db, table);
  const auto all = table_bits(reference, table);
  ASSERT_GT(rows.size(), at_least) << table;
  ASSERT_LT(rows.size(), all.size()) << table << ": the fault cut nothing short";
  for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_EQ(rows[i], all[i]) << table << " row " << i;
}

std::string reference_run() {
  static const std::string dir = [] {
    const std::string out = fresh_dir("storage-reference");
    const ProcessResult r = run_cosim(
        {"run", source_path("configs/examples/flat_1ms.yaml"), "--out", out, "--mode", "in-process"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return dir + "/run.db";
}

/// Runs the 1 ms flat floor into a 1 MiB file system of its own (a tmpfs in a private mount
/// namespace, made with unshare), then copies what it left there to DIR/kept.
ProcessResult run_on_a_full_disk(const std::string& dir, const std::string& mode,
                                 const std::string& domain) {
  fs::create_directories(dir + "/small");
  fs::create_directories(dir + "/kept");
  const std::string script = "mount --make-rprivate / && mount -t tmpfs -o size=1m tmpfs '" + dir +
                             "/small' || exit 99\n'" COSIM_BINARY "' run '" +
                             source_path("configs/examples/flat_1ms.yaml") + "' --out '" + dir +
                             "/small' --mode " + mode + " --domain " + domain +
                             "\ncode=$?\ncp -a '" + dir + "/small/.' '" + dir + "/kept/'\nexit $code\n";
  return run_program({"unshare", "--mount", "sh", "-c", script});
}

/// Why run_on_a_full_disk could not make its file system ("" when it could).
std::string tmpfs_missing(const ProcessResult& r) {
  return r.exit_code == 99 ? "cannot mount a tmpfs in a private mount namespace: " + r.err : "";
}

void expect_full_disk_handled(const std::string& dir, const ProcessResult& r) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string db = dir + "/kept/run.db";
  EXPECT_NE(r.err.find(dir + "/small/run.db: COMMIT: database or disk is full"), std::string::npos)
      << r.err;
  // run.db alone: no journal, WAL or reserve left beside it.
  EXPECT_EQ(files_in(dir + "/kept"), std::vector<std::string>{"run.db"});
  EXPECT_EQ(integrity_check(db), "ok");
  EXPECT_EQ(outcome_of(db), "failed: " + dir + "/small/run.db: COMMIT: database or disk is full");
  // Every step committed before the disk filled, bit for bit: 1 MiB holds about 3 s.
  for (const char* table : {"vehicle_state", "motor_state", "terrain_state", "vehicle_kinematics"})
    expect_prefix_of(db, reference_run(), table, 1000);
}

TEST(FullDisk, DistributedRunKeepsEveryCommittedStepInRunDbAloneAndSaysFailed) {
  const std::string dir = fresh_dir("full-disk-distributed");
  const ProcessResult r = run_on_a_full_disk(dir, "distributed", "70");
  SKIP_OR_FAIL_IF_MISSING(tmpfs_missing(r));
  expect_full_disk_handled(dir, r);
  // The last line says what the recording holds, read from it.
  EXPECT_NE(r.err.find("run failed (1); the recording " + dir + "/small/run.db holds every topic "
                       "up to t = "),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(processes_matching(dir).empty()) << "a process was left running";
}

TEST(FullDisk, InProcessRunKeepsEveryCommittedStepInRunDbAloneAndSaysFailed) {
  const std::string dir = fresh_dir("full-disk-in-process");
  const ProcessResult r = run_on_a_full_disk(dir, "in-process", "71");
  SKIP_OR_FAIL_IF_MISSING(tmpfs_missing(r));
  expect_full_disk_handled(dir, r);
}

TEST(ReadOnlyOut, AnOutputFolderMadeReadOnlyMidRunIsAnErrorAndTheRecordingStaysWhole) {
  const std::string dir = fresh_dir("read-only-out");
  const std::string out = dir + "/out";
  fs::create_directories(out);
  // Not root: a user namespace whose user 1000 is this user without its capabilities, so
  // that the folder's permissions hold for it (root would write anyway).
  SKIP_OR_FAIL_IF_MISSING(
      run_program({"unshare", "--user", "--map-user=1000", "--map-group=1000", "true"}).exit_code ==
              0
          ? ""
          : "cannot make a user namespace (unshare --user)");
  const std::string scenario = source_path("configs/examples/flat_1ms.yaml");
  // Paced at 4 x: 2.5 s, so that the folder turns read-only while the run writes.
  BackgroundProcess run = start_process(
      "/usr/bin/unshare", {"--user", "--map-user=1000", "--map-group=1000", COSIM_BINARY, "run",
                           scenario, "--out", out, "--domain", "72", "--realtime-factor", "4"});
  ASSERT_GT(wait_until_under_way(run, out, "cosim-logger", out + "/run.db", 100), 0);
  ASSERT_EQ(chmod(out.c_str(), 0555), 0);
  const ProcessResult r = run.wait();
  chmod(out.c_str(), 0755);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  // What could not be written is named, and the run does not pass as a success.
  EXPECT_NE(r.err.find(out + "/run.db-journal: cannot remove: Permission denied; the recording "
                             "itself is complete (outcome \"completed\")"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out + "/summary.json"));
  // The recording is whole: every step of the 10 s, the same as the undisturbed run.
  EXPECT_EQ(outcome_of(out + "/run.db"), "completed");
  expect_tables_identical(out + "/run.db", reference_run(), 10000);
  EXPECT_TRUE(processes_matching(out).empty()) << "a process was left running";
}

TEST(KilledLogger, LeavesOneReadableRecordingThatSaysItWasNotClosed) {
  const std::string dir = fresh_dir("killed-logger");
  const std::string scenario = long_run_scenario(dir, "killed-logger", "logger: { commit_interval_s: 0.1 }\n");
  BackgroundProcess run =
      start_process(COSIM_BINARY, {"run", scenario, "--out", dir + "/out", "--domain", "73"});
  const int logger = wait_until_under_way(run, scenario, "cosim-logger", dir + "/out/run.db", 500);
  ASSERT_GT(logger, 0);
  ASSERT_EQ(kill(logger, SIGKILL), 0);
  const ProcessResult r = run.wait();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string db = dir + "/out/run.db";
  EXPECT_EQ(files_in(dir + "/out"), std::vector<std::string>{"run.db"});
  EXPECT_EQ(integrity_check(db), "ok");
  EXPECT_EQ(outcome_of(db), "failed: the logger ended without closing the recording");
  // The steps it holds have no gap, from step 0.
  const long long rows = recorded_rows(db);
  EXPECT_GE(rows, 500);
  EXPECT_EQ(query_integer(db, "SELECT MAX(step) + 1 FROM vehicle_state", -1), rows);
  EXPECT_NE(r.err.find("holds every topic up to t = "), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

}  // namespace
}  // namespace cosim::testing
