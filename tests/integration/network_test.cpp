// Runs across hosts: network namespaces made by the test (netns.hpp) stand in for machines,
// the scenario's `hosts:` starts each role in one, and `network:` chooses transports and
// discovery. Under 10 % UDP loss, and on three hosts with multicast, a discovery server or
// unicast peers, the tables must be bit-identical to a run on one host. Each test has its own
// DDS domains (160-179); the namespaces isolate the runs on them from each other as well.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "netns.hpp"
#include "process.hpp"

/// Without network namespaces (not root, no `ip`) these tests skip (SKIP_OR_FAIL_IF_MISSING).
#define SKIP_OR_FAIL_WITHOUT_NETNS() SKIP_OR_FAIL_IF_MISSING(netns_unavailable())

namespace cosim::testing {
namespace {

namespace fs = std::filesystem;

/// Where each role runs: host names of `hosts:` ("" for the launcher's machine).
struct Placement {
  std::string orchestrator, logger, motor, terrain, vehicle;
};

/// A scenario of about 1080 steps of 10 ms (the paper's flat floor, to rest after cut-off),
/// with `network` (a flow map, or "") and `hosts` (name -> launch prefix).
std::string scenario_text(const std::string& name, const Placement& at, const std::string& network,
                          const std::map<std::string, std::string>& hosts,
                          const std::string& extra = "") {
  auto host = [](const std::string& h) { return h.empty() ? std::string() : ", host: " + h; };
  std::ostringstream out;
  out << "scenario: " << name << "\n"
      << "motor: { period_ms: 10, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284"
      << host(at.motor) << " }\n"
      << "vehicle: { period_ms: 10" << host(at.vehicle) << " }\n"
      << "terrain: { period_ms: 10" << host(at.terrain) << " }\n"
      << "logger: { commit_interval_s: 1" << host(at.logger) << " }\n";
  if (!at.orchestrator.empty()) out << "orchestrator: { host: " << at.orchestrator << " }\n";
  if (!network.empty()) out << "network: " << network << "\n";
  if (!hosts.empty()) {
    out << "hosts:\n";
    for (const auto& [host_name, launch] : hosts)
      out << "  " << host_name << ": { launch: \"" << launch << "\" }\n";
  }
  out << extra;
  return out.str();
}

std::string write_file(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2.0;
}

/// Seconds of the day of a log line "[HH:MM:SS.mmm] ...", or -1.
double log_time_s(const std::string& line) {
  int h = 0, m = 0;
  double s = 0.0;
  if (std::sscanf(line.c_str(), "[%d:%d:%lf]", &h, &m, &s) != 3) return -1.0;
  return h * 3600.0 + m * 60.0 + s;
}

/// Wall time of the stepping: from the orchestrator's START to the logger's last commit, from
/// the services' info log lines (discovery and admission before START are left out).
double stepping_seconds(const std::string& err) {
  std::istringstream lines(err);
  std::string line;
  double started = -1.0, committed = -1.0;
  while (std::getline(lines, line)) {
    if (line.find("run started") != std::string::npos) started = log_time_s(line);
    if (line.find("committed every step") != std::string::npos) committed = log_time_s(line);
  }
  if (started < 0.0 || committed < 0.0) return -1.0;
  return committed >= started ? committed - started : committed + 86400.0 - started;
}

struct RunTimes {
  double wall_s = 0.0;      ///< summary.json wall_time_s: the whole run
  double stepping_s = 0.0;  ///< START to the last commit
  long long steps = 0;
};

/// Runs `scenario` in `domain` into `out`; expects success and the reference tables.
RunTimes run_and_compare(const std::string& scenario, const std::string& out, int domain,
                         const std::string& reference_db) {
  const ProcessResult r = run_cosim({"run", scenario, "--out", out, "--domain",
                                     std::to_string(domain), "--service-log-level", "info"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  if (r.exit_code != 0) return {};
  expect_tables_identical(out + "/run.db", reference_db, 1000);
  std::ifstream in(out + "/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  RunTimes t;
  t.wall_s = summary["wall_time_s"].get<double>();
  t.steps = summary["steps"].get<long long>();
  t.stepping_s = stepping_seconds(r.err);
  EXPECT_GT(t.stepping_s, 0.0) << r.err;
  return t;
}

/// The reference: the same roles on the launcher's machine, default transports (loopback
/// and shared memory).
std::string one_host_reference(const std::string& dir, int domain) {
  const std::string scenario =
      write_file(dir + "/one-host.yaml", scenario_text("one-host", {}, "", {}));
  const ProcessResult r =
      run_cosim({"run", scenario, "--out", dir + "/one-host", "--domain", std::to_string(domain)});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir + "/one-host/run.db";
}

// ---------------------------------------------------------------------------------------
// Issue 5: packet loss.

TEST(PacketLoss, TenPercentUdpLossOnBothHostsChangesNoBitAndCostsMillisecondsPerStep) {
  SKIP_OR_FAIL_WITHOUT_NETNS();
  const std::string dir = fresh_dir("packet-loss");
  const std::string reference_db = one_host_reference(dir, 165);
  TestHosts hosts(2);
  const Placement split{"h1", "h1", "h2", "h2", "h1"};
  const std::string scenario = write_file(
      dir + "/two-hosts.yaml", scenario_text("two-hosts", split, "{ transport: udp }",
                                             {{"h1", hosts.launch(0)}, {"h2", hosts.launch(1)}},
                                             "timeouts: { join_s: 30 }\n"));
  constexpr int kRuns = 3;
  std::vector<double> clean_step, clean_wall, lossy_step, lossy_wall;
  long long steps = 0;
  for (int i = 0; i < kRuns; ++i) {
    const RunTimes t =
        run_and_compare(scenario, dir + "/clean-" + std::to_string(i), 160, reference_db);
    clean_step.push_back(t.stepping_s);
    clean_wall.push_back(t.wall_s);
    steps = t.steps;
  }
  hosts.drop_udp_at_random(0.1);
  for (int i = 0; i < kRuns; ++i) {
    const RunTimes t =
        run_and_compare(scenario, dir + "/lossy-" + std::to_string(i), 160, reference_db);
    lossy_step.push_back(t.stepping_s);
    lossy_wall.push_back(t.wall_s);
  }
  const long long dropped = hosts.dropped_packets();
  EXPECT_GT(dropped, 100) << "the loss rule dropped (almost) nothing";
  const double step_ratio = median(lossy_step) / median(clean_step);
  const double extra_ms_per_step =
      1e3 * (median(lossy_step) - median(clean_step)) / static_cast<double>(steps);
  std::cout << "packet loss 10 %: " << steps << " steps; stepping median " << median(clean_step)
            << " s clean, " << median(lossy_step) << " s lossy (x" << step_ratio << ", +"
            << extra_ms_per_step << " ms per step); whole run median " << median(clean_wall)
            << " s clean, " << median(lossy_wall) << " s lossy (x"
            << median(lossy_wall) / median(clean_wall) << "); " << dropped / kRuns
            << " packets dropped per run\n";
  RecordProperty("stepping_slowdown", std::to_string(step_ratio));
  RecordProperty("extra_ms_per_step", std::to_string(extra_ms_per_step));
  RecordProperty("wall_slowdown", std::to_string(median(lossy_wall) / median(clean_wall)));
  // With the default 3 s heartbeat (or the 50 ms this project had) a step that lost a packet
  // waited for the next heartbeat: 25x slower and more. Repair within milliseconds keeps it
  // to about a millisecond a step (measured 0.96 before the logger took blocks, 1.07-1.18
  // after), a few times the clean step: a ratio alone would move with the clean step, which
  // the logger's blocks made 25 % faster (4.75 x before, 6.1-7.2 x after, same lossy time
  // within 8 %).
  EXPECT_LT(extra_ms_per_step, 2.5);
  EXPECT_LT(step_ratio, 12.0);
}

// ---------------------------------------------------------------------------------------
// Issue 7: three hosts.

enum class Discovery { multicast, server, unicast };

struct MultiHostCase {
  std::string name;
  Discovery discovery;
  int domain;
  int reference_domain;
};

void PrintTo(const MultiHostCase& c, std::ostream* out) { *out << c.name; }

class MultiHost : public ::testing::TestWithParam<MultiHostCase> {};

TEST_P(MultiHost, ThreeHostsOnABridgeGiveTheTablesOfOneHost) {
  SKIP_OR_FAIL_WITHOUT_NETNS();
  const MultiHostCase& c = GetParam();
  const std::string dir = fresh_dir("multi-host-" + c.name);
  const std::string reference_db = one_host_reference(dir, c.reference_domain);
  TestHosts hosts(3);
  std::string network = "{ transport: udp }";
  if (c.discovery == Discovery::server) {
    network = "{ transport: udp, discovery_server: \"" + hosts.address(0) + ":11811\" }";
    // The server's clients retry every 450 ms until it answers: no need to wait for it here.
    hosts.start(0, {"fast-discovery-server", "-i", "0", "-l", hosts.address(0), "-p", "11811"});
  }
  if (c.discovery == Discovery::unicast) {
    network = "{ transport: udp, peers: [" + hosts.address(0) + ", " + hosts.address(1) + ", " +
              hosts.address(2) + "] }";
  }
  // Multicast is counted, and dropped where discovery must do without it.
  hosts.filter_multicast(c.discovery != Discovery::multicast);
  const std::string scenario = write_file(
      dir + "/three-hosts.yaml",
      scenario_text("three-hosts", {"h1", "h1", "h2", "h2", "h3"}, network,
                    {{"h1", hosts.launch(0)}, {"h2", hosts.launch(1)}, {"h3", hosts.launch(2)}}));
  run_and_compare(scenario, dir + "/three-hosts", c.domain, reference_db);
  if (c.discovery == Discovery::multicast) {
    EXPECT_GT(hosts.multicast_packets(), 0) << "multicast discovery sent nothing to the group";
  } else {
    EXPECT_EQ(hosts.multicast_packets(), 0) << "a participant sent multicast";
  }
}

INSTANTIATE_TEST_SUITE_P(Discovery, MultiHost,
                         ::testing::Values(MultiHostCase{"multicast", Discovery::multicast, 161,
                                                         166},
                                           MultiHostCase{"server", Discovery::server, 162, 167},
                                           MultiHostCase{"unicast", Discovery::unicast, 163, 168}),
                         [](const auto& test) { return test.param.name; });

// Discovery goes over UDP also on one machine (samples through shared memory): a host whose
// firewall accepts only the loopback's input must still run, since discovery among its own
// processes passes the loopback.
TEST(OneHost, ARunBehindAFirewallThatAcceptsOnlyTheLoopbacksInputGivesTheSameTables) {
  SKIP_OR_FAIL_WITHOUT_NETNS();
  const std::string dir = fresh_dir("loopback-only");
  const std::string reference_db = one_host_reference(dir, 171);
  TestHosts hosts(2);
  hosts.run(0, {"iptables", "-A", "INPUT", "-i", "lo", "-j", "ACCEPT"});
  hosts.run(0, {"iptables", "-A", "INPUT", "-j", "DROP"});
  const std::string scenario =
      write_file(dir + "/behind-firewall.yaml", scenario_text("behind-firewall", {}, "", {}));
  // Throws, with the run's output, if the run fails.
  hosts.run(0, {COSIM_BINARY, "run", scenario, "--out", dir + "/out", "--domain", "172"});
  expect_tables_identical(dir + "/out/run.db", reference_db, 1000);
  // The firewall did drop something: what arrived on the host's link (its own multicast,
  // looped back there) rather than on the loopback.
  EXPECT_GT(hosts.input_packets(0, "DROP"), 0) << "the firewall dropped nothing: it tested nothing";
}

TEST(MultiHostFailure, AParticipantOnAHostThatIsCutOffIsNamedAfterTheJoinTimeout) {
  SKIP_OR_FAIL_WITHOUT_NETNS();
  const std::string dir = fresh_dir("multi-host-cut-off");
  TestHosts hosts(3);
  hosts.cut_off(2);
  const std::string scenario = write_file(
      dir + "/cut-off.yaml",
      scenario_text("cut-off", {"h1", "h1", "h2", "h2", "h3"}, "{ transport: udp }",
                    {{"h1", hosts.launch(0)}, {"h2", hosts.launch(1)}, {"h3", hosts.launch(2)}},
                    "timeouts: { join_s: 2 }\n"));
  const auto started = std::chrono::steady_clock::now();
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "164"});
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_EQ(r.exit_code, 3) << r.err;  // an admission timeout
  EXPECT_NE(r.err.find("participant vehicle (role vehicle, host h3) never joined within 2 s"),
            std::string::npos)
      << r.err;
  EXPECT_LT(took_s, 15.0);
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

// ---------------------------------------------------------------------------------------
// Launch prefixes (no namespaces needed).

TEST(HostLaunch, AHostWhoseLaunchCommandFailsIsNamed) {
  const std::string dir = fresh_dir("host-launch-fails");
  const std::string scenario = write_file(
      dir + "/unreachable.yaml",
      scenario_text("unreachable", {"", "", "", "", "far"}, "", {{"far", "sh -c 'exit 255' --"}}));
  const ProcessResult r = run_cosim({"run", scenario, "--out", dir + "/out", "--domain", "169"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("participant vehicle (role vehicle, host far, pid "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("exited with code 255"), std::string::npos) << r.err;
  EXPECT_TRUE(processes_matching(scenario).empty()) << "a process was left running";
}

TEST(HostLaunch, TheCommandPlaceholderGetsTheWholeCommandLineAsOneShellQuotedWord) {
  const std::string dir = fresh_dir("host-launch-quoted");
  // As `ssh host {command}` would: one word that a shell splits again, here with a run id
  // holding a space and a quote.
  const std::string scenario = write_file(
      dir + "/quoted.yaml",
      scenario_text("quoted", {"sh", "sh", "sh", "sh", "sh"}, "", {{"sh", "sh -c {command}"}}));
  const ProcessResult r = run_cosim(
      {"run", scenario, "--out", dir + "/quoted", "--domain", "170", "--run-id", "it's a run"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ProcessResult p =
      run_cosim({"run", scenario, "--out", dir + "/in-process", "--mode", "in-process"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  expect_tables_identical(dir + "/quoted/run.db", dir + "/in-process/run.db", 1000);
}

}  // namespace
}  // namespace cosim::testing

namespace cosim::testing {
namespace {

// deploy/host/start-participant.sh is what systemd units (deploy/systemd) run on each host:
// the five roles started by it alone, without the launcher, make a complete run.
TEST(DeployScripts, StartParticipantStartsEveryRoleOfARunWithoutTheLauncher) {
  const std::string dir = fresh_dir("start-participant");
  const std::string scenario =
      write_file(dir + "/by-hand.yaml", scenario_text("by-hand", {}, "{ transport: udp }", {}));
  setenv("COSIM_BINDIR", fs::path(COSIM_BINARY).parent_path().c_str(), 1);
  const std::string script = source_path("deploy/host/start-participant.sh");
  std::vector<std::pair<std::string, BackgroundProcess>> roles;
  for (const std::string role : {"orchestrator", "logger", "motor", "terrain", "vehicle"}) {
    std::vector<std::string> args{role, scenario, "175", "by-hand-run"};
    if (role == "logger") args.insert(args.end(), {"--db", dir + "/run.db"});
    roles.emplace_back(role, start_process(script, args));
  }
  for (auto& [role, process] : roles) {
    const ProcessResult r = process.wait();
    EXPECT_EQ(r.exit_code, 0) << role << ": " << r.err;
  }
  const ProcessResult p =
      run_cosim({"run", scenario, "--out", dir + "/in-process", "--mode", "in-process"});
  ASSERT_EQ(p.exit_code, 0) << p.err;
  expect_tables_identical(dir + "/run.db", dir + "/in-process/run.db", 1000);
}

TEST(DeployScripts, StartParticipantRefusesAnUnknownRoleAndALoggerWithoutDb) {
  const std::string script = source_path("deploy/host/start-participant.sh");
  const std::string scenario = source_path("configs/paper/flat.yaml");
  const ProcessResult unknown = run_program({script, "pilot", scenario, "175", "r"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown role 'pilot'"), std::string::npos) << unknown.err;
  const ProcessResult no_db = run_program({script, "logger", scenario, "175", "r"});
  EXPECT_EQ(no_db.exit_code, 2);
  EXPECT_NE(no_db.err.find("the logger needs --db"), std::string::npos) << no_db.err;
}

}  // namespace
}  // namespace cosim::testing
