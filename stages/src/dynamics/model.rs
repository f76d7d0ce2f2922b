//! The equations of motion assembled from a [`Driveline`]: degree-of-freedom layout, diagonal mass
//! matrix, and the generalised forces of every element (paper Eq. 12 generalised to any network),
//! with each mesh's k(φ) tabulated for an [`OperatingPoint`], and the static deflected state.

use crate::dynamics::driveline::{ContactModel, DampingMass, Driveline, ParameterError};
use crate::dynamics::mesh_stiffness::{
    fractional_part, MeshConditions, MeshContact, MeshStiffness,
};
use crate::dynamics::pair_contact::PairContactTable;
use crate::dynamics::phase_table::MeshPhaseTable;
use crate::dynamics::placement::Projection;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Standard gravity as the paper reports accelerations, g = 9.8 m/s².
pub const GRAVITY_M_PER_S2: f64 = 9.8;

/// Where a gear's three coordinates sit in the coordinate vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GearDofs {
    /// Rotation θ.
    pub angle: usize,
    /// Lateral x, along the line of action.
    pub lateral: usize,
    /// Vertical y, perpendicular to it.
    pub vertical: usize,
}

#[derive(Debug, Clone)]
struct CompiledCoupling {
    a: usize,
    b: usize,
    stiffness: f64,
    damping: f64,
}

/// The supports of every gear to ground, on the contiguous block of translational coordinates
/// starting at `first_dof`, in layout order.
#[derive(Debug, Clone, Default)]
struct SupportBlock {
    first_dof: usize,
    stiffness: Vec<f64>,
    damping: Vec<f64>,
}

#[derive(Debug, Clone)]
struct CompiledMesh {
    pinion: GearDofs,
    wheel: GearDofs,
    /// Where this mesh is not a gear's first, its line of action in that gear's frame: pinion,
    /// wheel. `None` for both on every mesh of a train without idlers, whose evaluation then
    /// takes the gears' x as the line of action. Boxed: only the out-of-line part of the
    /// evaluation reads it, and the fields every mesh's evaluation reads stay together.
    projections: Option<Box<[Option<Projection>; 2]>>,
    pinion_teeth: f64,
    /// Mesh periods per radian of pinion rotation, z1/2π.
    phase_per_rad: f64,
    /// Mesh periods added to the phase: 0 but for the second mesh of an idler.
    phase_offset: f64,
    pinion_base_radius_m: f64,
    wheel_base_radius_m: f64,
    /// T1T2, between the base-circle tangent points: a pair s from T1 is this less s from T2.
    line_of_action_length_m: f64,
    /// 2ξ·√m_e: the damping is this times √k.
    damping_per_sqrt_stiffness: f64,
    friction_coefficient: f64,
    stiffness: Arc<MeshStiffness>,
    /// What `table` is tabulated for.
    conditions: MeshConditions,
    table: MeshPhaseTable,
    /// The tooth pairs one by one, for instantaneous contact at an operating point; `None`
    /// evaluates `table`'s k(φ) as a linear spring.
    pairs: Option<PairContactTable>,
    /// Normal backlash j_bn \[m\].
    backlash_m: f64,
    /// The mesh force under the operating point's mean torques (0 before one) \[N\].
    static_force_n: f64,
}

/// A gear's displacement along (`row` 0) or across (1) a mesh's line of action.
#[inline]
fn projected(q: &[f64], dofs: GearDofs, projection: Option<Projection>, row: usize) -> f64 {
    match projection {
        Some(p) => p[row][0] * q[dofs.lateral] + p[row][1] * q[dofs.vertical],
        None => {
            q[if row == 0 {
                dofs.lateral
            } else {
                dofs.vertical
            }]
        }
    }
}

/// Add `force` along (`row` 0) or across (1) a mesh's line of action to a gear's x and y.
#[inline]
fn add_projected(
    acc: &mut [f64],
    dofs: GearDofs,
    projection: Option<Projection>,
    row: usize,
    force: f64,
) {
    match projection {
        Some(p) => {
            acc[dofs.lateral] += p[row][0] * force;
            acc[dofs.vertical] += p[row][1] * force;
        }
        None => {
            acc[if row == 0 {
                dofs.lateral
            } else {
                dofs.vertical
            }] += force
        }
    }
}

impl CompiledMesh {
    /// rb1·θ1 − rb2·θ2 + x1 − x2 for coordinates (or, given velocities, its rate), x along this
    /// mesh's line of action.
    fn relative_displacement(&self, q: &[f64]) -> f64 {
        match &self.projections {
            None => self.in_line_displacement(q),
            Some(projections) => self.projected_displacement(q, projections),
        }
    }

    /// [`Self::relative_displacement`] of a mesh that is both its gears' first.
    #[inline(always)]
    fn in_line_displacement(&self, q: &[f64]) -> f64 {
        self.pinion_base_radius_m * q[self.pinion.angle]
            - self.wheel_base_radius_m * q[self.wheel.angle]
            + q[self.pinion.lateral]
            - q[self.wheel.lateral]
    }

