# expect: motor.back_emf_constant_v_per_radps
# R and k_t but no k_e.
scenario: bad
motor:
  model: dynamic
  armature_resistance_ohm: 1.5
  torque_constant_nm_per_a: 0.01
