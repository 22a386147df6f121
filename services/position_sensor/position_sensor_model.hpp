#pragma once
// Position sensor: the paper's overhead camera, which tracks a coloured marker on the
// vehicle. Plain C++: no DDS, no wall clock.
//
// At each sensor step k (one per sensor period dt), from the true position x_k:
//   x_noisy,k = x_k + sigma n_k                  n_k standard normal, seeded (GaussianNoise)
//   x_meas,k  = round(x_noisy,k / q) q           quantisation, when the resolution q > 0
//   s_raw,k   = (x_meas,k - x_meas,k-1) / dt     backward difference, k >= 1
//   s_k       = s_k-1 + a (s_raw,k - s_k-1)      first-order low-pass T s' = s_raw - s,
//               a = 1 - exp(-dt / T)             exact for s_raw held over the step;
//                                                a = 1 (no filter) when T = 0
//   s_0       = initial_speed_mps                nothing to difference at the first sample
// x_meas,k depends on x_k of the same step: direct feedthrough.
#include <cstdint>
#include <random>
#include <string>

namespace cosim {

struct PositionSensorConfig {
  double noise_std_m = 0.0;                   ///< sigma, >= 0 (0: no noise)
  double resolution_m = 0.0;                  ///< q, >= 0 (0: no quantisation)
  double speed_filter_time_constant_s = 0.0;  ///< T, >= 0 (0: no low-pass)
  double initial_speed_mps = 0.0;             ///< s_0, the first sample's speed estimate
  std::uint64_t seed = 1;                     ///< noise seed (see GaussianNoise)

  /// "" when the configuration is usable, otherwise "KEY: problem" for the first bad key
  /// (KEY is the field's name).
  std::string validate() const;
};

struct PositionSensorInputs {
  double position_m = 0.0;  ///< x_k, the true position
};

struct PositionSensorOutputs {
  double measured_position_m = 0.0;  ///< x_meas,k
  double estimated_speed_mps = 0.0;  ///< s_k
};

/// A reproducible stream of standard normal numbers: the same sequence on every run for the
/// same (seed, stream_index), as every recording of the project is on one platform.
///
/// Engine: std::mt19937_64, whose output sequence the C++ standard fixes, seeded with
///   splitmix64(splitmix64(seed) XOR stream_index),
/// where splitmix64(x) is one SplitMix64 output from state x (add 0x9E3779B97F4A7C15, then
/// the xor-shift-multiply finaliser); it is a bijection, so for one seed every stream index
/// gets its own engine seed (the fleet's vehicles use stream = vehicle index).
/// Transform: the Marsaglia polar method. Each 64-bit output keeps its top 53 bits, k, as
/// u = k 2^-52 - 1 in [-1, 1) (exact); pairs (u, v) are drawn until 0 < s = u^2 + v^2 < 1,
/// and give the two normals u f and v f with f = sqrt(-2 ln(s) / s), returned in that order.
/// std::normal_distribution is not used: its algorithm is implementation-defined, so the
/// sequence would change with the standard library. std::log may differ in its last bit
/// between C libraries (so may std::sin in the vehicle model): recordings are bit-identical
/// across runs and machines of one platform, not across C libraries.
class GaussianNoise {
 public:
  GaussianNoise(std::uint64_t seed, std::uint64_t stream_index);
  /// The next standard normal number (mean 0, standard deviation 1).
  double next();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Life cycle: construct from a config (validated here), then call step() once per sensor
/// period with that period's true position. step() returns the measurement at the step's
/// instant and keeps what the next speed estimate needs.
class PositionSensorModel {
 public:
  /// stream_index selects an independent noise stream for the same seed: one per vehicle of
  /// a fleet. Throws std::invalid_argument with validate()'s text when the config is not
  /// usable.
  explicit PositionSensorModel(const PositionSensorConfig& config, std::uint64_t stream_index = 0);

  /// The measurement of in.position_m; step_s is the sensor period dt (> 0, else throws
  /// std::invalid_argument).
  PositionSensorOutputs step(const PositionSensorInputs& in, double step_s);
  /// True: the measured position at a step depends on that step's true position.
  bool direct_feedthrough() const { return true; }

 private:
  PositionSensorConfig config_;
  GaussianNoise noise_;
  bool has_previous_ = false;
  double previous_measured_position_m_ = 0.0;
  double estimated_speed_mps_;
};

}  // namespace cosim
