# expect: connections[6].from
# expect-text: `vehicle` (kind `vehicle`) has no output `positon_m`
# expect-text: did you mean `position_m`?
# A connection names a port its component does not have.
scenario: bad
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
  camera:
    kind: position_sensor
    period_ms: 200
connections:
  # The vehicle's state at step k feeds the motor (eq. 5) and the floor lookup ...
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: terrain.position_m }
  # ... whose outputs of step k give the forces at step k (eq. 3, 7, 9, 16).
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }
  - { from: vehicle.positon_m, to: camera.position_m }
