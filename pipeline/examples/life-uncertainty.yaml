# How sure is the verdict? The default run's 540 position (its twelve Table 5 groups, the required
# 2000 h shared equally) with the assumptions that move it most (the sensitivity study of
# design-review.yaml: the material's grade, the accuracy grades behind the load factors, the
# flank roughness and the oil, and the driving shaft's stiffness) drawn from their plausible
# ranges, 16 Latin-hypercube samples through the whole chain, and the material's S-N scatter
# (N10/N90 = 3) on top: uncertainty.csv gives each gear's life P10/P50/P90 and its probability
# of failing the required life; the report's histogram shows them for the limiting gear.
name: life-uncertainty
output: out/life-uncertainty
driveline: { preset: shao2022 }
drive_modes:
  preset: table5
  only: [pto540-g01, pto540-g02, pto540-g03, pto540-g04, pto540-g05, pto540-g06,
         pto540-g07, pto540-g08, pto540-g09, pto540-g10, pto540-g11, pto540-g12]
fatigue:
  required_life_h: 2000
  duty_cycle: { preset: uniform }
  scatter: { life_ratio_n10_n90: 3 }
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]
rerun: off
uncertainty:
  samples: 16
  seed: 1
  parameters:
    # The material's strength grade, ISO 6336-5 ML to ME for a case-hardened steel (each curve
    # scaled with its knee), flank and root drawn apart.
    - { path: fatigue.material.contact, distribution: uniform, low: 1300, high: 1650 }
    - { path: fatigue.material.bending, distribution: uniform, low: 624, high: 1050 }
    # The 540 pair's accuracy grades, a whole number each: the draw from 5.5 to 8.5 rounded,
    # grade 6, 7 or 8 alike.
    - { path: "driveline.gears[0].accuracy_grade", distribution: uniform, low: 5.5, high: 8.5 }
    - { path: "driveline.gears[2].accuracy_grade", distribution: uniform, low: 5.5, high: 8.5 }
    - { path: fatigue.strength.flank_roughness_rz_um, distribution: uniform, low: 2, high: 8 }
    - { path: fatigue.strength.lubricant.viscosity_40c_mm2_per_s, distribution: uniform, low: 46, high: 100 }
    # The one assumption of the dynamics that moves gear 1's contact.
    - { path: "driveline.couplings[driving-shaft].stiffness_nm_per_rad", distribution: log_normal, sigma: 0.2 }
