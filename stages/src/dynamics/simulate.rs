//! The `simulate` stage: a streaming source that starts the driveline from its static deflected
//! state at nominal speed, discards a warm-up, and yields blocks of samples at the output rate.

use crate::dynamics::driveline::{ContactModel, ParameterError};
use crate::dynamics::integrator::{Integrator, OdeSystem, Rk4};
use crate::dynamics::model::{DrivelineModel, Inputs, MeshSample, GRAVITY_M_PER_S2};
use crate::dynamics::signal::{Quantity, Signal, SignalBlock, SignalLayout};
use std::sync::Arc;

/// What drives the model: the engine's torque and the machine's load torque.
pub trait Excitation {
    /// Engine torque before the governor's correction \[N·m\], at time `time_s` since the start
    /// of the simulation and engine crank angle `engine_angle_rad`.
    fn engine_torque_nm(&self, time_s: f64, engine_angle_rad: f64) -> f64;
    /// Load torque at the PTO \[N·m\].
    fn load_torque_nm(&self, time_s: f64, load_angle_rad: f64) -> f64;
    /// Mean engine torque \[N·m\], for the static initial state.
    fn mean_engine_torque_nm(&self) -> f64;
    /// Mean load torque \[N·m\], for the static initial state.
    fn mean_load_torque_nm(&self) -> f64;
    /// The governor's speed target at `time_s` as a multiple of the nominal speed (default 1): a
    /// measured speed record makes it follow the record.
    fn speed_target_ratio(&self, _time_s: f64) -> f64 {
        1.0
    }
    /// Called before the integrator evaluates any time up to `until_s`, and only with rising
    /// times: a random load generates its process here, block by block, so that the evaluations
    /// themselves stay pure (`&self`) and the process needs memory for one sample period only.
    fn prepare(&mut self, _until_s: f64) {}
}

/// Engine speed governor: a PI controller on engine speed adding to the engine torque, so that the
/// mean PTO speed stays at its nominal value whatever the losses and load fluctuations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Governor {
    /// Proportional gain \[N·m·s/rad\]. Default 20: with about 2.6 kg·m² of inertia on the engine
    /// side this closes the loop near 1.2 Hz, far below the torsional modes and the 90–110 Hz
    /// firing frequency, so the governor holds the mean speed without shaping the vibration.
    pub proportional_nm_s_per_rad: f64,
    /// Integral gain \[N·m/rad\]. Default 40, a PI zero at 0.3 Hz, below the crossover.
    pub integral_nm_per_rad: f64,
}

impl Default for Governor {
    fn default() -> Self {
        Self {
            proportional_nm_s_per_rad: 20.0,
            integral_nm_per_rad: 40.0,
        }
    }
}

/// Settings of one simulation run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulationSettings {
    /// Analysed duration after the warm-up \[s\] (default 10, as in the paper's RMS values).
    pub duration_s: f64,
    /// Discarded warm-up \[s\] (default 3). The slowest start-up transient found, gear 1's lateral
    /// vibration in the 540 position at group 2, leaves the RMS over the next 6 s 6 % high after
    /// 1 s, 2 % after 2 s, and within 0.2 % of the settled value after 3 s.
    pub warmup_s: f64,
    /// Output sample rate \[Hz\] (default 6000, as the paper's simulation and bench).
    pub sample_rate_hz: f64,
    /// Integration steps per output sample (default 10: dt = 1/60 000 s at 6000 Hz).
    pub steps_per_sample: u32,
    /// Samples emitted before the analysed window (at negative times, out of the end of the
    /// warm-up) and after it, for an output filter that needs them (default 0).
    pub margin_samples: usize,
    /// What the acceleration columns hold (default the instantaneous values).
    pub accelerations: AccelerationSampling,
}

/// How the acceleration columns sample the gears' accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AccelerationSampling {
    /// The acceleration at the sample's instant.
    #[default]
    Instantaneous,
    /// The mean acceleration over the sample periods either side, (v(t + h) − v(t − h))/2h: what
    /// an acquisition's integrating front end takes in, so that nothing of the motion between
    /// two samples is lost to a sample falling beside it (its response, sin(2πfh)/(2πfh), is a
    /// low-pass with zeros at multiples of half the rate). The simulator then integrates one
    /// sample ahead of the one it records.
    MeanOverTwoPeriods,
}

impl Default for SimulationSettings {
    fn default() -> Self {
        Self {
            duration_s: 10.0,
            warmup_s: 3.0,
            sample_rate_hz: 6000.0,
            steps_per_sample: 10,
            margin_samples: 0,
            accelerations: AccelerationSampling::Instantaneous,
        }
    }
}

impl SimulationSettings {
    /// Number of output samples in the analysed window.
    pub fn sample_count(&self) -> usize {
        (self.duration_s * self.sample_rate_hz).round() as usize
    }

    /// Time of the first analysed sample since the start of the simulation: the warm-up
    /// rounded to whole samples \[s\].
    pub fn analysis_start_s(&self) -> f64 {
        self.warmup_samples() as f64 / self.sample_rate_hz
    }

    fn warmup_samples(&self) -> usize {
        (self.warmup_s * self.sample_rate_hz).round() as usize
    }

    /// Integration steps a run of these settings takes over the warm-up, the margins and the
    /// window, given the mesh jumps per second (each one more step; see
    /// [`DrivelineModel::mesh_jumps_per_s`]): the measure of its cost.
    pub fn estimated_steps(&self, mesh_jumps_per_s: f64) -> f64 {
        let samples = self.warmup_samples() + self.sample_count() + self.margin_samples;
        let simulated_s = samples as f64 / self.sample_rate_hz;
        simulated_s * (self.sample_rate_hz * f64::from(self.steps_per_sample) + mesh_jumps_per_s)
    }

    /// Integration step \[s\].
    pub fn step_s(&self) -> f64 {
        1.0 / (self.sample_rate_hz * f64::from(self.steps_per_sample))
    }

