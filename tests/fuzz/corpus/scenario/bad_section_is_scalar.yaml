# expect: end
# expect-text: expected a map, got a scalar
# A scalar where a map belongs.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
end: 60
