// The terrain kind's floor (FloorProfile: slope and rolling coefficient by position) as an
// FMU. Row n of the FMU (after the vehicle's position of step n is set) is terrain_state
// row n; the floor has no state.
//
// The kind's `segments:` list becomes a fixed number of segments (FMI 2.0 has no arrays):
// segment_count of them are used, segment_<i>_start_m, _slope_deg or _slope_rad (one of
// the two, as in the kind; slope_deg is taken when it is not +0, and converted as the kind
// converts it), and _rolling_coefficient; the others are ignored.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "fmu/export/exported_model.hpp"
#include "terrain/terrain_config.hpp"
#include "terrain/terrain_model.hpp"

namespace cosim::fmu_export {
namespace {

constexpr double kPi = 3.14159265358979323846;  // as terrain_kind.cpp's
constexpr unsigned kSegments = 8;               // the most segments
constexpr unsigned kFields = 4;                 // per segment: start, slope_deg, slope_rad, mu_r

enum Ref : unsigned { kSegmentCount, kFirstSegment };
enum Field : unsigned { kStart, kSlopeDeg, kSlopeRad, kRolling };
constexpr unsigned kPosition = kFirstSegment + kSegments * kFields;  // the input
constexpr unsigned kSlope = kPosition + 1;                           // outputs
constexpr unsigned kRollingCoefficient = kSlope + 1;

constexpr unsigned segment_ref(unsigned i, Field field) {
  return kFirstSegment + i * kFields + field;
}

class TerrainExport final : public ExportedModel {
 public:
  explicit TerrainExport(const TerrainConfig& config) : floor_(config) {}
  void outputs(Values& v, double) const override {
    const FloorPoint floor = floor_.at(v[kPosition]);  // as TerrainParticipant::step
    v[kSlope] = floor.slope_rad;
    v[kRollingCoefficient] = floor.rolling_coefficient;
  }
  void advance(const Values&, double, double) override {}

 private:
  FloorProfile floor_;
};

std::string segment_key(unsigned i, const char* field) {
  return "segment_" + std::to_string(i + 1) + "_" + field;
}

std::unique_ptr<ExportedModel> make_terrain(const Values& v) {
  TerrainConfig t;
  t.segments.clear();
  const auto count = static_cast<unsigned>(v[kSegmentCount]);
  for (unsigned i = 0; i < count; ++i) {
    FloorSegment s;
    s.start_m = v[segment_ref(i, kStart)];
    const double deg = v[segment_ref(i, kSlopeDeg)], rad = v[segment_ref(i, kSlopeRad)];
    const bool deg_given = deg != 0.0 || std::signbit(deg);
    if (deg_given && rad != 0.0)
      throw std::invalid_argument(segment_key(i, "slope_rad") + ": give only one of " +
                                  segment_key(i, "slope_deg") + ", " + segment_key(i, "slope_rad"));
    s.slope_rad = deg_given ? deg * kPi / 180.0 : rad;
    s.rolling_coefficient = v[segment_ref(i, kRolling)];
    if (i == 0 && s.start_m != 0.0)
      throw std::invalid_argument(segment_key(i, "start_m") +
                                  ": the first segment must start at 0");
    if (i > 0 && !(s.start_m > t.segments.back().start_m))
      throw std::invalid_argument(segment_key(i, "start_m") +
                                  ": must be greater than the previous segment's start_m");
    t.segments.push_back(s);
  }
  return std::make_unique<TerrainExport>(t);
}

Definition terrain() {
  const FloorSegment floor;  // the kind's default floor: flat, Table 1's mu_r
  Definition def;
  def.model_identifier = "cosim_terrain";
  def.kind = "terrain";
  def.note = "Up to " + std::to_string(kSegments) +
             " segments (segment_count of them used), each from its start_m on.";
  def.variables.push_back(integer_parameter(kSegmentCount, "segment_count", 1,
                                            "how many of the segments make the floor",
                                            NumberRange::closed(1.0, kSegments)));
  for (unsigned i = 0; i < kSegments; ++i) {
    const std::string which = "segment " + std::to_string(i + 1) + ": ";
    def.variables.push_back(real_parameter(segment_ref(i, kStart), segment_key(i, "start_m"),
                                           floor.start_m, "m",
                                           which + "where it starts along the travelled distance"));
    def.variables.push_back(real_parameter(segment_ref(i, kSlopeDeg), segment_key(i, "slope_deg"),
                                           0.0, "deg", which + "slope phi in degrees, uphill > 0",
                                           NumberRange::open(-90.0, 90.0)));
    def.variables.push_back(real_parameter(segment_ref(i, kSlopeRad), segment_key(i, "slope_rad"),
                                           floor.slope_rad, "rad",
                                           which + "slope phi in radians (when slope_deg is 0)",
                                           NumberRange::open(-kPi / 2, kPi / 2)));
    def.variables.push_back(real_parameter(
        segment_ref(i, kRolling), segment_key(i, "rolling_coefficient"), floor.rolling_coefficient,
        "1", which + "mu_r", NumberRange::non_negative()));
  }
  def.variables.push_back(input(kPosition, "position_m"));
  def.variables.push_back(output(kSlope, "slope_rad"));
  def.variables.push_back(output(kRollingCoefficient, "rolling_coefficient"));
  def.make = make_terrain;
  return finish(std::move(def));
}

}  // namespace

const Definition& terrain_definition() {
  static const Definition definition = terrain();
  return definition;
}

}  // namespace cosim::fmu_export
