// The paper's three floors against checksums of their tables taken before the system
// structure became open (components and connections declared in the scenario): whatever
// the scenario's form and however the framework derives the run from it, these tables must
// stay bit-identical. The in-process run is the reference; run_test checks that the
// distributed run equals it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "process.hpp"

namespace cosim::testing {
namespace {

/// FNV-1a (64 bit) over every cell of every row, each cell and row terminated, so that a
/// moved cell boundary changes the hash too.
std::string table_checksum(const std::vector<std::vector<std::string>>& rows) {
  std::uint64_t hash = 1469598103934665603ULL;
  auto add = [&hash](unsigned char byte) {
    hash ^= byte;
    hash *= 1099511628211ULL;
  };
  for (const auto& row : rows) {
    for (const auto& cell : row) {
      for (char c : cell) add(static_cast<unsigned char>(c));
      add(0x1f);
    }
    add(0x1e);
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

struct TableChecksum {
  const char* table;
  std::size_t rows;
  const char* checksum;
};

struct FloorBaseline {
  const char* file;
  std::vector<TableChecksum> tables;
};

void PrintTo(const FloorBaseline& floor, std::ostream* out) { *out << floor.file; }

class PaperBaseline : public ::testing::TestWithParam<FloorBaseline> {};

TEST_P(PaperBaseline, EveryTableIsBitIdenticalToTheRecordingBeforeTheOpenStructure) {
  const FloorBaseline& floor = GetParam();
  const std::string out = fresh_dir(
      "baseline-" + std::string(floor.file).substr(std::string(floor.file).rfind('/') + 1));
  const ProcessResult r =
      run_cosim({"run", source_path(floor.file), "--out", out, "--mode", "in-process"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const TableChecksum& expected : floor.tables) {
    const auto rows = table_bits(out + "/run.db", expected.table);
    ASSERT_GT(rows.size(), 0u) << expected.table << " is empty";
    EXPECT_EQ(rows.size(), expected.rows) << expected.table;
    EXPECT_EQ(table_checksum(rows), expected.checksum) << expected.table;
  }
}

// Taken with the code at 4b2aa24 (in-process; the distributed runs are equal to it). The
// paper's floors are given in the components form (configs/paper) and in the role form
// (tests/fixtures/role_form): both must give these tables.
INSTANTIATE_TEST_SUITE_P(
    Floors, PaperBaseline,
    ::testing::Values(FloorBaseline{"configs/paper/flat.yaml",
                                    {{"motor_state", 55, "31b80df2ed9e9e0a"},
                                     {"terrain_state", 55, "6fe571c96d30336f"},
                                     {"vehicle_state", 55, "4c33a16eac363e7e"},
                                     {"vehicle_kinematics", 55, "28a623e7570d1a5d"}}},
                      FloorBaseline{"configs/paper/upslope.yaml",
                                    {{"motor_state", 53, "388ee9499a6ba0ec"},
                                     {"terrain_state", 53, "9df5fc87f8ed0818"},
                                     {"vehicle_state", 53, "26ad306be6096892"},
                                     {"vehicle_kinematics", 53, "353a567c171c2ad3"}}},
                      FloorBaseline{"configs/paper/downslope.yaml",
                                    {{"motor_state", 61, "3018ee09a6fa3e68"},
                                     {"terrain_state", 61, "d198f24d143baadc"},
                                     {"vehicle_state", 61, "cf3609e4270e81cc"},
                                     {"vehicle_kinematics", 61, "1b43ba6d41c418c4"}}},
                      FloorBaseline{"configs/examples/dynamic_motor_multirate.yaml",
                                    {{"motor_state", 10761, "cd14b8525ce40f83"},
                                     {"terrain_state", 1077, "f4c19b026533451b"},
                                     {"vehicle_state", 1077, "c8d822ae6c4e9005"},
                                     {"vehicle_kinematics", 1077, "23f29ad5c61895f7"}}},
                      FloorBaseline{"configs/examples/hilly_track.yaml",
                                    {{"motor_state", 429, "66fb7d21caec2e41"},
                                     {"terrain_state", 429, "8b9d0b177758c647"},
                                     {"vehicle_state", 429, "530c5bbff562fb65"},
                                     {"vehicle_kinematics", 429, "85cd01547b4f539e"}}},
                      FloorBaseline{"tests/fixtures/role_form/flat.yaml",
                                    {{"motor_state", 55, "31b80df2ed9e9e0a"},
                                     {"terrain_state", 55, "6fe571c96d30336f"},
                                     {"vehicle_state", 55, "4c33a16eac363e7e"},
                                     {"vehicle_kinematics", 55, "28a623e7570d1a5d"}}},
                      FloorBaseline{"tests/fixtures/role_form/upslope.yaml",
                                    {{"motor_state", 53, "388ee9499a6ba0ec"},
                                     {"terrain_state", 53, "9df5fc87f8ed0818"},
                                     {"vehicle_state", 53, "26ad306be6096892"},
                                     {"vehicle_kinematics", 53, "353a567c171c2ad3"}}},
                      FloorBaseline{"tests/fixtures/role_form/downslope.yaml",
                                    {{"motor_state", 61, "3018ee09a6fa3e68"},
                                     {"terrain_state", 61, "d198f24d143baadc"},
                                     {"vehicle_state", 61, "cf3609e4270e81cc"},
                                     {"vehicle_kinematics", 61, "1b43ba6d41c418c4"}}}));

}  // namespace
}  // namespace cosim::testing
