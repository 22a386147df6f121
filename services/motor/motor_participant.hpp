#pragma once
// The motor in lockstep: shaft speed from vehicle_kinematics and the supply voltage (the
// drive schedule, or a connection such as a battery) and PWM duty cycle (1, or a
// connection such as a speed controller) in; motor_state out, and the current drawn from
// the supply on `<motor>_supply` when something reads it; for every vehicle of the scenario.
//
// Within a step, `<motor>_supply` goes out as soon as the inputs it depends on are there
// (the dynamic motor's: the duty only), before motor_state, which needs the supply voltage
// of the step: a battery fed by the motor's current can answer with it (no algebraic loop).
#include <memory>
#include <vector>

#include "cosim/component_participant.hpp"
#include "cosim/lockstep.hpp"
#include "cosim/scenario.hpp"
#include "cosim/topics.hpp"
#include "motor/motor_model.hpp"

namespace cosim {

class MotorParticipant final : public SteppedParticipant {
 public:
  /// The motor `config` (one of motors(scenario), motor/motor_kind.hpp); `supply`: the sink of
  /// `<motor>_supply`, when the structure has that topic.
  MotorParticipant(const Scenario& scenario, const MotorConfig& config, Sink<MotorState>& out,
                   Sink<SignalSample>* supply = nullptr);

  const std::string& role() const override { return role_; }
  const std::string& name() const override { return config_.name; }
  SimTimeNs period_ns() const override { return config_.period_ns; }
  bool publish_ready_outputs(Step n, SimTimeNs time_ns) override;
  std::string missing_inputs(SimTimeNs time_ns) const override;
  StepResult step(Step n, SimTimeNs time_ns) override;
  /// Hands the connected supply and duty inputs to the transport.
  void attach_inputs(InputHub& hub);

  InputPort<VehicleKinematics> kinematics;

 private:
  struct Present {
    bool kinematics, supply_voltage, duty;  ///< for every vehicle
  };
  Present present_at(SimTimeNs time_ns) const;
  /// Vehicle number `i`'s inputs at `time_ns`; those not `there` yet are NaN.
  MotorInputs inputs_of(std::size_t i, SimTimeNs time_ns, const Present& there) const;
  bool present(const ConnectedInput& input, SimTimeNs time_ns) const;
  void publish_supply(Step n, SimTimeNs time_ns, const Present& there);

  const std::string role_ = "motor";
  MotorConfig config_;
  std::vector<DriveSchedule> drives_;  // one per vehicle
  std::vector<std::string> vehicle_ids_;
  std::vector<std::unique_ptr<MotorModel>> motors_;  // one per vehicle
  Sink<MotorState>& out_;
  ConnectedInput supply_voltage_, duty_;  ///< unconnected: the drive schedule, 1
  Sink<SignalSample>* supply_ = nullptr;
  bool supply_published_ = false;  ///< in the step under way
};

/// The motor `config` as the scenario configures it: the built-in model, or a replay of a
/// recording (`replay:`). `kinematics` is set to the input port the host must feed; `hub`
/// (when given) takes the connected supply and duty inputs.
std::unique_ptr<SteppedParticipant> make_motor_participant(
    const Scenario& scenario, const MotorConfig& config, Sink<MotorState>& out,
    InputPort<VehicleKinematics>*& kinematics, Sink<SignalSample>* supply = nullptr,
    InputHub* hub = nullptr);

/// The name of motor `config`'s supply topic when the structure has it, else "".
std::string motor_supply_topic(const Scenario& scenario, const MotorConfig& config);

}  // namespace cosim
