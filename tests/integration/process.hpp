#pragma once
// Running the cosim binary from a test, and reading what it recorded.
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

/// In a TEST body: `why` (a string, "" when the capability is there) names what the test
/// needs and this machine lacks (root, network or mount or user namespaces). The test then
/// skips, unless COSIM_REQUIRE_NETNS is set (.ci/run sets it: CI runs as root, so a skip
/// there would hide a lost capability), where it fails.
#define SKIP_OR_FAIL_IF_MISSING(why_expression)                                      \
  if (const std::string why = (why_expression); !why.empty()) {                      \
    if (std::getenv("COSIM_REQUIRE_NETNS") != nullptr)                               \
      FAIL() << why << " (COSIM_REQUIRE_NETNS is set: these tests must run here)"; \
    GTEST_SKIP() << why;                                                             \
  }

namespace cosim::testing {

struct ProcessResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs COSIM_BINARY with `args` to completion (no shell), capturing both streams.
ProcessResult run_cosim(const std::vector<std::string>& args);

/// Runs `words` (the program looked up in PATH) to completion, capturing both streams.
ProcessResult run_program(const std::vector<std::string>& words);

/// A process started in the background, its stderr captured. One still running when it
/// goes out of scope (a test that failed an assertion and returned early) is stopped:
/// SIGTERM, SIGKILL 5 s later, and reaped, so that no test leaves a run behind. Started
/// processes also get SIGTERM should the test binary itself die (PR_SET_PDEATHSIG).
struct BackgroundProcess {
  int pid = -1;
  std::string err_path;
  BackgroundProcess() = default;
  BackgroundProcess(BackgroundProcess&& other) noexcept;
  BackgroundProcess& operator=(BackgroundProcess&& other) noexcept;
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;
  ~BackgroundProcess();
  /// Whether it is still running (reaps it once it has ended, without blocking).
  bool running();
  /// Waits for it to end; returns its exit code and stderr.
  ProcessResult wait();

 private:
  /// Stops it if it still runs (SIGTERM, SIGKILL 5 s later) and reaps it.
  void stop();
  bool ended_ = false;
  int status_ = 0;
};

/// Starts `binary args...` without waiting (no shell).
BackgroundProcess start_process(const std::string& binary, const std::vector<std::string>& args);

/// Path of a service binary beside COSIM_BINARY (e.g. "cosim-terrain").
std::string service_binary(const std::string& name);

/// A double as table_bits() writes it: "f:" and its bit pattern, so equal text means
/// bit-identical values.
std::string double_bits(double value);

/// A JSON value (from `cosim export --format json` or `cosim echo`) as table_bits() writes
/// the same cell: doubles by bit pattern, strings as they are, integers as digits.
std::string json_cell_bits(const nlohmann::ordered_json& value);

/// Every row of `table`, ordered by (step, vehicle_id), as exact bit patterns: two tables
/// compare equal only if every double is bit-identical.
std::vector<std::vector<std::string>> table_bits(const std::string& db_path,
                                                 const std::string& table);

/// A file's whole text ("" when it cannot be read).
std::string read_text(const std::string& path);

/// A fresh, empty folder for one test's output.
std::string fresh_dir(const std::string& name);

/// Process ids whose command line contains `needle` (other than this process).
std::vector<int> processes_matching(const std::string& needle);

std::string source_path(const std::string& relative);

/// Rows in `table` of a recording being written (0 while it cannot be read yet).
long long recorded_rows(const std::string& db_path, const std::string& table = "vehicle_state");

/// The recording's metadata value of `key` ("" when it has none or cannot be read).
std::string recorded_metadata(const std::string& db_path, const std::string& key);

/// The integer that `sql` (one row, one column) gives on `db_path`, or `fallback` when the
/// database cannot be read or the value is NULL. Waits up to 1 s on a write lock.
long long query_integer(const std::string& db_path, const std::string& sql, long long fallback);

/// The run.db of the paper's flat floor (configs/paper/flat.yaml) run in-process, made once
/// per test program: what a distributed run of that floor must give bit for bit.
const std::string& flat_reference_db();

/// The role-form flat floor (tests/fixtures/role_form/flat.yaml) with `terrain_keys` (whole
/// lines) added to its terrain section and `extra` after the rest, written to
/// DIR/scenario.yaml; its path.
std::string flat_with_terrain(const std::string& dir, const std::string& terrain_keys,
                              const std::string& extra = "");

/// A long run written to DIR/long.yaml and its path: every role at 10 ms, power on for
/// 500 s, up to 600 s, no stop at rest. `terrain_keys` (", key: value") go into the terrain
/// section, `extra` (whole lines) after the rest.
std::string long_run_scenario(const std::string& dir, const std::string& name,
                              const std::string& extra = "", const std::string& terrain_keys = "");

/// Waits (polling, bounded to 30 s) until the service `binary_name` of the run of
/// `scenario` is running and `db_path` holds at least `steps` vehicle steps; returns the
/// service's pid. On failure it interrupts `run` and returns -1 after reporting why.
int wait_until_under_way(BackgroundProcess& run, const std::string& scenario,
                         const std::string& binary_name, const std::string& db_path,
                         long long steps);

/// Checks that every step table of the paper's system in `db` has more than `more_than` rows
/// and is, bit for bit, the table of `reference_db`.
void expect_tables_identical(const std::string& db, const std::string& reference_db,
                             std::size_t more_than = 0);
/// The same for `tables` (a component's, a second motor's).
void expect_tables_identical(const std::string& db, const std::string& reference_db,
                             std::size_t more_than, const std::vector<std::string>& tables);

/// `PRAGMA integrity_check` of a database: "ok" when sound.
std::string integrity_check(const std::string& db_path);

/// The rows `sql` gives on `db_path`, every column read as a double.
std::vector<std::vector<double>> query_rows(const std::string& db_path, const std::string& sql);

}  // namespace cosim::testing
