#include "process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace cosim::testing {
namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string source_path(const std::string& relative) {
  return (fs::path(COSIM_SOURCE_DIR) / relative).string();
}

std::string fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cosim-it-" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string service_binary(const std::string& name) {
  return (fs::path(COSIM_BINARY).parent_path() / name).string();
}

namespace {

/// In a forked child: end with the test binary, which may be killed by its timeout.
void end_with_parent(pid_t parent) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);  // it died before the line above
}

}  // namespace

BackgroundProcess start_process(const std::string& binary, const std::vector<std::string>& args) {
  BackgroundProcess p;
  const pid_t parent = getpid();
  p.err_path = fresh_dir("background-" + std::to_string(std::rand())) + "/stderr";
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(binary.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  p.pid = fork();
  if (p.pid < 0) throw std::runtime_error("fork failed");
  if (p.pid == 0) {
    end_with_parent(parent);
    const int err_fd = open(p.err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(err_fd, 2);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return p;
}

BackgroundProcess::BackgroundProcess(BackgroundProcess&& other) noexcept
    : pid(std::exchange(other.pid, -1)),
      err_path(std::move(other.err_path)),
      ended_(other.ended_),
      status_(other.status_) {}

BackgroundProcess& BackgroundProcess::operator=(BackgroundProcess&& other) noexcept {
  if (this != &other) {
    stop();
    pid = std::exchange(other.pid, -1);
    err_path = std::move(other.err_path);
    ended_ = other.ended_;
    status_ = other.status_;
  }
  return *this;
}

BackgroundProcess::~BackgroundProcess() { stop(); }

void BackgroundProcess::stop() {
  if (pid <= 0 || !running()) return;
  kill(pid, SIGTERM);
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (running() && std::chrono::steady_clock::now() < limit)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // reaping, bounded
  if (running()) {
    kill(pid, SIGKILL);
    waitpid(pid, &status_, 0);
  }
}

bool BackgroundProcess::running() {
  if (!ended_ && waitpid(pid, &status_, WNOHANG) == pid) ended_ = true;
  return !ended_;
}

ProcessResult BackgroundProcess::wait() {
  if (!ended_) waitpid(pid, &status_, 0);
  ended_ = true;
  const int status = status_;
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.err = read_text(err_path);
  return result;
}

ProcessResult run_program(const std::vector<std::string>& words) {
  const fs::path capture = fs::path(fresh_dir("capture-" + std::to_string(std::rand())));
  const std::string out_path = (capture / "stdout").string();
  const std::string err_path = (capture / "stderr").string();
  std::vector<char*> argv;
  for (const auto& w : words) argv.push_back(const_cast<char*>(w.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    end_with_parent(parent);
    const int out_fd = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_text(out_path);
  result.err = read_text(err_path);
  fs::remove_all(capture);
  return result;
}

ProcessResult run_cosim(const std::vector<std::string>& args) {
  std::vector<std::string> words{COSIM_BINARY};
  words.insert(words.end(), args.begin(), args.end());
  return run_program(words);
}

std::string double_bits(double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return "f:" + std::to_string(bits);
}

std::string json_cell_bits(const nlohmann::ordered_json& value) {
  if (value.is_number_float()) return double_bits(value.get<double>());
  return value.is_string() ? value.get<std::string>() : value.dump();
}

std::vector<std::vector<std::string>> table_bits(const std::string& db_path,
                                                 const std::string& table) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot open " + db_path);
  }
  sqlite3_stmt* s = nullptr;
  const std::string sql = "SELECT * FROM " + table + " ORDER BY step, vehicle_id";
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db);
    sqlite3_close(db);
    throw std::runtime_error(db_path + ": " + message);
  }
  std::vector<std::vector<std::string>> rows;
  while (sqlite3_step(s) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      if (sqlite3_column_type(s, c) == SQLITE_FLOAT) {
        row.push_back(double_bits(sqlite3_column_double(s, c)));
      } else {
        row.push_back(reinterpret_cast<const char*>(sqlite3_column_text(s, c)));
      }
    }
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

std::vector<int> processes_matching(const std::string& needle) {
  std::vector<int> found;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int pid = std::stoi(name);
    if (pid == getpid()) continue;
    std::string cmdline = read_text(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(needle) != std::string::npos) found.push_back(pid);
  }
  return found;
}

long long query_integer(const std::string& db_path, const std::string& sql, long long fallback) {
  sqlite3* db = nullptr;
  long long value = fallback;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 1000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW && sqlite3_column_type(s, 0) != SQLITE_NULL) {
      value = sqlite3_column_int64(s, 0);
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return value;
}

std::string recorded_metadata(const std::string& db_path, const std::string& key) {
  sqlite3* db = nullptr;
  std::string value;
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "SELECT value FROM metadata WHERE key = ?", -1, &s, nullptr) ==
        SQLITE_OK) {
      sqlite3_bind_text(s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
      if (sqlite3_step(s) == SQLITE_ROW)
        value = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return value;
}

long long recorded_rows(const std::string& db_path, const std::string& table) {
  return query_integer(db_path, "SELECT COUNT(*) FROM " + table, 0);
}

void expect_tables_identical(const std::string& db, const std::string& reference_db,
                             std::size_t more_than) {
  expect_tables_identical(db, reference_db, more_than,
                          {"vehicle_state", "motor_state", "terrain_state", "vehicle_kinematics"});
}

void expect_tables_identical(const std::string& db, const std::string& reference_db,
                             std::size_t more_than, const std::vector<std::string>& tables) {
  for (const std::string& table : tables) {
    const auto rows = table_bits(db, table);
    EXPECT_GT(rows.size(), more_than) << table << " of " << db;
    EXPECT_EQ(rows, table_bits(reference_db, table))
        << table << " differs between " << db << " and " << reference_db;
  }
}

const std::string& flat_reference_db() {
  static const std::string db = [] {
    const std::string dir = fresh_dir("flat-reference");
    EXPECT_EQ(run_cosim({"run", source_path("configs/paper/flat.yaml"), "--out", dir, "--mode",
                         "in-process"})
                  .exit_code,
              0);
    return dir + "/run.db";
  }();
  return db;
}

std::string flat_with_terrain(const std::string& dir, const std::string& terrain_keys,
                              const std::string& extra) {
  std::string scenario = read_text(source_path("tests/fixtures/role_form/flat.yaml"));
  const std::string section = "terrain:\n";
  scenario.replace(scenario.find(section), section.size(), section + terrain_keys);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream(path) << scenario << extra;
  return path;
}

std::string long_run_scenario(const std::string& dir, const std::string& name,
                              const std::string& extra, const std::string& terrain_keys) {
  const std::string path = dir + "/long.yaml";
  std::ofstream(path) << "scenario: " << name << R"(
motor: { period_ms: 10, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }
vehicle: { period_ms: 10 }
terrain: { period_ms: 10)"
                      << terrain_keys << R"( }
drive: { cutoff_s: 500 }
end: { max_time_s: 600, stop_when_at_rest: false }
)" << extra;
  return path;
}

