# expect: vehicle.name
# expect-text: already used by `motor.name`
# Two roles named motor.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
vehicle:
  name: motor
