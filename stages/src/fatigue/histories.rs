//! What a drive mode rates ([`StressHistories`]): the root of every gear its loaded meshes turn
//! and each flank they work on, each a [`StressHistory`] with the meshes that stress it
//! ([`MeshFeed`]); and the merge of two meshes' samples into the history of an idler's root
//! ([`HistoryMerge`]), whose teeth one mesh bends one way and the other the other way.

use crate::dynamics::driveline::{Driveline, ParameterError};
use crate::dynamics::placement::Flank;
use crate::dynamics::signal::{Quantity, Signal};
use crate::fatigue::tooth_stress::ToothSample;
use crate::fatigue::vocabulary::{FailureMode, GearRole};

/// The flanks that load a history: one, or both (an idler's root).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum LoadedFlanks {
    /// One flank.
    One(Flank),
    /// Both: the root bends one way in one mesh and the other way in the next.
    Both,
}

impl LoadedFlanks {
    /// `leading`, `trailing` or `both`, as the tables write it.
    pub fn name(self) -> &'static str {
        match self {
            LoadedFlanks::One(flank) => flank.name(),
            LoadedFlanks::Both => "both",
        }
    }
}

/// One stress history a drive mode rates: a gear's root, or one flank of a gear.
#[derive(Debug, Clone, PartialEq)]
pub struct StressHistory {
    /// The gear's index among the driveline's bodies.
    pub body: usize,
    /// The gear, by its id.
    pub gear: String,
    /// Root bending or flank contact.
    pub failure: FailureMode,
    /// The loaded meshes whose pairs stress it, by their place among the mode's loaded meshes:
    /// one; two for an idler's root. The first rates it.
    pub meshes: Vec<usize>,
    /// The gear's role in the first of `meshes`: which gear of that pair ISO 6336 rates.
    pub role: GearRole,
    /// Teeth of the gear.
    pub teeth: u32,
    /// The flank or flanks its stresses come from.
    pub flanks: LoadedFlanks,
    /// The signal it is recorded and written as.
    pub signal: Signal,
}

impl StressHistory {
    /// Whether the root bends both ways (ISO 6336-3's alternating bending).
    pub fn reversed(&self) -> bool {
        self.failure == FailureMode::Bending && self.flanks == LoadedFlanks::Both
    }
}

/// Where the stresses of one gear of a loaded mesh go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideFeed {
    /// The history of its root.
    pub bending: u32,
    /// +1, or −1 on the flank opposite the one its first loaded mesh works on: the fillet that
    /// mesh stretches, this one compresses.
    pub bending_sign: f64,
    /// The history of the flank this mesh loads.
    pub contact: u32,
    /// Its tooth in contact is `(entered + tooth_offset) mod z`
    /// ([`crate::dynamics::placement::MeshSide::tooth_offset`]).
    pub tooth_offset: i64,
}

/// Where the stresses of one loaded mesh go: its pinion's and its wheel's, and the phase the
/// mesh runs at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshFeed {
    /// The driving gear.
    pub pinion: SideFeed,
    /// The driven gear.
    pub wheel: SideFeed,
    /// What the mesh phase adds to z1·θ1/2π, in mesh periods.
    pub phase_offset: f64,
}

impl MeshFeed {
    /// The feed of a mode's only loaded mesh: pinion bending, pinion contact, wheel bending,
    /// wheel contact, at phase 0.
    pub const ALONE: MeshFeed = MeshFeed {
        pinion: SideFeed {
            bending: 0,
            bending_sign: 1.0,
            contact: 1,
            tooth_offset: 0,
        },
        wheel: SideFeed {
            bending: 2,
            bending_sign: 1.0,
            contact: 3,
            tooth_offset: 0,
        },
        phase_offset: 0.0,
    };

    /// The side of `role`.
    pub fn side(&self, role: GearRole) -> &SideFeed {
        match role {
            GearRole::Pinion => &self.pinion,
            GearRole::Wheel => &self.wheel,
        }
    }
}

/// One loaded mesh of a gear: its place among the mode's loaded meshes, the gear's role and
/// flank there, and its tooth offset.
type GearLoad = (usize, GearRole, Flank, i64);

/// Every history of a drive mode and what feeds it.
#[derive(Debug, Clone, PartialEq)]
pub struct StressHistories {
    /// Gear by gear from the engine to the load, each gear's root first, then its flanks: for one
    /// loaded mesh, pinion bending, pinion contact, wheel bending, wheel contact.
    pub histories: Vec<StressHistory>,
    /// One per loaded mesh, in the order of [`Driveline::loaded_meshes`].
    pub feeds: Vec<MeshFeed>,
}

