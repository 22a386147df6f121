// The floor profile: piecewise-constant slope (eq. 7, 9 take phi and mu_r from it).
#include <gtest/gtest.h>

#include "terrain/terrain_model.hpp"
#include "test_helpers.hpp"

namespace cosim {
namespace {

using namespace cosim::test;

/// Flat from 0 m, 3 deg up from 5 m, 2 deg down on a smoother floor from 12 m.
TerrainConfig three_segments() {
  TerrainConfig config;
  config.segments = {FloorSegment{0.0, 0.0, 0.136}, FloorSegment{5.0, kSlopeRad, 0.136},
                     FloorSegment{12.0, -2.0 * kPi / 180.0, 0.1}};
  return config;
}

void expect_segment(const FloorProfile& floor, double position_m, const FloorSegment& segment) {
  const FloorPoint point = floor.at(position_m);
  EXPECT_EQ(point.slope_rad, segment.slope_rad) << "at " << position_m << " m";
  EXPECT_EQ(point.rolling_coefficient, segment.rolling_coefficient) << "at " << position_m << " m";
}

TEST(FloorProfile, ReturnsTheSegmentUnderEachPosition) {
  const TerrainConfig config = three_segments();
  const FloorProfile floor(config);
  expect_segment(floor, 0.0, config.segments[0]);
  expect_segment(floor, 2.5, config.segments[0]);
  expect_segment(floor, 4.999999, config.segments[0]);
  expect_segment(floor, 7.0, config.segments[1]);
  expect_segment(floor, 11.999999, config.segments[1]);
  expect_segment(floor, 50.0, config.segments[2]);
  expect_segment(floor, 1e9, config.segments[2]);
}

TEST(FloorProfile, ASegmentStartsExactlyAtItsBoundary) {
  const TerrainConfig config = three_segments();
  const FloorProfile floor(config);
  expect_segment(floor, 5.0, config.segments[1]);
  expect_segment(floor, 12.0, config.segments[2]);
}

TEST(FloorProfile, PositionsBehindTheStartGetTheFirstSegment) {
  const TerrainConfig config = three_segments();
  const FloorProfile floor(config);
  expect_segment(floor, -0.001, config.segments[0]);
  expect_segment(floor, -100.0, config.segments[0]);
}

TEST(FloorProfile, TheDefaultIsTheFlatTable1Floor) {
  const FloorProfile floor{TerrainConfig{}};
  EXPECT_EQ(floor.at(3.0).slope_rad, 0.0);
  EXPECT_EQ(floor.at(3.0).rolling_coefficient, kRolling);
}

}  // namespace
}  // namespace cosim
