# The driveline of Shao et al. (2022): the paper's Table 2 where it gives a value, an
# assumption with its reason where it does not (docs/parameters.md gives each in full).
# Units are in the field names; `ptolife presets show shao2022` prints this file.
#
# 17 DOF: the engine, gears 1 to 5 (each turning and translating), the load. Gears 1 and 2 sit on
# the driving shaft, gears 3 and 4 run free on the driven shaft, and the sliding sleeve (gear 5)
# engages gear 3 (position pto540) or gear 4 (pto1000); the other driven gear idles.
material:
  youngs_modulus_gpa: 206.8  # Table 2
  poisson_ratio: 0.3  # Table 2
  density_kg_per_m3: 7850.0  # steel
engine_rated_speed_rpm: 2200.0  # paper, section 3.2: group 12 of the 540 position
engine: engine
load: load
bodies:
- id: engine
  inertia_kg_m2: 2.5  # assumed: crank train, flywheel and damper of a 162 kW diesel
- id: load
  inertia_kg_m2: 1.5  # assumed: loading-motor rotor and PTO stub
gears:
# gear 1, the 540 pinion: assumed (not in the paper), same 189 mm centre distance as 2/4
- id: gear1
  teeth: 18
  module_mm: 4.500000000000001  # 4.5 mm; the last digit is what earlier versions ran (see docs/parameters.md)
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 50.0  # assumed: shaft diameter
  lumped_mass_kg: 3.8  # assumed: shaft and bearing masses lumped on the gear
  lumped_inertia_kg_m2: 0.00084  # assumed: the shaft turning with the gear
# gear 2, the 1000 pinion: Table 2
- id: gear2
  teeth: 22
  module_mm: 6.0
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 50.0  # assumed: shaft diameter
  lumped_mass_kg: 3.8  # assumed: shaft and bearing masses lumped on the gear
  lumped_inertia_kg_m2: 0.00084  # assumed: the shaft turning with the gear
# gear 3, the 540 wheel: assumed, as gear 1
- id: gear3
  teeth: 66
  module_mm: 4.500000000000001  # 4.5 mm; the last digit is what earlier versions ran (see docs/parameters.md)
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 70.0  # assumed: shaft diameter
  lumped_mass_kg: 4.5  # assumed: shaft and bearing masses lumped on the gear
  lumped_inertia_kg_m2: 0.0  # free on the driven shaft: the shaft does not turn with it
# gear 4, the 1000 wheel: Table 2
- id: gear4
  teeth: 41
  module_mm: 6.0
  face_width_mm: 28.0
  pressure_angle_deg: 20.0
  bore_mm: 70.0  # assumed: shaft diameter
  lumped_mass_kg: 4.5  # assumed: shaft and bearing masses lumped on the gear
  lumped_inertia_kg_m2: 0.0  # free on the driven shaft: the shaft does not turn with it
# gear 5, the sliding sleeve: Table 2
- id: gear5
  teeth: 24
  module_mm: 3.5
  face_width_mm: 22.0
  pressure_angle_deg: 20.0
  bore_mm: 60.0  # assumed: shaft diameter
  lumped_mass_kg: 3.0  # assumed: shaft and bearing masses lumped on the gear
  lumped_inertia_kg_m2: 0.00135  # assumed: the shaft turning with the gear
support:  # every gear's
  lateral_stiffness_n_per_m: 500000000.0  # Table 2
  vertical_stiffness_n_per_m: 500000000.0  # Table 2
  lateral_damping_n_s_per_m: 400000.0  # Table 2
  vertical_damping_n_s_per_m: 400000.0  # Table 2
meshes:
- id: 1-3
  gears: [gear1, gear3]
  centre_distance_mm: 189.0  # gears 1/3 and 2/4 share the two shafts
  backlash_mm: 0.193  # assumed: the minimum of ISO/TR 10064-2, 2/3*(0.06 + 0.0005*a + 0.03*mn)
- id: 2-4
  gears: [gear2, gear4]
  centre_distance_mm: 189.0
  backlash_mm: 0.223  # assumed: the minimum of ISO/TR 10064-2
mesh_damping_ratio: 0.07  # paper, section 2.2.1
friction_coefficient: 0.06  # assumed: mixed lubrication, 0.04-0.08 (Benedict-Kelley)
mesh_damping_mass: torsional  # the equivalent mass of the torsional mesh mode, which realises the damping ratio (the paper, section 2.1.3, names the gear masses: translational)
mesh_contact: instantaneous  # every tooth pair loaded by the deflection of the instant, extended contact, back flanks across the backlash
friction_regularisation_m_per_s: 0.1  # a few per cent slide-to-roll at 4-6 m/s rolling
couplings:
- id: clutch
  bodies: [engine, gear1]
  stiffness_nm_per_rad: 20000.0  # assumed: PTO input shaft in series with the wet clutch
  damping_nm_s_per_rad: 10.0  # assumed: about 6 % of the first torsional mode
- id: driving-shaft
  bodies: [gear1, gear2]
  stiffness_nm_per_rad: 490000.0  # assumed: driving shaft from gear 1 to gear 2, 50 mm x 100 mm
  damping_nm_s_per_rad: 5.0  # assumed
- id: sleeve-540
  bodies: [gear3, gear5]
  stiffness_nm_per_rad: 5000000.0  # assumed: the 24-tooth spline of gear 5
  damping_nm_s_per_rad: 20.0  # assumed: about 10 %
  radial_stiffness_n_per_m: 1000000000.0  # assumed: twice a support
  radial_damping_n_s_per_m: 12000.0  # assumed
- id: sleeve-1000
  bodies: [gear4, gear5]
  stiffness_nm_per_rad: 5000000.0
  damping_nm_s_per_rad: 20.0
  radial_stiffness_n_per_m: 1000000000.0
  radial_damping_n_s_per_m: 12000.0
- id: coupling
  bodies: [gear5, load]
  stiffness_nm_per_rad: 30000.0  # assumed: stub shaft and cross universal joint
  damping_nm_s_per_rad: 20.0  # assumed
positions:
- id: pto540
  engage: [sleeve-540]
  drags:
  - body: gear4
    torque_nm: 2.0  # assumed: churning and needle-bearing drag of the free gear
- id: pto1000
  engage: [sleeve-1000]
  drags:
  - body: gear3
    torque_nm: 2.0