    fn validate(&self) -> Result<(), ParameterError> {
        let finite_positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(ParameterError::new(
                    format!("simulation.{name}"),
                    format!("must be a finite number greater than zero, got {v}"),
                ))
            }
        };
        finite_positive("duration_s", self.duration_s)?;
        finite_positive("sample_rate_hz", self.sample_rate_hz)?;
        if !(self.warmup_s.is_finite() && self.warmup_s >= 0.0) {
            return Err(ParameterError::new(
                "simulation.warmup_s",
                format!(
                    "must be a finite number of zero or more, got {}",
                    self.warmup_s
                ),
            ));
        }
        if self.steps_per_sample == 0 {
            return Err(ParameterError::new(
                "simulation.steps_per_sample",
                "must be at least 1",
            ));
        }
        if self.margin_samples > self.warmup_samples() {
            return Err(ParameterError::new(
                "simulation.warmup_s",
                format!(
                    "must cover the output filter's lead-in of {:.2} ms, got {} s",
                    1e3 * self.margin_samples as f64 / self.sample_rate_hz,
                    self.warmup_s
                ),
            ));
        }
        Ok(())
    }
}

/// Why a simulation stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimulationError {
    /// A parameter is not physical; found before integrating.
    #[error("invalid parameter {0}")]
    Parameter(#[from] ParameterError),
    /// The state became non-finite or left the range a gear mesh can hold.
    #[error("{label}: the integration diverged at t = {time_s:.6} s ({reason})")]
    Diverged {
        /// Label of the run (the drive mode id).
        label: String,
        /// Simulated time since the start, warm-up included \[s\].
        time_s: f64,
        /// What was found.
        reason: String,
    },
}

/// The model with its excitation and governor as one first-order system. State:
/// `[q (n), q̇ (n), ∫(ω_ref − ω_engine) dt]`.
struct DrivenDriveline<'a, E> {
    model: &'a DrivelineModel,
    excitation: &'a E,
    governor: Governor,
    engine_speed_ref_rad_per_s: f64,
    engine_dof: usize,
    load_dof: usize,
    /// Passed on as [`Inputs::mesh_lead_s`].
    mesh_lead_s: f64,
}

impl<E: Excitation> DrivenDriveline<'_, E> {
    /// The excitation and the governor's correction; `error` is the engine's speed error
    /// ω_ref(t) − ω_engine.
    fn inputs(&self, t_s: f64, y: &[f64], error: f64) -> Inputs {
        let n = self.model.dof_count();
        let correction = self.governor.proportional_nm_s_per_rad * error
            + self.governor.integral_nm_per_rad * y[2 * n];
        Inputs {
            engine_torque_nm: self.excitation.engine_torque_nm(t_s, y[self.engine_dof])
                + correction,
            load_torque_nm: self.excitation.load_torque_nm(t_s, y[self.load_dof]),
            mesh_lead_s: self.mesh_lead_s,
        }
    }

    fn evaluate(
        &self,
        t_s: f64,
        y: &[f64],
        dydt: &mut [f64],
        meshes: Option<&mut [MeshSample]>,
    ) -> Inputs {
        let n = self.model.dof_count();
        let error = self.engine_speed_ref_rad_per_s * self.excitation.speed_target_ratio(t_s)
            - y[n + self.engine_dof];
        let inputs = self.inputs(t_s, y, error);
        let (q, rest) = y.split_at(n);
        let v = &rest[..n];
        let (dq, rest) = dydt.split_at_mut(n);
        dq.copy_from_slice(v);
        self.model
            .accelerations(q, v, inputs, &mut rest[..n], meshes);
        rest[n] = error;
        inputs
    }
}

impl<E: Excitation> OdeSystem for DrivenDriveline<'_, E> {
    fn dimension(&self) -> usize {
        2 * self.model.dof_count() + 1
    }

    fn derivative(&self, t_s: f64, y: &[f64], dydt: &mut [f64]) {
        self.evaluate(t_s, y, dydt, None);
    }
}

/// Fraction of the integration step by which a step stops short of a predicted mesh jump. The
/// linear prediction errs by about ½·α·τ² (angular acceleration α ≈ 4e4 rad/s² of the pinion):
/// under 1e-8 s, a thousandth of the 1.7e-5 s step.
const JUMP_MARGIN: f64 = 1e-3;

/// A mesh deflection beyond this means the model has left any physical state: the static
/// deflection at full torque is about 3e-5 m.
pub const DIVERGED_DEFLECTION_M: f64 = 1e-3;

/// The `simulate` stage. Create it with [`Simulator::new`] (which validates everything), then pull
/// blocks with [`Simulator::next_block`] until it returns `None`. The blocks do not depend on how
/// many samples are asked for at a time.
pub struct Simulator<E: Excitation, I: Integrator = Rk4> {
    label: String,
    model: Arc<DrivelineModel>,
    excitation: E,
    governor: Governor,
    settings: SimulationSettings,
    engine_speed_rad_per_s: f64,
    integrator: I,
    layout: Arc<SignalLayout>,
    /// Per signal of the whole layout ([`SignalLayout::of`]), whether the blocks carry it.
    recorded: Vec<bool>,
    state: Vec<f64>,
    derivative: Vec<f64>,
    /// Whether `derivative` is f at the current state with no mesh lead: the record of a sample
    /// evaluates it, and the step that follows takes it as its first stage.
    derivative_is_current: bool,
    meshes: Vec<MeshSample>,
    /// For [`AccelerationSampling::MeanOverTwoPeriods`]: the velocities one and two samples
    /// before the present state, each once the integration has passed it, and the columns of
    /// the accelerations with their coordinates.
    earlier_velocities: [Option<Vec<f64>>; 2],
    acceleration_columns: Vec<(usize, usize)>,
    sample_index: u64,
    emitted: usize,
    warmed_up: bool,
}

impl<E: Excitation> Simulator<E, Rk4> {
    /// A simulator with the RK4 integrator.
    pub fn new(
        label: impl Into<String>,
        model: Arc<DrivelineModel>,
        excitation: E,
        governor: Governor,
        engine_speed_rad_per_s: f64,
        settings: SimulationSettings,
    ) -> Result<Self, SimulationError> {
        Self::with_integrator(
            label,
            model,
            excitation,
            governor,
            engine_speed_rad_per_s,
            settings,
            Rk4::default(),
        )
    }
}

