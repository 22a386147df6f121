#include "netns.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "process.hpp"

namespace cosim::testing {
namespace {

const std::string kPrefix = "cosimtest-";

/// Runs `words`; throws with the command and its stderr when it fails.
std::string must(const std::vector<std::string>& words) {
  const ProcessResult r = run_program(words);
  if (r.exit_code != 0) {
    std::string command;
    for (const auto& w : words) command += (command.empty() ? "" : " ") + w;
    throw std::runtime_error("`" + command + "` failed (" + std::to_string(r.exit_code) +
                             "): " + r.err);
  }
  return r.out;
}

std::vector<std::string> in(const std::string& ns, std::vector<std::string> command) {
  command.insert(command.begin(), {"ip", "netns", "exec", ns});
  return command;
}

/// Namespaces of test processes that are gone (killed by a timeout, say): their names hold
/// the pid of the process that made them.
void remove_stale_namespaces() {
  std::istringstream list(run_program({"ip", "netns", "list"}).out);
  std::string line;
  while (std::getline(list, line)) {
    const std::string name = line.substr(0, line.find(' '));
    if (name.rfind(kPrefix, 0) != 0) continue;
    const int pid = std::atoi(name.substr(kPrefix.size()).c_str());
    if (pid > 0 && kill(pid, 0) != 0 && errno == ESRCH) run_program({"ip", "netns", "del", name});
  }
}

/// Sums the packet counters of the rules in `chain` whose line holds `needle`.
long long packets_in(const std::string& ns, const std::string& chain, const std::string& needle) {
  std::istringstream table(must(in(ns, {"iptables", "-L", chain, "-v", "-x", "-n"})));
  std::string line;
  long long total = 0;
  while (std::getline(table, line)) {
    std::istringstream words(line);
    std::string packets;
    words >> packets;
    if (line.find(needle) != std::string::npos && !packets.empty() &&
        std::isdigit(static_cast<unsigned char>(packets[0])))
      total += std::stoll(packets);
  }
  return total;
}

/// Waits until eth0 of `ns` reports the state UP. The kernel reports a new link's carrier up
/// to a second after `ip link set up`, and Fast DDS 2.9 takes the interfaces that are up when
/// a participant is created and never looks again: a participant started earlier would never
/// use the link.
void wait_until_link_up(const std::string& ns) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (run_program(in(ns, {"ip", "-br", "link", "show", "eth0"})).out.find(" UP ") ==
         std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error(ns + ": eth0 did not come up within 10 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

std::string netns_unavailable() {
  if (geteuid() != 0) return "network namespaces need root";
  if (run_program({"ip", "-V"}).exit_code != 0) return "no `ip` command (iproute2)";
  if (run_program({"iptables", "--version"}).exit_code != 0) return "no `iptables` command";
  return {};
}

TestHosts::TestHosts(int count) {
  static int made = 0;  // several sets of hosts in one process get different names
  remove_stale_namespaces();
  const std::string stem = kPrefix + std::to_string(getpid()) + "-" + std::to_string(made++) + "-";
  try {
    for (int i = 0; i < count; ++i) {
      names_.push_back(stem + "h" + std::to_string(i + 1));
      must({"ip", "netns", "add", names_.back()});
      must(in(names_.back(), {"ip", "link", "set", "lo", "up"}));
    }
    if (count == 2) {
      must({"ip", "link", "add", "eth0", "netns", names_[0], "type", "veth", "peer", "name", "eth0",
            "netns", names_[1]});
    } else {
      switch_ = stem + "switch";
      must({"ip", "netns", "add", switch_});
      must(in(switch_, {"ip", "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"}));
      must(in(switch_, {"ip", "link", "set", "br0", "up"}));
      for (int i = 0; i < count; ++i) {
        const std::string port = "port" + std::to_string(i + 1);
        must({"ip", "link", "add", "eth0", "netns", names_[i], "type", "veth", "peer", "name", port,
              "netns", switch_});
        must(in(switch_, {"ip", "link", "set", port, "master", "br0"}));
        must(in(switch_, {"ip", "link", "set", port, "up"}));
      }
    }
    for (int i = 0; i < count; ++i) {
      must(in(names_[i], {"ip", "addr", "add", address(i) + "/24", "dev", "eth0"}));
      must(in(names_[i], {"ip", "link", "set", "eth0", "up"}));
    }
    for (const auto& name : names_) wait_until_link_up(name);
  } catch (...) {
    remove();
    throw;
  }
}

TestHosts::~TestHosts() { remove(); }

void TestHosts::remove() {
  for (int pid : started_) kill(pid, SIGTERM);
  for (int pid : started_) {
    // Bounded: a process that ignores SIGTERM is killed after 2 s.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (waitpid(pid, nullptr, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  started_.clear();
  for (const auto& name : names_) run_program({"ip", "netns", "del", name});
  if (!switch_.empty()) run_program({"ip", "netns", "del", switch_});
  names_.clear();
  switch_.clear();
}

std::string TestHosts::run(int host, const std::vector<std::string>& command) const {
  return must(in(name(host), command));
}

void TestHosts::start(int host, const std::vector<std::string>& command) {
  const std::vector<std::string> words = in(name(host), command);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& w : words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  started_.push_back(pid);
}

void TestHosts::drop_udp_at_random(double probability) const {
  for (int i = 0; i < count(); ++i) {
    run(i, {"iptables", "-A", "INPUT", "-p", "udp", "-m", "statistic", "--mode", "random",
            "--probability", std::to_string(probability), "-j", "DROP"});
  }
}

void TestHosts::filter_multicast(bool drop) const {
  for (int i = 0; i < count(); ++i) {
    run(i, {"iptables", "-A", "OUTPUT", "-p", "udp", "-d", "224.0.0.0/4", "-j",
            drop ? "DROP" : "ACCEPT"});
  }
}

void TestHosts::cut_off(int host) const {
  run(host, {"iptables", "-A", "INPUT", "-p", "udp", "-j", "DROP"});
  run(host, {"iptables", "-A", "OUTPUT", "-p", "udp", "-j", "DROP"});
}

long long TestHosts::dropped_packets() const {
  long long total = 0;
  for (int i = 0; i < count(); ++i) total += packets_in(name(i), "INPUT", "statistic");
  return total;
}

long long TestHosts::input_packets(int host, const std::string& needle) const {
  return packets_in(name(host), "INPUT", needle);
}

long long TestHosts::multicast_packets() const {
  long long total = 0;
  for (int i = 0; i < count(); ++i) total += packets_in(name(i), "OUTPUT", "224.0.0.0/4");
  return total;
}

}  // namespace cosim::testing
