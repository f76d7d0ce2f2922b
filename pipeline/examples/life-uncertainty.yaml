# How sure is the verdict? The default run's 540 position (its twelve Table 5 groups, the required
# 2000 h shared equally) with the assumed parameters that move it most (the sensitivity study of
# design-review.yaml) drawn from their plausible ranges, 16 Latin-hypercube samples through the
# whole chain, and the material's S-N scatter (N10/N90 = 3) on top: uncertainty.csv gives each
# gear's life P10/P50/P90 and its probability of failing the required life.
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
    - { path: "driveline.couplings[driving-shaft].stiffness_nm_per_rad", distribution: log_normal, sigma: 0.2 }
    - { path: "driveline.couplings[coupling].stiffness_nm_per_rad", distribution: uniform, low: 2.0e4, high: 3.9e4 }
    - { path: "driveline.bodies[engine].inertia_kg_m2", distribution: uniform, low: 2.0, high: 3.0 }
    - { path: "excitation.engine.harmonics[0].amplitude_ratio", distribution: normal, std: 0.1, low: 0.6, high: 1.0 }
