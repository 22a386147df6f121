# The paper's flat floor (configs/paper/flat.yaml) with its vehicle, motor and terrain
# played by the project's own models exported as FMI 2.0 FMUs (docs/fmi.md, "The
# project's models as FMUs"): the tables are bit-identical to the builtin floor's, column
# for column (vehicle_state here holds vehicle_kinematics' columns too). The FMUs are
# built by the default build into build/fmus/; an FMU run has no stop at rest, so it ends
# where the builtin run comes to rest (10.8 s).
scenario: fmu-flat
description: The paper's flat floor, its three models as FMUs

components:
  vehicle:
    kind: fmu
    fmu: ../../build/fmus/vehicle.fmu
    period_ms: 200
    parameters: { mass_kg: 1.2, gravity_mps2: 9.81, frontal_area_m2: 0.0 }   # Table 1
  motor:
    kind: fmu
    fmu: ../../build/fmus/motor.fmu
    period_ms: 200
    parameters:
      max_tractive_force_n: 2.8              # Table 1, F_t at stall
      wheel_torque_slope_nm_per_mps: 0.0284  # Table 1, K_m (eq. 6)
      drive_cutoff_s: 10                     # power on from 0 to 10 s, at 6 V
  terrain:
    kind: fmu
    fmu: ../../build/fmus/terrain.fmu
    period_ms: 200
    parameters: { segment_1_slope_deg: 0.0, segment_1_rolling_coefficient: 0.136 }

connections:
  - { from: vehicle.shaft_speed_radps, to: motor.shaft_speed_radps_in }
  - { from: vehicle.position_m, to: terrain.position_m }
  - { from: motor.shaft_torque_nm, to: vehicle.shaft_torque_nm }
  - { from: motor.torque_speed_slope_nm_per_radps, to: vehicle.torque_speed_slope_nm_per_radps }
  - { from: terrain.slope_rad, to: vehicle.slope_rad }
  - { from: terrain.rolling_coefficient, to: vehicle.rolling_coefficient }

end:
  max_time_s: 10.8
