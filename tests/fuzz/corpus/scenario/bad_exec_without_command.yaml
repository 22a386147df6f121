# expect: terrain.implementation
# expect-text: `exec` needs
# exec chosen, but no command line given.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
terrain:
  implementation: exec
