# The paper's flat floor (Pungle, section 5.1): Table 1 parameters, 200 ms step,
# power on for 10 s, then cut-off and coast until the vehicle is at rest.
scenario: paper-flat
description: Small PMDC electric vehicle on a flat floor (Table 1, 200 ms Euler step)

vehicles: [ev1]

drivetrain:
  gear_ratio: 9.21          # Table 1
  efficiency: 1.0           # the paper's F_t max is measured at the wheel
  wheel_radius_m: 0.024     # Table 1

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

connections:
  # The vehicle's state at step k feeds the motor (eq. 5) and the floor lookup ...
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: terrain.position_m }
  # ... whose outputs of step k give the forces at step k (eq. 3, 7, 9, 16).
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }

drive:
  power_on_s: 0
  cutoff_s: 10              # "simulated for 10 sec", then power cut-off
  supply_voltage_v: 6.0

end:
  max_time_s: 60
  stop_when_at_rest: true   # coast until stopped (the deceleration range)

analysis:
  cruise_speed_fraction: 0.99   # cruising = speed within 1 % of the top speed

# The paper's own figures (Table 2, section 5), printed beside ours in the results table.
reference:
  source: Pungle, Table 2 and section 5.1
  top_speed_mps: 1.0
  distance_acceleration_m: 4.25
  distance_cruising_m: 4.87
  distance_powered_m: 9.12
  distance_deceleration_m: 0.45
  distance_total_m: 9.57
  deceleration_time_paper_convention_s: 0.76
  tractive_force_n: 1.6
  rolling_resistance_n: 1.6
  grade_resistance_n: 0.0