    /// [`Self::relative_displacement`] of an idler's second mesh.
    fn projected_displacement(&self, q: &[f64], [p, w]: &[Option<Projection>; 2]) -> f64 {
        self.pinion_base_radius_m * q[self.pinion.angle]
            - self.wheel_base_radius_m * q[self.wheel.angle]
            + projected(q, self.pinion, *p, 0)
            - projected(q, self.wheel, *w, 0)
    }

    /// The mesh's state at `phase` and its forces at `deflection` and its `rate`.
    #[inline(always)]
    fn force(&self, phase: f64, deflection: f64, rate: f64) -> MeshForces {
        let (k, force, direction, arm) = match &self.pairs {
            None => {
                let state = self.table.state_at(phase);
                let k = state.stiffness_n_per_m;
                // Paper Eq. (5): Fm = k·(r2θ2 − r4θ4 + x2 − x4) + c·(d/dt of the same).
                let force = k * deflection + self.damping_per_sqrt_stiffness * k.sqrt() * rate;
                (k, force, state.friction_direction, state.friction_arm_m)
            }
            Some(pairs) => {
                let contact = pairs.contact(phase, deflection);
                let k = contact.secant_n_per_m;
                // The damping of the flanks in contact, at the secant stiffness as the frozen
                // curve has it. Teeth push and cannot pull: where the flanks part faster than
                // they spring back, the damping leaves them unloaded, not in tension.
                let total = contact.force_n + self.damping_per_sqrt_stiffness * k.sqrt() * rate;
                let force = if contact.force_n >= 0.0 {
                    total.max(0.0)
                } else {
                    total.min(0.0)
                };
                (k, force, contact.friction_direction, contact.friction_arm_m)
            }
        };
        let friction = self.friction_coefficient * direction * force;
        let pinion_moment = self.friction_coefficient * arm * force;
        MeshForces {
            stiffness: k,
            force,
            friction,
            pinion_moment,
            // A pair s from T1 is T1T2 − s from T2, and the wheel turns the other way: its
            // moment is −μ·Σ share·(T1T2 − s)·direction·Fm.
            wheel_moment: pinion_moment - self.line_of_action_length_m * friction,
        }
    }

    /// The relative displacement across the line of action, y1 − y2 (or its rate).
    #[cfg(test)]
    fn relative_sliding(&self, q: &[f64]) -> f64 {
        let [p, w] = self.projections.as_deref().copied().unwrap_or([None, None]);
        projected(q, self.pinion, p, 1) - projected(q, self.wheel, w, 1)
    }

    /// The mesh phase at pinion angle `angle_rad`, not wrapped.
    #[inline(always)]
    fn phase(&self, angle_rad: f64) -> f64 {
        self.phase_per_rad * angle_rad + self.phase_offset
    }
}

/// What a mesh exerts at one instant, as [`CompiledMesh::force`] gives it.
#[derive(Debug, Clone, Copy)]
struct MeshForces {
    /// k(φ) \[N/m\].
    stiffness: f64,
    /// Fm along the line of action \[N\].
    force: f64,
    /// The tooth friction μ·f·Fm across it, on the pinion's y (the wheel's takes its opposite)
    /// \[N\].
    friction: f64,
    /// The friction's moment about the pinion's axis, in its sense of rotation \[N·m\]: the
    /// sliding force at the contact points' distances from the axis' tangent point.
    pinion_moment: f64,
    /// The same about the wheel's axis, in the wheel's sense of rotation \[N·m\].
    wheel_moment: f64,
}

impl MeshForces {
    /// Add the forces to the pinion's and wheel's angles (`dofs` pinion, wheel); the
    /// translations are the caller's, which knows the frames.
    #[inline(always)]
    fn add_to_angles(&self, acc: &mut [f64], mesh: &CompiledMesh) {
        acc[mesh.pinion.angle] += self.pinion_moment - mesh.pinion_base_radius_m * self.force;
        acc[mesh.wheel.angle] += self.wheel_moment + mesh.wheel_base_radius_m * self.force;
    }
}

/// The instantaneous state of one mesh.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MeshSample {
    /// Dynamic mesh force Fm = k·δ + c·δ̇ \[N\].
    pub force_n: f64,
    /// Tooth friction force Ff = μ·f·Fm along y \[N\].
    pub friction_n: f64,
    /// Mesh stiffness k(φ) \[N/m\].
    pub stiffness_n_per_m: f64,
    /// Mesh phase φ in \[0, 1).
    pub phase: f64,
    /// The power the tooth friction takes out of the gears, −(M1·θ̇1 + M2·θ̇2 + Ff·(ẏ1 − ẏ2)),
    /// its moments M and its force Ff across the line of action \[W\].
    pub friction_loss_w: f64,
}