impl<E: Excitation, I: Integrator> Simulator<E, I> {
    /// A simulator with a given integrator. Checks the settings (the sample rate must exceed twice
    /// the highest mesh frequency) and computes the static deflected state.
    pub fn with_integrator(
        label: impl Into<String>,
        model: Arc<DrivelineModel>,
        excitation: E,
        governor: Governor,
        engine_speed_rad_per_s: f64,
        settings: SimulationSettings,
        integrator: I,
    ) -> Result<Self, SimulationError> {
        settings.validate()?;
        if !(engine_speed_rad_per_s.is_finite() && engine_speed_rad_per_s > 0.0) {
            return Err(ParameterError::new(
                "engine_speed_rad_per_s",
                format!("must be a finite number greater than zero, got {engine_speed_rad_per_s}"),
            )
            .into());
        }
        for (i, mesh) in model.driveline().meshes.iter().enumerate() {
            let fm = model.mesh_frequency_hz(i, engine_speed_rad_per_s);
            if settings.sample_rate_hz <= 2.0 * fm {
                return Err(ParameterError::new(
                    "simulation.sample_rate_hz",
                    format!(
                        "must exceed twice the mesh frequency of pair {} ({fm:.1} Hz), got {}",
                        mesh.name, settings.sample_rate_hz
                    ),
                )
                .into());
            }
        }
        let layout = Arc::new(SignalLayout::of(&model));
        let meshes = vec![MeshSample::default(); model.driveline().meshes.len()];
        let acceleration_columns = acceleration_columns(&model, &layout, |_| true);
        let mut sim = Self {
            recorded: vec![true; layout.len()],
            label: label.into(),
            excitation,
            governor,
            settings,
            engine_speed_rad_per_s,
            integrator,
            layout,
            state: Vec::new(),
            derivative: Vec::new(),
            derivative_is_current: false,
            meshes,
            earlier_velocities: [None, None],
            acceleration_columns,
            sample_index: 0,
            emitted: 0,
            warmed_up: false,
            model,
        };
        sim.state = sim.static_state()?;
        sim.derivative = vec![0.0; sim.state.len()];
        Ok(sim)
    }

    /// The names of the columns of every block.
    pub fn layout(&self) -> &Arc<SignalLayout> {
        &self.layout
    }

    /// The same simulator with only the signals `kept` in its blocks, before its first block: a
    /// block's every signal is a push per fine sample, and where nothing writes the signals the
    /// stages read a few.
    pub fn recording_only(mut self, kept: impl Fn(&Signal) -> bool) -> Self {
        assert!(
            self.emitted == 0 && !self.warmed_up,
            "before the first block"
        );
        let whole = SignalLayout::of(&self.model);
        self.recorded = whole.signals().iter().map(&kept).collect();
        self.layout = Arc::new(SignalLayout::new(
            whole
                .signals()
                .iter()
                .zip(&self.recorded)
                .filter(|(_, &recorded)| recorded)
                .map(|(signal, _)| signal.clone())
                .collect(),
        ));
        self.acceleration_columns = acceleration_columns(&self.model, &self.layout, kept);
        self
    }

    /// The settings of this run.
    pub fn settings(&self) -> &SimulationSettings {
        &self.settings
    }

    /// Samples left to emit, the margins included.
    pub fn remaining_samples(&self) -> usize {
        self.settings.sample_count() + 2 * self.settings.margin_samples - self.emitted
    }

    /// The static deflected state: every body at its nominal speed, the displacements of
    /// [`DrivelineModel::static_displacements`] under the mean torques, and the governor's
    /// integral set to balance whatever torque the engine side still lacks (the idle drag).
    fn static_state(&self) -> Result<Vec<f64>, SimulationError> {
        let model = &self.model;
        let v = model.nominal_velocities(self.engine_speed_rad_per_s)?;
        let inputs = Inputs {
            engine_torque_nm: self.excitation.mean_engine_torque_nm(),
            load_torque_nm: self.excitation.mean_load_torque_nm(),
            mesh_lead_s: 0.0,
        };
        let q = model.static_displacements(&v, inputs)?;
        let mut f = vec![0.0; q.len()];
        model.forces(&q, &v, inputs, &mut f);
        let pinned = model.angle_dof(model.driveline().engine);
        let mut y = q;
        y.extend_from_slice(&v);
        y.push(-f[pinned] / self.governor.integral_nm_per_rad);
        Ok(y)
    }

    fn time_s(&self) -> f64 {
        self.sample_index as f64 / self.settings.sample_rate_hz
    }

    /// Integrate over one sample period in steps of at most `step_s`, ending a step a
    /// [`JUMP_MARGIN`] short of each predicted mesh jump. The step that follows reads the mesh
    /// phases just past the jump (a lead of about one margin), so it sees the far side in every
    /// stage; the error of that is the margin's share of one step, a thousandth, and a jump costs
    /// one extra step instead of a separate step across it.
    fn advance_one_sample(&mut self) -> Result<(), SimulationError> {
        let dt = self.settings.step_s();
        let margin = JUMP_MARGIN * dt;
        let n = self.model.dof_count();
        let mut t = self.time_s();
        let t_end = (self.sample_index + 1) as f64 / self.settings.sample_rate_hz;
        self.excitation.prepare(t_end);
        if self.settings.accelerations == AccelerationSampling::MeanOverTwoPeriods {
            let [one, two] = &mut self.earlier_velocities;
            std::mem::swap(one, two);
            let v = &self.state[n..2 * n];
            match one {
                Some(one) => one.copy_from_slice(v),
                None => *one = Some(v.to_vec()),
            }
        }
        while t < t_end {
            let mut h = dt.min(t_end - t);
            let (q, v) = self.state[..2 * n].split_at(n);
            let next_jump = |lead| {
                self.model
                    .time_to_next_mesh_jump_s(q, v, lead)
                    .unwrap_or(f64::INFINITY)
            };
            let mut lead = 0.0;
            let mut tau = next_jump(lead);
            // Several jumps can fall within a few margins (both meshes, or friction and
            // stiffness together): step over each of them.
            while tau <= 2.0 * margin {
                lead += tau + margin;
                tau = next_jump(lead);
            }
            if tau < h {
                h = tau - margin;
            }
            let mut system = driven(
                &self.model,
                &self.excitation,
                self.governor,
                self.engine_speed_rad_per_s,
            );
            system.mesh_lead_s = lead;
            if self.derivative_is_current && lead == 0.0 {
                self.integrator
                    .step_from(&system, t, h, &mut self.state, &self.derivative);
            } else {
                self.integrator.step(&system, t, h, &mut self.state);
            }
            self.derivative_is_current = false;
            t = if t_end - (t + h) < 1e-3 * margin {
                t_end
            } else {
                t + h
            };
        }
        self.sample_index += 1;
        self.check_state()
    }

