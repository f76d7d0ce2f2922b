# A design review in one run: the default run says the 540 pinion (gear 1) pits first. Three
# designs over the 540 position's twelve Table 5 groups, the required 2000 h shared equally:
# the preset (baseline), gears 1 and 3 widened to 36 mm, and a clutch shaft half again as stiff.
# Each variant's outputs go to out/design-review/<variant>/; comparison.csv and report.html in
# out/design-review/ compare them with the first; sensitivity.csv and the tornado chart show
# which assumption moves the baseline's verdict.
name: design-review
output: out/design-review
driveline: { preset: shao2022 }
drive_modes:
  preset: table5
  only: [pto540-g01, pto540-g02, pto540-g03, pto540-g04, pto540-g05, pto540-g06,
         pto540-g07, pto540-g08, pto540-g09, pto540-g10, pto540-g11, pto540-g12]
fatigue:
  required_life_h: 2000
  duty_cycle: { preset: uniform }
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]
rerun: off                    # a recording per variant: { save: recording.rrd }
variants:
  baseline: {}
  wider-540:
    driveline:
      gears:
        - { id: gear1, face_width_mm: 36 }
        - { id: gear3, face_width_mm: 36 }
  stiffer-clutch:
    driveline: { couplings: [{ id: clutch, stiffness_nm_per_rad: 3.0e4 }] }
# Every assumed parameter of docs/parameters.md at the ends of its plausible range, one at a time
# about the baseline (58 more runs of the twelve modes, 10 of them rated on the baseline's
# stresses and 4 on its simulation): sensitivity.csv and the tornado chart.
sensitivity: {}
