# A four-speed rear PTO, 540 / 540E / 1000 / 1000E, as one stage: four fixed gears on the input
# shaft, four free gears on the output shaft, a dog clutch locking one of them to the shaft in each
# position; the other three pairs idle against their drag. Every pair has 84 teeth of module
# 4.5 mm on the 189 mm centre distance of the paper's gearbox (shao2022), and one mesh per path,
# so the stub turns the same way in every position.
#
# Ratios (engine r/min per PTO r/min), against published ones:
#   540   66/18 = 3.667, the paper's 540 pair (engine 1980 r/min; New Holland T6010: 3.648)
#   540E  64/20 = 3.200, engine 1728 r/min, 0.87 of the 540's (Deere OMSJ15763: 0.71; economy
#         trains give 540 at 0.67-0.90 of the normal engine speed)
#   1000  55/29 = 1.897, engine 1897 r/min (the paper's 41/22 = 1.864; New Holland T6010: 2.120)
#   1000E 51/33 = 1.545, engine 1545 r/min
# The tooth counts are assumed (no source gives a four-speed set); the 540 and economy pairs,
# which carry more torque per kilowatt, are 36 mm wide, the 1000 pairs 28 mm as the paper's.
# The loads: 540 at 1000 N·m (56 kW, the limit Deere and Kubota put on 540 running), the economy
# positions at part load, 1000 near the paper's bench case. Inertias, stiffnesses, supports,
# damping and friction are the shao2022 preset's (`ptolife presets show shao2022` gives their
# sources).
name: four-speed-pto
output: out/four-speed-pto
driveline:
  material: { youngs_modulus_gpa: 206.8, poisson_ratio: 0.3, density_kg_per_m3: 7850 }
  engine_rated_speed_rpm: 2200
  engine: engine
  load: stub
  bodies:
    - { id: engine, inertia_kg_m2: 2.5 }
    - { id: output-shaft, inertia_kg_m2: 0.004 }   # Ø60 × 400 mm, 8.9 kg
    - { id: stub, inertia_kg_m2: 1.5 }
  gears:
    # the input shaft (Ø50 mm), its four fixed gears
    - { id: in-540, teeth: 18, module_mm: 4.5, face_width_mm: 36, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 2.0, lumped_inertia_kg_m2: 0.0004 }
    - { id: in-540e, teeth: 20, module_mm: 4.5, face_width_mm: 36, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 2.0, lumped_inertia_kg_m2: 0.0004 }
    - { id: in-1000, teeth: 29, module_mm: 4.5, face_width_mm: 28, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 2.0, lumped_inertia_kg_m2: 0.0004 }
    - { id: in-1000e, teeth: 33, module_mm: 4.5, face_width_mm: 28, pressure_angle_deg: 20, bore_mm: 50,
        lumped_mass_kg: 2.0, lumped_inertia_kg_m2: 0.0004 }
    # the output shaft's four free gears (needle bearings on the Ø60 mm shaft)
    - { id: out-540, teeth: 66, module_mm: 4.5, face_width_mm: 36, pressure_angle_deg: 20, bore_mm: 70,
        lumped_mass_kg: 2.2, lumped_inertia_kg_m2: 0 }
    - { id: out-540e, teeth: 64, module_mm: 4.5, face_width_mm: 36, pressure_angle_deg: 20, bore_mm: 70,
        lumped_mass_kg: 2.2, lumped_inertia_kg_m2: 0 }
    - { id: out-1000, teeth: 55, module_mm: 4.5, face_width_mm: 28, pressure_angle_deg: 20, bore_mm: 70,
        lumped_mass_kg: 2.2, lumped_inertia_kg_m2: 0 }
    - { id: out-1000e, teeth: 51, module_mm: 4.5, face_width_mm: 28, pressure_angle_deg: 20, bore_mm: 70,
        lumped_mass_kg: 2.2, lumped_inertia_kg_m2: 0 }
  support:
    lateral_stiffness_n_per_m: 5.0e8
    vertical_stiffness_n_per_m: 5.0e8
    lateral_damping_n_s_per_m: 4.0e5
    vertical_damping_n_s_per_m: 4.0e5
  meshes:                                # named by their tooth counts
    - { id: 18-66, gears: [in-540, out-540], centre_distance_mm: 189 }
    - { id: 20-64, gears: [in-540e, out-540e], centre_distance_mm: 189 }
    - { id: 29-55, gears: [in-1000, out-1000], centre_distance_mm: 189 }
    - { id: 33-51, gears: [in-1000e, out-1000e], centre_distance_mm: 189 }
  mesh_damping_ratio: 0.07
  friction_coefficient: 0.06
  mesh_damping_mass: torsional
  mesh_contact: instantaneous
  friction_regularisation_m_per_s: 0.1
  couplings:
    - { id: clutch, bodies: [engine, in-540], stiffness_nm_per_rad: 2.0e4, damping_nm_s_per_rad: 10 }
    # the input shaft between its gears: Ø50 mm, about 50 mm apart
    - { id: input-1, bodies: [in-540, in-540e], stiffness_nm_per_rad: 9.8e5, damping_nm_s_per_rad: 5 }
    - { id: input-2, bodies: [in-540e, in-1000], stiffness_nm_per_rad: 9.8e5, damping_nm_s_per_rad: 5 }
    - { id: input-3, bodies: [in-1000, in-1000e], stiffness_nm_per_rad: 9.8e5, damping_nm_s_per_rad: 5 }
    # the dog clutches: the shao2022 sleeve's spline stiffness
    - { id: dog-540, bodies: [out-540, output-shaft], stiffness_nm_per_rad: 5.0e6, damping_nm_s_per_rad: 20 }
    - { id: dog-540e, bodies: [out-540e, output-shaft], stiffness_nm_per_rad: 5.0e6, damping_nm_s_per_rad: 20 }
    - { id: dog-1000, bodies: [out-1000, output-shaft], stiffness_nm_per_rad: 5.0e6, damping_nm_s_per_rad: 20 }
    - { id: dog-1000e, bodies: [out-1000e, output-shaft], stiffness_nm_per_rad: 5.0e6, damping_nm_s_per_rad: 20 }
    - { id: stub-shaft, bodies: [output-shaft, stub], stiffness_nm_per_rad: 3.0e4, damping_nm_s_per_rad: 20 }
  positions:
    - id: pto540
      engage: [dog-540]
      drags: [{ body: out-540e, torque_nm: 2 }, { body: out-1000, torque_nm: 2 }, { body: out-1000e, torque_nm: 2 }]
    - id: pto540e
      engage: [dog-540e]
      drags: [{ body: out-540, torque_nm: 2 }, { body: out-1000, torque_nm: 2 }, { body: out-1000e, torque_nm: 2 }]
    - id: pto1000
      engage: [dog-1000]
      drags: [{ body: out-540, torque_nm: 2 }, { body: out-540e, torque_nm: 2 }, { body: out-1000e, torque_nm: 2 }]
    - id: pto1000e
      engage: [dog-1000e]
      drags: [{ body: out-540, torque_nm: 2 }, { body: out-540e, torque_nm: 2 }, { body: out-1000, torque_nm: 2 }]
drive_modes:
  - { id: pto540, gear_position: pto540, pto_speed_rpm: 540, pto_torque_nm: 1000 }
  - { id: pto540e, gear_position: pto540e, pto_speed_rpm: 540, pto_torque_nm: 700 }
  - { id: pto1000, gear_position: pto1000, pto_speed_rpm: 1000, pto_torque_nm: 1400 }
  - { id: pto1000e, gear_position: pto1000e, pto_speed_rpm: 1000, pto_torque_nm: 800 }
excitation:
  engine: { preset: diesel-6cyl }
fatigue:
  required_life_h: 2000
  duty_cycle: { shares: { pto540: 0.3, pto540e: 0.3, pto1000: 0.2, pto1000e: 0.2 } }
