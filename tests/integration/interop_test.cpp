// Another vendor plays a role: the terrain written in C against Cyclone DDS
// (tests/interop/cyclone_terrain) replaces the built-in one, started by `exec:`.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "process.hpp"

namespace cosim::testing {
namespace {

struct Floor {
  std::string file;
  double slope_deg;
  int domain;
};

class CycloneTerrain : public ::testing::TestWithParam<Floor> {};

void PrintTo(const Floor& floor, std::ostream* out) { *out << floor.file; }

/// The slope as the scenario loader computes it, in 17 significant digits (exact).
std::string slope_rad_text(double slope_deg) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", slope_deg * 3.14159265358979323846 / 180.0);
  return text;
}

TEST_P(CycloneTerrain, GivesTheSameVehicleStateAsTheBuiltInTerrain) {
  const Floor& floor = GetParam();
  const std::string name = std::to_string(floor.domain);
  const std::string reference = fresh_dir("cyclone-reference-" + name);
  ASSERT_EQ(run_cosim({"run", source_path(floor.file), "--out", reference, "--mode", "in-process"})
                .exit_code,
            0);

  std::ifstream in(source_path(floor.file));
  std::stringstream text;
  text << in.rdbuf();
  std::string scenario = text.str();
  const std::string section = "terrain:\n";
  scenario.replace(scenario.find(section), section.size(),
                   section +
                       "  exec: \"" COSIM_CYCLONE_TERRAIN
                       " --domain {domain} --run-id {run_id} --name {name}"
                       " --period-ns {period_ns} --vehicle-period-ns {vehicle_period_ns}"
                       " --max-time-ns {max_time_ns} --vehicles {vehicles} --readers 2"
                       " --segment 0:" +
                       slope_rad_text(floor.slope_deg) + ":0.136\"\n");
  const std::string dir = fresh_dir("cyclone-" + name);
  const std::string path = dir + "/cyclone.yaml";
  std::ofstream(path) << scenario;

  const ProcessResult r =
      run_cosim({"run", path, "--out", dir, "--domain", std::to_string(floor.domain)});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* table : {"vehicle_state", "terrain_state", "motor_state"}) {
    EXPECT_EQ(table_bits(dir + "/run.db", table), table_bits(reference + "/run.db", table))
        << table;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Paper, CycloneTerrain,
    ::testing::Values(Floor{"tests/fixtures/role_form/flat.yaml", 0.0, 131},
                      Floor{"tests/fixtures/role_form/downslope.yaml", -3.0, 132},
                      Floor{"tests/fixtures/role_form/upslope.yaml", 3.0, 133}),
    [](const auto& test) { return std::to_string(test.param.domain); });

}  // namespace
}  // namespace cosim::testing