impl MeshSample {
    /// The sample at mesh phase `phase` (not wrapped) of `mesh` exerting `forces`, its gears
    /// turning at `pinion_speed` and `wheel_speed` \[rad/s\] and sliding apart across the line
    /// of action at `sliding` (ẏ1 − ẏ2) \[m/s\].
    #[inline(always)]
    fn of(phase: f64, forces: &MeshForces, [pinion_speed, wheel_speed, sliding]: [f64; 3]) -> Self {
        Self {
            force_n: forces.force,
            friction_n: forces.friction,
            stiffness_n_per_m: forces.stiffness,
            phase: fractional_part(phase),
            friction_loss_w: -(forces.pinion_moment * pinion_speed
                + forces.wheel_moment * wheel_speed
                + forces.friction * sliding),
        }
    }
}

/// The mean operating point a model's mesh tables are built for: the loaded mesh's force comes
/// from the static deflection under the mean torques, the sliding velocities from the speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Engine speed \[rad/s\].
    pub engine_speed_rad_per_s: f64,
    /// Mean engine torque \[N·m\].
    pub engine_torque_nm: f64,
    /// Mean load torque \[N·m\].
    pub load_torque_nm: f64,
}

/// External torques on the engine and load bodies at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// Torque driving the engine body \[N·m\].
    pub engine_torque_nm: f64,
    /// Torque resisting the load body \[N·m\].
    pub load_torque_nm: f64,
    /// Time by which the mesh phases are read ahead of the pinion angles, φ = z·(θ + lead·θ̇)/2π
    /// \[s\]. Zero but for an integration step that starts a hair short of a stiffness jump: it
    /// reads the far side of the jump in every stage (see
    /// [`DrivelineModel::time_to_next_mesh_jump_s`]).
    pub mesh_lead_s: f64,
}

/// The assembled equations of motion M·q̈ = f(t, q, q̇) with a diagonal M.
#[derive(Debug, Clone)]
pub struct DrivelineModel {
    driveline: Driveline,
    body_dofs: Vec<usize>,
    gear_dofs: Vec<Option<GearDofs>>,
    inverse_mass: Vec<f64>,
    /// Torsional couplings, then each radial coupling as two one-dimensional ones (x and y).
    couplings: Vec<CompiledCoupling>,
    supports: SupportBlock,
    meshes: Vec<CompiledMesh>,
    /// Whether some mesh is an idler's second, which the evaluation takes out of line.
    with_idlers: bool,
    drags: Vec<(usize, f64)>,
}

impl DrivelineModel {
    /// Validate `driveline` and assemble its equations; the mesh stiffness of every pair is
    /// computed here, once, and tabulated for unloaded contact with Coulomb friction, the model
    /// before an operating point is known ([`Self::at_operating_point`] gives the one to run).
    pub fn new(driveline: Driveline) -> Result<Self, ParameterError> {
        driveline.validate()?;
        // Layout: every body's angle in body order, then x and y of every gear in body order. The
        // supports then act on one contiguous block, which `accelerations` runs through as
        // slices.
        let mut mass: Vec<f64> = driveline.bodies.iter().map(|b| b.inertia_kg_m2).collect();
        let body_dofs: Vec<usize> = (0..driveline.bodies.len()).collect();
        let first_translation = mass.len();
        let mut gear_dofs = Vec::new();
        let mut supports = SupportBlock::default();
        for (angle, body) in driveline.bodies.iter().enumerate() {
            gear_dofs.push(body.gear.as_ref().map(|g| {
                let dofs = GearDofs {
                    angle,
                    lateral: mass.len(),
                    vertical: mass.len() + 1,
                };
                mass.extend([g.mass_kg, g.mass_kg]);
                let s = &g.support;
                supports
                    .stiffness
                    .extend([s.lateral_stiffness_n_per_m, s.vertical_stiffness_n_per_m]);
                supports
                    .damping
                    .extend([s.lateral_damping_n_s_per_m, s.vertical_damping_n_s_per_m]);
                dofs
            }));
        }
        supports.first_dof = first_translation;
        let mut couplings: Vec<CompiledCoupling> = driveline
            .torsional_couplings
            .iter()
            .map(|c| CompiledCoupling {
                a: body_dofs[c.bodies.0],
                b: body_dofs[c.bodies.1],
                stiffness: c.stiffness_nm_per_rad,
                damping: c.damping_nm_s_per_rad,
            })
            .collect();
        // A radial coupling acts on x and y alike: compile it as two one-dimensional couplings.
        couplings.extend(driveline.radial_couplings.iter().flat_map(|c| {
            let (a, b) = (
                gear_dofs[c.bodies.0].unwrap(),
                gear_dofs[c.bodies.1].unwrap(),
            );
            [(a.lateral, b.lateral), (a.vertical, b.vertical)].map(|(a, b)| CompiledCoupling {
                a,
                b,
                stiffness: c.stiffness_n_per_m,
                damping: c.damping_n_s_per_m,
            })
        }));
        let placements = driveline.placements()?;
        let meshes: Vec<CompiledMesh> = driveline
            .meshes
            .iter()
            .zip(&placements)
            .enumerate()
            .map(|(i, (m, placement))| {
                let pair = driveline.gear_pair(i)?;
                let stiffness = Arc::new(MeshStiffness::with_misalignment(
                    &pair,
                    &driveline.material,
                    m.misalignment_m,
                ));
                let (rb1, rb2) = (pair.pinion.base_radius_m(), pair.wheel.base_radius_m());
                let equivalent_mass_kg = match m.damping_mass {
                    DampingMass::Translational => {
                        let (mp, mw) = (
                            driveline.gear(m.pinion, "")?.mass_kg,
                            driveline.gear(m.wheel, "")?.mass_kg,
                        );
                        mp * mw / (mp + mw)
                    }
                    DampingMass::Torsional => {
                        let (jp, jw) = (
                            driveline.bodies[m.pinion].inertia_kg_m2,
                            driveline.bodies[m.wheel].inertia_kg_m2,
                        );
                        jp * jw / (jp * rb2 * rb2 + jw * rb1 * rb1)
                    }
                };
                let conditions = MeshConditions::UNLOADED;
                let projections = [placement.pinion.projection, placement.wheel.projection];
                Ok(CompiledMesh {
                    pinion: gear_dofs[m.pinion].unwrap(),
                    wheel: gear_dofs[m.wheel].unwrap(),
                    projections: projections
                        .iter()
                        .any(Option::is_some)
                        .then(|| Box::new(projections)),
                    pinion_teeth: f64::from(pair.pinion.teeth),
                    phase_per_rad: f64::from(pair.pinion.teeth) / TAU,
                    phase_offset: placement.phase_offset,
                    pinion_base_radius_m: rb1,
                    wheel_base_radius_m: rb2,
                    line_of_action_length_m: stiffness.line_of_action_length_m(),
                    damping_per_sqrt_stiffness: 2.0 * m.damping_ratio * equivalent_mass_kg.sqrt(),
                    friction_coefficient: m.friction_coefficient,
                    table: MeshPhaseTable::new(&stiffness, &conditions),
                    pairs: None,
                    backlash_m: m.backlash_m,
                    conditions,
                    stiffness,
                    static_force_n: 0.0,
                })
            })
            .collect::<Result<_, ParameterError>>()?;
        let drags = driveline
            .drags
            .iter()
            .map(|d| (body_dofs[d.body], d.torque_nm))
            .collect();
        Ok(Self {
            inverse_mass: mass.iter().map(|m| 1.0 / m).collect(),
            body_dofs,
            gear_dofs,
            couplings,
            supports,
            with_idlers: meshes.iter().any(|m| m.projections.is_some()),
            meshes,
            drags,
            driveline,
        })
    }

