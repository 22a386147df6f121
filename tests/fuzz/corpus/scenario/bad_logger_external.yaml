# expect: logger.implementation
# expect-text: must be one of builtin
# The logger can only be the built-in one.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
logger:
  implementation: external
