# Field loads: a rotary tiller's PTO torque and speed record played into the driveline in the
# 540 position, for the load spectra a design review reads (spectra/tillage-540.parquet) and the
# gears' damage under field work instead of the test bench's constant torque.
#
# The record is SYNTHETIC (see its header): ptolife's own rotary_tiller model with sensor noise,
# standing in for a telemetry file. Replace `file` and the column names with a real record.
# The mode takes the record's mean torque and speed; the speed record is the governor's target.
name: field-rotary-tiller
output: out/field-rotary-tiller
driveline: { preset: shao2022 }
drive_modes:
  # Nominal values; a measured load replaces them with the record's means (see resolved.yaml).
  - { id: tillage-540, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }
excitation:
  load:
    kind: measured
    file: ../../load_spectra/data/rotary-tiller-540-synthetic.csv
    time: { column: time_s, unit: s }
    torque: { column: pto_torque_nm, unit: N·m }
    speed: { column: pto_speed_rpm, unit: rpm }
    length: repeat
simulation: { duration_s: 60, warmup_s: 3 }
fatigue:
  required_life_h: 2000
  duty_cycle: { hours: { tillage-540: 2000 } }
outputs: { signals: decimated, decimation: 10 }
stages: [simulate, mesh_force, tooth_stress, rainflow, damage, report]
rerun: { save: recording.rrd }
