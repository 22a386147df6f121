#pragma once
// Speed controller: a discrete PI controller from the measured vehicle speed to the PWM duty
// cycle, following a target-speed profile. Plain C++: no DDS, no wall clock.
//
// At step k, time t_k:
//   e_k    = v_target(t_k) - v_measured,k                     speed error
//   u_k    = Kp e_k + I_k + d_ff                               PI law with feed-forward duty
//   duty_k = clamp(u_k, duty_min, duty_max)                    output limits
//   I_k+1  = I_k + Ki dt e_k                                   integrator, unless
//            (u_k >= duty_max and e_k > 0) or (u_k <= duty_min and e_k < 0)
// The skipped update is conditional integration (clamping anti-windup): while the output is
// held at a limit, the integrator does not grow in the direction that deepens the saturation,
// so the duty leaves the limit as soon as the error changes sign.
// duty_k depends on v_measured,k of the same step: direct feedthrough.
//
// The target v_target(t) is given by points (t_i, v_i): linear between points, or held at
// v_i from t_i to t_i+1 (`hold`); v_0 before the first point, the last v_i after the last.
#include <string>
#include <vector>

namespace cosim {

/// How the target speed runs between two profile points.
enum class ProfileInterpolation {
  linear,  ///< straight line from (t_i, v_i) to (t_i+1, v_i+1)
  hold,    ///< v_i from t_i up to t_i+1, then a step to v_i+1
};

struct SpeedControllerConfig {
  double proportional_gain = 0.0;              ///< Kp, duty per m/s of error, >= 0
  double integral_gain = 0.0;                  ///< Ki, duty per (m/s * s) of integrated error, >= 0
  double duty_min = 0.0;                       ///< lower output limit, 0 <= duty_min < duty_max
  double duty_max = 1.0;                       ///< upper output limit, duty_min < duty_max <= 1
  double feedforward_duty = 0.0;               ///< d_ff, added to the PI output, in [0, 1]
  std::vector<double> profile_time_s{0.0};     ///< t_i: >= 0, strictly increasing, non-empty
  std::vector<double> profile_speed_mps{0.0};  ///< v_i: finite, one per profile_time_s
  ProfileInterpolation profile_interpolation = ProfileInterpolation::linear;
  double initial_integral = 0.0;  ///< I_0, in duty units, finite

  /// "" when the configuration is usable, otherwise "KEY: problem" for the first bad key
  /// (KEY is the field's name).
  std::string validate() const;
};

struct SpeedControllerInputs {
  double measured_speed_mps = 0.0;  ///< v_measured,k
};

struct SpeedControllerOutputs {
  double duty = 0.0;              ///< duty_k, in [duty_min, duty_max]
  double target_speed_mps = 0.0;  ///< v_target(t_k)
  double error_mps = 0.0;         ///< e_k
  double integral = 0.0;          ///< I_k, the integrator used at this step, in duty units
};

/// Life cycle: construct from a config (validated here), then call step() once per
/// controller step with that step's measured speed. step() returns the outputs at the step's
/// instant and advances the integrator to the next step.
class SpeedControllerModel {
 public:
  /// Throws std::invalid_argument with validate()'s text when the config is not usable.
  explicit SpeedControllerModel(const SpeedControllerConfig& config);

  /// v_target(time_s) from the profile.
  double target_speed_mps(double time_s) const;
  /// The PI law at time_s (= t_k) for the measured speed; then I_k -> I_k+1 over step_s.
  SpeedControllerOutputs step(const SpeedControllerInputs& in, double time_s, double step_s);
  /// True: the duty at a step depends on that step's measured speed (an ordering constraint).
  bool direct_feedthrough() const { return true; }
  /// The integrator the next step() will use (I_k+1 after step k), in duty units.
  double integral() const { return integral_; }

 private:
  SpeedControllerConfig config_;
  double integral_;
};

}  // namespace cosim
