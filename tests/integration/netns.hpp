#pragma once
// Hosts for one test: network namespaces joined by a veth pair (two hosts) or a bridge (more),
// made with `ip` (needs root) and removed when the test ends, also when it fails. Processes
// started in them run as `ip netns exec NAME ...`, which a scenario's `hosts:` says as
// `launch: "ip netns exec NAME"`.
#include <string>
#include <vector>

namespace cosim::testing {

/// "" when this process can make network namespaces, else why not (for GTEST_SKIP).
std::string netns_unavailable();

class TestHosts {
 public:
  /// `count` hosts (network namespaces) with the addresses 10.99.0.1, 10.99.0.2, ... on one
  /// link. Their names carry this process's id; hosts left behind by a test process that
  /// died are removed first.
  explicit TestHosts(int count);
  ~TestHosts();
  TestHosts(const TestHosts&) = delete;
  TestHosts& operator=(const TestHosts&) = delete;

  int count() const { return static_cast<int>(names_.size()); }
  const std::string& name(int host) const { return names_.at(host); }
  std::string address(int host) const { return "10.99.0." + std::to_string(host + 1); }
  /// The `launch:` prefix that runs a command on `host`.
  std::string launch(int host) const { return "ip netns exec " + name(host); }

  /// Runs `command` on `host` to completion; throws, with its output, if it fails.
  std::string run(int host, const std::vector<std::string>& command) const;
  /// Starts `command` on `host` in the background; it is stopped (SIGTERM, then SIGKILL)
  /// before the hosts are removed.
  void start(int host, const std::vector<std::string>& command);

  /// On every host, drops arriving UDP packets at random with `probability`
  /// (iptables -m statistic --mode random).
  void drop_udp_at_random(double probability) const;
  /// UDP packets dropped so far by drop_udp_at_random, over all hosts.
  long long dropped_packets() const;
  /// On every host, counts UDP packets sent to a multicast group (224.0.0.0/4), and drops
  /// them if `drop`.
  void filter_multicast(bool drop) const;
  /// UDP packets sent to multicast groups so far (with filter_multicast), over all hosts.
  long long multicast_packets() const;
  /// Packets counted so far by the rules of `host`'s INPUT chain whose line holds `needle`
  /// (`iptables -L INPUT -v`: a target such as "DROP", an interface, an address).
  long long input_packets(int host, const std::string& needle) const;
  /// On `host`, drops every UDP packet, in and out: the host is cut off.
  void cut_off(int host) const;

 private:
  void remove();  ///< stops what was started, deletes the namespaces (and so their links)

  std::vector<std::string> names_;
  std::string switch_;  ///< the namespace holding the bridge ("" for two hosts)
  std::vector<int> started_;
};

}  // namespace cosim::testing
