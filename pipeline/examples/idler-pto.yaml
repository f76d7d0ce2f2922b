# An idler between the clutch shaft and the stub: a one-speed 540 rear PTO whose stub sits low,
# below and behind the input, as on tractors with a drop from the clutch shaft to the stub. An
# 18-tooth input gear drives a 35-tooth idler on a fixed pin, which drives the 66-tooth gear on the
# stub shaft; the idler does not change the ratio (66/18 = 3.667, 540 r/min at the PTO is
# 1980 r/min at the engine, the paper's 540 pair) but turns the stub the same way as the input, and
# it bridges the 290 mm between the two shafts with two meshes of 119.25 and 227.25 mm.
#
# The idler's teeth are loaded on one flank by the input and on the other by the stub's gear, so
# its root is bent both ways: its bending is rated on ISO 6336's alternating strength (0.7 of the
# pulsating one), and each of its flanks on its own contact history.
#
# The tooth counts, module, width and directions are a plausible layout, assumed, not a
# manufacturer's; the supports, damping, friction and the engine are the shao2022 preset's
# (`ptolife presets show shao2022` gives their sources).
name: idler-pto
output: out/idler-pto
driveline:
  material: { youngs_modulus_gpa: 206.8, poisson_ratio: 0.3, density_kg_per_m3: 7850 }
  engine_rated_speed_rpm: 2200
  engine: engine
  load: stub
  bodies:
    - { id: engine, inertia_kg_m2: 2.5 }
    - { id: stub, inertia_kg_m2: 1.5 }     # the implement's driveline and the PTO stub
  gears:
    - { id: input, teeth: 18, module_mm: 4.5, face_width_mm: 30, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 3.8, lumped_inertia_kg_m2: 0.00084 }   # half the Ø50 clutch shaft, one bearing
    - { id: idler, teeth: 35, module_mm: 4.5, face_width_mm: 30, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 1.5, lumped_inertia_kg_m2: 0 }          # needle bearing on a fixed Ø35 pin
    - { id: output, teeth: 66, module_mm: 4.5, face_width_mm: 30, pressure_angle_deg: 20, bore_mm: 60,
        lumped_mass_kg: 4.5, lumped_inertia_kg_m2: 0.0012 }    # a third of the Ø60 stub shaft
  support:                                 # every gear's (the paper's Table 2)
    lateral_stiffness_n_per_m: 5.0e8
    vertical_stiffness_n_per_m: 5.0e8
    lateral_damping_n_s_per_m: 4.0e5
    vertical_damping_n_s_per_m: 4.0e5
  meshes:                                  # the driving gear first; the next gear's direction
    - { id: input-idler, gears: [input, idler], centre_distance_mm: 119.25, direction_deg: -30 }
    - { id: idler-output, gears: [idler, output], centre_distance_mm: 227.25, direction_deg: -100 }
  mesh_damping_ratio: 0.07
  friction_coefficient: 0.06
  mesh_damping_mass: torsional
  mesh_contact: instantaneous
  friction_regularisation_m_per_s: 0.1
  couplings:
    - { id: clutch, bodies: [engine, input], stiffness_nm_per_rad: 2.0e4, damping_nm_s_per_rad: 10 }
    - { id: stub-shaft, bodies: [output, stub], stiffness_nm_per_rad: 3.0e4, damping_nm_s_per_rad: 20 }
  positions:
    - { id: pto540 }                       # one speed: nothing to engage
drive_modes:
  - { id: light, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 600 }
  - { id: rated, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }
excitation:
  engine: { preset: diesel-6cyl }
fatigue:
  required_life_h: 2000
  duty_cycle: { shares: { light: 0.7, rated: 0.3 } }
