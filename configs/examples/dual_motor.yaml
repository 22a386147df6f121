# The paper's flat floor driven by two motors, one per driven wheel (as in the paper's
# ref. 8), each with half of Table 1's motor: half the stall force and half the torque
# slope. The vehicle sums their tractive forces (eq. 3 for each), so the run gives the
# single-motor vehicle of configs/paper/flat.yaml. Their outputs are recorded in
# motor_left_state and motor_right_state.
scenario: dual-motor
description: The paper's flat floor with two half-size motors, one per driven wheel

vehicles: [ev1]

drivetrain:
  gear_ratio: 9.21          # Table 1, each wheel's gear
  efficiency: 1.0
  wheel_radius_m: 0.024     # Table 1

components:
  vehicle:
    kind: vehicle
    period_ms: 200
    parameters:
      mass_kg: 1.2              # Table 1
      gravity_mps2: 9.81        # Table 1
      frontal_area_m2: 0.0      # aerodynamic drag neglected (section 3.3)
      integrator: euler         # eq. 19-20
  motor_left:
    kind: motor
    period_ms: 200
    parameters:
      model: quasi_static
      max_tractive_force_n: 1.4              # half of Table 1's 2.8 N
      wheel_torque_slope_nm_per_mps: 0.0142  # half of Table 1's K_m
  motor_right:
    kind: motor
    period_ms: 200
    parameters:
      model: quasi_static
      max_tractive_force_n: 1.4
      wheel_torque_slope_nm_per_mps: 0.0142
  terrain:
    kind: terrain
    period_ms: 200
    parameters:
      segments:
        - { start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.136 }   # Table 1

connections:
  # Each motor reads the vehicle's shaft speed (both wheels turn alike) ...
  - { from: vehicle.shaft_speed_radps, to: [motor_left.shaft_speed_radps, motor_right.shaft_speed_radps] }
  - { from: vehicle.position_m, to: terrain.position_m }
  # ... and both drive the vehicle: its torque inputs take any number of motors, summed.
  - { from: motor_left.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor_right.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor_left.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: motor_right.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }

drive:
  power_on_s: 0
  cutoff_s: 10
  supply_voltage_v: 6.0

end:
  max_time_s: 60
  stop_when_at_rest: true
