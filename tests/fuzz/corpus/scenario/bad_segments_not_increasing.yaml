# expect: terrain.segments[2].start_m
# start_m goes back.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
terrain:
  segments:
    - { start_m: 0 }
    - { start_m: 10 }
    - { start_m: 5 }
