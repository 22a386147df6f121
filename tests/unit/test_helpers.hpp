#pragma once
// Shared by the unit tests: the paper's Table 1, its closed-form solution, a temporary
// directory, and the three real participants wired together in memory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "cosim/lockstep.hpp"
#include "cosim/recorder.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "motor/motor_kind.hpp"
#include "motor/motor_participant.hpp"
#include "terrain/terrain_kind.hpp"
#include "terrain/terrain_participant.hpp"
#include "vehicle/vehicle_kind.hpp"
#include "vehicle/vehicle_participant.hpp"

namespace cosim::test {

// ---------------------------------------------------------------------------------------
// Table 1 and what follows from it.

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMaxTractiveForceN = 2.8;  ///< F_t at stall
inline constexpr double kWheelSlope = 0.0284;      ///< K_m (eq. 6)
inline constexpr double kGearRatio = 9.21;         ///< G
inline constexpr double kWheelRadiusM = 0.024;     ///< r
inline constexpr double kMassKg = 1.2;             ///< m
inline constexpr double kRolling = 0.136;          ///< mu_r
inline constexpr double kGravity = 9.81;           ///< g
inline constexpr double kSlopeRad = 3.0 * kPi / 180.0;

/// dF_t/dv at the wheel: K_m / r.
inline constexpr double kForceSlope = kWheelSlope / kWheelRadiusM;
/// Time constant of the speed: m / (K_m / r).
inline constexpr double kTau = kMassKg / kForceSlope;

inline std::string source_path(const std::string& relative) {
  return std::string(COSIM_SOURCE_DIR) + "/" + relative;
}

inline Scenario paper_scenario(const std::string& floor) {
  return load_scenario(source_path("configs/paper/" + floor + ".yaml"));
}

inline DrivetrainConfig paper_drivetrain() { return DrivetrainConfig{}; }

/// The quasi-static motor of Table 1 at the shaft: T_stall = F r/(eta G), K = K_m r/(eta G^2).
inline MotorConfig paper_motor(double efficiency = 1.0) {
  MotorConfig m;
  m.stall_torque_nm = kMaxTractiveForceN * kWheelRadiusM / (efficiency * kGearRatio);
  m.torque_slope_nm_per_radps =
      kWheelSlope * kWheelRadiusM / (efficiency * kGearRatio * kGearRatio);
  m.rated_voltage_v = 6.0;
  return m;
}

inline VehicleConfig paper_vehicle(Integrator integrator = Integrator::euler,
                                   double initial_velocity_mps = 0.0) {
  VehicleConfig v;
  v.integrator = integrator;
  v.initial_velocity_mps = initial_velocity_mps;
  return v;
}

/// Top speed on a floor of slope phi (positive uphill): where F_t = F_r + F_g.
inline double top_speed(double slope_rad) {
  return (kMaxTractiveForceN - kRolling * kMassKg * kGravity * std::cos(slope_rad) -
          kMassKg * kGravity * std::sin(slope_rad)) /
         kForceSlope;
}

/// Closed form of eq. 16 from rest: v(t) = v_max (1 - exp(-t / tau)).
inline double exact_speed(double slope_rad, double t_s) {
  return top_speed(slope_rad) * (1.0 - std::exp(-t_s / kTau));
}

// ---------------------------------------------------------------------------------------

/// A directory of its own for one test, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test_name =
        info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "test";
    for (char& c : test_name) c = c == '/' ? '_' : c;  // parameterised names hold '/'
    path_ = std::filesystem::temp_directory_path() /
            ("cosim_unit_" + test_name + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// ---------------------------------------------------------------------------------------
// The real participants in one process.

/// A topic in memory: delivers every sample to the subscribed ports, keeps a copy, and
/// records it if a recorder is attached.
template <class T>
class MemoryTopic final : public Sink<T> {
 public:
  void subscribe(InputPort<T>& port) { ports_.push_back(&port); }
  void write(const T& sample) override {
    for (InputPort<T>* port : ports_) {
      EXPECT_EQ(
          port->deliver(sample.vehicle_id().c_str(), static_cast<Step>(sample.step()), sample), "");
    }
    written.push_back(sample);
    if (recorder != nullptr) {
      const bool inserted = recorder->record(sample);
      EXPECT_TRUE(inserted) << "duplicate sample";
    }
  }

  std::vector<T> written;
  Recorder* recorder = nullptr;

 private:
  std::vector<InputPort<T>*> ports_;
};

/// Vehicle, motor and terrain of a scenario, each behind its own LockstepRunner.
class CoSimulation {
 public:
  static constexpr std::size_t kVehicle = 0, kMotor = 1, kTerrain = 2;

  explicit CoSimulation(const Scenario& scenario, Recorder* recorder = nullptr)
      : vehicle(scenario, kinematics, vehicle_state),
        motor(scenario, first_motor(scenario), motor_state),
        terrain(scenario, terrain_state) {
    kinematics.recorder = recorder;
    motor_state.recorder = recorder;
    terrain_state.recorder = recorder;
    vehicle_state.recorder = recorder;
    kinematics.subscribe(motor.kinematics);
    kinematics.subscribe(terrain.kinematics);
    motor_state.subscribe(*vehicle.motors.front());
    terrain_state.subscribe(vehicle.terrain);
    for (SteppedParticipant* p : std::vector<SteppedParticipant*>{&vehicle, &motor, &terrain}) {
      runners.emplace_back(*p, last_step_for(scenario.end.max_time_ns, p->period_ns()));
    }
  }
  CoSimulation(const CoSimulation&) = delete;
  CoSimulation& operator=(const CoSimulation&) = delete;

  /// Advances the runners round-robin, in `order`, until the vehicle ends the run (or every
  /// runner is done). Returns the run's final instant.
  SimTimeNs run(const std::vector<std::size_t>& order) {
    LockstepRunner& vehicle_runner = runners[kVehicle];
    while (!vehicle_runner.finished_early()) {
      bool progressed = false;
      bool all_done = true;
      for (std::size_t i : order) {
        progressed = runners[i].advance() == LockstepRunner::Progress::advanced || progressed;
        all_done = all_done && runners[i].done();
      }
      if (all_done) break;
      if (!progressed) {
        ADD_FAILURE() << "deadlock: vehicle waits for " << vehicle_runner.waiting_for();
        break;
      }
    }
    return vehicle_runner.time_of(vehicle_runner.last_completed_step());
  }

  MemoryTopic<VehicleKinematics> kinematics;
  MemoryTopic<VehicleState> vehicle_state;
  MemoryTopic<MotorState> motor_state;
  MemoryTopic<TerrainState> terrain_state;
  VehicleParticipant vehicle;
  MotorParticipant motor;
  TerrainParticipant terrain;
  std::vector<LockstepRunner> runners;  ///< indexed by kVehicle, kMotor, kTerrain
};

}  // namespace cosim::test
