#pragma once
// The project's topics: names, IDL types and their fields, in one place. The logger's
// tables, the exporters and the DDS wrapper all read these traits, so a field added to
// the IDL is added here once.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "control.h"
#include "cosim/sim_time.hpp"
#include "motor_state.h"
#include "signals.h"
#include "terrain_state.h"
#include "vehicle_state.h"

namespace cosim {

template <class T>
struct TopicTraits;

// Each traits type gives the topic and DDS type names, and `fields(sample, visitor)`
// calls visitor(column, field) for every field after the step header, in IDL order. With
// a const sample the visitor gets values, with a mutable one references (to assign).

template <>
struct TopicTraits<MotorState> {
  static constexpr const char* topic = "motor_state";
  static constexpr const char* type_name = "cosim::MotorState";
  using Batch = MotorStateBatch;
  static constexpr const char* batch_topic = "motor_state_batch";
  template <class Sample, class Visitor>
  static void fields(Sample& s, Visitor&& v) {
    v("shaft_torque_nm", s.shaft_torque_nm());
    v("shaft_speed_radps", s.shaft_speed_radps());
    v("current_a", s.current_a());
    v("voltage_v", s.voltage_v());
    v("torque_speed_slope_nm_per_radps", s.torque_speed_slope_nm_per_radps());
  }
};

template <>
struct TopicTraits<TerrainState> {
  static constexpr const char* topic = "terrain_state";
  static constexpr const char* type_name = "cosim::TerrainState";
  using Batch = TerrainStateBatch;
  static constexpr const char* batch_topic = "terrain_state_batch";
  template <class Sample, class Visitor>
  static void fields(Sample& s, Visitor&& v) {
    v("slope_rad", s.slope_rad());
    v("rolling_coefficient", s.rolling_coefficient());
  }
};

template <>
struct TopicTraits<VehicleKinematics> {
  static constexpr const char* topic = "vehicle_kinematics";
  static constexpr const char* type_name = "cosim::VehicleKinematics";
  using Batch = VehicleKinematicsBatch;
  static constexpr const char* batch_topic = "vehicle_kinematics_batch";
  template <class Sample, class Visitor>
  static void fields(Sample& s, Visitor&& v) {
    v("position_m", s.position_m());
    v("velocity_mps", s.velocity_mps());
    v("shaft_speed_radps", s.shaft_speed_radps());
  }
};

template <>
struct TopicTraits<VehicleState> {
  static constexpr const char* topic = "vehicle_state";
  static constexpr const char* type_name = "cosim::VehicleState";
  using Batch = VehicleStateBatch;
  static constexpr const char* batch_topic = "vehicle_state_batch";
  template <class Sample, class Visitor>
  static void fields(Sample& s, Visitor&& v) {
    v("position_m", s.position_m());
    v("velocity_mps", s.velocity_mps());
    v("acceleration_mps2", s.acceleration_mps2());
    v("tractive_force_n", s.tractive_force_n());
    v("rolling_resistance_n", s.rolling_resistance_n());
    v("grade_resistance_n", s.grade_resistance_n());
    v("aero_drag_n", s.aero_drag_n());
    v("inertia_force_n", s.inertia_force_n());
  }
};

/// The samples of a component whose kind has no IDL type: its outputs as numbers, in the
/// order of its topic's outputs. Its topic is named by the structure (`<component>_state`),
/// and it always travels one sample per vehicle (never batched).
template <>
struct TopicTraits<SignalSample> {
  static constexpr const char* topic = "";  ///< none of its own: each component names one
  static constexpr const char* type_name = "cosim::SignalSample";
  template <class Sample, class Visitor>
  static void fields(Sample& s, Visitor&& v) {
    for (auto& value : s.values()) v("value", value);
  }
};

/// Whether T has a batch type (`network.samples: batched`).
template <class T, class = void>
inline constexpr bool has_batch_v = false;
template <class T>
inline constexpr bool has_batch_v<T, std::void_t<typename TopicTraits<T>::Batch>> = true;

/// At most this many samples travel in one batch (the IDL's sequence bound).
inline constexpr std::size_t kBatchItems = 256;

/// A batch type's traits: its topic (`<topic>_batch`, with `network.samples: batched`) and
/// the type of its items.
template <class Item>
struct BatchTopic {
  using ItemType = Item;
  static constexpr const char* topic = TopicTraits<Item>::batch_topic;
};
template <>
struct TopicTraits<MotorStateBatch> : BatchTopic<MotorState> {
  static constexpr const char* type_name = "cosim::MotorStateBatch";
};
template <>
struct TopicTraits<TerrainStateBatch> : BatchTopic<TerrainState> {
  static constexpr const char* type_name = "cosim::TerrainStateBatch";
};
template <>
struct TopicTraits<VehicleKinematicsBatch> : BatchTopic<VehicleKinematics> {
  static constexpr const char* type_name = "cosim::VehicleKinematicsBatch";
};
template <>
struct TopicTraits<VehicleStateBatch> : BatchTopic<VehicleState> {
  static constexpr const char* type_name = "cosim::VehicleStateBatch";
};

/// Whether T is one of the batch types.
template <class T>
inline constexpr bool is_batch_v = false;
template <>
inline constexpr bool is_batch_v<MotorStateBatch> = true;
template <>
inline constexpr bool is_batch_v<TerrainStateBatch> = true;
template <>
inline constexpr bool is_batch_v<VehicleKinematicsBatch> = true;
template <>
inline constexpr bool is_batch_v<VehicleStateBatch> = true;

/// Calls `each` with the step samples a DDS sample of W stands for: the sample itself, or
/// a batch's items.
template <class W, class F>
void for_each_item(const W& sample, F&& each) {
  if constexpr (is_batch_v<W>) {
    for (const auto& item : sample.items()) each(item);
  } else {
    each(sample);
  }
}

/// The topic that carries the batches of `topic`'s samples (`network.samples: batched`).
inline std::string batch_topic_name(const std::string& topic) { return topic + "_batch"; }

/// The topic that carries `topic`'s samples to the logger in blocks of many steps, from a
/// built-in participant (recorded_in_blocks, cosim/topology.hpp); of `topic`'s batch type.
inline std::string record_topic_name(const std::string& topic) { return topic + "_record"; }

/// The topic step samples of T travel under: its own, or its batch topic when batched.
template <class T>
const char* wire_topic(bool batched) {
  return batched ? TopicTraits<T>::batch_topic : TopicTraits<T>::topic;
}

/// Visits every column of a step sample, header first: (column, value) with
/// std::int64_t, std::string_view or double values.
template <class T, class Visitor>
void visit_sample(const T& s, Visitor&& v) {
  v("step", static_cast<std::int64_t>(s.step()));
  v("sim_time_ns", static_cast<std::int64_t>(s.sim_time_ns()));
  v("vehicle_id", std::string_view(s.vehicle_id().c_str()));
  TopicTraits<T>::fields(s, v);
}

/// Control topics (not recorded as step tables).
inline constexpr const char* kParticipantStatusTopic = "participant_status";
inline constexpr const char* kRunControlTopic = "run_control";

/// States a participant reports in ParticipantStatus.state.
enum class ParticipantState : std::int32_t {
  joining = 0,  ///< endpoints created, waiting for its peers to match
  ready = 1,    ///< matched, waiting for START
  running = 2,
  finished = 3,        ///< completed its last step (last_step), waiting for STOP
  finished_early = 4,  ///< its model ended the run at last_step
  committed = 5,       ///< logger: everything up to the final time is in run.db
  failed = 6,          ///< message says why
  exited = 7,
};

enum class RunCommand : std::int32_t { start = 1, stop = 2, abort = 3 };

std::string_view to_string(ParticipantState state);

/// Calls `f(T{})` for the paper's IDL type T registered as `type_name` (VehicleKinematics,
/// MotorState, TerrainState, VehicleState); false, calling nothing, for any other name
/// (SignalSample's included): where a topic's type comes as text (the structure, a
/// recording), the code for that type is chosen once, here.
template <class F>
bool with_step_type(std::string_view type_name, F&& f) {
  const auto as = [&](auto sample) {
    if (type_name != TopicTraits<decltype(sample)>::type_name) return false;
    f(sample);
    return true;
  };
  return as(VehicleKinematics{}) || as(MotorState{}) || as(TerrainState{}) || as(VehicleState{});
}

/// Checks a sample's stamp and values: sim_time_ns == step * period, finite numbers.
template <class T>
std::string validate_step_sample(const T& sample, SimTimeNs producer_period_ns) {
  // A step from the wire may be any 64-bit value: the product must not overflow.
  SimTimeNs stamp_ns = 0;
  if (sample.step() > static_cast<std::uint64_t>(std::numeric_limits<SimTimeNs>::max()) ||
      __builtin_mul_overflow(static_cast<SimTimeNs>(sample.step()), producer_period_ns,
                             &stamp_ns)) {
    return "step " + std::to_string(sample.step()) + " is out of range";
  }
  if (sample.sim_time_ns() != stamp_ns) {
    return "stamp sim_time_ns " + std::to_string(sample.sim_time_ns()) + " is not step " +
           std::to_string(sample.step()) + " x period " + std::to_string(producer_period_ns);
  }
  std::string problem;
  struct Check {
    std::string& problem;
    void operator()(const char*, std::int64_t) {}
    void operator()(const char*, std::string_view) {}
    void operator()(const char* column, double value) {
      if (problem.empty() && !std::isfinite(value))
        problem = std::string(column) + " is not finite";
    }
  };
  visit_sample(sample, Check{problem});
  return problem;
}

}  // namespace cosim
