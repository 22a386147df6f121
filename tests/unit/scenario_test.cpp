// Scenario loader: the paper's configs, unit conversions, model derivations, and every
// bad-input fixture in tests/fixtures/bad_scenarios/ (each names its expected key).
#include "cosim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "motor/motor_kind.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

std::string source_path(const std::string& relative) {
  return std::string(COSIM_SOURCE_DIR) + "/" + relative;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Expects `actual` within 1e-15 of `expected`, relative.
void expect_relative(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 1e-15 * std::abs(expected));
}

/// A valid scenario: the Table 1 motor line, everything else default, plus `extra`.
std::string minimal(const std::string& extra = "", const std::string& motor_extra = "") {
  return "scenario: test\n"
         "motor:\n"
         "  max_tractive_force_n: 2.8\n"
         "  wheel_torque_slope_nm_per_mps: 0.0284\n" +
         motor_extra + extra;
}

/// The message of the ScenarioError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "test.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// ---------------------------------------------------------------------------------------
// The paper's configurations.

struct PaperCase {
  const char* file;
  const char* name;
  double slope_deg;
};

class PaperConfig : public ::testing::TestWithParam<PaperCase> {};

TEST_P(PaperConfig, LoadsTable1) {
  const std::string path = source_path(std::string("configs/paper/") + GetParam().file);
  const Scenario sc = load_scenario(path);
  EXPECT_EQ(sc.file, path);
  EXPECT_EQ(sc.text, read_text(path));
  EXPECT_EQ(sc.name, GetParam().name);
  EXPECT_EQ(sc.vehicle_ids, std::vector<std::string>{"ev1"});

  expect_relative(first_motor(sc).stall_torque_nm, 2.8 * 0.024 / 9.21);
  expect_relative(first_motor(sc).torque_slope_nm_per_radps, 0.0284 * 0.024 / (9.21 * 9.21));
  EXPECT_EQ(first_motor(sc).model, MotorModelKind::quasi_static);
  EXPECT_EQ(first_motor(sc).rated_voltage_v, 6.0);

  ASSERT_EQ(terrain_of(sc).segments.size(), 1u);
  expect_relative(terrain_of(sc).segments[0].slope_rad, GetParam().slope_deg * kPi / 180.0);
  EXPECT_EQ(terrain_of(sc).segments[0].start_m, 0.0);
  EXPECT_EQ(terrain_of(sc).segments[0].rolling_coefficient, 0.136);

  EXPECT_EQ(first_motor(sc).period_ns, 200'000'000);
  EXPECT_EQ(vehicle_of(sc).period_ns, 200'000'000);
  EXPECT_EQ(terrain_of(sc).period_ns, 200'000'000);
  EXPECT_EQ(vehicle_of(sc).mass_kg, 1.2);
  EXPECT_EQ(vehicle_of(sc).gravity_mps2, 9.81);
  EXPECT_EQ(vehicle_of(sc).frontal_area_m2, 0.0);
  EXPECT_EQ(vehicle_of(sc).integrator, Integrator::euler);
  EXPECT_EQ(sc.drive.power_on_ns, 0);
  EXPECT_EQ(sc.drive.cutoff_ns, 10 * kNanosPerSecond);
  EXPECT_EQ(sc.drive.supply_voltage_v, 6.0);
  EXPECT_EQ(sc.end.max_time_ns, 60 * kNanosPerSecond);
  EXPECT_TRUE(sc.end.stop_when_at_rest);
  EXPECT_EQ(sc.analysis.cruise_speed_fraction, 0.99);
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperConfig,
                         ::testing::Values(PaperCase{"flat.yaml", "paper-flat", 0.0},
                                           PaperCase{"upslope.yaml", "paper-upslope", 3.0},
                                           PaperCase{"downslope.yaml", "paper-downslope", -3.0}),
                         [](const auto& test) { return std::string(test.param.name).substr(6); });

