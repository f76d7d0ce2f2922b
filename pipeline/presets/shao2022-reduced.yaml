# The paper's Eq. (12) network on the shao2022 parameters: 8 DOF (engine, gears 2 and 4, load,
# and the translations of gears 2 and 4), gears 4 and 5 merged into one body, no idle pair; one
# position, pto1000. The clutch and coupling stiffnesses stand for the whole torsional path
# between the bodies kept. Every value is shao2022's; `ptolife presets show shao2022` gives
# their sources.
material:
  youngs_modulus_gpa: 206.8
  poisson_ratio: 0.3
  density_kg_per_m3: 7850.0
engine_rated_speed_rpm: 2200.0
engine: engine
load: load
bodies:
- id: engine
  inertia_kg_m2: 2.5
- id: load
  inertia_kg_m2: 1.5
gears:
- id: gear2
  teeth: 22
  module_mm: 6.0
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 50.0
  lumped_mass_kg: 3.8
  lumped_inertia_kg_m2: 0.00084
# gear 4 with gear 5 merged onto it: shao2022's 4.5 kg lumped on gear 4 plus gear 5's 3.469 kg
# (its 0.469 kg ring and 3.0 kg lumped), and gear 5's whole inertia
- id: gear4
  teeth: 41
  module_mm: 6.0
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 70.0
  lumped_mass_kg: 7.968765836301563
  lumped_inertia_kg_m2: 0.0019743960939536823
support:
  lateral_stiffness_n_per_m: 500000000.0
  vertical_stiffness_n_per_m: 500000000.0
  lateral_damping_n_s_per_m: 400000.0
  vertical_damping_n_s_per_m: 400000.0
meshes:
- id: 2-4
  gears: [gear2, gear4]
  centre_distance_mm: 189.0
  backlash_mm: 0.223
mesh_damping_ratio: 0.07
friction_coefficient: 0.06
mesh_damping_mass: torsional
mesh_contact: instantaneous
friction_regularisation_m_per_s: 0.1
couplings:
- id: clutch
  bodies: [engine, gear2]
  stiffness_nm_per_rad: 20000.0
  damping_nm_s_per_rad: 10.0
- id: coupling
  bodies: [gear4, load]
  stiffness_nm_per_rad: 30000.0
  damping_nm_s_per_rad: 20.0
positions:
- id: pto1000
