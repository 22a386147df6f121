#pragma once
// Processes the benchmark starts: spawned without a shell, each in its own process group
// (so a timeout ends its whole tree), dying with the benchmark, and watched for resident
// memory through /proc while they run.
#include <sys/resource.h>
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cosim::bench {

struct ProcessSpec {
  std::string program;
  std::vector<std::string> args;
  /// Changes to the benchmark's environment; an empty value removes the variable.
  std::map<std::string, std::string> env;
  std::string log_path;  ///< stdout and stderr go here ("" : /dev/null)
};

/// Resident memory of one process, from /proc/PID/status (kB).
struct MemoryUse {
  long peak_kb = 0;    ///< the largest VmHWM seen
  long steady_kb = 0;  ///< the median of the VmRSS samples
  int samples = 0;
};

/// Samples VmRSS and VmHWM of a process and its descendants, by program name.
class MemorySampler {
 public:
  explicit MemorySampler(pid_t root) : root_(root) {}
  void sample();
  /// Per program (basename of argv[0]); a name run by several processes keeps the largest.
  std::map<std::string, MemoryUse> result() const;

 private:
  struct Track {
    std::string name;
    long peak_kb = 0;
    std::vector<long> rss_kb;
  };
  pid_t root_;
  std::map<pid_t, Track> tracks_;
};

class Process {
 public:
  explicit Process(const ProcessSpec& spec);
  ~Process();  ///< kills the process group if still running
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return pid_; }
  /// CLOCK_REALTIME ns just before fork: what "from exec" is measured from.
  std::int64_t started_ns() const { return started_ns_; }
  /// Blocks until the process ends; after `timeout` kills its group (exit code -1).
  /// With `sampler`, samples memory every `sample_every` meanwhile.
  int wait(std::chrono::milliseconds timeout, MemorySampler* sampler = nullptr,
           std::chrono::milliseconds sample_every = std::chrono::milliseconds(50));
  /// Non-blocking: whether it has ended (exit code in `exit_code`).
  bool poll();
  void terminate();  ///< SIGTERM to the group
  int exit_code() const { return exit_code_; }
  std::int64_t ended_ns() const { return ended_ns_; }
  /// Once it has ended: the CPU time (user + system, s) of the process and of every
  /// descendant it waited for (a `cosim run`: the launcher and each participant).
  double cpu_s() const { return cpu_s_; }

 private:
  void record(int status, const rusage& usage);
  pid_t pid_ = -1;
  bool running_ = true;
  int exit_code_ = -1;
  std::int64_t started_ns_ = 0;
  std::int64_t ended_ns_ = 0;
  double cpu_s_ = 0.0;
};

/// The CPU time (user + system, ns) a live process has used so far, all its threads
/// (/proc/PID/task/*/schedstat); -1 if it cannot be read.
std::int64_t process_cpu_ns(pid_t pid);
/// The same for this process (CLOCK_PROCESS_CPUTIME_ID).
std::int64_t own_cpu_ns();

}  // namespace cosim::bench
