#include "cosim/results.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace cosim {
namespace {

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}

}  // namespace

std::string results_table(const Scenario& scenario, const RunSummary& summary) {
  std::ostringstream out;
  if (summary.vehicles.empty()) {  // a run without the vehicle: no vehicle figures
    out << "\n"
        << scenario.name << " (" << summary.mode << ", " << summary.steps << " steps, "
        << fixed(summary.sim_time_s, 3) << " s simulated in " << fixed(summary.wall_time_s, 3)
        << " s): recorded";
    std::string tables;
    for (const TopicPlan& plan : scenario.structure.topics())
      tables += (tables.empty() ? " " : ", ") + plan.topic;
    out << tables << "\n";
    return out.str();
  }
  for (const auto& [id, v] : summary.vehicles) {
    out << "\n"
        << scenario.name << " / " << id << " (" << summary.mode << ", " << summary.steps
        << " steps, " << fixed(summary.sim_time_s, 3) << " s simulated in "
        << fixed(summary.wall_time_s, 3) << " s)\n";
    struct Line {
      const char* label;
      double ours;
      const char* reference_key;
    };
    const std::vector<Line> lines{
        {"top speed [m/s]", v.top_speed_mps, "top_speed_mps"},
        {"distance, acceleration [m]", v.distance_m.acceleration, "distance_acceleration_m"},
        {"distance, cruising [m]", v.distance_m.cruising, "distance_cruising_m"},
        {"distance, powered [m]", v.distance_m.acceleration + v.distance_m.cruising,
         "distance_powered_m"},
        {"distance, deceleration [m]", v.distance_m.deceleration, "distance_deceleration_m"},
        {"distance, total [m]", v.distance_m.total, "distance_total_m"},
        {"deceleration time [s]", v.deceleration_time_s.value_or(std::nan("")),
         "deceleration_time_s"},
        {"deceleration time, paper convention [s]", v.deceleration_time_paper_convention_s,
         "deceleration_time_paper_convention_s"},
        {"steady tractive force [N]", v.steady_state_forces_n.tractive, "tractive_force_n"},
        {"steady rolling resistance [N]", v.steady_state_forces_n.rolling, "rolling_resistance_n"},
        {"steady grade resistance [N]", v.steady_state_forces_n.grade, "grade_resistance_n"},
    };
    out << "  " << std::left << std::setw(42) << "quantity" << std::right << std::setw(10) << "ours"
        << std::setw(10) << "paper" << std::setw(10) << "diff"
        << "\n";
    for (const Line& l : lines) {
      out << "  " << std::left << std::setw(42) << l.label << std::right << std::setw(10)
          << fixed(l.ours, 4);
      auto ref = scenario.reference.find(l.reference_key);
      if (ref != scenario.reference.end()) {
        const double diff = ref->second != 0.0
                                ? (l.ours - ref->second) / std::abs(ref->second) * 100.0
                                : l.ours - ref->second;
        out << std::setw(10) << fixed(ref->second, 4) << std::setw(9)
            << (ref->second != 0.0 ? fixed(diff, 1) + "%" : fixed(diff, 3) + " ");
      }
      out << "\n";
    }
  }
  return out.str();
}

}  // namespace cosim
