# expect: motor.perod_ms
# expect-text: did you mean `period_ms`?
# A typo of period_ms.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  perod_ms: 100