    fn check_state(&self) -> Result<(), SimulationError> {
        let diverged = |reason: String| SimulationError::Diverged {
            label: self.label.clone(),
            time_s: self.time_s(),
            reason,
        };
        if let Some(i) = self.state.iter().position(|x| !x.is_finite()) {
            return Err(diverged(format!("state component {i} is not finite")));
        }
        for (i, mesh) in self.model.driveline().meshes.iter().enumerate() {
            let deflection = self.model.mesh_deflection_m(i, &self.state);
            // Under instantaneous contact the teeth move freely across the backlash.
            let play = match mesh.contact {
                ContactModel::Instantaneous => mesh.backlash_m,
                _ => 0.0,
            };
            if deflection > DIVERGED_DEFLECTION_M || deflection < -play - DIVERGED_DEFLECTION_M {
                return Err(diverged(format!(
                    "mesh {} deflection {deflection:.3e} m exceeds {DIVERGED_DEFLECTION_M} m \
                     beyond the flanks",
                    mesh.name
                )));
            }
        }
        Ok(())
    }

    /// Simulate up to `max_samples` further output samples; `None` once the analysed duration is
    /// complete. The first call integrates through the warm-up.
    pub fn next_block(
        &mut self,
        max_samples: usize,
    ) -> Result<Option<SignalBlock>, SimulationError> {
        if !self.warmed_up {
            for _ in 0..self.settings.warmup_samples() - self.settings.margin_samples {
                self.advance_one_sample()?;
            }
            self.warmed_up = true;
        }
        let count = max_samples.min(self.remaining_samples());
        if count == 0 {
            return Ok(None);
        }
        let mut block = SignalBlock {
            layout: self.layout.clone(),
            time_s: Vec::with_capacity(count),
            // Not `vec![Vec::with_capacity(count); n]`: its clones would start empty and grow.
            columns: (0..self.layout.names().len())
                .map(|_| Vec::with_capacity(count))
                .collect(),
        };
        let warmup_s = self.settings.analysis_start_s();
        let mean = self.settings.accelerations == AccelerationSampling::MeanOverTwoPeriods;
        for _ in 0..count {
            // Sample 0 is the state at the end of the warm-up; each later one is a sample period
            // on. The mean accelerations need the next sample's velocities: the state is
            // already there.
            if self.emitted > 0 && !mean {
                self.advance_one_sample()?;
            }
            self.record(&mut block, warmup_s);
            if mean {
                self.advance_one_sample()?;
                self.record_mean_accelerations(&mut block);
            }
            self.emitted += 1;
        }
        Ok(Some(block))
    }

    /// Overwrite the last row's accelerations with their means over the sample periods either
    /// side of it, the state being one sample past it; over the one period after it where the
    /// run has no sample before it (a warm-up no longer than the filter's lead-in).
    fn record_mean_accelerations(&self, block: &mut SignalBlock) {
        let n = self.model.dof_count();
        let h = 1.0 / self.settings.sample_rate_hz;
        let after = &self.state[n..2 * n];
        let (before, span) = match &self.earlier_velocities {
            [_, Some(before)] => (before, 2.0 * h),
            [Some(at), None] => (at, h),
            [None, None] => unreachable!("the state is a sample past the row"),
        };
        for &(column, dof) in &self.acceleration_columns {
            let row = block.columns[column]
                .last_mut()
                .expect("the row just recorded");
            *row = (after[dof] - before[dof]) / span / GRAVITY_M_PER_S2;
        }
    }

    fn record(&mut self, block: &mut SignalBlock, warmup_s: f64) {
        let t = self.time_s();
        self.excitation.prepare(t);
        let system = driven(
            &self.model,
            &self.excitation,
            self.governor,
            self.engine_speed_rad_per_s,
        );
        let inputs = system.evaluate(t, &self.state, &mut self.derivative, Some(&mut self.meshes));
        self.derivative_is_current = true;
        let model = &self.model;
        let n = model.dof_count();
        let (q, v, a) = (
            &self.state[..n],
            &self.state[n..2 * n],
            &self.derivative[n..2 * n],
        );
        block.time_s.push(t - warmup_s);
        let mut columns = block.columns.iter_mut();
        let mut recorded = self.recorded.iter();
        let mut push = |x: f64| {
            if *recorded.next().expect("a flag per signal") {
                columns.next().expect("layout matches").push(x);
            }
        };
        push(inputs.engine_torque_nm);
        push(inputs.load_torque_nm);
        for (id, _) in model.driveline().bodies.iter().enumerate() {
            let dof = model.angle_dof(id);
            push(q[dof]);
            push(v[dof]);
            if let Some(g) = model.gear_dofs(id) {
                push(q[g.lateral]);
                push(q[g.vertical]);
                push(a[g.lateral] / GRAVITY_M_PER_S2);
                push(a[g.vertical] / GRAVITY_M_PER_S2);
            }
        }
        for (i, m) in self.meshes.iter().enumerate() {
            push(m.force_n);
            push(m.friction_n);
            push(m.stiffness_n_per_m);
            push(m.friction_loss_w);
            push(model.transmission_error_m(i, q));
        }
    }
}

/// The columns of `layout` that hold the `kept` accelerations of the gears, with their
/// coordinates; `layout` holds every kept signal.
fn acceleration_columns(
    model: &DrivelineModel,
    layout: &SignalLayout,
    kept: impl Fn(&Signal) -> bool,
) -> Vec<(usize, usize)> {
    model
        .driveline()
        .bodies
        .iter()
        .enumerate()
        .filter_map(|(id, body)| Some((body, model.gear_dofs(id)?)))
        .flat_map(|(body, dofs)| {
            [
                (Quantity::LateralAcceleration, dofs.lateral),
                (Quantity::VerticalAcceleration, dofs.vertical),
            ]
            .map(|(quantity, dof)| (Signal::body(&body.name, quantity), dof))
        })
        .filter(|(signal, _)| kept(signal))
        .map(|(signal, dof)| {
            let column = layout.index(&signal);
            (column.expect("the layout has every kept acceleration"), dof)
        })
        .collect()
}

