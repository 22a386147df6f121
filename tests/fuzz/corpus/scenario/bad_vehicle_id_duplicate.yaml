# expect: vehicles[1]
# expect-text: duplicate vehicle id
# ev1 twice.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
vehicles: [ev1, ev1]