// ---------------------------------------------------------------------------------------
// Defaults and conversions.

TEST(Scenario, DefaultsApplyToAbsentKeys) {
  const Scenario sc = parse_scenario(minimal(), "mem.yaml");
  EXPECT_EQ(sc.file, "mem.yaml");
  EXPECT_EQ(sc.text, minimal());
  EXPECT_EQ(sc.vehicle_ids, std::vector<std::string>{"ev1"});
  EXPECT_EQ(first_motor(sc).name, "motor");
  EXPECT_EQ(vehicle_of(sc).name, "vehicle");
  EXPECT_EQ(terrain_of(sc).name, "terrain");
  EXPECT_EQ(sc.logger.name, "logger");
  EXPECT_TRUE(sc.logger.enabled);
  EXPECT_EQ(sc.logger.commit_interval_ns, kNanosPerSecond);
  EXPECT_EQ(terrain_of(sc).segments.size(), 1u);
  EXPECT_EQ(sc.step_timeout_ns, 10 * kNanosPerSecond);
  EXPECT_EQ(sc.join_timeout_ns, 10 * kNanosPerSecond);
  EXPECT_EQ(first_motor(sc).armature_inductance_h, 0.0);  // quasi-static: no electrical part
  EXPECT_FALSE(sc.security.enabled());
}

TEST(Scenario, SecurityFolderIsTakenRelativeToTheScenarioFile) {
  const std::string file = source_path("configs/paper/scenario.yaml");
  const Scenario sc = parse_scenario(minimal("security: { dir: ../qos }\n"), file);
  ASSERT_TRUE(sc.security.enabled());
  EXPECT_TRUE(fs::equivalent(sc.security.dir, source_path("configs/qos")));
  const Scenario absolute =
      parse_scenario(minimal("security: { dir: " + source_path("configs") + " }\n"), file);
  EXPECT_EQ(absolute.security.dir, source_path("configs"));
}

TEST(Scenario, WheelFormUsesEfficiency) {
  const Scenario sc = parse_scenario(
      minimal("drivetrain: {gear_ratio: 5, efficiency: 0.8, wheel_radius_m: 0.03}\n"), "m.yaml");
  expect_relative(first_motor(sc).stall_torque_nm, 2.8 * 0.03 / (0.8 * 5.0));
  expect_relative(first_motor(sc).torque_slope_nm_per_radps, 0.0284 * 0.03 / (0.8 * 5.0 * 5.0));
}

TEST(Scenario, ShaftFormIsTakenAsIs) {
  const Scenario sc = parse_scenario(
      "scenario: s\nmotor: {stall_torque_nm: 0.007, torque_slope_nm_per_radps: 0.0001}\n",
      "m.yaml");
  EXPECT_EQ(first_motor(sc).stall_torque_nm, 0.007);
  EXPECT_EQ(first_motor(sc).torque_slope_nm_per_radps, 0.0001);
}

/// All three participant periods given with the same key and value.
Scenario with_periods(const std::string& key, const std::string& value) {
  const std::string line = "  " + key + ": " + value + "\n";
  // Down to 1 us steps: more than the default end.max_steps in 60 s.
  return parse_scenario(
      minimal("vehicle:\n" + line + "terrain:\n" + line + "end: {max_steps: 1000000000}\n", line),
      "p.yaml");
}

