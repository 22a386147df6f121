// The structure of the code that issue-level rules ask for: common/ knows no component
// kind, every kind comes from the one registry, and the role form is a shorthand for the
// same components and connections as the components form.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cosim/components.hpp"
#include "cosim/scenario.hpp"
#include "motor/motor_kind.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"

namespace cosim {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = COSIM_SOURCE_DIR;

TEST(CodeStructure, NothingInCommonIncludesAHeaderOfAService) {
  std::set<std::string> services;
  for (const auto& entry : fs::directory_iterator(kRoot / "services"))
    if (entry.is_directory()) services.insert(entry.path().filename().string());
  ASSERT_GT(services.count("motor"), 0u);
  // "cosim/..." is common's own folder (services/cosim holds the command line's files).
  services.erase("cosim");
  const std::regex include(R"re(^\s*#\s*include\s*"([A-Za-z0-9_]+)/([^"]+)")re");
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kRoot / "common")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      EXPECT_EQ(services.count(m[1].str()), 0u)
          << entry.path().string() << ":" << n << " includes " << m[1].str() << "/...";
      if (m[1].str() == "cosim") {
        EXPECT_TRUE(fs::exists(kRoot / "common/include/cosim" / m[2].str()))
            << entry.path().string() << ":" << n << " includes cosim/" << m[2].str()
            << ", which is not common's";
      }
    }
  }
  EXPECT_GT(files, 20u);
}

TEST(CodeStructure, ThePapersKindsAreRegisteredWithProgramsOfTheirOwn) {
  for (const char* name : {"vehicle", "motor", "terrain"}) {
    const ComponentKind* kind = kind_registry().find(name);
    ASSERT_NE(kind, nullptr) << name;
    EXPECT_EQ(kind->service, name);
    // The three come together: each needs the others, none is needed by a run without them.
    EXPECT_FALSE(kind->needs.empty()) << name;
    EXPECT_TRUE(static_cast<bool>(kind->fixed_inputs)) << name;
  }
  for (const char* name : {"battery", "speed_controller", "position_sensor", "fmu"}) {
    const ComponentKind* kind = kind_registry().find(name);
    ASSERT_NE(kind, nullptr) << name;
    EXPECT_TRUE(kind->service.empty()) << name;
    EXPECT_TRUE(kind->needs.empty()) << name;
  }
}

std::set<std::string> connections_of(const Scenario& sc) {
  std::set<std::string> out;
  for (const Connection& k : sc.structure.connections)
    out.insert(k.from.text() + " -> " + k.to.text());
  return out;
}

TEST(RoleForm, IsTheSameSystemAsTheComponentsForm) {
  const Scenario components = load_scenario((kRoot / "configs/paper/flat.yaml").string());
  const Scenario roles = load_scenario((kRoot / "tests/fixtures/role_form/flat.yaml").string());
  ASSERT_EQ(components.components.size(), 3u);
  ASSERT_EQ(roles.components.size(), components.components.size());
  for (const ComponentConfig& c : components.components) {
    const ComponentConfig* r = roles.component(c.component);
    ASSERT_NE(r, nullptr) << c.component;
    EXPECT_EQ(r->kind, c.kind);
    EXPECT_EQ(r->name, c.name);
    EXPECT_EQ(r->period_ns, c.period_ns);
    EXPECT_EQ(r->implementation, c.implementation);
    EXPECT_EQ(r->setup->parameters_json, c.setup->parameters_json) << c.component;
    const ComponentDecl* a = components.structure.find(c.component);
    const ComponentDecl* b = roles.structure.find(c.component);
    ASSERT_NE(a, nullptr);
    ASSERT_NE(b, nullptr);
    ASSERT_EQ(a->interface.topics.size(), b->interface.topics.size());
    for (std::size_t t = 0; t < a->interface.topics.size(); ++t) {
      EXPECT_EQ(a->interface.topics[t].name, b->interface.topics[t].name);
      EXPECT_EQ(a->interface.topics[t].outputs, b->interface.topics[t].outputs);
    }
  }
  EXPECT_EQ(connections_of(roles).size(), 6u);
  EXPECT_EQ(connections_of(roles), connections_of(components));
  EXPECT_EQ(first_motor(roles).stall_torque_nm, first_motor(components).stall_torque_nm);
  EXPECT_EQ(vehicle_of(roles).mass_kg, vehicle_of(components).mass_kg);
  EXPECT_EQ(terrain_of(roles).segments.size(), 1u);
}

TEST(RoleForm, ARenamedParticipantKeepsItsComponentName) {
  const Scenario sc = parse_scenario(
      "scenario: renamed\n"
      "motor: {name: left_drive, max_tractive_force_n: 2.8, wheel_torque_slope_nm_per_mps: "
      "0.0284}\n",
      "renamed.yaml");
  const ComponentConfig* motor = sc.component("motor");
  ASSERT_NE(motor, nullptr);
  EXPECT_EQ(motor->name, "left_drive");
  EXPECT_EQ(first_motor(sc).name, "left_drive");
  EXPECT_EQ(first_motor(sc).state_topic(), "motor_state");
  EXPECT_EQ(sc.structure.find("motor")->participant, "left_drive");
}

TEST(PaperKinds, GiveTheirResolvedParametersToAnExecProgram) {
  const Scenario sc = load_scenario((kRoot / "configs/paper/flat.yaml").string());
  const std::string motor = sc.component("motor")->setup->parameters_json;
  EXPECT_NE(motor.find("\"stall_torque_nm\""), std::string::npos) << motor;
  EXPECT_NE(motor.find("\"model\":\"quasi_static\""), std::string::npos) << motor;
  const std::string vehicle = sc.component("vehicle")->setup->parameters_json;
  EXPECT_NE(vehicle.find("\"mass_kg\":1.2"), std::string::npos) << vehicle;
  EXPECT_NE(vehicle.find("\"gear_ratio\":9.21"), std::string::npos) << vehicle;
  const std::string terrain = sc.component("terrain")->setup->parameters_json;
  EXPECT_NE(terrain.find("\"rolling_coefficient\":0.136"), std::string::npos) << terrain;
}

TEST(PaperKinds, TheVehicleReadsEveryMotorFromItsTopic) {
  const Scenario sc = load_scenario((kRoot / "configs/examples/dual_motor.yaml").string());
  const std::vector<const MotorConfig*> all = motors(sc);
  ASSERT_EQ(all.size(), 2u);
  const std::vector<FixedInput> in =
      kind_registry().find("vehicle")->fixed_inputs(sc.structure, "vehicle");
  for (const MotorConfig* m : all) {
    EXPECT_TRUE(std::any_of(in.begin(), in.end(), [&](const FixedInput& f) {
      return f.from == m->component + ".shaft_torque_nm" && f.to == "shaft_torque_nm";
    })) << m->component;
  }
  EXPECT_EQ(motor_named(sc, all[1]->component), all[1]);
  EXPECT_EQ(motor_named(sc, "no_such_motor"), nullptr);
}

}  // namespace
}  // namespace cosim
