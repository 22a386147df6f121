# expect: vehicle.gravity_mps2
# expect-text: finite
# Not a number.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
vehicle:
  gravity_mps2: .nan