    /// The network this model was assembled from.
    pub fn driveline(&self) -> &Driveline {
        &self.driveline
    }

    /// Number of coordinates (degrees of freedom).
    pub fn dof_count(&self) -> usize {
        self.inverse_mass.len()
    }

    /// The mass \[kg\] or inertia \[kg·m²\] of coordinate `dof`.
    pub fn mass(&self, dof: usize) -> f64 {
        1.0 / self.inverse_mass[dof]
    }

    /// Index of body `id`'s rotation in the coordinate vector.
    pub fn angle_dof(&self, id: usize) -> usize {
        self.body_dofs[id]
    }

    /// Coordinates of body `id` if it is a gear.
    pub fn gear_dofs(&self, id: usize) -> Option<GearDofs> {
        self.gear_dofs[id]
    }

    /// The mesh stiffness of mesh `index`.
    pub fn mesh_stiffness(&self, index: usize) -> &Arc<MeshStiffness> {
        &self.meshes[index].stiffness
    }

    /// What the k(φ) and friction table of mesh `index` is built for.
    pub fn mesh_conditions(&self, index: usize) -> MeshConditions {
        self.meshes[index].conditions
    }

    /// The name of coordinate `dof`: `gear2 rotation`, `gear2 lateral`, `gear2 vertical`.
    pub fn coordinate_name(&self, dof: usize) -> String {
        for (id, body) in self.driveline.bodies.iter().enumerate() {
            if self.angle_dof(id) == dof {
                return format!("{} rotation", body.name);
            }
            if let Some(g) = self.gear_dofs(id) {
                if g.lateral == dof {
                    return format!("{} lateral", body.name);
                }
                if g.vertical == dof {
                    return format!("{} vertical", body.name);
                }
            }
        }
        panic!("no coordinate {dof}; there are {}", self.dof_count())
    }

    /// Mean of mesh `index`'s k(φ) over one mesh period as its table has it (loaded at the
    /// operating point's static force where the model is at one) \[N/m\].
    pub fn mean_mesh_stiffness_n_per_m(&self, index: usize) -> f64 {
        const PHASES: usize = 3072;
        let table = &self.meshes[index].table;
        (0..PHASES)
            .map(|i| {
                table
                    .state_at((i as f64 + 0.5) / PHASES as f64)
                    .stiffness_n_per_m
            })
            .sum::<f64>()
            / PHASES as f64
    }

