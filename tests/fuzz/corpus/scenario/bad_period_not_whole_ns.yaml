# expect: motor.period_ms
# expect-text: whole number of nanoseconds
# 0.0000001 ms is 0.1 ns.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  period_ms: 0.0000001
