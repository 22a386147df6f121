# expect: line 6, column 6
# expect-text: YAML syntax error
# A flow sequence that is never closed.
scenario: bad
vehicles: [ev1, ev2
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
