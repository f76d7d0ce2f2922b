//! The signals a simulation gives, as values: a [`Signal`] is an owner (the excitation, a body,
//! a mesh) and a [`Quantity`] with its unit. Its column name (`gear2.accel_lateral_g`) and its
//! Rerun entity path (`accel/gear2/lateral`) are derived here and nowhere else; every consumer
//! asks a [`SignalLayout`] for a signal by value. [`SignalBlock`] holds consecutive samples of a
//! layout's signals.

use crate::dynamics::model::DrivelineModel;
use crate::dynamics::placement::Flank;
use std::fmt;
use std::sync::Arc;

/// What a signal measures, and in which unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Quantity {
    /// The engine's torque on the crank \[N·m\].
    EngineTorque,
    /// The load's torque on the PTO shaft \[N·m\].
    LoadTorque,
    /// A body's rotation angle \[rad\].
    Angle,
    /// A body's rotation speed \[rad/s\].
    Speed,
    /// A gear's displacement along the line of action \[m\].
    LateralDisplacement,
    /// A gear's displacement perpendicular to it \[m\].
    VerticalDisplacement,
    /// A gear's acceleration along the line of action \[g\].
    LateralAcceleration,
    /// A gear's acceleration perpendicular to it \[g\].
    VerticalAcceleration,
    /// A mesh's force along the line of action \[N\].
    MeshForce,
    /// A mesh's tooth friction force \[N\].
    MeshFriction,
    /// A mesh's stiffness \[N/m\].
    MeshStiffness,
    /// The power a mesh's tooth friction dissipates \[W\].
    MeshFrictionLoss,
    /// A mesh's transmission error rb1·θ1 − rb2·θ2 \[m\].
    TransmissionError,
    /// A gear's tooth-root bending stress \[Pa\]: the `tooth_stress` stage's, tooth by tooth.
    BendingStress,
    /// A gear's flank contact stress \[Pa\].
    ContactStress,
}

impl Quantity {
    /// The quantity's part of a column name, with the unit.
    fn column_suffix(self) -> &'static str {
        match self {
            Quantity::EngineTorque => "engine_torque_nm",
            Quantity::LoadTorque => "load_torque_nm",
            Quantity::Angle => "angle_rad",
            Quantity::Speed => "speed_rad_per_s",
            Quantity::LateralDisplacement => "lateral_m",
            Quantity::VerticalDisplacement => "vertical_m",
            Quantity::LateralAcceleration => "accel_lateral_g",
            Quantity::VerticalAcceleration => "accel_vertical_g",
            Quantity::MeshForce => "force_n",
            Quantity::MeshFriction => "friction_n",
            Quantity::MeshStiffness => "stiffness_n_per_m",
            Quantity::MeshFrictionLoss => "friction_loss_w",
            Quantity::TransmissionError => "transmission_error_m",
            Quantity::BendingStress => "bending",
            Quantity::ContactStress => "contact",
        }
    }

    /// Whether the quantity is an acceleration: what a bench's accelerometers measure, and what
    /// the output sampler's anti-aliasing filter takes.
    pub fn is_acceleration(self) -> bool {
        matches!(
            self,
            Quantity::LateralAcceleration | Quantity::VerticalAcceleration
        )
    }
}

/// Whom a signal belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Owner {
    /// The excitation: engine and load torque.
    Excitation,
    /// A body of the driveline, by its name (`engine`, `gear2`).
    Body(String),
    /// A gear mesh, by its name (`2-4`).
    Mesh(String),
    /// One flank of a gear, by the gear's name, where a mode loads both flanks (an idler).
    Flank(String, Flank),
}

/// One signal: an owner and a quantity.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Signal {
    /// Whose it is.
    pub owner: Owner,
    /// What it measures.
    pub quantity: Quantity,
}

impl Signal {
    /// An excitation torque, [`Quantity::EngineTorque`] or [`Quantity::LoadTorque`].
    pub fn excitation(quantity: Quantity) -> Self {
        Self {
            owner: Owner::Excitation,
            quantity,
        }
    }

    /// A quantity of body `body`.
    pub fn body(body: &str, quantity: Quantity) -> Self {
        Self {
            owner: Owner::Body(body.to_string()),
            quantity,
        }
    }

    /// A quantity of mesh `mesh`.
    pub fn mesh(mesh: &str, quantity: Quantity) -> Self {
        Self {
            owner: Owner::Mesh(mesh.to_string()),
            quantity,
        }
    }

    /// The contact stress of one flank of gear `gear`, for a gear whose two flanks a mode
    /// loads.
    pub fn flank(gear: &str, flank: Flank) -> Self {
        Self {
            owner: Owner::Flank(gear.to_string(), flank),
            quantity: Quantity::ContactStress,
        }
    }