int wait_until_under_way(BackgroundProcess& run, const std::string& scenario,
                         const std::string& binary_name, const std::string& db_path,
                         long long steps) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  int service = -1;
  while (std::chrono::steady_clock::now() < deadline) {
    for (int pid : processes_matching(scenario)) {
      std::ifstream cmdline("/proc/" + std::to_string(pid) + "/cmdline");
      std::string text((std::istreambuf_iterator<char>(cmdline)), {});
      if (text.find(binary_name) != std::string::npos) service = pid;
    }
    if (service > 0 && recorded_rows(db_path) >= steps) return service;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // polling a state, bounded
  }
  kill(run.pid, SIGINT);
  ADD_FAILURE() << "the run did not get under way: " << run.wait().err;
  return -1;
}

std::string integrity_check(const std::string& db_path) {
  sqlite3* db = nullptr;
  std::string result = "cannot open";
  if (sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr) == SQLITE_OK &&
        sqlite3_step(s) == SQLITE_ROW) {
      result = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    }
    sqlite3_finalize(s);
  }
  sqlite3_close(db);
  return result;
}

std::vector<std::vector<double>> query_rows(const std::string& db_path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  std::vector<std::vector<double>> rows;
  while (s != nullptr && sqlite3_step(s) == SQLITE_ROW) {
    std::vector<double> row;
    for (int c = 0; c < sqlite3_column_count(s); ++c) row.push_back(sqlite3_column_double(s, c));
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return rows;
}

}  // namespace cosim::testing
