# The default run (`ptolife run` with no file): the paper's Table 5 sweep, both gear positions,
# the 17-DOF model with six-cylinder firing pulses, 3 s warm-up + 10 s analysed at 6000 Hz, and
# the fatigue chain: tooth stresses, rainflow cycles, Miner damage per mode and over a uniform
# duty cycle of the required life; the report, and a Rerun recording of every signal (decimated to
# stay under 150 MB).
name: paper-table5
output: out/paper-table5
driveline: { preset: shao2022 }
drive_modes: { preset: table5 }
excitation:
  engine: { preset: diesel-6cyl }
  load: { kind: constant }
simulation: { duration_s: 10, warmup_s: 3, sample_rate_hz: 6000, steps_per_sample: 10 }
fatigue:
  material: { preset: 18CrNiMo7-6-case-carburized }
  miner: elementary
  residue: half
  required_life_h: 2000
  duty_cycle: { preset: uniform }
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]
rerun: { save: recording.rrd }
