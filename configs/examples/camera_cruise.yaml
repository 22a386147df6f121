# The paper's section 6 closed: an overhead camera tracks the vehicle, a PI speed controller
# turns its speed estimate into the PWM duty cycle of a dynamic PMDC motor, and a battery
# pack supplies the motor, on the paper's 3 degree upslope (Table 1). The controller holds
# 0.4 m/s; the pack's current is the motor's supply current, its terminal voltage the
# motor's supply voltage. Each component is its own process (or all in one with
# `--mode in-process`); their outputs are recorded in camera_state, cruise_state,
# pack_state and motor_supply.
scenario: camera-cruise
description: Camera -> PI speed controller -> PWM duty of a battery-fed dynamic motor, 3 degree upslope

vehicles: [ev1]

drivetrain:
  gear_ratio: 9.21          # Table 1
  efficiency: 1.0
  wheel_radius_m: 0.024     # Table 1

components:
  vehicle:
    kind: vehicle
    period_ms: 10
    parameters:
      mass_kg: 1.2              # Table 1
      gravity_mps2: 9.81        # Table 1
      frontal_area_m2: 0.0      # aerodynamic drag neglected (section 3.3)
      integrator: euler
  motor:
    kind: motor
    period_ms: 1                # the armature's L / R is about 0.9 ms
    parameters:
      model: dynamic            # L di/dt = V - R i - k_e omega, T = k_t i
      max_tractive_force_n: 2.8           # Table 1, at drive.supply_voltage_v (6 V)
      wheel_torque_slope_nm_per_mps: 0.0284  # Table 1, K_m (eq. 6)
      armature_inductance_h: 0.005
  terrain:
    kind: terrain
    period_ms: 10
    parameters:
      segments:
        - { start_m: 0, slope_deg: 3.0, rolling_coefficient: 0.136 }   # Table 1

  # A 2S lithium-ion pack of 1 Ah: 6.0 V empty, 8.4 V full. It runs at the motor's rate,
  # so it sees the motor's current of every step.
  pack:
    kind: battery
    period_ms: 1
    parameters:
      ocv_soc: [0.0, 0.1, 0.5, 0.9, 1.0]
      ocv_voltage_v: [6.0, 6.8, 7.4, 8.0, 8.4]
      capacity_ah: 1.0
      series_resistance_ohm: 0.08
      rc_resistance_ohm: 0.03
      rc_capacitance_f: 800
      initial_soc: 0.85
  # The paper's camera: 20 frames a second, 1 mm pixels, 1 mm of noise.
  camera:
    kind: position_sensor
    period_ms: 50
    parameters:
      noise_std_m: 0.001
      resolution_m: 0.001
      speed_filter_time_constant_s: 0.3
      seed: 2026
  # PI from the camera's speed to the duty cycle: ramp to 0.4 m/s over 2 s, then hold.
  cruise:
    kind: speed_controller
    period_ms: 50
    parameters:
      proportional_gain: 1.0
      integral_gain: 1.0
      feedforward_duty: 0.6
      profile_time_s: [0, 2]
      profile_speed_mps: [0, 0.4]

connections:
  # The paper's loop: the vehicle's state feeds the motor and the floor lookup, their
  # outputs of the step give the forces (eq. 3, 5, 7, 9, 16).
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: [terrain.position_m, camera.position_m] }
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }
  # The electrical loop: no algebraic loop, since the dynamic motor's current is state.
  - { from: pack.terminal_voltage_v, to: motor.supply_voltage_v }
  - { from: motor.supply_current_a, to: pack.current_a }
  # The control loop.
  - { from: camera.estimated_speed_mps, to: cruise.measured_speed_mps }
  - { from: cruise.duty, to: motor.duty }

drive:
  # The motor's rated voltage (at which Table 1's stall force holds); the pack supplies it.
  supply_voltage_v: 6.0
  power_on_s: 0
  cutoff_s: 20

end:
  max_time_s: 20
  stop_when_at_rest: false
