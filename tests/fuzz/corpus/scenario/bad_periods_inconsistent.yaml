# expect: vehicle.period_ms
# expect-text: multiple of the base tick 30000000 ns
# 200 ms is not a multiple of 30 ms.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  period_ms: 30
vehicle:
  period_ms: 200
terrain:
  period_ms: 30
