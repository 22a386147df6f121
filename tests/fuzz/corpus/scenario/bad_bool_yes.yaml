# expect: end.stop_when_at_rest
# expect-text: expected true or false
# Only true/false are booleans.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
end:
  stop_when_at_rest: yes
