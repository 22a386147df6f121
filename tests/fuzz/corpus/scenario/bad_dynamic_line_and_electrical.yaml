# expect: motor.max_tractive_force_n
# expect-text: not allowed
# The line is derived from R, k_t, k_e.
scenario: bad
motor:
  model: dynamic
  armature_resistance_ohm: 1.5
  torque_constant_nm_per_a: 0.01
  back_emf_constant_v_per_radps: 0.01
  max_tractive_force_n: 2.8
