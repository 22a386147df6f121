#pragma once
// Equivalent-circuit battery pack. Plain C++: no DDS, no wall clock.
//
// Circuit: an open-circuit voltage source OCV(SoC), a series resistance R0 and, optionally,
// one RC pair (R1 parallel C1; absent when R1 = 0). I is the current drawn, positive when
// discharging, negative when charging.
//   V        = OCV(SoC) - R0 I - V_RC                     terminal voltage
//   OCV(SoC)   linear interpolation in the (ocv_soc, ocv_voltage_v) table
//   dV_RC/dt = I / C1 - V_RC / R1                          RC pair, V_RC(0) = 0 (at rest)
//   SoC(k+1) = SoC(k) - I(k) dt / (3600 C_Ah)              coulomb counting
// Within a step the current is held, so the RC pair advances by its exact solution
//   V_RC(k+1) = V_RC(k) e^(-dt/tau) + R1 I (1 - e^(-dt/tau)),   tau = R1 C1,
// stable for any step (like DynamicMotor's armature current).
//
// Empty and full: SoC is kept in [0, 1] but never clamped silently. When a step would take
// SoC below 0, SoC becomes 0 and the pack is `empty`: the open-circuit voltage is OCV(0)
// and the outputs from the next step on report empty = true until a charge (negative
// current) raises SoC above 0 again. Likewise a step that would take SoC above 1 leaves
// SoC at 1 and the pack reports `full` until a discharge lowers SoC below 1. The flags
// mean "the limit was hit", not "SoC equals 0 or 1": a pack that starts at SoC 1 (or
// lands exactly on 0) is not flagged until a step would cross the limit. The model does
// not limit the current: while empty (full) it goes on drawing (accepting) it with SoC
// pinned, which is not physical; the flag is there so that the host can end or fail the
// run with a clear message. The charge of the step that crosses the limit is not split
// at the crossing.
#include <string>
#include <vector>

namespace cosim {

/// Pack parameters (scenario keys named as the fields).
struct BatteryConfig {
  std::vector<double> ocv_soc;         ///< SoC breakpoints, strictly increasing, first 0, last 1
  std::vector<double> ocv_voltage_v;   ///< open-circuit voltage at each breakpoint, > 0
  double capacity_ah = 0.0;            ///< C_Ah > 0 (no default: must be given)
  double series_resistance_ohm = 0.0;  ///< R0 >= 0
  double rc_resistance_ohm = 0.0;      ///< R1 >= 0; 0: no RC pair
  double rc_capacitance_f = 0.0;       ///< C1 > 0 when R1 > 0 (ignored, but >= 0, otherwise)
  double initial_soc = 1.0;            ///< in [0, 1]
  /// "" when usable, else "KEY: problem" for the first bad field in the order above, KEY
  /// being the scenario key name (ocv_soc, ocv_voltage_v, capacity_ah,
  /// series_resistance_ohm, rc_resistance_ohm, rc_capacitance_f, initial_soc).
  std::string validate() const;
};

struct BatteryInputs {
  double current_a = 0.0;  ///< I drawn from the pack: > 0 discharge, < 0 charge
};

/// The pack at a step's instant.
struct BatteryOutputs {
  double terminal_voltage_v = 0.0;      ///< V = OCV(SoC) - R0 I - V_RC
  double soc = 0.0;                     ///< state of charge, [0, 1]
  double current_a = 0.0;               ///< I, as given in the inputs
  double open_circuit_voltage_v = 0.0;  ///< OCV(SoC)
  double rc_voltage_v = 0.0;            ///< V_RC (0 without an RC pair)
  bool empty = false;                   ///< a discharge would have taken SoC below 0
  bool full = false;                    ///< a charge would have taken SoC above 1
};

/// Life cycle: construct from a config, then call step() once per battery step with that
/// step's current. step() returns the outputs at the step's instant and advances SoC and
/// V_RC to the next step.
class BatteryModel {
 public:
  /// Throws std::invalid_argument with validate()'s text if the config is not usable.
  explicit BatteryModel(const BatteryConfig& config);

  /// Outputs at the step's instant for the current drawn at that instant (terminal voltage
  /// depends directly on the current: direct feedthrough), then advances SoC and V_RC over
  /// step_s (>= 0) with the current held.
  BatteryOutputs step(const BatteryInputs& inputs, double step_s);
  /// True: the terminal voltage at a step depends on that step's current.
  bool direct_feedthrough() const { return true; }

  /// SoC at the next step's instant.
  double soc() const { return soc_; }
  /// V_RC at the next step's instant.
  double rc_voltage_v() const { return rc_voltage_v_; }
  /// The OCV table at `soc`, linear interpolation between breakpoints (`soc` outside
  /// [0, 1] gets the end value).
  double open_circuit_voltage_v(double soc) const;

 private:
  std::vector<double> ocv_soc_;
  std::vector<double> ocv_voltage_v_;
  double capacity_as_;  ///< 3600 C_Ah: the capacity in ampere-seconds
  double series_resistance_ohm_;
  double rc_resistance_ohm_;
  double rc_time_constant_s_;  ///< tau = R1 C1 (0 without an RC pair)
  double soc_;
  double rc_voltage_v_ = 0.0;
  bool empty_ = false;
  bool full_ = false;
};

}  // namespace cosim
