# A coast-down test (as in the paper's ref. 3): a car-sized vehicle is driven to about
# 34 m/s, then the power is cut and it coasts; its deceleration gives the rolling
# coefficient and the drag area. `cosim fit` recovers them from a measured speed trace:
#   cosim fit configs/examples/coastdown.yaml --data trace.csv \
#     --fit terrain.segments[0].rolling_coefficient,vehicle.drag_coefficient --out fit/
scenario: coastdown
description: Car-sized vehicle powered to speed for 60 s, then coasting (rolling + aerodynamic drag)

vehicles: [car]

drivetrain:
  gear_ratio: 9.0
  efficiency: 1.0
  wheel_radius_m: 0.3

components:
  vehicle:
    kind: vehicle
    period_ms: 100
    parameters:
      mass_kg: 1500
      gravity_mps2: 9.81
      air_density_kgpm3: 1.2
      frontal_area_m2: 2.0
      drag_coefficient: 0.3       # C_d; C_d A = 0.6 m2
      integrator: rk4
  motor:
    kind: motor
    period_ms: 100
    parameters:
      model: quasi_static
      max_tractive_force_n: 4000            # at stall, at the wheel
      wheel_torque_slope_nm_per_mps: 30     # F_t = 4000 - 30/0.3 v = 4000 - 100 v
  terrain:
    kind: terrain
    period_ms: 100
    parameters:
      segments:
        - { start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.012 }

connections:
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps }
  - { from: vehicle.position_m, to: terrain.position_m }
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }

drive:
  power_on_s: 0
  cutoff_s: 60
  supply_voltage_v: 12.0

end:
  max_time_s: 180
  stop_when_at_rest: true
