//! A gearbox as a network with its gear positions ([`DrivelineNetwork`]): every body, coupling and
//! mesh it has, and for each named position which shiftable couplings and meshes (a sliding
//! sleeve, a dog clutch, a sliding gear) are engaged and which bodies drag. A position's
//! [`Driveline`] is what the dynamics runs; building it finds the position's power path from the
//! engine to the load and refuses a position without one, or with two that lock the train.

use crate::dynamics::driveline::{
    Body, BodyId, DragTorque, Driveline, GearMeshDefinition, RadialCoupling, TorsionalCoupling,
};
use crate::dynamics::gear::GearMaterial;
use crate::dynamics::placement::PlacementPart;

/// The radial part of a coupling between two gears: the centring of a splined sleeve in the gear
/// it engages, acting alike on x and y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RadialStiffness {
    /// Radial stiffness \[N/m\].
    pub stiffness_n_per_m: f64,
    /// Radial damping \[N·s/m\].
    pub damping_n_s_per_m: f64,
}

/// A torsional spring-damper between two bodies (clutch, shaft, spline, coupling), with a radial
/// part where it centres one gear in another.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// The user's id, for example `clutch`.
    pub name: String,
    /// The bodies it joins; the torque is `k·(θa − θb) + c·(ωa − ωb)`.
    pub bodies: (BodyId, BodyId),
    /// Torsional stiffness \[N·m/rad\].
    pub stiffness_nm_per_rad: f64,
    /// Torsional damping \[N·m·s/rad\].
    pub damping_nm_s_per_rad: f64,
    /// The radial centring, for a coupling of two gears.
    pub radial: Option<RadialStiffness>,
}

/// A shiftable element a gear position engages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Element {
    /// [`DrivelineNetwork::couplings`]`[i]`.
    Coupling(usize),
    /// [`DrivelineNetwork::meshes`]`[i]`.
    Mesh(usize),
}

/// One gear position: a named power path.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPositionDefinition {
    /// The user's id, which drive modes name, for example `pto1000`.
    pub id: String,
    /// The shiftable couplings and meshes it engages; every element that no position names is
    /// always engaged.
    pub engaged: Vec<Element>,
    /// The drags in this position: an idle gear's churning and bearing losses.
    pub drags: Vec<DragTorque>,
}

/// What in a network a [`NetworkError`] is about, for the file's line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NetworkPart {
    /// [`DrivelineNetwork::bodies`]`[i]`.
    Body(usize),
    /// [`DrivelineNetwork::couplings`]`[i]`.
    Coupling(usize),
    /// [`DrivelineNetwork::meshes`]`[i]`.
    Mesh(usize),
    /// [`DrivelineNetwork::positions`]`[i]`.
    Position(usize),
}

/// A network that cannot run: which part, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct NetworkError {
    /// The part at fault.
    pub part: NetworkPart,
    /// What is wrong and what would do.
    pub message: String,
}

/// A driveline network with its gear positions.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivelineNetwork {
    /// Name, for example `shao2022`.
    pub name: String,
    /// Material of every gear.
    pub material: GearMaterial,
    /// The bodies: rotors and gears, in the order of their coordinates.
    pub bodies: Vec<Body>,
    /// Couplings, always engaged unless a position names them.
    pub couplings: Vec<Coupling>,
    /// Meshes, always in mesh unless a position names them.
    pub meshes: Vec<GearMeshDefinition>,
    /// The body the engine torque acts on.
    pub engine: BodyId,
    /// The body the load torque acts on.
    pub load: BodyId,
    /// The gear positions, at least one.
    pub positions: Vec<GearPositionDefinition>,
}

impl DrivelineNetwork {
    /// Index of the position `id`.
    pub fn position(&self, id: &str) -> Option<usize> {
        self.positions.iter().position(|p| p.id == id)
    }

    fn shiftable(&self, element: Element) -> bool {
        self.positions.iter().any(|p| p.engaged.contains(&element))
    }

    fn engaged(&self, position: usize, element: Element) -> bool {
        !self.shiftable(element) || self.positions[position].engaged.contains(&element)
    }

