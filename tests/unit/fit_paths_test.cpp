// cosim fit's parameter specifications and paths into a scenario file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cosim/fit.hpp"
#include "cosim/scenario.hpp"
#include "motor/motor_kind.hpp"
#include "terrain/terrain_kind.hpp"
#include "vehicle/vehicle_kind.hpp"

namespace cosim {
namespace {

std::string paper_flat() {
  std::ifstream in(std::string(COSIM_SOURCE_DIR) + "/configs/paper/flat.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FitSpec, ReadsPathStartAndBounds) {
  FitSpec s = parse_fit_spec("vehicle.mass_kg");
  EXPECT_EQ(s.path, "vehicle.mass_kg");
  EXPECT_FALSE(s.has_start);
  s = parse_fit_spec(" terrain.segments[1].rolling_coefficient=0.1[0:0.5] ");
  EXPECT_EQ(s.path, "terrain.segments[1].rolling_coefficient");
  EXPECT_TRUE(s.has_start);
  EXPECT_EQ(s.start, 0.1);
  EXPECT_EQ(s.lo, 0.0);
  EXPECT_EQ(s.hi, 0.5);
  s = parse_fit_spec("motor.max_tractive_force_n=[1:]");
  EXPECT_FALSE(s.has_start);
  EXPECT_EQ(s.lo, 1.0);
  EXPECT_GT(s.hi, 1e300);
  EXPECT_THROW(parse_fit_spec("vehicle.mass_kg=heavy"), std::invalid_argument);
  EXPECT_THROW(parse_fit_spec("vehicle.mass_kg=1[2:1]"), std::invalid_argument);
  EXPECT_THROW(parse_fit_spec("=1"), std::invalid_argument);
}

TEST(FitPaths, FindNumbersInEitherFormAndWriteOthersInTheirPlace) {
  const std::string text = paper_flat();
  const ScenarioNumber mass = find_scenario_number(text, "flat.yaml", "vehicle.mass_kg");
  EXPECT_EQ(mass.path, "components.vehicle.parameters.mass_kg");
  EXPECT_EQ(mass.value, 1.2);
  const ScenarioNumber mu =
      find_scenario_number(text, "flat.yaml", "terrain.segments[0].rolling_coefficient");
  EXPECT_EQ(mu.value, 0.136);
  const ScenarioNumber gear = find_scenario_number(text, "flat.yaml", "drivetrain.gear_ratio");
  EXPECT_EQ(gear.path, "drivetrain.gear_ratio");
  EXPECT_EQ(find_scenario_number(text, "flat.yaml", "components.vehicle.parameters.mass_kg").pos,
            mass.pos);
  const std::string changed = substitute_numbers(text, {mass, mu, gear}, {1.7, 0.1 + 0.02, 8.5});
  const Scenario sc = parse_scenario(changed, "changed.yaml");
  EXPECT_EQ(vehicle_of(sc).mass_kg, 1.7);
  EXPECT_EQ(terrain_of(sc).segments[0].rolling_coefficient, 0.1 + 0.02);  // bit for bit
  EXPECT_EQ(vehicle_of(sc).drivetrain.gear_ratio, 8.5);
  // Everything else, comments included, is as it was.
  EXPECT_NE(changed.find("# Table 1"), std::string::npos);
  EXPECT_EQ(substitute_numbers(text, {mass}, {1.2}), text);
  // components.NAME.KEY is short for components.NAME.parameters.KEY too (the long walk that
  // fails part way must not change the document the short one then walks).
  EXPECT_EQ(find_scenario_number(text, "flat.yaml", "components.vehicle.mass_kg").pos, mass.pos);
  EXPECT_EQ(find_scenario_number(text, "flat.yaml", "components.terrain.segments[0].slope_deg").path,
            "components.terrain.parameters.segments[0].slope_deg");
}

TEST(Scenario, PathsRelativeToMovesWhereRelativePathsStart) {
  // A copy written elsewhere (as cosim sweep writes each run's) names its origin's folder.
  const std::string dir = std::string(COSIM_SOURCE_DIR) + "/configs/examples";
  std::ifstream in(dir + "/fmu_flat.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_THROW(parse_scenario(text.str(), "/tmp/elsewhere/copy.yaml"), ScenarioError);
  const std::string moved = text.str() + "paths_relative_to: " + dir + "\n";
  const Scenario sc = parse_scenario(moved, "/tmp/elsewhere/copy.yaml");
  ASSERT_EQ(sc.components.size(), 3u);
  try {
    parse_scenario(text.str() + "paths_relative_to: no/such\n", "/tmp/elsewhere/copy.yaml");
    FAIL() << "a missing folder was taken";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("paths_relative_to: no such folder: /tmp/elsewhere/no/such"),
              std::string::npos)
        << e.what();
  }
}

TEST(FitPaths, RefuseWhatIsNotANumberOfTheFile) {
  const std::string text = paper_flat();
  for (const char* path :
       {"vehicle.wheelbase_m", "vehicle.integrator", "terrain.segments[3].start_m",
        "terrain.segments", "components.nothing.parameters.x"}) {
    try {
      find_scenario_number(text, "flat.yaml", path);
      ADD_FAILURE() << path << " was found";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("flat.yaml: ") + path), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace cosim
