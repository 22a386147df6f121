#include "bench/bench_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "cosim/host.hpp"
#include "cosim/step_times.hpp"

namespace cosim::bench {
namespace {

namespace fs = std::filesystem;

/// The "Key:   N kB" value of /proc/PID/status, or -1.
long status_kb(const std::string& status, const std::string& key) {
  const auto at = status.find(key + ":");
  if (at == std::string::npos) return -1;
  return std::strtol(status.c_str() + at + key.size() + 1, nullptr, 10);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The direct children of `pid`, from /proc/PID/task/*/children.
std::vector<pid_t> children_of(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::istringstream in(read_text(task.path().string() + "/children"));
    pid_t child = 0;
    while (in >> child) out.push_back(child);
  }
  return out;
}

std::string program_name(pid_t pid) {
  const std::string cmdline = read_text("/proc/" + std::to_string(pid) + "/cmdline");
  const std::string argv0 = cmdline.substr(0, cmdline.find('\0'));
  return fs::path(argv0).filename().string();
}

}  // namespace

void MemorySampler::sample() {
  std::vector<pid_t> pending{root_};
  while (!pending.empty()) {
    const pid_t pid = pending.back();
    pending.pop_back();
    const std::string status = read_text("/proc/" + std::to_string(pid) + "/status");
    const long rss = status_kb(status, "VmRSS");
    const long hwm = status_kb(status, "VmHWM");
    if (rss >= 0 && hwm >= 0) {
      Track& track = tracks_[pid];
      // Right after fork the child still runs the parent's program: start over at exec.
      const std::string name = program_name(pid);
      if (name != track.name) track = Track{name, 0, {}};
      track.peak_kb = std::max(track.peak_kb, hwm);
      track.rss_kb.push_back(rss);
    }
    for (pid_t child : children_of(pid)) pending.push_back(child);
  }
}

std::map<std::string, MemoryUse> MemorySampler::result() const {
  std::map<std::string, MemoryUse> out;
  for (const auto& [pid, track] : tracks_) {
    if (track.name.empty() || track.rss_kb.empty()) continue;
    std::vector<long> rss = track.rss_kb;
    std::nth_element(rss.begin(), rss.begin() + static_cast<long>(rss.size() / 2), rss.end());
    MemoryUse use{track.peak_kb, rss[rss.size() / 2], static_cast<int>(rss.size())};
    MemoryUse& kept = out[track.name];
    if (use.peak_kb > kept.peak_kb) kept = use;
  }
  return out;
}

Process::Process(const ProcessSpec& spec) {
  std::vector<std::string> env_text, env_removed;
  for (const auto& [key, value] : spec.env) {
    if (value.empty()) {
      env_removed.push_back(key);
    } else {
      env_text.push_back(key + "=" + value);
    }
  }
  std::vector<char*> argv{const_cast<char*>(spec.program.c_str())};
  for (const auto& a : spec.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  started_ns_ = wall_clock_ns();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the benchmark
    if (getppid() != parent) _exit(127);
    const int fd = open(spec.log_path.empty() ? "/dev/null" : spec.log_path.c_str(),
                        O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    for (const auto& key : env_removed) unsetenv(key.c_str());
    for (auto& text : env_text) putenv(text.data());
    execv(spec.program.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid_, pid_);  // also from here, so the group exists before we may signal it
}

Process::~Process() {
  if (!running_) return;
  kill(-pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
}

void Process::record(int status, const rusage& usage) {
  cpu_s_ = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
  ended_ns_ = wall_clock_ns();
  running_ = false;
  exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool Process::poll() {
  if (!running_) return true;
  int status = 0;
  rusage usage{};
  if (wait4(pid_, &status, WNOHANG, &usage) == pid_) record(status, usage);
  return !running_;
}

void Process::terminate() {
  if (running_) kill(-pid_, SIGTERM);
}

int Process::wait(std::chrono::milliseconds timeout, MemorySampler* sampler,
                  std::chrono::milliseconds sample_every) {
  if (!running_) return exit_code_;
  // The end is taken by a blocking waitpid here, so its time is exact; a watcher thread
  // samples memory meanwhile and enforces the timeout.
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  bool timed_out = false;
  std::thread watcher([&] {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<std::chrono::steady_clock::time_point> interrupt_sent;
    std::unique_lock<std::mutex> lock(mutex);
    while (!done) {
      // The child has a process group of its own, which a Ctrl-C on the benchmark does not
      // reach: pass it on, so that a run stops as an interrupted run does (and is waited for).
      // Again every 200 ms until it has ended: one that reaches the child between its fork
      // and its exec (still running the benchmark's handler) is lost with the exec, and the
      // run would go on to its end (seen once in CI, an hour-long run).
      const auto now = std::chrono::steady_clock::now();
      if (interrupt_requested() &&
          (!interrupt_sent || now - *interrupt_sent >= std::chrono::milliseconds(200))) {
        kill(-pid_, SIGINT);
        interrupt_sent = now;
      }
      if (sampler != nullptr) {
        lock.unlock();
        sampler->sample();
        lock.lock();
      }
      if (std::chrono::steady_clock::now() > deadline) {
        timed_out = true;
        kill(-pid_, SIGKILL);
        return;
      }
      ended.wait_for(lock, sampler != nullptr ? sample_every : std::chrono::milliseconds(200),
                     [&] { return done; });
    }
  });
  int status = 0;
  rusage usage{};  // of the process and the descendants it waited for
  while (wait4(pid_, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  record(status, usage);
  {
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
  }
  ended.notify_all();
  watcher.join();
  if (timed_out) exit_code_ = -1;
  return exit_code_;
}

std::int64_t process_cpu_ns(pid_t pid) {
  std::error_code error;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::int64_t total = 0;
  bool any = false;
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    std::ifstream in(task.path() / "schedstat");
    long long on_cpu_ns = 0;
    if (in >> on_cpu_ns) {
      total += on_cpu_ns;
      any = true;
    }
  }
  return any ? total : -1;
}

std::int64_t own_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace cosim::bench
