# A floor of several segments: flat, a 3 degree climb, flat, a 2 degree descent, with a
# rougher patch. The vehicle is powered for 20 s, then coasts to rest.
scenario: hilly-track
description: Paper vehicle on a four-segment floor profile

vehicles: [ev1]
motor:
  period_ms: 50
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
vehicle: { period_ms: 50, mass_kg: 1.2, integrator: rk4 }
terrain:
  period_ms: 50
  segments:
    - { start_m: 0,  slope_deg: 0.0,  rolling_coefficient: 0.136 }
    - { start_m: 5,  slope_deg: 3.0,  rolling_coefficient: 0.136 }
    - { start_m: 8,  slope_deg: 0.0,  rolling_coefficient: 0.160 }
    - { start_m: 12, slope_deg: -2.0, rolling_coefficient: 0.136 }
drive: { power_on_s: 0, cutoff_s: 20, supply_voltage_v: 6.0 }
end: { max_time_s: 60, stop_when_at_rest: true }
