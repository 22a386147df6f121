# expect: drive.supply_voltage_v
# expect-text: finite
# Infinite voltage.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
drive:
  supply_voltage_v: .inf