TEST(Scenario, PeriodUnitsConvertToNanoseconds) {
  EXPECT_EQ(first_motor(with_periods("period_ms", "200")).period_ns, 200'000'000);
  EXPECT_EQ(first_motor(with_periods("period_ms", "0.5")).period_ns, 500'000);
  EXPECT_EQ(vehicle_of(with_periods("period_us", "250")).period_ns, 250'000);
  EXPECT_EQ(terrain_of(with_periods("period_ns", "1000")).period_ns, 1000);
  EXPECT_EQ(first_motor(with_periods("period_s", "0.2")).period_ns, 200'000'000);
  EXPECT_EQ(first_motor(with_periods("period_s", "1e-3")).period_ns, 1'000'000);
}

TEST(Scenario, PeriodsThatAreMultiplesOfTheBaseTickAreAccepted) {
  const Scenario sc = parse_scenario(
      minimal("vehicle: {period_ms: 50}\nterrain: {period_s: 0.2}\n", "  period_us: 100000\n"),
      "p.yaml");
  EXPECT_EQ(first_motor(sc).period_ns, 100'000'000);
  EXPECT_EQ(vehicle_of(sc).period_ns, 50'000'000);
  EXPECT_EQ(terrain_of(sc).period_ns, 200'000'000);
}

TEST(Scenario, DurationsInSecondsConvertToNanoseconds) {
  const Scenario sc =
      parse_scenario(minimal("drive: {power_on_s: 0.5, cutoff_s: 2.25, supply_voltage_v: 4.5}\n"
                             "logger: {enabled: false, commit_interval_s: 0.25}\n"
                             "end: {max_time_s: 30, stop_when_at_rest: false}\n"
                             "timeouts: {step_s: 1.5, join_s: 20}\n"),
                     "d.yaml");
  EXPECT_EQ(sc.drive.power_on_ns, 500'000'000);
  EXPECT_EQ(sc.drive.cutoff_ns, 2'250'000'000);
  EXPECT_EQ(first_motor(sc).rated_voltage_v, 4.5);
  EXPECT_EQ(sc.drive.voltage_at(400'000'000), 0.0);
  EXPECT_EQ(sc.drive.voltage_at(500'000'000), 4.5);
  EXPECT_EQ(sc.drive.voltage_at(2'250'000'000), 0.0);
  EXPECT_FALSE(sc.logger.enabled);
  EXPECT_EQ(sc.logger.commit_interval_ns, 250'000'000);
  EXPECT_EQ(sc.end.max_time_ns, 30 * kNanosPerSecond);
  // The default lease, not given: DDS-Security may lengthen it (secured_network).
  EXPECT_FALSE(sc.network.lease_given);
  const Scenario leased = parse_scenario(minimal("timeouts: {liveliness_s: 0.6}\n"), "l.yaml");
  EXPECT_TRUE(leased.network.lease_given);
  EXPECT_EQ(leased.network.lease_ns, 600'000'000);
  EXPECT_FALSE(sc.end.stop_when_at_rest);
  EXPECT_EQ(sc.step_timeout_ns, 1'500'000'000);
  EXPECT_EQ(sc.join_timeout_ns, 20 * kNanosPerSecond);
}

TEST(Scenario, SegmentsVehiclesAndVehicleKeys) {
  const Scenario sc = parse_scenario(
      minimal("vehicles: [ev1, ev-2, EV_3]\n"
              "vehicle: {mass_kg: 2, integrator: rk4, initial_position_m: -1.5, "
              "initial_velocity_mps: 0.25, frontal_area_m2: 0.01, drag_coefficient: 0.8}\n"
              "terrain:\n  segments:\n"
              "    - {start_m: 0}\n"
              "    - {start_m: 1.5, slope_rad: 0.1, rolling_coefficient: 0.05}\n"
              "    - {start_m: 3, slope_deg: -10}\n"),
      "s.yaml");
  EXPECT_EQ(sc.vehicle_ids, (std::vector<std::string>{"ev1", "ev-2", "EV_3"}));
  EXPECT_EQ(vehicle_of(sc).integrator, Integrator::rk4);
  EXPECT_EQ(vehicle_of(sc).mass_kg, 2.0);
  EXPECT_EQ(vehicle_of(sc).initial_position_m, -1.5);
  EXPECT_EQ(vehicle_of(sc).initial_velocity_mps, 0.25);
  ASSERT_EQ(terrain_of(sc).segments.size(), 3u);
  EXPECT_EQ(terrain_of(sc).segments[0].slope_rad, 0.0);
  EXPECT_EQ(terrain_of(sc).segments[0].rolling_coefficient, 0.136);
  EXPECT_EQ(terrain_of(sc).segments[1].start_m, 1.5);
  EXPECT_EQ(terrain_of(sc).segments[1].slope_rad, 0.1);
  EXPECT_EQ(terrain_of(sc).segments[1].rolling_coefficient, 0.05);
  expect_relative(terrain_of(sc).segments[2].slope_rad, -10.0 * kPi / 180.0);
}

// ---------------------------------------------------------------------------------------
// The dynamic model has the quasi-static model's steady state.

TEST(Scenario, DynamicDerivedFromTheLineHasTheSameSteadyState) {
  const Scenario sc =
      parse_scenario(minimal("drive: {supply_voltage_v: 6}\n", "  model: dynamic\n"), "d.yaml");
  const MotorConfig& m = first_motor(sc);
  ASSERT_EQ(m.model, MotorModelKind::dynamic);
  const double v = 6.0;
  expect_relative(m.stall_torque_nm, 2.8 * 0.024 / 9.21);
  EXPECT_EQ(m.torque_constant_nm_per_a, m.back_emf_constant_v_per_radps);
  expect_relative(m.torque_constant_nm_per_a * v / m.armature_resistance_ohm, m.stall_torque_nm);
  expect_relative(
      m.torque_constant_nm_per_a * m.back_emf_constant_v_per_radps / m.armature_resistance_ohm,
      m.torque_slope_nm_per_radps);
  EXPECT_EQ(m.armature_inductance_h, 0.005);
  EXPECT_EQ(m.rated_voltage_v, v);
}

TEST(Scenario, DynamicFromElectricalParametersDerivesTheLine) {
  const Scenario sc = parse_scenario(
      "scenario: e\ndrive: {supply_voltage_v: 12}\n"
      "motor: {model: dynamic, armature_resistance_ohm: 2, torque_constant_nm_per_a: 0.02,\n"
      "        back_emf_constant_v_per_radps: 0.03, armature_inductance_h: 0.001}\n",
      "e.yaml");
  const MotorConfig& m = first_motor(sc);
  expect_relative(m.stall_torque_nm, 0.02 * 12.0 / 2.0);
  expect_relative(m.torque_slope_nm_per_radps, 0.02 * 0.03 / 2.0);
  EXPECT_EQ(m.armature_inductance_h, 0.001);
  EXPECT_EQ(m.rated_voltage_v, 12.0);
}

// ---------------------------------------------------------------------------------------
// Error format.

TEST(Scenario, ARunOfManyParticipantsIsFoundOnEveryWellKnownPortItNeeds) {
  // Unicast discovery (`peers:`, and a secured run on one machine) reaches the well-known
  // ports of participant ids 0..participants_per_host-1 on each host: every process of the
  // run, with room for tools beside it.
  EXPECT_EQ(parse_scenario(minimal(), "n.yaml").network.participants_per_host,
            kParticipantsPerPeerHost);
  std::ifstream in(source_path("configs/examples/observed_flat.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string components = "components:\n";
  const std::string connections = "connections:\n";
  std::string cameras, wires;
  constexpr int kCameras = 24;
  for (int i = 0; i < kCameras; ++i) {
    const std::string name = "cam" + std::to_string(i);
    cameras += "  " + name + ": { kind: position_sensor, period_ms: 50 }\n";
    wires += "  - { from: vehicle.position_m, to: " + name + ".position_m }\n";
  }
  yaml.insert(yaml.find(components) + components.size(), cameras);
  yaml.insert(yaml.find(connections) + connections.size(), wires);
  const Scenario many = parse_scenario(yaml, "many.yaml");
  // vehicle, motor, terrain, camera, cruise, pack and the cameras; orchestrator, logger and
  // the launcher; the tools' room.
  EXPECT_EQ(many.network.participants_per_host, 6u + kCameras + 3u + kToolParticipantsBesideARun);
}

TEST(Scenario, NetworkAndHostsDefaultToOneMachineAndFastDdsDefaults) {
  const Scenario sc = parse_scenario(minimal(), "n.yaml");
  EXPECT_TRUE(sc.network.is_default());
  EXPECT_TRUE(sc.hosts.empty());
  EXPECT_EQ(sc.orchestrator_host, "");
  EXPECT_EQ(first_motor(sc).host, "");
  EXPECT_EQ(sc.logger.host, "");
}

TEST(Scenario, DiscoveryServerGivesServerDiscoveryOverUdp) {
  const Scenario sc =
      parse_scenario(minimal("network: {transport: udp, discovery_server: \"10.1.2.3:11900\", "
                             "discovery_server_id: 3}\n"),
                     "n.yaml");
  EXPECT_EQ(sc.network.transport, TransportKind::udp);
  EXPECT_EQ(sc.network.discovery, DiscoveryKind::server);
  EXPECT_EQ(sc.network.discovery_server_address, "10.1.2.3");
  EXPECT_EQ(sc.network.discovery_server_port, 11900);
  EXPECT_EQ(sc.network.discovery_server_id, 3);
  EXPECT_FALSE(sc.network.is_default());
}

TEST(Scenario, PeersGiveUnicastDiscovery) {
  const Scenario sc = parse_scenario(
      minimal("network:\n  peers: [10.0.0.1, 10.0.0.2]\n  interfaces: [10.0.0.1]\n"), "n.yaml");
  EXPECT_EQ(sc.network.transport, TransportKind::builtin);
  EXPECT_EQ(sc.network.discovery, DiscoveryKind::unicast);
  EXPECT_EQ(sc.network.peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  EXPECT_EQ(sc.network.interfaces, (std::vector<std::string>{"10.0.0.1"}));
}

TEST(Scenario, RolesRunOnTheNamedHosts) {
  const Scenario sc =
      parse_scenario(minimal("hosts:\n"
                             "  h1: {launch: \"ip netns exec cosim-h1\"}\n"
                             "  h2: {launch: \"ssh -o BatchMode=yes cosim@h2 {command}\"}\n"
                             "  here:\n"
                             "orchestrator: {host: h1}\n"
                             "logger: {host: here}\n"
                             "vehicle: {host: h2}\n"
                             "terrain: {host: h2, exec: \"./t --domain {domain}\"}\n",
                             "  host: h1\n"),
                     "h.yaml");
  ASSERT_EQ(sc.hosts.size(), 3u);
  EXPECT_EQ(sc.hosts.at("h1").launch, "ip netns exec cosim-h1");
  EXPECT_EQ(sc.hosts.at("h2").launch, "ssh -o BatchMode=yes cosim@h2 {command}");
  EXPECT_EQ(sc.hosts.at("here").launch, "");
  EXPECT_EQ(sc.orchestrator_host, "h1");
  EXPECT_EQ(sc.logger.host, "here");
  EXPECT_EQ(first_motor(sc).host, "h1");
  EXPECT_EQ(vehicle_of(sc).host, "h2");
  EXPECT_EQ(terrain_of(sc).host, "h2");
}

TEST(ScenarioErrors, MessageIsFileKeyProblemOnOneLine) {
  const ScenarioError e("a.yaml", "motor.period_ms", "must be > 0\nsecond line");
  EXPECT_STREQ(e.what(), "a.yaml: motor.period_ms: must be > 0 second line");
  EXPECT_EQ(e.file(), "a.yaml");
  EXPECT_EQ(e.key(), "motor.period_ms");
}

TEST(ScenarioErrors, ValueErrorsNameTheKeyAndLine) {
  EXPECT_EQ(error_of(minimal("vehicle:\n  mass_kg: -1\n")),
            "test.yaml: vehicle.mass_kg: must be > 0, got -1 (line 6)");
}

TEST(ScenarioErrors, MissingFile) {
  const std::string path = source_path("tests/fixtures/no_such_file.yaml");
  try {
    load_scenario(path);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "-");
    EXPECT_EQ(std::string(e.what()).rfind(path + ": -: cannot open file", 0), 0u) << e.what();
  }
}

TEST(ScenarioErrors, DirectoryIsNotAFile) {
  EXPECT_THROW(load_scenario(source_path("tests/fixtures")), ScenarioError);
}

TEST(ScenarioErrors, EmptyText) {
  EXPECT_EQ(error_of(""), "test.yaml: -: the file is empty (expected a map of scenario keys)");
  EXPECT_EQ(error_of("   \n"), error_of(""));
}

TEST(ScenarioErrors, UnknownKeyWithoutNearMatchListsKnownKeys) {
  EXPECT_NE(error_of(minimal("drivetrain: {gearbox: 3}\n"))
                .find("drivetrain.gearbox: unknown key (known keys: gear_ratio, efficiency, "
                      "wheel_radius_m)"),
            std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Bad-input fixtures. Each starts with "# expect: KEY" and may add "# expect-text: TEXT"
// lines; loading must throw a one-line ScenarioError that starts with the path, has
// exactly that key and contains every expected text.

const char* const kFixtureDir = "tests/fixtures/bad_scenarios";

std::vector<std::string> fixture_paths() {
  std::vector<std::string> paths;
  for (const auto& entry : fs::directory_iterator(source_path(kFixtureDir)))
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct Expectation {
  std::string key;
  std::vector<std::string> texts;
};

Expectation read_expectation(const std::string& path) {
  std::ifstream in(path);
  Expectation out;
  std::string line;
  const std::string key_tag = "# expect: ";
  const std::string text_tag = "# expect-text: ";
  if (std::getline(in, line) && line.rfind(key_tag, 0) == 0) out.key = line.substr(key_tag.size());
  while (std::getline(in, line) && line.rfind(text_tag, 0) == 0)
    out.texts.push_back(line.substr(text_tag.size()));
  return out;
}

class BadScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(BadScenario, ThrowsOneLineErrorNamingTheKey) {
  const std::string path = GetParam();
  const Expectation expected = read_expectation(path);
  ASSERT_FALSE(expected.key.empty()) << path << ": first line must be '# expect: KEY'";
  try {
    load_scenario(path);
    FAIL() << path << ": loaded without error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), expected.key) << what;
    EXPECT_NE(what.find(expected.key), std::string::npos) << what;
    for (const auto& text : expected.texts) EXPECT_NE(what.find(text), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, BadScenario, ::testing::ValuesIn(fixture_paths()),
                         [](const auto& test) {
                           std::string name = fs::path(test.param).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(BadScenarioFixtures, AreAllFound) { EXPECT_GE(fixture_paths().size(), 115u); }

}  // namespace
}  // namespace cosim

namespace cosim {
namespace {

TEST(Scenario, HeartbeatIsSlowOnOneMachineAndFastAcrossANetwork) {
  const std::string base =
      "scenario: hb\nmotor: { max_tractive_force_n: 2.8, "
      "wheel_torque_slope_nm_per_mps: 0.0284 }\n";
  EXPECT_EQ(parse_scenario(base, "a.yaml").network.heartbeat_ns, kLocalHeartbeatNs);
  EXPECT_EQ(parse_scenario(base + "network: { transport: udp }\n", "b.yaml").network.heartbeat_ns,
            kNetworkHeartbeatNs);
  EXPECT_EQ(parse_scenario(base + "hosts: { h1: { launch: \"ip netns exec h1\" } }\n", "c.yaml")
                .network.heartbeat_ns,
            kNetworkHeartbeatNs);
  EXPECT_EQ(parse_scenario(base + "network: { heartbeat_ms: 5 }\n", "d.yaml").network.heartbeat_ns,
            5'000'000);
  EXPECT_THROW(parse_scenario(base + "network: { heartbeat_ms: 0 }\n", "e.yaml"), ScenarioError);
}

TEST(Scenario, ResendRequestsAreSuppressedForAHeartbeatOnlyWhereNothingIsLost) {
  const std::string base =
      "scenario: ns\nmotor: { max_tractive_force_n: 2.8, "
      "wheel_torque_slope_nm_per_mps: 0.0284 }\n";
  EXPECT_EQ(parse_scenario(base, "a.yaml").network.nack_suppression_ns, kLocalHeartbeatNs);
  EXPECT_EQ(parse_scenario(base + "network: { heartbeat_ms: 5, samples: batched }\n", "b.yaml")
                .network.nack_suppression_ns,
            5'000'000);
  EXPECT_EQ(
      parse_scenario(base + "network: { transport: udp }\n", "c.yaml").network.nack_suppression_ns,
      0);
  EXPECT_EQ(parse_scenario(base + "hosts: { h1: { launch: \"ip netns exec h1\" } }\n", "d.yaml")
                .network.nack_suppression_ns,
            0);
}

/// The smallest scenario text for the shared-memory sizes, and a fleet of `n` for it.
const char* const kShmBase =
    "scenario: shm\nmotor: { max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: 0.0284 }\n";
std::string fleet_of(int n) {
  std::string fleet = "vehicles: [";
  for (int i = 0; i < n; ++i) fleet += (i > 0 ? ", v" : "v") + std::to_string(i);
  return fleet + "]\n";
}

TEST(Scenario, ABatchedFleetSendsFromASharedMemorySegmentSizedForIt) {
  const std::string base = kShmBase;
  const std::string fleet = fleet_of(1000);
  const std::string batched = "network: { samples: batched }\n";
  // 16 KiB a vehicle: 1000 vehicles 16 MiB; Fast DDS's own 512 KiB otherwise.
  EXPECT_EQ(parse_scenario(base + fleet + batched, "a.yaml").network.shm_segment_bytes,
            16u * 1024 * 1000);
  EXPECT_EQ(parse_scenario(base + fleet, "b.yaml").network.shm_segment_bytes, 0u);
  EXPECT_EQ(
      parse_scenario(base + "vehicles: [a, b]\n" + batched, "c.yaml").network.shm_segment_bytes,
      0u);
  EXPECT_EQ(shared_memory_segment_for(33), 33u * 16 * 1024);
  EXPECT_EQ(shared_memory_segment_for(32), 0u);  // exactly the default
  EXPECT_EQ(shared_memory_segment_for(100000), 64u * 1024 * 1024);
}

TEST(Scenario, AFleetSentPerVehicleHasSharedMemoryPortsForAStepOfIt) {
  const std::string base = kShmBase;
  const std::string fleet = fleet_of(1000);
  // Four messages a vehicle, rounded up to a power of two: 4000 -> 4096.
  EXPECT_EQ(parse_scenario(base + fleet, "a.yaml").network.shm_port_queue_messages, 4096u);
  EXPECT_EQ(parse_scenario(base + fleet + "network: { samples: batched }\n", "b.yaml")
                .network.shm_port_queue_messages,
            0u);
  EXPECT_EQ(parse_scenario(base, "c.yaml").network.shm_port_queue_messages, 0u);
  EXPECT_EQ(shared_memory_port_queue_for(128), 0u);  // 512, Fast DDS's own
  EXPECT_EQ(shared_memory_port_queue_for(129), 1024u);
  EXPECT_EQ(shared_memory_port_queue_for(1000000), 65536u);
}

}  // namespace
}  // namespace cosim
