# The paper's validation point (§3, Tables 3 and 4): group 6 of the 1000 position, 1000 r/min and
# 1460 N·m at the PTO, with the 17-DOF model and with the paper's 8-DOF Eq. (12) model.
name: paper-validation
output: out/paper-validation
driveline: { preset: shao2022 }
drive_modes:
  - { id: pto1000-g06, gear_position: pto1000, group: 6, pto_speed_rpm: 1000, pto_torque_nm: 1460 }
  - { id: pto1000-g06-reduced, gear_position: pto1000, group: 6, pto_speed_rpm: 1000, pto_torque_nm: 1460, driveline: shao2022-reduced }
excitation:
  engine: { preset: diesel-6cyl }
stages: [simulate, mesh_force]
