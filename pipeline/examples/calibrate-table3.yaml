# `ptolife calibrate pipeline/examples/calibrate-table3.yaml --targets
# pipeline/examples/table3-tested-targets.csv`: the mesh damping ratio, the tooth friction and the
# firing pulses' order-3 amplitude fitted to the paper's measured acceleration spreads (Table 3,
# tested). What the fit gives, and why its values are not a model to adopt, is in
# docs/validation.md; the shao2022 preset stays as it is.
name: calibrate-table3
output: out/calibrate-table3
driveline: { preset: shao2022 }
drive_modes: { preset: table5, only: [pto1000-g06] }
simulation: { duration_s: 2, warmup_s: 2 }
stages: [simulate, mesh_force]
rerun: off
calibration:
  max_iterations: 40
  unknowns:
    - { path: driveline.mesh_damping_ratio, low: 0.02, high: 0.15 }
    - { path: driveline.friction_coefficient, low: 0.03, high: 0.12 }
    - { path: "excitation.engine.harmonics[0].amplitude_ratio", low: 0.4, high: 1.2 }
