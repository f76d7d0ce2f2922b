# A design-review variant: the default run says the 540 pinion (gear 1) pits first. Here gears 1
# and 3 are 36 mm wide instead of 28 mm, over the 540 position's twelve Table 5 groups, the
# required 2000 h shared equally. With the preset's 28 mm, the same duty cycle gives gear 1 a
# contact life of 224 h (S = 0.82); with 36 mm, 746 h (S = 0.92): better, not yet enough.
name: wider-540-pair
output: out/wider-540-pair
driveline:
  preset: shao2022
  gears:
    - { face_width_mm: 36 }   # gear 1
    - {}                      # gear 2 as in the preset
    - { face_width_mm: 36 }   # gear 3
drive_modes:
  preset: table5
  only: [pto540-g01, pto540-g02, pto540-g03, pto540-g04, pto540-g05, pto540-g06,
         pto540-g07, pto540-g08, pto540-g09, pto540-g10, pto540-g11, pto540-g12]
fatigue:
  required_life_h: 2000
  duty_cycle: { preset: uniform }
stages: [simulate, mesh_force, tooth_stress, rainflow, damage]