    /// The stiffness matrix of the network linearised about rest: the couplings and supports,
    /// and each mesh at its mean stiffness along its line of action, k·g·gᵀ with
    /// g = (rb1 at θ1, −rb2 at θ2, 1 at x1, −1 at x2), x1 and x2 along the mesh's line of action.
    /// Friction, which couples y to the mesh force without a potential, and the drags are left
    /// out: the matrix is symmetric.
    pub fn stiffness_matrix(&self) -> DMatrix<f64> {
        self.linearised(
            |c| c.stiffness,
            &self.supports.stiffness,
            |index| self.mean_mesh_stiffness_n_per_m(index),
        )
    }

    /// The damping matrix of the same linearisation: the couplings' and supports' dampers, and
    /// each mesh's 2ξ·√(m_e·k) at its mean stiffness, along the same g.
    #[cfg(test)]
    pub(crate) fn damping_matrix(&self) -> DMatrix<f64> {
        self.linearised(
            |c| c.damping,
            &self.supports.damping,
            |index| {
                self.meshes[index].damping_per_sqrt_stiffness
                    * self.mean_mesh_stiffness_n_per_m(index).sqrt()
            },
        )
    }

    /// Σ of every element's coefficient times g·gᵀ over its coordinates: `coupling` and `mesh`
    /// give each coupling's and mesh's coefficient, `support` the supports' in layout order.
    fn linearised(
        &self,
        coupling: impl Fn(&CompiledCoupling) -> f64,
        support: &[f64],
        mesh: impl Fn(usize) -> f64,
    ) -> DMatrix<f64> {
        let n = self.dof_count();
        let mut k = DMatrix::zeros(n, n);
        let mut spring = |entries: &[(usize, f64)], coefficient: f64| {
            for &(i, gi) in entries {
                for &(j, gj) in entries {
                    k[(i, j)] += coefficient * gi * gj;
                }
            }
        };
        for c in &self.couplings {
            spring(&[(c.a, 1.0), (c.b, -1.0)], coupling(c));
        }
        for (i, &coefficient) in support.iter().enumerate() {
            spring(&[(self.supports.first_dof + i, 1.0)], coefficient);
        }
        for (index, m) in self.meshes.iter().enumerate() {
            let [p, w] = m.projections.as_deref().copied().unwrap_or([None, None]);
            let along = |projection: Option<Projection>| projection.map_or([1.0, 0.0], |p| p[0]);
            let (p, w) = (along(p), along(w));
            spring(
                &[
                    (m.pinion.angle, m.pinion_base_radius_m),
                    (m.wheel.angle, -m.wheel_base_radius_m),
                    (m.pinion.lateral, p[0]),
                    (m.pinion.vertical, p[1]),
                    (m.wheel.lateral, -w[0]),
                    (m.wheel.vertical, -w[1]),
                ],
                mesh(index),
            );
        }
        k
    }

    /// The model to run at `point`: the meshes in power flow loaded by their static mean force when
    /// its definition asks for loaded contact, every mesh's friction law at its pinion's speed.
    /// The static force comes from this model's static deflection under the mean torques.
    pub fn at_operating_point(&self, point: &OperatingPoint) -> Result<Self, ParameterError> {
        let speeds = self.nominal_velocities(point.engine_speed_rad_per_s)?;
        let inputs = Inputs {
            engine_torque_nm: point.engine_torque_nm,
            load_torque_nm: point.load_torque_nm,
            mesh_lead_s: 0.0,
        };
        let q = self.static_displacements(&speeds, inputs)?;
        let mut samples = vec![MeshSample::default(); self.meshes.len()];
        let mut scratch = vec![0.0; self.dof_count()];
        self.accelerations(&q, &speeds, inputs, &mut scratch, Some(&mut samples));
        let mut model = self.clone();
        let loaded = &self.driveline.loaded_meshes;
        for (i, (mesh, definition)) in model
            .meshes
            .iter_mut()
            .zip(&self.driveline.meshes)
            .enumerate()
        {
            let force_n = samples[i].force_n.max(0.0);
            let contact = match definition.contact {
                ContactModel::Instantaneous => MeshContact::Instantaneous { force_n },
                ContactModel::Loaded if loaded.contains(&i) => MeshContact::Loaded { force_n },
                _ => MeshContact::Unloaded,
            };
            mesh.conditions = MeshConditions {
                contact,
                friction: definition.friction_law,
                pinion_speed_rad_per_s: speeds[mesh.pinion.angle],
            };
            mesh.table = MeshPhaseTable::new(&mesh.stiffness, &mesh.conditions);
            mesh.pairs = matches!(contact, MeshContact::Instantaneous { .. })
                .then(|| PairContactTable::new(&mesh.stiffness, &mesh.conditions, mesh.backlash_m));
            mesh.static_force_n = samples[i].force_n;
        }
        Ok(model)
    }

