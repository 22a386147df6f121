# expect: motor.period_ms
# expect-text: duplicate key
# The same key twice.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  period_ms: 100
  period_ms: 200
