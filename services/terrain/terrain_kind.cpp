// The terrain kind: its floor segments, its ports, and the paper's wiring its participant
// reads (the vehicle's position).
#include "terrain/terrain_kind.hpp"

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "terrain/terrain_ports.hpp"

namespace cosim {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::vector<std::string> kSegmentKeys{"start_m", "slope_deg", "slope_rad",
                                            "rolling_coefficient"};

std::string show(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

FloorSegment read_segment(const Parameters& s) {
  FloorSegment seg;
  seg.start_m = s.number("start_m", seg.start_m);
  const std::vector<std::string> slope = s.present({"slope_deg", "slope_rad"});
  if (slope.size() > 1) s.fail(slope[1], "give only one of slope_deg, slope_rad");
  if (s.has("slope_deg"))
    seg.slope_rad = s.number("slope_deg", 0.0, NumberRange::open(-90.0, 90.0)) * kPi / 180.0;
  if (s.has("slope_rad"))
    seg.slope_rad = s.number("slope_rad", 0.0, NumberRange::open(-kPi / 2, kPi / 2));
  seg.rolling_coefficient =
      s.number("rolling_coefficient", seg.rolling_coefficient, NumberRange::non_negative());
  return seg;
}

/// The floor: segments sorted by start_m, the first at 0.
std::vector<FloorSegment> read_segments(const Parameters& terrain) {
  std::vector<FloorSegment> out;
  for (const Parameters& s : terrain.maps("segments", kSegmentKeys)) {
    out.push_back(read_segment(s));
    if (out.size() == 1 && out[0].start_m != 0.0)
      s.fail("start_m", "the first segment must start at 0, got " + show(out[0].start_m));
    if (out.size() > 1 && !(out.back().start_m > out[out.size() - 2].start_m))
      s.fail("start_m", "must be greater than the previous segment's start_m (" +
                            show(out[out.size() - 2].start_m) + "), got " +
                            show(out.back().start_m));
  }
  return out;
}

ComponentSetup configure_terrain(const Parameters& p, const KindContext& context) {
  TerrainConfig t;
  static_cast<ParticipantConfig&>(t) = context.component;
  t.period_ns = context.component.period_ns;
  if (p.has("segments")) t.segments = read_segments(p);
  nlohmann::json segments = nlohmann::json::array();
  for (const FloorSegment& s : t.segments)
    segments.push_back({{"start_m", s.start_m},
                        {"slope_rad", s.slope_rad},
                        {"rolling_coefficient", s.rolling_coefficient}});
  ComponentSetup setup;
  setup.interface = terrain_interface(context.component.component);
  setup.parameters_json = nlohmann::json{{"segments", segments}}.dump();
  setup.config = t;
  return setup;
}

}  // namespace

ComponentKind terrain_kind() {
  ComponentKind kind;
  kind.name = "terrain";
  kind.description = "the floor: slope and rolling coefficient by position, in segments";
  kind.parameter_keys = {"segments"};
  kind.default_period_ns = TerrainConfig().period_ns;
  kind.configure = configure_terrain;
  kind.service = "terrain";
  kind.replayable = true;
  kind.singleton = true;
  kind.needs = {"vehicle"};
  // The vehicle's position (topic vehicle_kinematics).
  kind.fixed_inputs = [](const SystemStructure&, const std::string&) {
    return std::vector<FixedInput>{{"vehicle.position_m", "position_m"}};
  };
  return kind;
}

const TerrainConfig& terrain_of(const Scenario& scenario) {
  for (const ComponentConfig& c : scenario.components)
    if (c.kind == "terrain") return std::any_cast<const TerrainConfig&>(c.setup->config);
  throw std::logic_error("scenario " + scenario.file + " has no terrain");
}

}  // namespace cosim