    /// Mesh `index`'s static transmission error over one mesh period under the operating
    /// point's mean mesh force F: F/k(φ), the teeth's deflection along the line of action, at
    /// `points` phases from 0 \[m\]. Without micro-geometry the unloaded error is zero, so the
    /// loaded one is this deflection.
    pub fn static_transmission_error_m(&self, index: usize, points: usize) -> Vec<f64> {
        let m = &self.meshes[index];
        (0..points)
            .map(|i| {
                let phase = i as f64 / points as f64;
                m.static_force_n / m.table.state_at(phase).stiffness_n_per_m
            })
            .collect()
    }

    /// Mesh `index`'s transmission error at coordinates `q`: rb1·θ1 − rb2·θ2, what encoders on
    /// its two shafts measure, as a displacement along the line of action \[m\].
    pub fn transmission_error_m(&self, index: usize, q: &[f64]) -> f64 {
        let m = &self.meshes[index];
        m.pinion_base_radius_m * q[m.pinion.angle] - m.wheel_base_radius_m * q[m.wheel.angle]
    }

    /// Every coordinate's velocity at the nominal motion with the engine at
    /// `engine_speed_rad_per_s`: each body at its kinematic speed, no translation.
    pub fn nominal_velocities(
        &self,
        engine_speed_rad_per_s: f64,
    ) -> Result<Vec<f64>, ParameterError> {
        let mut v = vec![0.0; self.dof_count()];
        for (id, ratio) in self
            .driveline
            .nominal_speed_ratios()?
            .into_iter()
            .enumerate()
        {
            v[self.angle_dof(id)] = engine_speed_rad_per_s * ratio.expect("validated");
        }
        Ok(v)
    }

    /// The static deflected state at velocities `v` under `inputs`: displacements solving
    /// f(q) = 0 with the engine angle held at zero (Newton with a finite-difference Jacobian,
    /// the forces being piecewise linear in q). The engine's own equation is left out: what
    /// torque it still lacks (an idle drag) is the governor's to supply. Instantaneous contact
    /// starts from the state of its secant curves: at rest, with the teeth not yet touching, its
    /// meshes have no stiffness to start from.
    pub fn static_displacements(
        &self,
        v: &[f64],
        inputs: Inputs,
    ) -> Result<Vec<f64>, ParameterError> {
        if self.meshes.iter().any(|m| m.pairs.is_some()) {
            let mut secant = self.clone();
            for m in &mut secant.meshes {
                m.pairs = None;
            }
            let start = secant.static_displacements(v, inputs)?;
            // At phase 0, a node of both tables, the pairs give the secant's force: its state is
            // already the static one. Newton only polishes it, and cannot where a mesh carries
            // no force at all (an idle gear without drag floats in its backlash, and the state
            // with its teeth just touching is as static as any).
            return Ok(self
                .static_displacements_from(start.clone(), v, inputs)
                .unwrap_or(start));
        }
        self.static_displacements_from(vec![0.0; self.dof_count()], v, inputs)
    }

    /// Newton's iterations of [`Self::static_displacements`] from `q`.
    fn static_displacements_from(
        &self,
        mut q: Vec<f64>,
        v: &[f64],
        inputs: Inputs,
    ) -> Result<Vec<f64>, ParameterError> {
        let n = self.dof_count();
        let pinned = self.angle_dof(self.driveline.engine);
        let free: Vec<usize> = (0..n).filter(|&i| i != pinned).collect();
        let mut f0 = vec![0.0; n];
        let mut f1 = vec![0.0; n];
        for _ in 0..4 {
            self.forces(&q, v, inputs, &mut f0);
            let mut jacobian = DMatrix::zeros(free.len(), free.len());
            for (col, &j) in free.iter().enumerate() {
                let h = 1e-9;
                q[j] += h;
                self.forces(&q, v, inputs, &mut f1);
                q[j] -= h;
                for (row, &i) in free.iter().enumerate() {
                    jacobian[(row, col)] = (f1[i] - f0[i]) / h;
                }
            }
            let rhs = DVector::from_iterator(free.len(), free.iter().map(|&i| -f0[i]));
            let step = jacobian.lu().solve(&rhs).ok_or_else(|| {
                ParameterError::new("driveline", "the static stiffness matrix is singular")
            })?;
            for (k, &j) in free.iter().enumerate() {
                q[j] += step[k];
            }
            if step.amax() < 1e-15 {
                break;
            }
        }
        Ok(q)
    }

    /// Mesh frequency of mesh `index` when the engine turns at `engine_speed_rad_per_s` \[Hz\].
    pub fn mesh_frequency_hz(&self, index: usize, engine_speed_rad_per_s: f64) -> f64 {
        let pinion = self.driveline.meshes[index].pinion;
        let ratio =
            self.driveline.nominal_speed_ratios().expect("validated")[pinion].expect("validated");
        self.meshes[index].pinion_teeth * engine_speed_rad_per_s * ratio / TAU
    }

