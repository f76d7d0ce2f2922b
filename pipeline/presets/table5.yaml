# The 24 drive modes of Shao et al. (2022), Table 5: PTO speed and torque of groups 1-12
# in each gear position. `drive_modes: {preset: table5, only: [ids]}` keeps some of them.
- id: pto540-g01
  gear_position: pto540
  group: 1
  pto_speed_rpm: 490.0
  pto_torque_nm: 2980.0
- id: pto540-g02
  gear_position: pto540
  group: 2
  pto_speed_rpm: 500.0
  pto_torque_nm: 2920.0
- id: pto540-g03
  gear_position: pto540
  group: 3
  pto_speed_rpm: 510.0
  pto_torque_nm: 2863.0
- id: pto540-g04
  gear_position: pto540
  group: 4
  pto_speed_rpm: 520.0
  pto_torque_nm: 2808.0
- id: pto540-g05
  gear_position: pto540
  group: 5
  pto_speed_rpm: 530.0
  pto_torque_nm: 2755.0
- id: pto540-g06
  gear_position: pto540
  group: 6
  pto_speed_rpm: 540.0
  pto_torque_nm: 2704.0
- id: pto540-g07
  gear_position: pto540
  group: 7
  pto_speed_rpm: 550.0
  pto_torque_nm: 2655.0
- id: pto540-g08
  gear_position: pto540
  group: 8
  pto_speed_rpm: 560.0
  pto_torque_nm: 2607.0
- id: pto540-g09
  gear_position: pto540
  group: 9
  pto_speed_rpm: 570.0
  pto_torque_nm: 2561.0
- id: pto540-g10
  gear_position: pto540
  group: 10
  pto_speed_rpm: 580.0
  pto_torque_nm: 2517.0
- id: pto540-g11
  gear_position: pto540
  group: 11
  pto_speed_rpm: 590.0
  pto_torque_nm: 2475.0
- id: pto540-g12
  gear_position: pto540
  group: 12
  pto_speed_rpm: 600.0
  pto_torque_nm: 2433.0
- id: pto1000-g01
  gear_position: pto1000
  group: 1
  pto_speed_rpm: 950.0
  pto_torque_nm: 1537.0
- id: pto1000-g02
  gear_position: pto1000
  group: 2
  pto_speed_rpm: 960.0
  pto_torque_nm: 1521.0
- id: pto1000-g03
  gear_position: pto1000
  group: 3
  pto_speed_rpm: 970.0
  pto_torque_nm: 1505.0
- id: pto1000-g04
  gear_position: pto1000
  group: 4
  pto_speed_rpm: 980.0
  pto_torque_nm: 1490.0
- id: pto1000-g05
  gear_position: pto1000
  group: 5
  pto_speed_rpm: 990.0
  pto_torque_nm: 1475.0
- id: pto1000-g06
  gear_position: pto1000
  group: 6
  pto_speed_rpm: 1000.0
  pto_torque_nm: 1460.0
- id: pto1000-g07
  gear_position: pto1000
  group: 7
  pto_speed_rpm: 1100.0
  pto_torque_nm: 1327.0
- id: pto1000-g08
  gear_position: pto1000
  group: 8
  pto_speed_rpm: 1200.0
  pto_torque_nm: 1217.0
- id: pto1000-g09
  gear_position: pto1000
  group: 9
  pto_speed_rpm: 1300.0
  pto_torque_nm: 1123.0
- id: pto1000-g10
  gear_position: pto1000
  group: 10
  pto_speed_rpm: 1400.0
  pto_torque_nm: 1043.0
- id: pto1000-g11
  gear_position: pto1000
  group: 11
  pto_speed_rpm: 1500.0
  pto_torque_nm: 973.0
- id: pto1000-g12
  gear_position: pto1000
  group: 12
  pto_speed_rpm: 1600.0
  pto_torque_nm: 913.0