    /// The column name in signal tables: `engine_torque_nm`, `gear2.accel_lateral_g`,
    /// `mesh2-4.force_n`, `idler.leading_contact`.
    pub fn column_name(&self) -> String {
        let suffix = self.quantity.column_suffix();
        match &self.owner {
            Owner::Excitation => suffix.to_string(),
            Owner::Body(body) => format!("{body}.{suffix}"),
            Owner::Mesh(mesh) => format!("mesh{mesh}.{suffix}"),
            Owner::Flank(gear, flank) => format!("{gear}.{}_{suffix}", flank.name()),
        }
    }

    /// The Rerun entity path below a mode (docs/recording.md): `excitation/engine_torque`,
    /// `speed/gear2`, `displacement/gear2/lateral`, `accel/gear2/vertical`, `mesh/2-4/force`.
    /// `None` for the angles, which grow without bound and are recorded as their speeds.
    pub fn entity_path(&self) -> Option<String> {
        let path = match (&self.owner, self.quantity) {
            (Owner::Excitation, Quantity::EngineTorque) => "excitation/engine_torque".into(),
            (Owner::Excitation, Quantity::LoadTorque) => "excitation/load_torque".into(),
            (Owner::Body(_), Quantity::Angle) => return None,
            (Owner::Body(body), Quantity::Speed) => format!("speed/{body}"),
            (Owner::Body(body), Quantity::LateralDisplacement) => {
                format!("displacement/{body}/lateral")
            }
            (Owner::Body(body), Quantity::VerticalDisplacement) => {
                format!("displacement/{body}/vertical")
            }
            (Owner::Body(body), Quantity::LateralAcceleration) => format!("accel/{body}/lateral"),
            (Owner::Body(body), Quantity::VerticalAcceleration) => {
                format!("accel/{body}/vertical")
            }
            (Owner::Mesh(mesh), Quantity::MeshForce) => format!("mesh/{mesh}/force"),
            (Owner::Mesh(mesh), Quantity::MeshFriction) => format!("mesh/{mesh}/friction"),
            (Owner::Mesh(mesh), Quantity::MeshStiffness) => format!("mesh/{mesh}/stiffness"),
            (Owner::Mesh(mesh), Quantity::MeshFrictionLoss) => {
                format!("mesh/{mesh}/friction_loss")
            }
            (Owner::Mesh(mesh), Quantity::TransmissionError) => {
                format!("mesh/{mesh}/transmission_error")
            }
            (Owner::Body(gear), Quantity::BendingStress) => format!("stress/{gear}/bending"),
            (Owner::Body(gear), Quantity::ContactStress) => format!("stress/{gear}/contact"),
            (Owner::Flank(gear, flank), Quantity::ContactStress) => {
                format!("stress/{gear}/contact/{}", flank.name())
            }
            _ => return None,
        };
        Some(path)
    }

    /// The Rerun entity path of a stress's rainflow matrix below a mode:
    /// `rainflow/gear2/bending`; `None` for a signal that is not a tooth stress.
    pub fn rainflow_entity_path(&self) -> Option<String> {
        let failure = match self.quantity {
            Quantity::BendingStress => "bending",
            Quantity::ContactStress => "contact",
            _ => return None,
        };
        match &self.owner {
            Owner::Body(gear) => Some(format!("rainflow/{gear}/{failure}")),
            Owner::Flank(gear, flank) => {
                Some(format!("rainflow/{gear}/{failure}/{}", flank.name()))
            }
            _ => None,
        }
    }
}

impl fmt::Display for Signal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.column_name())
    }
}

/// A signal a layout does not hold.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the simulated signals have no column {0}")]
pub struct MissingSignal(pub Signal);

/// The signals of a [`SignalBlock`]'s columns, in order, and their column names.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalLayout {
    signals: Vec<Signal>,
    names: Vec<String>,
}

impl SignalLayout {
    /// A layout of `signals`, in order.
    pub fn new(signals: Vec<Signal>) -> Self {
        let names = signals.iter().map(Signal::column_name).collect();
        Self { signals, names }
    }

    /// The signals, in column order.
    pub fn signals(&self) -> &[Signal] {
        &self.signals
    }

    /// The column names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// How many columns.
    pub fn len(&self) -> usize {
        self.signals.len()
    }

    /// Whether there is no column.
    pub fn is_empty(&self) -> bool {
        self.signals.is_empty()
    }

    /// The column of `signal`.
    pub fn index(&self, signal: &Signal) -> Result<usize, MissingSignal> {
        self.signals
            .iter()
            .position(|s| s == signal)
            .ok_or_else(|| MissingSignal(signal.clone()))
    }