    /// Check what holds in every position: each mesh joins two gears that do not turn together,
    /// each radial coupling two gears, each rotor has an inertia and each body something joining
    /// it.
    pub fn check(&self) -> Result<(), NetworkError> {
        let error = |part, message: String| Err(NetworkError { part, message });
        if self.positions.is_empty() {
            return error(
                NetworkPart::Position(0),
                "expected at least one gear position".into(),
            );
        }
        for (i, body) in self.bodies.iter().enumerate() {
            let joined = self
                .couplings
                .iter()
                .any(|c| c.bodies.0 == i || c.bodies.1 == i)
                || self.meshes.iter().any(|m| m.pinion == i || m.wheel == i);
            if !joined {
                return error(
                    NetworkPart::Body(i),
                    format!(
                        "{} is joined to nothing: no coupling or mesh names it",
                        body.name
                    ),
                );
            }
            if body.gear.is_none() && !(body.inertia_kg_m2.is_finite() && body.inertia_kg_m2 > 0.0)
            {
                return error(
                    NetworkPart::Body(i),
                    format!(
                        "{} has no inertia: a rotor without teeth needs `inertia_kg_m2` greater \
                         than zero",
                        body.name
                    ),
                );
            }
        }
        for (i, c) in self.couplings.iter().enumerate() {
            if c.bodies.0 == c.bodies.1 {
                return error(
                    NetworkPart::Coupling(i),
                    format!(
                        "{} joins {} to itself",
                        c.name, self.bodies[c.bodies.0].name
                    ),
                );
            }
            if c.radial.is_some() {
                for b in [c.bodies.0, c.bodies.1] {
                    if self.bodies[b].gear.is_none() {
                        return error(
                            NetworkPart::Coupling(i),
                            format!(
                                "{} has a radial stiffness, but {} is not a gear: only gears \
                                 translate",
                                c.name, self.bodies[b].name
                            ),
                        );
                    }
                }
            }
        }
        for (i, m) in self.meshes.iter().enumerate() {
            for b in [m.pinion, m.wheel] {
                if self.bodies[b].gear.is_none() {
                    return error(
                        NetworkPart::Mesh(i),
                        format!(
                            "{} names {}, which is a body without teeth; a mesh joins two gears",
                            m.name, self.bodies[b].name
                        ),
                    );
                }
            }
            let (a, b) = (m.pinion, m.wheel);
            if a == b {
                return error(
                    NetworkPart::Mesh(i),
                    format!("{} meshes {} with itself", m.name, self.bodies[a].name),
                );
            }
            if let Some(c) = self.couplings.iter().enumerate().find(|(j, c)| {
                !self.shiftable(Element::Coupling(*j)) && (c.bodies == (a, b) || c.bodies == (b, a))
            }) {
                return error(
                    NetworkPart::Mesh(i),
                    format!(
                        "{} meshes {} with {}, which turn together on one shaft (coupling {} \
                         joins them); a mesh joins gears on two shafts",
                        m.name, self.bodies[a].name, self.bodies[b].name, c.1.name
                    ),
                );
            }
        }
        for i in 0..self.positions.len() {
            self.driveline(i)?;
        }
        Ok(())
    }