impl StressHistories {
    /// The histories of `driveline`'s loaded meshes.
    pub fn of(driveline: &Driveline) -> Result<Self, ParameterError> {
        let placements = driveline.placements()?;
        // Each gear on the path, in path order, with the loaded meshes it is in.
        let mut gears: Vec<(usize, Vec<GearLoad>)> = Vec::new();
        for (k, &m) in driveline.loaded_meshes.iter().enumerate() {
            let mesh = &driveline.meshes[m];
            let placement = &placements[m];
            for (body, role, side) in [
                (mesh.pinion, GearRole::Pinion, placement.pinion),
                (mesh.wheel, GearRole::Wheel, placement.wheel),
            ] {
                let load = (k, role, side.flank, side.tooth_offset);
                match gears.iter_mut().find(|(b, _)| *b == body) {
                    Some((_, loads)) => loads.push(load),
                    None => gears.push((body, vec![load])),
                }
            }
        }
        let mut histories = Vec::new();
        let mut sides: Vec<Vec<Option<SideFeed>>> =
            vec![vec![None; 2]; driveline.loaded_meshes.len()];
        for (body, loads) in &gears {
            let gear = driveline.bodies[*body].name.clone();
            let teeth = driveline.gear(*body, "loaded_meshes")?.geometry.teeth;
            let first_flank = loads[0].2;
            let both = loads.iter().any(|l| l.2 != first_flank);
            let bending = histories.len() as u32;
            histories.push(StressHistory {
                body: *body,
                gear: gear.clone(),
                failure: FailureMode::Bending,
                meshes: loads.iter().map(|l| l.0).collect(),
                role: loads[0].1,
                teeth,
                flanks: if both {
                    LoadedFlanks::Both
                } else {
                    LoadedFlanks::One(first_flank)
                },
                signal: Signal::body(&gear, Quantity::BendingStress),
            });
            for &(k, role, flank, tooth_offset) in loads {
                let contact = histories.len() as u32;
                histories.push(StressHistory {
                    body: *body,
                    gear: gear.clone(),
                    failure: FailureMode::Contact,
                    meshes: vec![k],
                    role,
                    teeth,
                    flanks: LoadedFlanks::One(flank),
                    signal: if both {
                        Signal::flank(&gear, flank)
                    } else {
                        Signal::body(&gear, Quantity::ContactStress)
                    },
                });
                sides[k][role as usize] = Some(SideFeed {
                    bending,
                    bending_sign: if flank == first_flank { 1.0 } else { -1.0 },
                    contact,
                    tooth_offset,
                });
            }
        }
        let feeds = driveline
            .loaded_meshes
            .iter()
            .zip(&sides)
            .map(|(&m, side)| MeshFeed {
                pinion: side[0].expect("every loaded mesh has a pinion"),
                wheel: side[1].expect("every loaded mesh has a wheel"),
                phase_offset: placements[m].phase_offset,
            })
            .collect();
        Ok(Self { histories, feeds })
    }

    /// Whether some history is fed by two meshes, so that the meshes' samples need a
    /// [`HistoryMerge`].
    pub fn merged(&self) -> bool {
        self.histories.iter().any(|h| h.meshes.len() > 1)
    }
}

/// The samples of several loaded meshes merged into each history's own, in time order: where two
/// meshes feed one history (an idler's root), each sample is the sum of both meshes' latest
/// contributions to the tooth, one sample per tooth and instant.
#[derive(Debug, Clone)]
pub struct HistoryMerge {
    /// Per history, the slot of each loaded mesh that feeds it (`None` where it feeds none).
    slots: Vec<Vec<Option<usize>>>,
    /// Per history, per tooth, each feeding mesh's latest contribution \[Pa\].
    latest: Vec<Vec<f64>>,
    /// Feeds per history.
    width: Vec<usize>,
    /// This block's samples: (mesh, sample).
    batch: Vec<(usize, ToothSample)>,
}

impl HistoryMerge {
    /// The merge of `histories`.
    pub fn new(histories: &StressHistories) -> Self {
        let meshes = histories.feeds.len();
        let slots: Vec<Vec<Option<usize>>> = histories
            .histories
            .iter()
            .map(|h| {
                (0..meshes)
                    .map(|k| h.meshes.iter().position(|&m| m == k))
                    .collect()
            })
            .collect();
        let width: Vec<usize> = histories.histories.iter().map(|h| h.meshes.len()).collect();
        Self {
            latest: histories
                .histories
                .iter()
                .zip(&width)
                .map(|(h, w)| vec![0.0; h.teeth as usize * w])
                .collect(),
            slots,
            width,
            batch: Vec::new(),
        }
    }

    /// Take one block's samples of mesh `mesh` (its stage's, in the order it gave them).
    pub fn push(&mut self, mesh: usize, samples: &[ToothSample]) {
        self.batch.extend(samples.iter().map(|&s| (mesh, s)));
    }

