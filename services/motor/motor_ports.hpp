#pragma once
// The motor kind's ports (cosim/system.hpp), as docs/participants.md and
// docs/components.md list them. Topic `<component>_state` (type cosim::MotorState) and,
// when something reads the current drawn from the supply, `<component>_supply`
// (cosim::SignalSample: supply_current_a).
#include <string>
#include <vector>

#include "cosim/system.hpp"
#include "motor/motor_config.hpp"

namespace cosim {

/// The quasi-static motor's torque, current and slope follow its inputs of the same step
/// (eq. 4); the dynamic motor's follow its armature current (state). `supply_read`: a
/// connection reads supply_current_a (a battery), which then has a topic of its own.
inline ComponentInterface motor_interface(const std::string& component, const MotorConfig& config,
                                          bool supply_read = false) {
  const std::vector<std::string> all = {"shaft_speed_radps", "supply_voltage_v", "duty"};
  const std::vector<std::string> line =
      config.model == MotorModelKind::quasi_static ? all : std::vector<std::string>{};
  ComponentInterface i;
  i.inputs = {
      input_port("shaft_speed_radps", "rad/s", "shaft speed omega the torque is computed for"),
      input_port("supply_voltage_v", "V", "supply voltage", 0.0,
                 "the drive schedule (drive.supply_voltage_v while powered, else 0)"),
      input_port("duty", "1", "PWM duty cycle in [0, 1]: the armature sees duty x supply", 1.0,
                 "1"),
  };
  i.outputs = {
      {"shaft_torque_nm", "N.m", SignalType::real, line, "shaft torque"},
      {"shaft_speed_radps",
       "rad/s",
       SignalType::real,
       {"shaft_speed_radps"},
       "the shaft speed the torque was computed for"},
      {"current_a", "A", SignalType::real, line, "armature current"},
      {"voltage_v",
       "V",
       SignalType::real,
       {"supply_voltage_v", "duty"},
       "voltage applied to the armature"},
      {"torque_speed_slope_nm_per_radps", "N.m.s/rad", SignalType::real, line,
       "dT/domega holding for this step"},
  };
  i.topics = {{component + "_state",
               {"shaft_torque_nm", "shaft_speed_radps", "current_a", "voltage_v",
                "torque_speed_slope_nm_per_radps"},
               "cosim::MotorState"}};
  if (supply_read) {
    // duty x the armature current: the dynamic motor's current is state, so only the duty
    // of the step counts (MotorModel::supply_current_a).
    const std::vector<std::string> drawn =
        config.model == MotorModelKind::quasi_static ? all : std::vector<std::string>{"duty"};
    i.outputs.push_back({"supply_current_a", "A", SignalType::real, drawn,
                         "current drawn from the supply: duty x armature current"});
    i.topics.push_back({component + "_supply", {"supply_current_a"}, ""});
  }
  return i;
}

}  // namespace cosim