    /// The driveline of position `position`: its engaged couplings and meshes, its drags, the
    /// meshes on its power path from the engine to the load as the loaded ones.
    pub fn driveline(&self, position: usize) -> Result<Driveline, NetworkError> {
        let p = &self.positions[position];
        let error = |message: String| NetworkError {
            part: NetworkPart::Position(position),
            message,
        };
        let engaged_couplings: Vec<usize> = (0..self.couplings.len())
            .filter(|&i| self.engaged(position, Element::Coupling(i)))
            .collect();
        let couplings: Vec<&Coupling> = engaged_couplings
            .iter()
            .map(|&i| &self.couplings[i])
            .collect();
        let meshes: Vec<usize> = (0..self.meshes.len())
            .filter(|&i| self.engaged(position, Element::Mesh(i)))
            .collect();
        let mut driveline = Driveline {
            name: format!("{} ({})", self.name, p.id),
            material: self.material,
            bodies: self.bodies.clone(),
            torsional_couplings: couplings
                .iter()
                .map(|c| TorsionalCoupling {
                    name: c.name.clone(),
                    bodies: c.bodies,
                    stiffness_nm_per_rad: c.stiffness_nm_per_rad,
                    damping_nm_s_per_rad: c.damping_nm_s_per_rad,
                })
                .collect(),
            radial_couplings: couplings
                .iter()
                .filter_map(|c| {
                    c.radial.map(|r| RadialCoupling {
                        name: c.name.clone(),
                        bodies: c.bodies,
                        stiffness_n_per_m: r.stiffness_n_per_m,
                        damping_n_s_per_m: r.damping_n_s_per_m,
                    })
                })
                .collect(),
            meshes: meshes.iter().map(|&m| self.meshes[m].clone()).collect(),
            drags: p.drags.clone(),
            engine: self.engine,
            load: self.load,
            // Set below, once the power path is known; the kinematics do not read it.
            loaded_meshes: Vec::new(),
        };
        let speeds = driveline
            .nominal_speed_ratios()
            .map_err(|e| error(format!("position {}: {}", p.id, e.reason)))?;
        let loaded = self.power_path_meshes(&couplings, &meshes);
        if loaded.is_empty() {
            let message = if self.reachable(&couplings, &meshes, self.engine, None)[self.load] {
                format!(
                    "position {} drives {} (the load) from {} (the engine) through couplings \
                     alone: no mesh carries its power, so there is no gear to rate",
                    p.id, self.bodies[self.load].name, self.bodies[self.engine].name
                )
            } else {
                format!(
                    "position {} has no power path: no chain of engaged couplings and meshes \
                     leads from {} (the engine) to {} (the load)",
                    p.id, self.bodies[self.engine].name, self.bodies[self.load].name
                )
            };
            return Err(error(message));
        }
        if let Some(i) = speeds.iter().position(Option::is_none) {
            return Err(error(format!(
                "in position {}, {} is joined to nothing that turns: engage a coupling or mesh \
                 to it, or leave it out",
                p.id, self.bodies[i].name
            )));
        }
        for &m in &loaded {
            let (pinion, wheel) = (self.meshes[m].pinion, self.meshes[m].wheel);
            if self.nearer_to_engine(&couplings, &meshes, wheel, pinion) {
                return Err(NetworkError {
                    part: NetworkPart::Mesh(m),
                    message: format!(
                        "in position {}, {} drives {}: list the driving gear first in the mesh's \
                         `gears`",
                        p.id, self.bodies[wheel].name, self.bodies[pinion].name
                    ),
                });
            }
        }
        // From the engine to the load: each loaded mesh's driving gear is nearer the engine than
        // the next one's.
        let mut ordered = loaded;
        let hops = self.hops_from_engine(&couplings, &meshes);
        ordered.sort_by_key(|&m| hops[self.meshes[m].pinion]);
        driveline.loaded_meshes = ordered
            .iter()
            .map(|&l| {
                meshes
                    .iter()
                    .position(|&m| m == l)
                    .expect("the power path runs through engaged meshes")
            })
            .collect();
        driveline.placements().map_err(|e| {
            let radial: Vec<usize> = engaged_couplings
                .iter()
                .copied()
                .filter(|&i| self.couplings[i].radial.is_some())
                .collect();
            NetworkError {
                part: match e.part {
                    PlacementPart::Mesh(i) => NetworkPart::Mesh(meshes[i]),
                    PlacementPart::RadialCoupling(j) => NetworkPart::Coupling(radial[j]),
                    PlacementPart::Driveline => NetworkPart::Position(position),
                },
                message: format!("in position {}, {}", p.id, e.error.reason),
            }
        })?;
        Ok(driveline)
    }

    /// The meshes on a path from the engine to the load through the engaged elements: those whose
    /// removal the power cannot go around. A mesh on a branch that ends in an idle gear is not
    /// among them.
    fn power_path_meshes(&self, couplings: &[&Coupling], meshes: &[usize]) -> Vec<usize> {
        // With the mesh's own edge left out, one of its gears reaches the engine without passing
        // the other, and the other reaches the load without passing the first.
        meshes
            .iter()
            .copied()
            .filter(|&m| {
                let mesh = &self.meshes[m];
                let (a, b) = (mesh.pinion, mesh.wheel);
                let others: Vec<usize> = meshes.iter().copied().filter(|&x| x != m).collect();
                let reach =
                    |from, to, avoid| self.reachable(couplings, &others, from, Some(avoid))[to];
                (reach(self.engine, a, b) && reach(b, self.load, a))
                    || (reach(self.engine, b, a) && reach(a, self.load, b))
            })
            .collect()
    }

    /// Whether `a` is on the engine's side of `b` in a power path: the engine reaches `a`
    /// without passing `b`, and not `b` without passing `a`.
    fn nearer_to_engine(
        &self,
        couplings: &[&Coupling],
        meshes: &[usize],
        a: BodyId,
        b: BodyId,
    ) -> bool {
        let others: Vec<usize> = meshes
            .iter()
            .copied()
            .filter(|&m| {
                let mesh = &self.meshes[m];
                !((mesh.pinion == a && mesh.wheel == b) || (mesh.pinion == b && mesh.wheel == a))
            })
            .collect();
        self.reachable(couplings, &others, self.engine, Some(b))[a]
            && !self.reachable(couplings, &others, self.engine, Some(a))[b]
    }

    /// Every body's distance from the engine in couplings and meshes passed.
    fn hops_from_engine(&self, couplings: &[&Coupling], meshes: &[usize]) -> Vec<usize> {
        let mut edges: Vec<(BodyId, BodyId)> = couplings.iter().map(|c| c.bodies).collect();
        edges.extend(
            meshes
                .iter()
                .map(|&m| (self.meshes[m].pinion, self.meshes[m].wheel)),
        );
        let mut hops = vec![usize::MAX; self.bodies.len()];
        hops[self.engine] = 0;
        let mut frontier = vec![self.engine];
        while !frontier.is_empty() {
            let mut next = Vec::new();
            for &at in &frontier {
                for &(a, b) in &edges {
                    let other = if a == at {
                        b
                    } else if b == at {
                        a
                    } else {
                        continue;
                    };
                    if hops[other] == usize::MAX {
                        hops[other] = hops[at] + 1;
                        next.push(other);
                    }
                }
            }
            frontier = next;
        }
        hops
    }