    /// The signals a [`crate::dynamics::simulate::Simulator`] of `model` writes: the excitation
    /// torques, each body's angle and speed, each gear's displacements and accelerations, each
    /// mesh's force, friction, stiffness, friction loss and transmission error.
    pub fn of(model: &DrivelineModel) -> SignalLayout {
        let d = model.driveline();
        let mut signals = vec![
            Signal::excitation(Quantity::EngineTorque),
            Signal::excitation(Quantity::LoadTorque),
        ];
        for (id, body) in d.bodies.iter().enumerate() {
            signals.push(Signal::body(&body.name, Quantity::Angle));
            signals.push(Signal::body(&body.name, Quantity::Speed));
            if model.gear_dofs(id).is_some() {
                for q in [
                    Quantity::LateralDisplacement,
                    Quantity::VerticalDisplacement,
                    Quantity::LateralAcceleration,
                    Quantity::VerticalAcceleration,
                ] {
                    signals.push(Signal::body(&body.name, q));
                }
            }
        }
        for mesh in &d.meshes {
            for q in [
                Quantity::MeshForce,
                Quantity::MeshFriction,
                Quantity::MeshStiffness,
                Quantity::MeshFrictionLoss,
                Quantity::TransmissionError,
            ] {
                signals.push(Signal::mesh(&mesh.name, q));
            }
        }
        SignalLayout::new(signals)
    }
}

/// A block of consecutive samples, one vector per signal of its layout.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalBlock {
    /// The signals.
    pub layout: Arc<SignalLayout>,
    /// Sample times in the analysed window (0 at the end of the warm-up) \[s\].
    pub time_s: Vec<f64>,
    /// One column per signal of `layout`.
    pub columns: Vec<Vec<f64>>,
}

impl SignalBlock {
    /// The samples of `signal`.
    pub fn column(&self, signal: &Signal) -> Result<&[f64], MissingSignal> {
        self.layout
            .index(signal)
            .map(|i| self.columns[i].as_slice())
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the block holds no sample.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The indices of the samples at times from `start_s` (inclusive) to `end_s` (exclusive).
    pub fn range_within(&self, start_s: f64, end_s: f64) -> std::ops::Range<usize> {
        let first = self.time_s.partition_point(|&t| t < start_s);
        let last = self.time_s.partition_point(|&t| t < end_s);
        first..last.max(first)
    }

    /// Append `other`, which must have the same layout.
    pub fn append(&mut self, other: &SignalBlock) {
        debug_assert_eq!(self.layout, other.layout);
        self.time_s.extend_from_slice(&other.time_s);
        for (a, b) in self.columns.iter_mut().zip(&other.columns) {
            a.extend_from_slice(b);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::shao2022::Position;
    use crate::dynamics::shao2022::Shao2022Parameters;

    #[test]
    fn names_and_paths_are_derived_from_owner_and_quantity() {
        let accel = Signal::body("gear2", Quantity::LateralAcceleration);
        assert_eq!(accel.column_name(), "gear2.accel_lateral_g");
        assert_eq!(accel.entity_path().as_deref(), Some("accel/gear2/lateral"));
        let force = Signal::mesh("2-4", Quantity::MeshForce);
        assert_eq!(force.column_name(), "mesh2-4.force_n");
        assert_eq!(force.entity_path().as_deref(), Some("mesh/2-4/force"));
        let torque = Signal::excitation(Quantity::LoadTorque);
        assert_eq!(torque.column_name(), "load_torque_nm");
        assert_eq!(
            torque.entity_path().as_deref(),
            Some("excitation/load_torque")
        );
        assert_eq!(Signal::body("engine", Quantity::Angle).entity_path(), None);
        let stress = Signal::body("gear1", Quantity::ContactStress);
        assert_eq!(stress.column_name(), "gear1.contact");
        assert_eq!(
            stress.entity_path().as_deref(),
            Some("stress/gear1/contact")
        );
        assert_eq!(
            stress.rainflow_entity_path().as_deref(),
            Some("rainflow/gear1/contact")
        );
        assert_eq!(force.rainflow_entity_path(), None);
        assert_eq!(
            Signal::body("engine", Quantity::Speed)
                .entity_path()
                .as_deref(),
            Some("speed/engine")
        );
    }

    #[test]
    fn the_layout_of_the_17_dof_model_has_its_46_signals_and_finds_each_by_value() {
        let model =
            DrivelineModel::new(Shao2022Parameters::default().full(Position::Pto1000)).unwrap();
        let layout = SignalLayout::of(&model);
        // 2 torques, 7 bodies × (angle, speed), 5 gears × 4, 2 meshes × 5.
        assert_eq!(layout.len(), 2 + 7 * 2 + 5 * 4 + 2 * 5);
        for (i, s) in layout.signals().iter().enumerate() {
            assert_eq!(layout.index(s), Ok(i));
            assert_eq!(layout.names()[i], s.column_name());
        }
        let absent = Signal::mesh("9-9", Quantity::MeshForce);
        assert_eq!(layout.index(&absent), Err(MissingSignal(absent)));
    }
}