    /// Jumps of every mesh's k(φ) or friction direction per second with the engine at
    /// `engine_speed_rad_per_s`: each costs the integrator one extra step, which makes a mode's
    /// cost grow with its speed.
    pub fn mesh_jumps_per_s(&self, engine_speed_rad_per_s: f64) -> f64 {
        self.meshes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                m.table.jump_phases().len() as f64
                    * self.mesh_frequency_hz(i, engine_speed_rad_per_s)
            })
            .sum()
    }

    /// Accelerations `acc` = M⁻¹·f(q, q̇) under `inputs`; when `meshes` is given, the state of
    /// every mesh is written into it. Inlined into the integrator, four times per step, whichever
    /// codegen unit the two land in.
    #[inline]
    pub fn accelerations(
        &self,
        q: &[f64],
        v: &[f64],
        inputs: Inputs,
        acc: &mut [f64],
        mut meshes: Option<&mut [MeshSample]>,
    ) {
        acc.fill(0.0);
        let engine = self.body_dofs[self.driveline.engine];
        let load = self.body_dofs[self.driveline.load];
        acc[engine] += inputs.engine_torque_nm;
        acc[load] -= inputs.load_torque_nm;
        for c in &self.couplings {
            let f = c.stiffness * (q[c.a] - q[c.b]) + c.damping * (v[c.a] - v[c.b]);
            acc[c.a] -= f;
            acc[c.b] += f;
        }
        let s = &self.supports;
        let block = s.first_dof..s.first_dof + s.stiffness.len();
        for (((a, &x), &dx), (&k, &c)) in acc[block.clone()]
            .iter_mut()
            .zip(&q[block.clone()])
            .zip(&v[block])
            .zip(s.stiffness.iter().zip(&s.damping))
        {
            *a -= k * x + c * dx;
        }
        for &(dof, torque) in &self.drags {
            acc[dof] -= torque.copysign(v[dof]);
        }
        for (i, m) in self.meshes.iter().enumerate() {
            if m.projections.is_some() {
                continue;
            }
            let (p, w) = (m.pinion, m.wheel);
            // A mesh that is both its gears' first has no phase offset.
            let phase = m.phase_per_rad * (q[p.angle] + inputs.mesh_lead_s * v[p.angle]);
            let forces = m.force(phase, m.in_line_displacement(q), m.in_line_displacement(v));
            forces.add_to_angles(acc, m);
            acc[p.lateral] -= forces.force;
            acc[w.lateral] += forces.force;
            acc[p.vertical] += forces.friction;
            acc[w.vertical] -= forces.friction;
            if let Some(out) = meshes.as_deref_mut() {
                let speeds = [v[p.angle], v[w.angle], v[p.vertical] - v[w.vertical]];
                out[i] = MeshSample::of(phase, &forces, speeds);
            }
        }
        if self.with_idlers {
            self.add_idler_mesh_forces(q, v, inputs, acc, meshes);
        }
        for (a, inv_m) in acc.iter_mut().zip(&self.inverse_mass) {
            *a *= inv_m;
        }
    }

    /// The part of [`Self::accelerations`] for the meshes an idler's frame projects (before
    /// the division by the masses). Out of line: a train without idlers, whose evaluation is
    /// inlined into the integrator, never calls it, and its code stays near what it was before
    /// there were idlers (the simulation of one 17-DOF mode: 7 % more instructions than then with
    /// this path in the loop, 3 % with it here).
    #[inline(never)]
    fn add_idler_mesh_forces(
        &self,
        q: &[f64],
        v: &[f64],
        inputs: Inputs,
        acc: &mut [f64],
        mut meshes: Option<&mut [MeshSample]>,
    ) {
        for (i, m) in self.meshes.iter().enumerate() {
            let Some(projections) = &m.projections else {
                continue;
            };
            let (p, w) = (m.pinion, m.wheel);
            let [pp, wp] = **projections;
            let phase = m.phase(q[p.angle] + inputs.mesh_lead_s * v[p.angle]);
            let forces = m.force(
                phase,
                m.projected_displacement(q, projections),
                m.projected_displacement(v, projections),
            );
            forces.add_to_angles(acc, m);
            add_projected(acc, p, pp, 0, -forces.force);
            add_projected(acc, w, wp, 0, forces.force);
            add_projected(acc, p, pp, 1, forces.friction);
            add_projected(acc, w, wp, 1, -forces.friction);
            if let Some(out) = meshes.as_deref_mut() {
                let sliding = projected(v, p, pp, 1) - projected(v, w, wp, 1);
                out[i] = MeshSample::of(phase, &forces, [v[p.angle], v[w.angle], sliding]);
            }
        }
    }

    /// Deflection of mesh `index` along the line of action, rb1·θ1 − rb2·θ2 + x1 − x2 \[m\].
    pub fn mesh_deflection_m(&self, index: usize, q: &[f64]) -> f64 {
        self.meshes[index].relative_displacement(q)
    }

    /// Time until the next jump of a mesh stiffness or friction direction, extrapolating the
    /// pinion angles linearly from `q` and `v` with the phases read `lead_s` ahead (as
    /// [`Inputs::mesh_lead_s`]) \[s\]; `None` when no pinion with a jumping table turns forward.
    /// The integrator ends its steps here, so that no step straddles a jump: RK4 across a jump is
    /// only first-order accurate.
    pub fn time_to_next_mesh_jump_s(&self, q: &[f64], v: &[f64], lead_s: f64) -> Option<f64> {
        let mut soonest: Option<f64> = None;
        for m in &self.meshes {
            let rate = m.phase_per_rad * v[m.pinion.angle];
            if rate <= 0.0 || m.table.jump_phases().is_empty() {
                continue;
            }
            let phase = m.phase(q[m.pinion.angle] + lead_s * v[m.pinion.angle]);
            let frac = fractional_part(phase);
            let ahead = m
                .table
                .jump_phases()
                .iter()
                .map(|&d| {
                    if d > frac + 1e-12 {
                        d - frac
                    } else {
                        d + 1.0 - frac
                    }
                })
                .fold(f64::INFINITY, f64::min);
            let tau = ahead / rate;
            soonest = Some(soonest.map_or(tau, |s: f64| s.min(tau)));
        }
        soonest
    }

    /// The energy the network stores at `q`, `v`: kinetic, in the couplings and supports, and in
    /// the meshes at their present stiffness \[J\]; with the stiffness and deflection of each mesh.
    #[cfg(test)]
    pub(crate) fn stored_energy_j(&self, q: &[f64], v: &[f64]) -> (f64, Vec<(f64, f64)>) {
        let kinetic: f64 = v
            .iter()
            .zip(&self.inverse_mass)
            .map(|(v, inv_m)| 0.5 * v * v / inv_m)
            .sum();
        let couplings: f64 = self
            .couplings
            .iter()
            .map(|c| 0.5 * c.stiffness * (q[c.a] - q[c.b]).powi(2))
            .sum();
        let s = &self.supports;
        let supports: f64 = s
            .stiffness
            .iter()
            .zip(&q[s.first_dof..])
            .map(|(k, x)| 0.5 * k * x * x)
            .sum();
        let meshes: Vec<(f64, f64)> = self
            .meshes
            .iter()
            .map(|m| {
                let k = m
                    .table
                    .state_at(m.phase(q[m.pinion.angle]))
                    .stiffness_n_per_m;
                (k, m.relative_displacement(q))
            })
            .collect();
        let mesh_energy: f64 = meshes.iter().map(|(k, d)| 0.5 * k * d * d).sum();
        (kinetic + couplings + supports + mesh_energy, meshes)
    }

    /// The power flows at `q`, `v` under `inputs` \[W\]: (engine in, load out, dissipated by every
    /// damper and drag, done by the tooth friction on the gears).
    #[cfg(test)]
    pub(crate) fn power_flows_w(&self, q: &[f64], v: &[f64], inputs: Inputs) -> [f64; 4] {
        let engine = inputs.engine_torque_nm * v[self.body_dofs[self.driveline.engine]];
        let load = inputs.load_torque_nm * v[self.body_dofs[self.driveline.load]];
        let mut dissipated: f64 = self
            .couplings
            .iter()
            .map(|c| c.damping * (v[c.a] - v[c.b]).powi(2))
            .sum();
        let s = &self.supports;
        dissipated += s
            .damping
            .iter()
            .zip(&v[s.first_dof..])
            .map(|(c, x)| c * x * x)
            .sum::<f64>();
        dissipated += self
            .drags
            .iter()
            .map(|&(dof, torque)| torque * v[dof].abs())
            .sum::<f64>();
        let mut friction = 0.0;
        for m in &self.meshes {
            let state = m.table.state_at(m.phase(q[m.pinion.angle]));
            let k = state.stiffness_n_per_m;
            let rate = m.relative_displacement(v);
            let c = m.damping_per_sqrt_stiffness * k.sqrt();
            dissipated += c * rate * rate;
            let force = k * m.relative_displacement(q) + c * rate;
            let mu_force = m.friction_coefficient * force;
            let friction_force = mu_force * state.friction_direction;
            // The moments of the sliding force at the contact points: s from the pinion's
            // tangent point, T1T2 − s from the wheel's, which turns the other way.
            let pinion_moment = mu_force * state.friction_arm_m;
            let wheel_moment = -mu_force
                * (m.line_of_action_length_m * state.friction_direction - state.friction_arm_m);
            friction += friction_force * m.relative_sliding(v)
                + pinion_moment * v[m.pinion.angle]
                + wheel_moment * v[m.wheel.angle];
        }
        [engine, load, dissipated, friction]
    }

    /// Generalised forces (not divided by mass) at rest relative to the nominal motion, for the
    /// static solution.
    pub(crate) fn forces(&self, q: &[f64], v: &[f64], inputs: Inputs, out: &mut [f64]) {
        self.accelerations(q, v, inputs, out, None);
        for (f, inv_m) in out.iter_mut().zip(&self.inverse_mass) {
            *f /= inv_m;
        }
    }
}
