# The paper's flat floor (Table 1, 200 ms) observed by three added components of
# registered kinds: the camera of the paper's section 6 (a position sensor at 50 ms), a
# speed controller fed by the camera's speed estimate, and a battery pack that supplies the
# motor's current. Each is its own process; their outputs are recorded in camera_state,
# cruise_state and pack_state, one column per port.
scenario: paper-flat-observed
description: The paper's flat floor with a camera, a speed controller and a battery observing it

vehicles: [ev1]

drivetrain:
  gear_ratio: 9.21
  efficiency: 1.0
  wheel_radius_m: 0.024

# The system: the paper's three components, each its own process, and the signals
# between them (docs/scenario.md, "System structure").
components:
  vehicle:
    kind: vehicle
    period_ms: 200
    parameters:
      mass_kg: 1.2              # Table 1
      gravity_mps2: 9.81        # Table 1
      frontal_area_m2: 0.0      # aerodynamic drag neglected (section 3.3)
      integrator: euler         # eq. 19-20
  motor:
    kind: motor
    period_ms: 200
    parameters:
      model: quasi_static       # T = T_stall - K * omega (eq. 4)
      max_tractive_force_n: 2.8           # Table 1, F_t at stall
      wheel_torque_slope_nm_per_mps: 0.0284  # Table 1, K_m (eq. 6)
  terrain:
    kind: terrain
    period_ms: 200
    parameters:
      segments:
        - { start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.136 }   # Table 1

  # The paper's section 6: an overhead camera that tracks the vehicle, 20 frames a second,
  # with 2 mm of noise and 1 mm pixels; a PI controller that would hold 0.4 m/s from it; a
  # 2 Ah pack that supplies the motor's current.
  camera:
    kind: position_sensor
    period_ms: 50
    parameters:
      noise_std_m: 0.002
      resolution_m: 0.001
      speed_filter_time_constant_s: 0.2
      seed: 7
  cruise:
    kind: speed_controller
    period_ms: 50
    parameters:
      proportional_gain: 2.0
      integral_gain: 4.0
      profile_time_s: [0, 2]
      profile_speed_mps: [0, 0.4]
  pack:
    kind: battery
    period_ms: 200
    parameters:
      ocv_soc: [0.0, 0.2, 0.8, 1.0]
      ocv_voltage_v: [5.4, 5.9, 6.2, 6.5]
      capacity_ah: 2.0
      series_resistance_ohm: 0.05
      rc_resistance_ohm: 0.02
      rc_capacitance_f: 500
      initial_soc: 0.9

connections:
  # The vehicle's state at step k feeds the motor (eq. 5) and the floor lookup ...
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: terrain.position_m }
  # ... whose outputs of step k give the forces at step k (eq. 3, 7, 9, 16).
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }
  # The added components observe the paper's system (they do not drive it yet).
  - { from: vehicle.position_m, to: camera.position_m }
  - { from: camera.estimated_speed_mps, to: cruise.measured_speed_mps }
  - { from: motor.current_a, to: pack.current_a }

drive:
  power_on_s: 0
  cutoff_s: 10
  supply_voltage_v: 6.0

end:
  max_time_s: 60
  stop_when_at_rest: true
