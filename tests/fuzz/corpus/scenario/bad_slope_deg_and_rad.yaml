# expect: terrain.segments[0].slope_rad
# Two spellings of one slope.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
terrain:
  segments:
    - { start_m: 0, slope_deg: 3, slope_rad: 0.05 }
