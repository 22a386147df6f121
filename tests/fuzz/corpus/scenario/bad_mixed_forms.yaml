# expect: motor.stall_torque_nm
# expect-text: cannot be mixed
# Wheel form complete, plus a shaft-form key.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  stall_torque_nm: 0.0073
