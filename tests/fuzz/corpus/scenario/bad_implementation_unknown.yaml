# expect: motor.implementation
# expect-text: must be one of builtin, replay, external, exec
# An implementation that does not exist.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
  implementation: fmu
