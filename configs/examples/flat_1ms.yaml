# A step-rate benchmark: the paper's flat floor (Table 1) at a 1 ms step for 10 s of
# simulated time (10 001 steps), powered throughout. docs/security.md measures the cost of
# DDS-Security with it.
scenario: flat-1ms
description: Table 1 vehicle on a flat floor, 1 ms Euler step, 10 s

vehicles: [ev1]

drivetrain:
  gear_ratio: 9.21          # Table 1
  efficiency: 1.0           # the paper's F_t max is measured at the wheel
  wheel_radius_m: 0.024     # Table 1

motor:
  model: quasi_static       # T = T_stall - K * omega (eq. 4)
  period_ms: 1
  max_tractive_force_n: 2.8           # Table 1, F_t at stall
  wheel_torque_slope_nm_per_mps: 0.0284  # Table 1, K_m (eq. 6)

vehicle:
  period_ms: 1
  mass_kg: 1.2              # Table 1
  gravity_mps2: 9.81        # Table 1
  frontal_area_m2: 0.0      # aerodynamic drag neglected (section 3.3)
  integrator: euler         # eq. 19-20

terrain:
  period_ms: 1
  segments:
    - { start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.136 }   # Table 1

drive:
  power_on_s: 0
  cutoff_s: 20              # after the end: powered all the way
  supply_voltage_v: 6.0

end:
  max_time_s: 10            # 10 000 steps of 1 ms: a step-rate benchmark
  stop_when_at_rest: false

analysis:
  cruise_speed_fraction: 0.99   # cruising = speed within 1 % of the top speed