    /// Every history's samples of the meshes pushed since the last call, to `out` in time order.
    pub fn drain(&mut self, out: &mut Vec<ToothSample>) {
        // Stable: one mesh's samples of one tooth and instant keep their order.
        self.batch
            .sort_by_key(|(_, s)| (s.index, s.history, s.tooth));
        let mut i = 0;
        while i < self.batch.len() {
            let (_, first) = self.batch[i];
            let history = first.history as usize;
            let width = self.width[history];
            let base = first.tooth as usize * width;
            let mut j = i;
            while j < self.batch.len() {
                let (mesh, s) = self.batch[j];
                if (s.index, s.history, s.tooth) != (first.index, first.history, first.tooth) {
                    break;
                }
                let slot = self.slots[history][mesh].expect("a mesh feeds the histories it names");
                self.latest[history][base + slot] = s.stress_pa;
                j += 1;
            }
            out.push(ToothSample {
                stress_pa: self.latest[history][base..base + width].iter().sum(),
                ..first
            });
            i = j;
        }
        self.batch.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::shao2022::Shao2022Parameters;

    fn idler() -> StressHistories {
        StressHistories::of(&Shao2022Parameters::default().idler_driveline(0.0)).unwrap()
    }

    #[test]
    fn an_idlers_root_is_one_history_fed_by_both_meshes_its_flanks_one_each() {
        let h = idler();
        let rows: Vec<(&str, FailureMode, &str, &[usize])> = h
            .histories
            .iter()
            .map(|h| {
                (
                    h.gear.as_str(),
                    h.failure,
                    h.flanks.name(),
                    h.meshes.as_slice(),
                )
            })
            .collect();
        use FailureMode::{Bending, Contact};
        assert_eq!(
            rows,
            [
                ("gear2", Bending, "leading", &[0][..]),
                ("gear2", Contact, "leading", &[0]),
                ("idler", Bending, "both", &[0, 1]),
                ("idler", Contact, "trailing", &[0]),
                ("idler", Contact, "leading", &[1]),
                ("gear4", Bending, "trailing", &[1]),
                ("gear4", Contact, "trailing", &[1]),
            ]
        );
        assert!(h.merged() && h.histories[2].reversed() && !h.histories[0].reversed());
        // The idler's root: stretched by the first mesh, compressed by the second.
        assert_eq!(
            (h.feeds[0].wheel.bending, h.feeds[0].wheel.bending_sign),
            (2, 1.0)
        );
        assert_eq!(
            (h.feeds[1].pinion.bending, h.feeds[1].pinion.bending_sign),
            (2, -1.0)
        );
        assert_eq!(
            (h.feeds[0].wheel.contact, h.feeds[1].pinion.contact),
            (3, 4)
        );
        assert_eq!(h.histories[4].signal.column_name(), "idler.leading_contact");
        // One loaded mesh: the four histories of the single-mesh feed.
        let single = StressHistories::of(&Shao2022Parameters::default().reduced()).unwrap();
        assert_eq!(single.feeds, [MeshFeed::ALONE]);
        assert!(!single.merged());
    }

    #[test]
    fn the_merge_sums_each_meshs_latest_contribution_per_tooth_in_time_order() {
        let h = idler();
        let mut merge = HistoryMerge::new(&h);
        let sample = |history, tooth, index, stress_pa| ToothSample {
            history,
            tooth,
            index,
            stress_pa,
        };
        // Tooth 3 of the idler's root (history 2) enters the first mesh, then the second before
        // the first lets go; gear 2's root (history 0) passes through untouched. The blocks come
        // mesh by mesh, not in time order.
        merge.push(
            0,
            &[
                sample(0, 5, 10, 7.0),
                sample(2, 3, 10, 100.0),
                sample(2, 3, 20, 0.0),
            ],
        );
        merge.push(1, &[sample(2, 3, 15, -80.0), sample(2, 3, 25, 0.0)]);
        let mut out = Vec::new();
        merge.drain(&mut out);
        let got: Vec<(u32, u32, u64, f64)> = out
            .iter()
            .map(|s| (s.history, s.tooth, s.index, s.stress_pa))
            .collect();
        assert_eq!(
            got,
            [
                (0, 5, 10, 7.0),
                (2, 3, 10, 100.0),
                (2, 3, 15, 20.0),
                (2, 3, 20, -80.0),
                (2, 3, 25, 0.0),
            ]
        );
        // What a mesh last gave is kept across blocks.
        merge.push(1, &[sample(2, 3, 30, -50.0)]);
        merge.push(0, &[sample(2, 3, 30, 10.0)]);
        out.clear();
        merge.drain(&mut out);
        assert_eq!(out.len(), 1);
        assert_eq!((out[0].index, out[0].stress_pa), (30, -40.0));
    }
}