fn driven<'a, E>(
    model: &'a DrivelineModel,
    excitation: &'a E,
    governor: Governor,
    engine_speed_ref_rad_per_s: f64,
) -> DrivenDriveline<'a, E> {
    let d = model.driveline();
    DrivenDriveline {
        model,
        excitation,
        governor,
        engine_speed_ref_rad_per_s,
        engine_dof: model.angle_dof(d.engine),
        load_dof: model.angle_dof(d.load),
        mesh_lead_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::driveline::Driveline;
    use crate::dynamics::shao2022::Position;
    use crate::dynamics::shao2022::Shao2022Parameters;
    use crate::dynamics::signal::{Owner, Quantity, Signal};
    use crate::dynamics::speed::rpm_to_rad_per_s;

    #[derive(Clone, Copy)]
    struct ConstantTorques {
        engine_nm: f64,
        load_nm: f64,
    }

    impl Excitation for ConstantTorques {
        fn engine_torque_nm(&self, _: f64, _: f64) -> f64 {
            self.engine_nm
        }
        fn load_torque_nm(&self, _: f64, _: f64) -> f64 {
            self.load_nm
        }
        fn mean_engine_torque_nm(&self) -> f64 {
            self.engine_nm
        }
        fn mean_load_torque_nm(&self) -> f64 {
            self.load_nm
        }
    }

    /// Group 6 of the 1000 position: 1460 N·m at 1000 r/min.
    fn group6() -> (ConstantTorques, f64) {
        let ratio = 41.0 / 22.0;
        (
            ConstantTorques {
                engine_nm: 1460.0 / ratio,
                load_nm: 1460.0,
            },
            rpm_to_rad_per_s(1000.0 * ratio),
        )
    }

    fn simulator(
        driveline: crate::dynamics::driveline::Driveline,
        settings: SimulationSettings,
    ) -> Result<Simulator<ConstantTorques>, SimulationError> {
        let (excitation, speed) = group6();
        let model = Arc::new(DrivelineModel::new(driveline)?);
        Simulator::new(
            "pto1000-g06",
            model,
            excitation,
            Governor::default(),
            speed,
            settings,
        )
    }

    fn expect_parameter(
        result: Result<Simulator<ConstantTorques>, SimulationError>,
        parameter: &str,
    ) {
        match result {
            Err(SimulationError::Parameter(p)) => assert_eq!(p.parameter, parameter, "{p}"),
            Err(other) => panic!("expected a parameter error, got {other}"),
            Ok(_) => panic!("expected a parameter error for {parameter}"),
        }
    }

    #[test]
    fn bad_parameters_are_rejected_by_name_before_integrating() {
        let p = Shao2022Parameters::default();
        let s = SimulationSettings::default();
        let full = || p.full(Position::Pto1000);

        let mut d = full();
        d.bodies[2].gear.as_mut().unwrap().mass_kg = 0.0;
        expect_parameter(simulator(d, s), "bodies[gear2].mass_kg");

        let mut d = full();
        d.bodies[0].inertia_kg_m2 = -2.5;
        expect_parameter(simulator(d, s), "bodies[engine].inertia_kg_m2");

        let mut d = full();
        d.torsional_couplings[0].stiffness_nm_per_rad = f64::NAN;
        expect_parameter(
            simulator(d, s),
            "torsional_couplings[clutch].stiffness_nm_per_rad",
        );

        let mut d = full();
        d.bodies[4]
            .gear
            .as_mut()
            .unwrap()
            .support
            .lateral_stiffness_n_per_m = 0.0;
        expect_parameter(
            simulator(d, s),
            "bodies[gear4].support.lateral_stiffness_n_per_m",
        );

        // A tip shortened to 0.2 module leaves a contact ratio below 1.
        let mut d = full();
        for body in [2, 4] {
            d.bodies[body]
                .gear
                .as_mut()
                .unwrap()
                .geometry
                .addendum_coefficient = 0.2;
        }
        expect_parameter(simulator(d, s), "meshes[2-4].pinion.addendum_coefficient");

        // 1000 Hz does not resolve the 683 Hz mesh frequency.
        expect_parameter(
            simulator(
                full(),
                SimulationSettings {
                    sample_rate_hz: 1000.0,
                    ..s
                },
            ),
            "simulation.sample_rate_hz",
        );
        expect_parameter(
            simulator(
                full(),
                SimulationSettings {
                    duration_s: f64::NAN,
                    ..s
                },
            ),
            "simulation.duration_s",
        );
    }

    #[test]
    fn an_unstable_step_is_a_typed_divergence_naming_mode_and_time() {
        // One step per 6000 Hz sample is 1.7e-4 s: |λ·dt| ≈ 20 for the supports, far outside RK4's
        // stability region.
        let settings = SimulationSettings {
            steps_per_sample: 1,
            warmup_s: 0.0,
            duration_s: 1.0,
            ..Default::default()
        };
        let mut sim = simulator(
            Shao2022Parameters::default().full(Position::Pto1000),
            settings,
        )
        .unwrap();
        let mut outcome = Ok(None);
        for _ in 0..10 {
            outcome = sim.next_block(600);
            if outcome.is_err() {
                break;
            }
        }
        match outcome {
            Err(SimulationError::Diverged { label, time_s, .. }) => {
                assert_eq!(label, "pto1000-g06");
                assert!(time_s > 0.0 && time_s < 1.0, "{time_s}");
            }
            other => panic!("expected divergence, got {other:?}"),
        }
    }

    /// A simulator of `driveline` under constant `excitation` with the engine at `speed`, its
    /// meshes tabulated for that operating point.
    fn at_operating_point(
        label: &str,
        driveline: Driveline,
        excitation: ConstantTorques,
        speed: f64,
        settings: SimulationSettings,
    ) -> Simulator<ConstantTorques> {
        let point = crate::dynamics::model::OperatingPoint {
            engine_speed_rad_per_s: speed,
            engine_torque_nm: excitation.engine_nm,
            load_torque_nm: excitation.load_nm,
        };
        let model = DrivelineModel::new(driveline)
            .unwrap()
            .at_operating_point(&point)
            .unwrap();
        let governor = Governor::default();
        Simulator::new(
            label,
            Arc::new(model),
            excitation,
            governor,
            speed,
            settings,
        )
        .unwrap()
    }

    /// Over 50 ms of group 6 with loaded contact and regularised friction, in the 1000 position
    /// of `driveline`:
    /// engine work = load work + dissipated + change in stored energy − work of the tooth
    /// friction on the gears − work of the stiffness variation (the parametric ½·k̇·δ², summed
    /// exactly as ½·Δk·(δ0² + δ1²)/2 between samples, so an idle mesh's jumps count too).
    /// Each term is computed from its physics, not from the equations of motion, so a wrong
    /// sign in any force of the model breaks the balance.
    /// The parameters with the frozen loaded contact, whose meshes store ½·k(φ)·δ² as the power
    /// balance sums it.
    fn frozen_contact() -> Shao2022Parameters {
        Shao2022Parameters {
            mesh_contact: crate::dynamics::driveline::ContactModel::Loaded,
            ..Default::default()
        }
    }

    fn assert_power_balance(driveline: Driveline) {
        let ratio = 41.0 / 22.0;
        let excitation = ConstantTorques {
            engine_nm: 1460.0 / ratio,
            load_nm: 1460.0,
        };
        let speed = rpm_to_rad_per_s(1000.0 * ratio);
        let settings = SimulationSettings {
            warmup_s: 0.2,
            duration_s: 0.05,
            sample_rate_hz: 240_000.0,
            steps_per_sample: 1,
            margin_samples: 0,
            ..Default::default()
        };
        let mut sim = at_operating_point("balance", driveline, excitation, speed, settings);
        // Through the warm-up to the window's start.
        sim.next_block(1).unwrap();
        let n = sim.model.dof_count();
        let sample = |sim: &Simulator<ConstantTorques>| {
            let (q, v) = (&sim.state[..n], &sim.state[n..2 * n]);
            let system = driven(&sim.model, &sim.excitation, sim.governor, speed);
            let mut dydt = vec![0.0; sim.state.len()];
            let mut samples = vec![MeshSample::default(); sim.meshes.len()];
            let inputs = system.evaluate(sim.time_s(), &sim.state, &mut dydt, Some(&mut samples));
            let (energy, meshes) = sim.model.stored_energy_j(q, v);
            let mut flows = sim.model.power_flows_w(q, v, inputs).to_vec();
            flows.push(samples.iter().map(|s| s.friction_loss_w).sum());
            (energy, meshes, flows)
        };
        let dt = 1.0 / settings.sample_rate_hz;
        let (first_energy, mut meshes, mut flows) = sample(&sim);
        let mut work = [0.0f64; 5];
        let mut parametric = 0.0;
        let mut energy = first_energy;
        for _ in 0..settings.sample_count() {
            sim.advance_one_sample().unwrap();
            let (e, m, f) = sample(&sim);
            for i in 0..5 {
                work[i] += 0.5 * dt * (flows[i] + f[i]);
            }
            for ((k0, d0), (k1, d1)) in meshes.iter().zip(&m) {
                parametric += 0.5 * (k1 - k0) * 0.5 * (d0 * d0 + d1 * d1);
            }
            (energy, meshes, flows) = (e, m, f);
        }
        let [engine, load, dissipated, friction, friction_loss] = work;
        let stored = energy - first_energy;
        let residual = engine - load - dissipated - stored + friction + parametric;
        println!(
            "engine {engine:.3} J, load {load:.3} J, dissipated {dissipated:.4} J, stored \
             {stored:.4} J, friction {friction:.4} J, parametric {parametric:.4} J, residual \
             {residual:.2e} J"
        );
        // 1e-3 of the engine's work, the figure; and, far tighter, 1e-3 of the energy
        // that is not merely passed through, so that neither friction nor the parametric term
        // could be dropped or flip its sign unnoticed.
        assert!(residual.abs() < 1e-3 * engine);
        let small = dissipated + friction.abs() + parametric.abs() + stored.abs();
        assert!(
            residual.abs() < 1e-3 * small,
            "residual {residual:e} J against {small:e} J"
        );
        assert!(dissipated > 0.0 && friction.abs() > 0.0 && parametric.abs() > 0.0);
        // The friction's moments make it dissipate (its work across the line of action alone
        // averages to nothing), and the loss each mesh's sample reports is that work, summed
        // in another order.
        assert!(friction < 0.0);
        assert!((friction_loss / -friction - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_power_balance_closes_over_a_window() {
        assert_power_balance(frozen_contact().full(Position::Pto1000));
    }

    #[test]
    fn the_power_balance_closes_through_an_idler() {
        // The idler's second mesh acts through the projection of its frame and its own phase: a
        // wrong sign or angle in either breaks the balance as a wrong force would.
        assert_power_balance(frozen_contact().idler_driveline(-1.2));
    }

    #[test]
    fn the_mesh_efficiency_is_within_a_quarter_of_niemanns_sliding_loss() {
        // Niemann's gear loss factor (Ohlendorf): P_loss = μ·P_in·H_V with
        // H_V = π·(u + 1)/(z1·u)·(1 − εα + ε1² + ε2²), ε1 and ε2 the recess and approach
        // paths over the base pitch, for a spur pair sharing the load equally in double
        // contact. ptolife shares it by stiffness and extends the path under load, so the two
        // can differ; the bound is 25 %.
        use crate::dynamics::mesh_force::{EngagedPair, MeshForceStage};
        for (position, pto_rpm, pto_nm) in [
            (Position::Pto1000, 1000.0, 1460.0),
            (Position::Pto540, 540.0, 1357.6),
        ] {
            let p = Shao2022Parameters::default();
            let driveline = p.full(position);
            let mesh = driveline.loaded_meshes[0];
            let pair = driveline.gear_pair(mesh).unwrap();
            let (pinion, wheel) = (driveline.meshes[mesh].pinion, driveline.meshes[mesh].wheel);
            let ratio = driveline.nominal_speed_ratios().unwrap()[driveline.load].unwrap();
            let excitation = ConstantTorques {
                engine_nm: pto_nm * ratio,
                load_nm: pto_nm,
            };
            let speed = rpm_to_rad_per_s(pto_rpm / ratio);
            let settings = SimulationSettings {
                warmup_s: 0.1,
                duration_s: 0.1,
                ..Default::default()
            };
            let mut sim =
                at_operating_point("efficiency", driveline.clone(), excitation, speed, settings);
            let engaged = EngagedPair {
                mesh: driveline.meshes[mesh].name.clone(),
                pinion: driveline.bodies[pinion].name.clone(),
                wheel: driveline.bodies[wheel].name.clone(),
                pinion_base_radius_m: pair.pinion.base_radius_m(),
                pinion_teeth: pair.pinion.teeth,
            };
            let mut stage = MeshForceStage::new(sim.layout(), &engaged).unwrap();
            while let Some(block) = sim.next_block(1000).unwrap() {
                stage.push(&block);
            }
            let efficiency = stage.finish().unwrap().efficiency;
            let pb = pair.pinion.base_pitch_m();
            let recess = (pair.contact_end_m() - pair.pitch_point_m()) / pb;
            let approach = (pair.pitch_point_m() - pair.contact_start_m()) / pb;
            let u = pair.ratio();
            let z1 = f64::from(pair.pinion.teeth);
            let h_v = std::f64::consts::PI * (u + 1.0) / (z1 * u)
                * (1.0 - pair.contact_ratio() + recess * recess + approach * approach);
            let niemann = p.friction_coefficient * h_v;
            let loss = 1.0 - efficiency;
            println!("{position:?}: loss {loss:.5}, Niemann {niemann:.5} (H_V {h_v:.4})");
            assert!((loss / niemann - 1.0).abs() < 0.25, "{loss} vs {niemann}");
        }
    }

    #[test]
    fn the_dynamic_transmission_error_follows_the_static_one_below_the_mesh_mode() {
        // Constant torques at group 6 of the 1000 position: the 22/41 pair's mesh frequency,
        // 683 Hz, lies below its mesh mode (3.3 kHz), so the gears' turning follows the teeth's
        // deflection F/k(φ), amplified by the modes below: the mesh mode's 1/(1 − (f/fn)²) is
        // 1.04 at fm, 1.2 at 2fm and 1.6 at 3fm, and the gears' centres swing on their supports
        // (gear 2's 4.9 g lateral std is 2.6 µm at fm) through the support modes at 0.8–1.4 kHz.
        // The idle 1-3 pair rattles and feeds the driving shaft its impacts. Measured 1.14, 1.41
        // and 2.06 times the static harmonics (1.24, 1.20, 1.81 with the frozen contact, whose
        // idle pair cannot rattle); asserted 1–2.5, and a peak-to-peak at least the static one.
        use crate::dynamics::mesh_force::{EngagedPair, MeshForceStage};
        use crate::dynamics::mesh_stiffness::MeshContact;
        use crate::dynamics::transmission_error::TransmissionErrorSummary;
        let (excitation, speed) = group6();
        let driveline = Shao2022Parameters::default().full(Position::Pto1000);
        let mesh = driveline.loaded_meshes[0];
        let pair = driveline.gear_pair(mesh).unwrap();
        let settings = SimulationSettings {
            warmup_s: 0.2,
            duration_s: 0.3,
            ..Default::default()
        };
        let mut sim = at_operating_point("te", driveline.clone(), excitation, speed, settings);
        let static_te =
            TransmissionErrorSummary::of_period(&sim.model.static_transmission_error_m(mesh, 1024))
                .unwrap();
        let engaged = EngagedPair {
            mesh: driveline.meshes[mesh].name.clone(),
            pinion: "gear2".into(),
            wheel: "gear4".into(),
            pinion_base_radius_m: pair.pinion.base_radius_m(),
            pinion_teeth: pair.pinion.teeth,
        };
        let mut stage = MeshForceStage::new(sim.layout(), &engaged).unwrap();
        let (mut apart, mut samples) = (0, 0);
        while let Some(block) = sim.next_block(1000).unwrap() {
            stage.push(&block);
            let idle = block
                .column(&Signal::mesh("1-3", Quantity::MeshForce))
                .unwrap();
            apart += idle.iter().filter(|&&f| f == 0.0).count();
            samples += idle.len();
        }
        // The idle pair rattles across its backlash: its teeth apart most of the time
        // (measured 98 %), between impacts of up to 2.3 kN on either flank.
        assert!(apart as f64 > 0.5 * samples as f64, "{apart} of {samples}");
        let dynamic = stage.finish().unwrap().transmission_error;
        for k in 0..3 {
            let ratio = dynamic.harmonics_m[k] / static_te.harmonics_m[k];
            println!("harmonic {}: dynamic / static {ratio:.3}", k + 1);
            assert!((1.0..2.5).contains(&ratio), "harmonic {}: {ratio}", k + 1);
        }
        assert!(dynamic.peak_to_peak_m > static_te.peak_to_peak_m);
        // The static error of the unmodified loaded pair: F·(1/k_min − 1/k_max), the loaded
        // k(φ) 3.06e8 to 5.35e8 N/m at F = 12.6 kN (docs/parameters.md): 17.7 µm. The table's
        // interpolation between its nodes: 1e-3.
        let contact = sim.model.mesh_conditions(mesh).contact;
        let MeshContact::Instantaneous { force_n } = contact else {
            panic!("{contact:?}")
        };
        let (k_min, k_max) = (0..1024)
            .map(|i| {
                let phase = i as f64 / 1024.0;
                let stiffness = sim.model.mesh_stiffness(mesh);
                stiffness.contact_at(phase, contact).stiffness_n_per_m
            })
            .fold((f64::INFINITY, 0.0f64), |(a, b), k| (a.min(k), b.max(k)));
        let expected = force_n * (1.0 / k_min - 1.0 / k_max);
        assert!(
            (static_te.peak_to_peak_m / expected - 1.0).abs() < 1e-3,
            "{} vs {expected}",
            static_te.peak_to_peak_m
        );
    }

    #[test]
    fn the_static_state_is_in_equilibrium() {
        // Started from the static deflected state, the mean mesh force over the first 20 ms is
        // already within 1 % of T_engine / rb2: no start-up transient to speak of.
        let settings = SimulationSettings {
            warmup_s: 0.0,
            duration_s: 0.02,
            ..Default::default()
        };
        let mut sim = simulator(Shao2022Parameters::default().reduced(), settings).unwrap();
        let block = sim.next_block(usize::MAX).unwrap().unwrap();
        let force = block
            .column(&Signal::mesh("2-4", Quantity::MeshForce))
            .unwrap();
        let mean = force.iter().sum::<f64>() / force.len() as f64;
        let expected = (1460.0 * 22.0 / 41.0) / (0.066 * 20f64.to_radians().cos());
        assert!((mean / expected - 1.0).abs() < 0.01, "{mean} vs {expected}");
    }

    /// RK4 that counts its steps.
    struct CountingRk4 {
        rk4: Rk4,
        steps: std::rc::Rc<std::cell::Cell<usize>>,
    }

    impl Integrator for CountingRk4 {
        fn step<S: OdeSystem>(&mut self, system: &S, t_s: f64, dt_s: f64, y: &mut [f64]) {
            self.steps.set(self.steps.get() + 1);
            self.rk4.step(system, t_s, dt_s, y);
        }
        fn step_from<S: OdeSystem>(
            &mut self,
            system: &S,
            t_s: f64,
            dt_s: f64,
            y: &mut [f64],
            derivative: &[f64],
        ) {
            self.steps.set(self.steps.get() + 1);
            self.rk4.step_from(system, t_s, dt_s, y, derivative);
        }
    }

    #[test]
    fn a_simulator_recording_some_signals_gives_the_columns_of_one_recording_all() {
        let settings = SimulationSettings {
            duration_s: 0.01,
            warmup_s: 0.01,
            sample_rate_hz: 30_000.0,
            steps_per_sample: 2,
            margin_samples: 4,
            accelerations: AccelerationSampling::MeanOverTwoPeriods,
        };
        let driveline = Shao2022Parameters::default().full(Position::Pto1000);
        let mut all = simulator(driveline.clone(), settings).unwrap();
        // Gear 2's and mesh 2-4's, as a chain of the 1000 position keeps them: among them
        // accelerations, whose columns the mean over two periods overwrites.
        let kept = |s: &Signal| match &s.owner {
            Owner::Body(body) => body == "gear2",
            Owner::Mesh(mesh) => mesh == "2-4",
            _ => false,
        };
        let mut some = simulator(driveline, settings).unwrap().recording_only(kept);
        let whole = all.layout().clone();
        let names: Vec<&str> = some.layout().names().iter().map(String::as_str).collect();
        assert_eq!(
            names,
            whole
                .signals()
                .iter()
                .zip(whole.names())
                .filter(|(s, _)| kept(s))
                .map(|(_, n)| n.as_str())
                .collect::<Vec<_>>()
        );
        assert!(names.contains(&"gear2.accel_vertical_g"), "{names:?}");
        while let Some(a) = all.next_block(97).unwrap() {
            let b = some.next_block(97).unwrap().expect("as many blocks");
            assert_eq!(b.time_s, a.time_s);
            for (column, signal) in b.columns.iter().zip(b.layout.signals()) {
                // Bit for bit: the same trajectory, the same value recorded.
                assert_eq!(
                    column,
                    a.column(signal).unwrap(),
                    "{}",
                    signal.column_name()
                );
            }
        }
        assert!(some.next_block(97).unwrap().is_none());
    }

    #[test]
    fn the_mean_accelerations_are_the_velocity_changes_over_two_sample_periods() {
        let settings = SimulationSettings {
            duration_s: 0.01,
            warmup_s: 0.01,
            sample_rate_hz: 30_000.0,
            steps_per_sample: 2,
            ..Default::default()
        };
        let driveline = Shao2022Parameters::default().full(Position::Pto1000);
        let mean = SimulationSettings {
            accelerations: AccelerationSampling::MeanOverTwoPeriods,
            ..settings
        };
        // The instantaneous run, sample by sample, with the velocities of every coordinate.
        let mut instantaneous = simulator(driveline.clone(), settings).unwrap();
        let n = instantaneous.model.dof_count();
        let mut rows = Vec::new();
        let mut velocities = Vec::new();
        while let Some(block) = instantaneous.next_block(1).unwrap() {
            rows.push(block);
            velocities.push(instantaneous.state[n..2 * n].to_vec());
        }
        let mut averaged = simulator(driveline, mean).unwrap();
        let block = averaged.next_block(usize::MAX).unwrap().unwrap();
        assert!(averaged.next_block(1).unwrap().is_none());
        let accelerations = averaged.acceleration_columns.clone();
        assert_eq!(accelerations.len(), 10, "five gears, two directions");
        let h = 1.0 / settings.sample_rate_hz;
        for i in 1..rows.len() - 1 {
            for (c, column) in block.columns.iter().enumerate() {
                match accelerations.iter().find(|(col, _)| *col == c) {
                    // The same steps, so the same trajectory, bit for bit.
                    None => assert_eq!(column[i], rows[i].columns[c][0], "column {c}"),
                    Some(&(_, dof)) => {
                        let expected = (velocities[i + 1][dof] - velocities[i - 1][dof])
                            / (2.0 * h)
                            / GRAVITY_M_PER_S2;
                        // Both divide the same difference of velocities: rounding only.
                        assert!((column[i] - expected).abs() <= 1e-12 * expected.abs());
                    }
                }
            }
        }
    }

    #[test]
    fn the_estimated_steps_are_the_steps_taken() {
        let settings = SimulationSettings {
            duration_s: 0.2,
            warmup_s: 0.05,
            margin_samples: 30,
            ..Default::default()
        };
        let (excitation, speed) = group6();
        // Unloaded contact with the friction switch: both meshes' tables jump.
        let model = Arc::new(
            DrivelineModel::new(Shao2022Parameters::default().full(Position::Pto1000)).unwrap(),
        );
        let jumps_per_s = model.mesh_jumps_per_s(speed);
        // Two meshes, each with a stiffness jump at either end of the double contact and the
        // friction switch at the pitch point, at 559 and 683 Hz: 3 · (559 + 683) = 3727.
        assert!((jumps_per_s - 3727.3).abs() < 1.0, "{jumps_per_s}");
        let steps = std::rc::Rc::new(std::cell::Cell::new(0));
        let counting = CountingRk4 {
            rk4: Rk4::default(),
            steps: steps.clone(),
        };
        let mut sim = Simulator::with_integrator(
            "pto1000-g06",
            model,
            excitation,
            Governor::default(),
            speed,
            settings,
            counting,
        )
        .unwrap();
        while sim.next_block(600).unwrap().is_some() {}
        let estimated = settings.estimated_steps(jumps_per_s);
        // The estimate counts one sample period more than is integrated (the first analysed
        // sample is the warm-up's last state) and takes the mesh frequencies at the nominal speed;
        // jumps that fall within a few margins of one another share a step. 0.5 % covers these.
        let taken = steps.get() as f64;
        assert!(
            (taken / estimated - 1.0).abs() < 5e-3,
            "{taken} steps taken, {estimated} estimated"
        );
    }
}
