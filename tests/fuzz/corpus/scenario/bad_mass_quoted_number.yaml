# expect: vehicle.mass_kg
# expect-text: expected a number
# A quoted number is a string in YAML.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
vehicle:
  mass_kg: "1.2"