    /// The bodies `from` reaches through `couplings` and `meshes` without entering `avoid`.
    fn reachable(
        &self,
        couplings: &[&Coupling],
        meshes: &[usize],
        from: BodyId,
        avoid: Option<BodyId>,
    ) -> Vec<bool> {
        let mut edges: Vec<(BodyId, BodyId)> = couplings.iter().map(|c| c.bodies).collect();
        edges.extend(
            meshes
                .iter()
                .map(|&m| (self.meshes[m].pinion, self.meshes[m].wheel)),
        );
        let mut seen = vec![false; self.bodies.len()];
        if Some(from) == avoid {
            return seen;
        }
        seen[from] = true;
        let mut stack = vec![from];
        while let Some(at) = stack.pop() {
            for &(a, b) in &edges {
                let next = if a == at {
                    b
                } else if b == at {
                    a
                } else {
                    continue;
                };
                if !seen[next] && Some(next) != avoid {
                    seen[next] = true;
                    stack.push(next);
                }
            }
        }
        seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::shao2022::{Position, Shao2022Parameters};

    fn paper() -> DrivelineNetwork {
        Shao2022Parameters::default().network()
    }

    fn refused(network: &DrivelineNetwork) -> NetworkError {
        network.check().expect_err("a network that cannot run")
    }

    #[test]
    fn each_position_loads_the_mesh_on_its_power_path_and_the_other_idles() {
        let network = paper();
        network.check().unwrap();
        for (position, loaded, idle) in [
            (Position::Pto540, "1-3", "gear4"),
            (Position::Pto1000, "2-4", "gear3"),
        ] {
            let d = network
                .driveline(network.position(position.id()).unwrap())
                .unwrap();
            assert_eq!(d.loaded_meshes.len(), 1);
            assert_eq!(d.meshes[d.loaded_meshes[0]].name, loaded);
            assert_eq!(d.bodies[d.drags[0].body].name, idle);
            // Both meshes stay in mesh, one sleeve is engaged.
            assert_eq!(
                (
                    d.meshes.len(),
                    d.torsional_couplings.len(),
                    d.radial_couplings.len()
                ),
                (2, 4, 1)
            );
        }
    }

    #[test]
    fn a_position_without_a_power_path_or_with_two_that_lock_is_refused() {
        // Neutral: neither sleeve in.
        let mut network = paper();
        network.positions.push(GearPositionDefinition {
            id: "neutral".into(),
            engaged: Vec::new(),
            drags: Vec::new(),
        });
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Position(2));
        assert!(e.message.contains("no power path"), "{e}");
        // Both sleeves in: gear 5 would turn at 18/66 and at 22/41 of the engine's speed.
        let mut network = paper();
        network.positions[1].engaged = vec![Element::Coupling(2), Element::Coupling(3)];
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Position(1));
        assert!(e.message.contains("locks the train"), "{e}");
        // A direct drive, gear 1 coupled straight to the load: no mesh to rate.
        let mut network = paper();
        network.couplings.push(Coupling {
            name: "direct".into(),
            bodies: (1, 6),
            stiffness_nm_per_rad: 1e5,
            damping_nm_s_per_rad: 1.0,
            radial: None,
        });
        network.positions.push(GearPositionDefinition {
            id: "direct".into(),
            engaged: vec![Element::Coupling(5)],
            drags: Vec::new(),
        });
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Position(2));
        assert!(e.message.contains("through couplings alone"), "{e}");
    }

    #[test]
    fn a_mesh_on_one_shaft_a_loose_body_and_a_driven_gear_listed_first_are_refused() {
        let mut network = paper();
        let mut mesh = network.meshes[0].clone();
        mesh.wheel = 2;
        network.meshes.push(mesh);
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Mesh(2));
        assert!(e.message.contains("turn together"), "{e}");

        let mut network = paper();
        network.bodies.push(Body {
            name: "flywheel".into(),
            inertia_kg_m2: 1.0,
            gear: None,
        });
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Body(7));
        assert!(e.message.contains("joined to nothing"), "{e}");

        let mut network = paper();
        let m = &mut network.meshes[0];
        (m.pinion, m.wheel) = (m.wheel, m.pinion);
        let e = refused(&network);
        assert_eq!(e.part, NetworkPart::Mesh(0));
        assert!(e.message.contains("gear1 drives gear3"), "{e}");
    }
}
