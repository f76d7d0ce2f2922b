# A design variant: the shao2022 driveline with a clutch shaft half again as stiff (3.0e4 instead of
# 2.0e4 N·m/rad) and a wider 1000 driving gear (30 mm instead of 28 mm), over the 1000 position's
# Table 5 groups 1, 6 and 12. Compare its summary.csv with paper-table5's.
name: stiffer-clutch
output: out/stiffer-clutch
driveline:
  preset: shao2022
  couplings:
    - { id: clutch, stiffness_nm_per_rad: 3.0e4 }
  gears:
    - { id: gear2, face_width_mm: 30 }
drive_modes: { preset: table5, only: [pto1000-g01, pto1000-g06, pto1000-g12] }
stages: [simulate, mesh_force]
