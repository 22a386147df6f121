# Multi-rate lockstep: the dynamic PMDC motor (armature circuit, L di/dt = V - R i - k_e w)
# steps every 1 ms, the vehicle and the terrain every 10 ms, on the paper's flat floor.
# The motor samples the vehicle's shaft speed with a zero-order hold (vehicle step
# floor(t / 10 ms)); the vehicle reads the motor's torque at its own instants (motor step
# 10 k). The electrical constants are derived from Table 1's torque line and the supply
# voltage, so the steady state equals the quasi-static motor's.
scenario: dynamic-motor-multirate
description: Dynamic PMDC motor at 1 ms with the vehicle and terrain at 10 ms (flat floor)

drivetrain: { gear_ratio: 9.21, efficiency: 1.0, wheel_radius_m: 0.024 }

motor:
  model: dynamic
  period_ms: 1
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  armature_inductance_h: 0.005      # L / R is about 0.9 ms

vehicle:
  period_ms: 10
  mass_kg: 1.2
  gravity_mps2: 9.81
  integrator: euler

terrain:
  period_ms: 10
  segments:
    - { start_m: 0, slope_deg: 0.0, rolling_coefficient: 0.136 }

drive: { power_on_s: 0, cutoff_s: 10, supply_voltage_v: 6.0 }
end: { max_time_s: 30, stop_when_at_rest: true }
