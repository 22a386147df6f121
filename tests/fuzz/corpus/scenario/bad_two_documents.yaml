# expect: -
# expect-text: 2 YAML documents
# Two YAML documents in one file.
scenario: bad
motor:
  max_tractive_force_n: 2.8
  wheel_torque_slope_nm_per_mps: 0.0284
---
scenario: again
