# A heterogeneous fleet on the paper's flat floor: three vehicles of Table 1 with their
# own masses (one also starts rolling and is cut off earlier). Every component serves
# every vehicle; what a vehicle's entry does not set is the shared value. Each top speed
# is the closed form of the quasi-static motor on a flat floor,
#   v_top = (F_max - mu_r m g) r / K_m.
scenario: fleet-masses
description: Three vehicles of different masses on the paper's flat floor

vehicles:
  - ev1                                   # Table 1: 1.2 kg
  - { id: light, mass_kg: 0.8 }
  - { id: heavy, mass_kg: 2.0, initial_velocity_mps: 0.05, drive: { cutoff_s: 8 } }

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
