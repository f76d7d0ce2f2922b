//! One drive mode's chain of named stages over sample blocks, as docs/architecture.md draws it:
//! `simulate` (with the output sampling), `mesh_force`, `tooth_stress`, `rainflow` and `damage`,
//! each a method over a block, behind one [`StageTimer`] that fills `timings.csv`. What else
//! reads the blocks — the signal files, the recording, the report's traces, a test's collector —
//! is a [`ModeOutput`]: the chain hands each its blocks, times it, and owns none of them.

use super::RunError;
use crate::plan::{LoadPlan, Plan, PlannedMode, FILTERED_ACCELERATIONS};
use ptolife_load_spectra::load_spectrum::{LoadSpectra, LoadSpectrumStage};
use ptolife_load_spectra::{
    derive_seed, DriveExcitation, EngineTorque, LoadTorque, MeasuredLoad, RotaryTillerLoad,
};
use ptolife_reports::StageTimings;
use ptolife_stages::dynamics::mesh_force::{EngagedPair, MeshForceStage, MeshForceSummary};
use ptolife_stages::dynamics::output_sampler::{AntiAliasingFilter, OutputSampler};
use ptolife_stages::dynamics::signal::{Owner, SignalBlock, SignalLayout};
use ptolife_stages::dynamics::simulate::{AccelerationSampling, SimulationSettings, Simulator};
use ptolife_stages::dynamics::speed::rpm_to_rad_per_s;
use ptolife_stages::fatigue::damage::{rate_gears, GearDamage};
use ptolife_stages::fatigue::histories::HistoryMerge;
use ptolife_stages::fatigue::tooth_rainflow::{ToothCycles, ToothRainflow};
use ptolife_stages::fatigue::tooth_stress::{ToothSample, ToothStressModel, ToothStressStage};
use ptolife_stages::fatigue::vocabulary::{FailureMode, GearRole};
use std::sync::Arc;
use std::time::Instant;

/// The stages and writers `timings.csv` has a column for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Timed {
    /// `simulate`, warm-up included.
    Simulate,
    /// The fine grid down to the output rate, through the anti-aliasing filter.
    OutputSampling,
    /// `mesh_force` and the load spectra.
    MeshForce,
    /// `tooth_stress` and `rainflow`, which run interleaved.
    ToothStressRainflow,
    /// `damage`.
    Damage,
    /// Writing `signals/<mode_id>.parquet`.
    SignalsWrite,
    /// Writing `cycles/<mode_id>.parquet`.
    CyclesWrite,
    /// Sending the mode's series to the recording.
    Recording,
}

/// The wall time of each stage and writer of one mode.
#[derive(Debug, Clone, Default)]
pub struct StageTimer {
    timings: StageTimings,
}

impl StageTimer {
    /// A timer of mode `label`.
    pub fn new(label: &str) -> Self {
        Self {
            timings: StageTimings {
                mode_id: label.to_string(),
                ..StageTimings::default()
            },
        }
    }

    /// Run `work`, adding its wall time to `what`.
    pub fn time<T>(&mut self, what: Timed, work: impl FnOnce() -> T) -> T {
        let started = Instant::now();
        let out = work();
        self.add(what, started.elapsed().as_secs_f64());
        out
    }

    /// Add `seconds` of wall time, measured elsewhere (on another thread), to `what`.
    pub fn add(&mut self, what: Timed, seconds: f64) {
        let t = &mut self.timings;
        *match what {
            Timed::Simulate => &mut t.simulate_s,
            Timed::OutputSampling => &mut t.output_sampling_s,
            Timed::MeshForce => &mut t.mesh_force_s,
            Timed::ToothStressRainflow => &mut t.tooth_stress_rainflow_s,
            Timed::Damage => &mut t.damage_s,
            Timed::SignalsWrite => &mut t.signals_write_s,
            Timed::CyclesWrite => &mut t.cycles_write_s,
            Timed::Recording => &mut t.recording_s,
        } += seconds;
    }

    /// The times so far.
    pub fn timings(&self) -> &StageTimings {
        &self.timings
    }
}

/// A reader of a mode's output blocks and tooth samples that is not a stage: a file, the
/// recording, the report's traces. The blocks carry every signal only in a chain built with
/// [`OutputSignals::Every`]; otherwise only the analysed ones (the excitation, the loaded meshes
/// and their gears), and an output reading another must make its case's chain `Every`.
pub trait ModeOutput {
    /// What the timer charges its time to.
    fn timed(&self) -> Timed;

    /// Take in one block of output samples.
    fn block(&mut self, block: &SignalBlock) -> Result<(), RunError>;

    /// Take in one block's tooth samples of the `tooth_stress` stage, in the order it gave them.
    fn tooth_samples(&mut self, _samples: &[ToothSample]) {}
}

/// Every output block of a mode, kept in memory: the whole record of the signals its chain
/// carries, for the validation tests and the benchmark.
#[derive(Debug, Clone, Default)]
pub struct SignalCollector {
    signals: Option<SignalBlock>,
}

impl SignalCollector {
    /// The record; `None` if no block came.
    pub fn into_signals(self) -> Option<SignalBlock> {
        self.signals
    }
}

impl ModeOutput for SignalCollector {
    fn timed(&self) -> Timed {
        Timed::SignalsWrite
    }

    fn block(&mut self, block: &SignalBlock) -> Result<(), RunError> {
        match &mut self.signals {
            Some(all) => all.append(block),
            None => self.signals = Some(block.clone()),
        }
        Ok(())
    }
}

/// What one drive mode's stages found.
#[derive(Debug)]
pub struct ModeOutcome {
    /// The loaded pairs, from the engine to the load.
    pub pairs: Vec<EngagedPair>,
    /// The `mesh_force` stage's summary of each loaded pair; empty without it.
    pub mesh: Vec<MeshForceSummary>,
    /// The load spectra of the PTO torque and the first loaded mesh's force, with `mesh_force`.
    pub spectra: Option<LoadSpectra>,
    /// The largest stress of any tooth of each history (its magnitude) \[Pa\], with
    /// `tooth_stress`.
    pub stress_peaks_pa: Option<Vec<f64>>,
    /// Every tooth's cycles, with `rainflow`.
    pub cycles: Option<ToothCycles>,
    /// Each history's damage, in history order, with `damage`.
    pub damage: Vec<GearDamage>,
    /// Output samples of the analysed window.
    pub output_samples: usize,
    /// The stages' and the outputs' wall time.
    pub timer: StageTimer,
    /// The outcomes of the chain's dependents ([`ModeChain::with_dependents`]), in their order.
    pub dependents: Vec<ModeOutcome>,
}

/// Which signals the output blocks of a [`ModeChain`] carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputSignals {
    /// Every signal of the simulation: for a case that writes or records them.
    Every,
    /// What the stages and the report read: the excitation, and the signals of the loaded
    /// meshes and of the gears they turn. The simulator records no other, and the
    /// anti-aliasing filter runs over those gears' accelerations alone.
    Analysed,
}

/// The stages of one drive mode in one realization, as the plan has them: the simulator, and
/// what reads its blocks.
pub struct ModeChain<'a> {
    simulate: Simulator<DriveExcitation>,
    /// Fine samples per block.
    block_samples: usize,
    /// Whether `simulate` runs on a thread of its own, a block ahead of the other stages.
    beside: bool,
    downstream: Downstream<'a>,
    /// The stages of other plans whose simulation is this one ([`Self::with_dependents`]).
    dependents: Vec<Downstream<'a>>,
}

/// Every stage after `simulate`, block by block.
struct Downstream<'a> {
    plan: &'a Plan,
    planned: &'a PlannedMode,
    pairs: Vec<EngagedPair>,
    sampler: OutputSampler,
    /// The analysed window of the fine grid, which the tooth stresses read.
    window_s: (f64, f64),
    /// The fine grid's rate \[Hz\].
    fine_rate_hz: f64,
    /// One per loaded mesh, with `mesh_force`.
    mesh_force: Vec<MeshForceStage>,
    load_spectrum: Option<LoadSpectrumStage>,
    /// One per loaded mesh, with `tooth_stress`.
    tooth_stress: Vec<ToothStressStage>,
    /// Where two meshes stress one history (an idler's root): their samples merged.
    merge: Option<HistoryMerge>,
    /// A loaded mesh's tooth samples of the current block, before the merge.
    mesh_samples: Vec<ToothSample>,
    /// The tooth samples of the current block, kept to hand them on as one slice.
    tooth_samples: Vec<ToothSample>,
    rainflow: Option<ToothRainflow>,
    output_samples: usize,
    warmed_up: bool,
    timer: StageTimer,
}

impl<'a> ModeChain<'a> {
    /// The chain of `planned` in `realization`, its stages those of the plan, its output blocks
    /// carrying `signals`; `label` names the mode in errors and timings.
    pub fn new(
        plan: &'a Plan,
        planned: &'a PlannedMode,
        realization: u32,
        label: &str,
        signals: OutputSignals,
    ) -> Result<Self, RunError> {
        // With the tooth stresses or the anti-aliasing filter, the simulator samples the finer
        // grid; the output sampler takes it down to the output grid the other stages read.
        let fine = fine_grid(plan);
        let engine = EngineTorque {
            mean_nm: planned.engine_torque_nm,
            harmonics: plan.harmonics.clone(),
        };
        let excitation = DriveExcitation::new(engine, load_of(plan, planned, realization, &fine))
            .expect("the plan checked the harmonic orders");
        let simulate = Simulator::new(
            label.to_string(),
            planned.model.clone(),
            excitation,
            plan.governor,
            planned.engine_speed_rad_per_s,
            fine,
        )?;
        let simulate = match signals {
            OutputSignals::Every => simulate,
            OutputSignals::Analysed => {
                let pairs = engaged_pairs(planned);
                let of_a_loaded_mesh =
                    |body: &str| pairs.iter().any(|p| p.pinion == body || p.wheel == body);
                simulate.recording_only(|signal| match &signal.owner {
                    Owner::Excitation => true,
                    Owner::Body(gear) | Owner::Flank(gear, _) => of_a_loaded_mesh(gear),
                    Owner::Mesh(mesh) => pairs.iter().any(|p| &p.mesh == mesh),
                })
            }
        };
        let downstream = Downstream::new(plan, planned, realization, label, simulate.layout());
        Ok(Self {
            block_samples: plan.block_samples * fine_grid_factor(plan) as usize,
            beside: false,
            dependents: Vec::new(),
            downstream,
            simulate,
        })
    }

    /// The same chain with `simulate` on a thread of its own, a block ahead of the other stages:
    /// for a core that would otherwise idle (a plan of fewer modes than threads, a long single
    /// run). The results are the same; only the wall time changes.
    pub fn with_simulation_beside(mut self) -> Self {
        self.beside = true;
        self
    }

    /// The same chain with each block of its simulation through the stages of `dependents` as
    /// well, each a plan's mode in the same `realization` (`label` naming it in the timings):
    /// plans whose simulation is this one's (their complete files differ only in what sets the
    /// stresses from it), which simulate nothing themselves. Their outcomes are the outcome's
    /// [`ModeOutcome::dependents`], in their order.
    pub fn with_dependents(
        mut self,
        dependents: &[(&'a Plan, &'a PlannedMode)],
        realization: u32,
        label: &str,
    ) -> Self {
        let layout = self.simulate.layout();
        self.dependents = dependents
            .iter()
            .map(|&(plan, planned)| {
                // Its stages read this simulation's grid, and would read their own the same.
                assert_eq!(&fine_grid(plan), self.simulate.settings());
                Downstream::new(plan, planned, realization, label, layout)
            })
            .collect();
        self
    }

    /// The loaded pairs, from the engine to the load.
    pub fn pairs(&self) -> &[EngagedPair] {
        &self.downstream.pairs
    }

    /// The signals of the blocks, fine and output alike.
    pub fn layout(&self) -> &Arc<SignalLayout> {
        self.simulate.layout()
    }

    /// Stream every block of the mode through the stages, keeping every output block: the whole
    /// signal record, for the validation tests and the benchmark.
    pub fn collect_signals(self) -> Result<SignalBlock, RunError> {
        let mut collector = SignalCollector::default();
        self.run(&mut [&mut collector], &mut |_| {})?;
        Ok(collector
            .into_signals()
            .expect("a plan's duration gives output samples"))
    }

    /// Stream every block of the mode through the stages and `outputs`; `simulated` is told the
    /// seconds of driveline time done (warm-up, then each block's).
    pub fn run(
        self,
        outputs: &mut [&mut dyn ModeOutput],
        simulated: &mut dyn FnMut(f64),
    ) -> Result<ModeOutcome, RunError> {
        let Self {
            mut simulate,
            block_samples,
            beside,
            mut downstream,
            mut dependents,
        } = self;
        let n = block_samples.max(1);
        if !beside {
            while let Some(fine) = downstream
                .timer
                .time(Timed::Simulate, || simulate.next_block(n))?
            {
                downstream.block(&fine, outputs, simulated)?;
                Downstream::dependents_block(&mut dependents, &fine)?;
            }
            return downstream.finish_with(outputs, dependents);
        }
        // Two blocks in flight: enough to keep both threads busy, and memory stays bounded.
        let (sender, receiver) = std::sync::mpsc::sync_channel(2);
        std::thread::scope(|scope| {
            let simulation = scope.spawn(move || {
                let mut seconds = 0.0;
                loop {
                    let started = Instant::now();
                    let next = simulate.next_block(n);
                    seconds += started.elapsed().as_secs_f64();
                    let last = !matches!(next, Ok(Some(_)));
                    // A closed channel: the other stages stopped at an error of their own.
                    if sender.send(next).is_err() || last {
                        return seconds;
                    }
                }
            });
            for next in receiver {
                let Some(fine) = next? else { break };
                downstream.block(&fine, outputs, simulated)?;
                Downstream::dependents_block(&mut dependents, &fine)?;
            }
            let seconds = simulation
                .join()
                .expect("the simulation thread does not panic");
            downstream.timer.add(Timed::Simulate, seconds);
            downstream.finish_with(outputs, dependents)
        })
    }
}

/// The loaded pairs of `planned`, from the engine to the load.
fn engaged_pairs(planned: &PlannedMode) -> Vec<EngagedPair> {
    let driveline = planned.model.driveline();
    planned
        .loaded_meshes()
        .iter()
        .map(|&m| {
            let mesh = &driveline.meshes[m];
            let pair = driveline
                .gear_pair(m)
                .expect("a loaded mesh is a gear pair");
            EngagedPair {
                mesh: mesh.name.clone(),
                pinion: driveline.bodies[mesh.pinion].name.clone(),
                wheel: driveline.bodies[mesh.wheel].name.clone(),
                pinion_base_radius_m: pair.pinion.base_radius_m(),
                pinion_teeth: pair.pinion.teeth,
            }
        })
        .collect()
}

impl<'a> Downstream<'a> {
    /// The stages of `plan` after `simulate` for `planned` in `realization`, reading fine blocks
    /// of `layout`; `label` names the mode in the timings.
    fn new(
        plan: &'a Plan,
        planned: &'a PlannedMode,
        realization: u32,
        label: &str,
        layout: &Arc<SignalLayout>,
    ) -> Self {
        let model = &planned.model;
        let driveline = model.driveline();
        let pairs = engaged_pairs(planned);
        let sampler = OutputSampler::new(
            layout,
            fine_grid_factor(plan) as usize,
            plan.settings.sample_count(),
            plan.anti_aliasing.clone(),
        );
        let fine_rate_hz = fine_grid(plan).sample_rate_hz;
        // Sample times from 0 to the duration, half a fine sample of tolerance, without the
        // margins the filter needs.
        let half_sample_s = 0.5 / fine_rate_hz;
        let window_s = (-half_sample_s, plan.settings.duration_s - half_sample_s);
        let stages = plan.stages;
        let fatigue = &plan.fatigue;
        let mesh_force: Vec<MeshForceStage> = pairs
            .iter()
            .filter(|_| stages.mesh_force)
            .map(|pair| {
                MeshForceStage::new(layout, pair).expect("the blocks carry the pair's signals")
            })
            .collect();
        // The spectra are written for realization 0 only.
        let load_spectrum = (stages.mesh_force && realization == 0).then(|| {
            let first = planned.loaded_meshes()[0];
            let pinion = driveline.gear_pair(first).expect("a gear pair").pinion;
            LoadSpectrumStage::new(
                layout,
                &pairs[0].force(),
                planned.mode.pto_torque_nm,
                planned.engine_torque_nm / pinion.base_radius_m(),
                fatigue.method,
            )
            .expect("simulate writes the load and the pair's force")
        });
        let histories = &planned.histories;
        let tooth_stress: Vec<ToothStressStage> = planned
            .loaded_meshes()
            .iter()
            .zip(&pairs)
            .zip(&histories.feeds)
            .zip(&planned.load_factors)
            .filter(|_| stages.tooth_stress)
            .map(|(((&m, pair), &feed), factors)| {
                let teeth = ToothStressModel::new(
                    &driveline
                        .gear_pair(m)
                        .expect("the plan built the model from gears"),
                    &driveline.material,
                    model.mesh_stiffness(m).clone(),
                    model.mesh_conditions(m).contact,
                    factors.applied,
                )
                .expect("the plan checked the rims");
                ToothStressStage::new(layout, &pair.mesh, &pair.pinion, teeth, feed)
                    .expect("simulate writes the pair's signals")
            })
            .collect();
        let rainflow = (stages.tooth_stress && stages.rainflow).then(|| {
            let teeth: Vec<u32> = histories.histories.iter().map(|h| h.teeth).collect();
            let hysteresis = vec![fatigue.hysteresis_pa; teeth.len()];
            ToothRainflow::new(&teeth, fatigue.method, &hysteresis, plan.cycles)
        });
        let merge =
            (stages.tooth_stress && histories.merged()).then(|| HistoryMerge::new(histories));
        Self {
            plan,
            planned,
            pairs,
            sampler,
            window_s,
            fine_rate_hz,
            mesh_force,
            load_spectrum,
            tooth_stress,
            merge,
            mesh_samples: Vec::new(),
            tooth_samples: Vec::new(),
            rainflow,
            output_samples: 0,
            warmed_up: false,
            timer: StageTimer::new(label),
        }
    }

    /// A block through the stages of a chain's dependents, which have no outputs of their own.
    fn dependents_block(dependents: &mut [Downstream], fine: &SignalBlock) -> Result<(), RunError> {
        for dependent in dependents {
            dependent.block(fine, &mut [], &mut |_| {})?;
        }
        Ok(())
    }

    /// [`Self::finish`], the dependents' outcomes with it.
    fn finish_with(
        self,
        outputs: &mut [&mut dyn ModeOutput],
        dependents: Vec<Downstream<'a>>,
    ) -> Result<ModeOutcome, RunError> {
        let mut outcome = self.finish(outputs)?;
        outcome.dependents = dependents
            .into_iter()
            .map(|d| d.finish(&mut []))
            .collect::<Result<_, _>>()?;
        Ok(outcome)
    }

    /// One block of the fine grid through every stage and output.
    fn block(
        &mut self,
        fine: &SignalBlock,
        outputs: &mut [&mut dyn ModeOutput],
        simulated: &mut dyn FnMut(f64),
    ) -> Result<(), RunError> {
        crate::interrupt::check()?;
        let (start, end) = self.window_s;
        let analysed = fine.range_within(start, end);
        let analysed_s = analysed.len() as f64 / self.fine_rate_hz;
        let block = self.sample(fine);
        self.mesh_force(&block);
        self.tooth_stress(fine, analysed, outputs);
        for output in outputs.iter_mut() {
            let timed = output.timed();
            self.timer.time(timed, || output.block(&block))?;
        }
        self.output_samples += block.len();
        let warmup = if self.warmed_up {
            0.0
        } else {
            self.plan.settings.warmup_s
        };
        self.warmed_up = true;
        simulated(warmup + analysed_s);
        Ok(())
    }

    /// The stages closed once the last block is through.
    fn finish(mut self, outputs: &mut [&mut dyn ModeOutput]) -> Result<ModeOutcome, RunError> {
        let mesh = std::mem::take(&mut self.mesh_force)
            .into_iter()
            .filter_map(MeshForceStage::finish)
            .collect();
        let stress_peaks_pa = (!self.tooth_stress.is_empty()).then(|| {
            let mut peaks = vec![0.0f64; self.planned.histories.histories.len()];
            for (stage, feed) in self.tooth_stress.iter().zip(&self.planned.histories.feeds) {
                for role in GearRole::ALL {
                    let side = feed.side(role);
                    for (failure, history) in [
                        (FailureMode::Bending, side.bending),
                        (FailureMode::Contact, side.contact),
                    ] {
                        let peak = &mut peaks[history as usize];
                        *peak = peak.max(stage.peak_pa(role, failure));
                    }
                }
            }
            peaks
        });
        let cycles = self.rainflow(outputs);
        let damage = self.damage(cycles.as_ref());
        let residue = self.plan.fatigue.residue;
        Ok(ModeOutcome {
            pairs: self.pairs,
            mesh,
            spectra: self.load_spectrum.map(|s| s.finish(residue)),
            stress_peaks_pa,
            cycles,
            damage,
            output_samples: self.output_samples,
            timer: self.timer,
            dependents: Vec::new(),
        })
    }

    /// The output samples a fine block completes.
    fn sample(&mut self, fine: &SignalBlock) -> SignalBlock {
        let sampler = &mut self.sampler;
        self.timer
            .time(Timed::OutputSampling, || sampler.push(fine))
    }

    /// `mesh_force`, with the load spectra, over output samples.
    fn mesh_force(&mut self, block: &SignalBlock) {
        let (stage, spectra) = (&mut self.mesh_force, &mut self.load_spectrum);
        self.timer.time(Timed::MeshForce, || {
            for stage in stage.iter_mut() {
                stage.push(block);
            }
            if let Some(spectra) = spectra {
                spectra.push(block);
            }
        });
    }

    /// `tooth_stress` over the samples `analysed` of a fine block (its part in the analysed
    /// window); its samples to `rainflow` and the outputs.
    fn tooth_stress(
        &mut self,
        fine: &SignalBlock,
        analysed: std::ops::Range<usize>,
        outputs: &mut [&mut dyn ModeOutput],
    ) {
        if self.tooth_stress.is_empty() {
            return;
        }
        self.stresses(Some((fine, analysed)));
        self.pass_on(outputs);
    }

    /// Every loaded mesh's `tooth_stress` stage over `window` (a fine block and its analysed
    /// samples), or finished without one, its samples into `tooth_samples`: as they come for one
    /// mesh, merged for several.
    fn stresses(&mut self, window: Option<(&SignalBlock, std::ops::Range<usize>)>) {
        fn step(
            stage: &mut ToothStressStage,
            window: &Option<(&SignalBlock, std::ops::Range<usize>)>,
            out: &mut impl FnMut(ToothSample),
        ) {
            match window {
                Some((fine, analysed)) => stage.push(fine, analysed.clone(), out),
                None => stage.finish(out),
            }
        }
        let Self {
            tooth_stress,
            merge,
            mesh_samples,
            tooth_samples,
            timer,
            ..
        } = self;
        timer.time(Timed::ToothStressRainflow, || {
            tooth_samples.clear();
            match merge {
                None => {
                    for stage in tooth_stress.iter_mut() {
                        step(stage, &window, &mut |s| tooth_samples.push(s));
                    }
                }
                Some(merge) => {
                    for (k, stage) in tooth_stress.iter_mut().enumerate() {
                        mesh_samples.clear();
                        step(stage, &window, &mut |s| mesh_samples.push(s));
                        merge.push(k, mesh_samples);
                    }
                    merge.drain(tooth_samples);
                }
            }
        });
    }

    /// The last tooth samples, and the `rainflow` stage closed with the plan's residue policy.
    fn rainflow(&mut self, outputs: &mut [&mut dyn ModeOutput]) -> Option<ToothCycles> {
        if !self.tooth_stress.is_empty() {
            self.stresses(None);
            self.pass_on(outputs);
        }
        let (rainflow, residue) = (&mut self.rainflow, self.plan.fatigue.residue);
        self.timer.time(Timed::ToothStressRainflow, || {
            rainflow.take().map(|counters| counters.finish(residue))
        })
    }

    /// A block's tooth samples, in the order the stage gave them, to the `rainflow` stage and to
    /// every output: one tight loop each, which costs less than one closure doing all.
    fn pass_on(&mut self, outputs: &mut [&mut dyn ModeOutput]) {
        let (rainflow, samples) = (&mut self.rainflow, &self.tooth_samples);
        self.timer.time(Timed::ToothStressRainflow, || {
            if let Some(counters) = rainflow {
                samples.iter().for_each(|&s| counters.push(s));
            }
            for output in outputs.iter_mut() {
                output.tooth_samples(samples);
            }
        });
    }

    /// `damage`: each gear's worst tooth on its permissible curve of this mode.
    fn damage(&mut self, cycles: Option<&ToothCycles>) -> Vec<GearDamage> {
        let (plan, planned) = (self.plan, self.planned);
        match cycles.filter(|_| plan.stages.damage) {
            Some(cycles) => self
                .timer
                .time(Timed::Damage, || rate_mode(plan, planned, cycles)),
            None => Vec::new(),
        }
    }
}

/// The `damage` stage of `planned` on its counted `cycles`: each stress history's worst tooth on
/// its permissible curve of the mode.
pub(crate) fn rate_mode(
    plan: &Plan,
    planned: &PlannedMode,
    cycles: &ToothCycles,
) -> Vec<GearDamage> {
    let failures: Vec<FailureMode> = planned
        .histories
        .histories
        .iter()
        .map(|h| h.failure)
        .collect();
    rate_gears(
        cycles,
        &plan.fatigue.rating,
        &failures,
        &planned.rating.curves,
        plan.settings.duration_s,
    )
}

/// The settings `plan`'s simulator runs with: its fine grid, the margins the anti-aliasing
/// filter reads either side of the window, and the accelerations sampled as the filter was
/// designed for.
fn fine_grid(plan: &Plan) -> SimulationSettings {
    let factor = fine_grid_factor(plan);
    SimulationSettings {
        sample_rate_hz: plan.settings.sample_rate_hz * f64::from(factor),
        steps_per_sample: plan.settings.steps_per_sample / factor,
        margin_samples: plan
            .anti_aliasing
            .as_ref()
            .map_or(0, AntiAliasingFilter::delay),
        accelerations: if plan.anti_aliasing.is_some() {
            FILTERED_ACCELERATIONS
        } else {
            AccelerationSampling::Instantaneous
        },
        ..plan.settings
    }
}

/// The fine grid over the output rate: the plan's oversampling when the tooth stresses or the
/// anti-aliasing filter read it, else 1.
pub fn fine_grid_factor(plan: &Plan) -> u32 {
    if plan.stages.tooth_stress || plan.anti_aliasing.is_some() {
        plan.fatigue.oversampling
    } else {
        1
    }
}

/// The load of `planned`'s mode in `realization`, simulated with `settings`.
fn load_of(
    plan: &Plan,
    planned: &PlannedMode,
    realization: u32,
    settings: &SimulationSettings,
) -> LoadTorque {
    let mode = &planned.mode;
    match &plan.load {
        LoadPlan::Constant => LoadTorque::Constant {
            torque_nm: mode.pto_torque_nm,
        },
        LoadPlan::RotaryTiller(tiller) => LoadTorque::RotaryTiller(RotaryTillerLoad::new(
            *tiller,
            mode.pto_torque_nm,
            derive_seed(plan.seed, &mode.id, realization),
        )),
        LoadPlan::Measured { record, playback } => LoadTorque::Measured(MeasuredLoad::new(
            record.clone(),
            *playback,
            settings.analysis_start_s(),
            rpm_to_rad_per_s(mode.pto_speed_rpm),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Group 6 of the 1000 position for 50 ms after 50 ms, simulated alone.
    fn group6(extra: &str) -> Plan {
        let text = format!(
            "name: t\ndriveline: {{preset: shao2022}}\ndrive_modes: {{preset: table5, only: [pto1000-g06]}}\n\
             simulation: {{duration_s: 0.05, warmup_s: 0.05{extra}}}\nstages: [simulate]\nrerun: off\n"
        );
        Plan::from_yaml("t.yaml", &text).unwrap()
    }

    #[test]
    fn a_run_has_the_requested_samples_and_the_engaged_pair() {
        let plan = group6("");
        let planned = &plan.modes[0];
        let chain = ModeChain::new(&plan, planned, 0, "g06", OutputSignals::Every).unwrap();
        assert_eq!(chain.pairs().len(), 1);
        assert_eq!(chain.pairs()[0].mesh, "2-4");
        assert_eq!(chain.collect_signals().unwrap().len(), 300);
        assert!((planned.mesh_frequency_hz(0) - 683.33).abs() < 0.01);
    }

    #[test]
    fn results_do_not_depend_on_the_block_size() {
        let signals = |block_s: &str| {
            let plan = group6(&format!(", block_s: {block_s}"));
            ModeChain::new(&plan, &plan.modes[0], 0, "g06", OutputSignals::Every)
                .unwrap()
                .collect_signals()
                .unwrap()
        };
        let whole = signals("1");
        // 1, 7 and 64 output samples at 6 kHz.
        for block_s in ["1.6667e-4", "1.16667e-3", "0.0106667"] {
            assert_eq!(signals(block_s), whole, "blocks of {block_s} s");
        }
    }

    #[test]
    fn a_chain_carrying_the_analysed_signals_finds_what_one_carrying_every_signal_does() {
        // Group 6 of the 540 position with every stage: the 1000 pair idles, and its gears'
        // signals are neither recorded nor filtered.
        let plan = Plan::from_yaml(
            "t.yaml",
            "name: t\ndriveline: {preset: shao2022}\ndrive_modes: {preset: table5, only: [pto540-g06]}\n\
             simulation: {duration_s: 0.05, warmup_s: 0.05}\n\
             stages: [simulate, mesh_force, tooth_stress, rainflow, damage]\nrerun: off\n",
        )
        .unwrap();
        let outcome = |signals| {
            let chain = ModeChain::new(&plan, &plan.modes[0], 0, "g06", signals).unwrap();
            let names = chain.layout().names().to_vec();
            (names, chain.run(&mut [], &mut |_| {}).unwrap())
        };
        let (every, all) = outcome(OutputSignals::Every);
        let (analysed, some) = outcome(OutputSignals::Analysed);
        assert!(every.iter().any(|n| n.starts_with("gear4.")), "{every:?}");
        assert!(
            !analysed.iter().any(|n| n.starts_with("gear4.")),
            "{analysed:?}"
        );
        assert!(analysed.len() < every.len() / 2, "{analysed:?}");
        // Bit for bit: the stages read the same samples of the same trajectory.
        assert_eq!(some.mesh, all.mesh);
        assert_eq!(some.stress_peaks_pa, all.stress_peaks_pa);
        assert_eq!(some.damage, all.damage);
        assert_eq!(some.spectra, all.spectra);
        assert_eq!(some.cycles, all.cycles);
        assert_eq!(some.output_samples, all.output_samples);
        assert!(!some.damage.is_empty() && some.spectra.is_some() && some.cycles.is_some());
    }

    #[test]
    fn the_simulation_on_a_thread_of_its_own_gives_the_same_signals_and_errors() {
        let plan = group6(", block_s: 0.01");
        let chain =
            || ModeChain::new(&plan, &plan.modes[0], 0, "g06", OutputSignals::Every).unwrap();
        assert_eq!(
            chain().with_simulation_beside().collect_signals().unwrap(),
            chain().collect_signals().unwrap()
        );
        // Gear 4 a thousandth of a millimetre wide, idling in the 540 position, its teeth a
        // frozen spring: the plan's checks pass, and its mesh deflects beyond 1 mm within half a
        // millisecond.
        let unstable = Plan::from_yaml(
            "t.yaml",
            "name: t\ndriveline: {preset: shao2022, mesh_contact: loaded, gears: [{}, {}, {}, {face_width_mm: 0.001}]}\n\
             drive_modes: {preset: table5, only: [pto540-g06]}\n\
             simulation: {duration_s: 0.05, warmup_s: 0.05}\nstages: [simulate]\nrerun: off\n",
        )
        .unwrap();
        for beside in [false, true] {
            let mut chain = ModeChain::new(
                &unstable,
                &unstable.modes[0],
                0,
                "g06",
                OutputSignals::Analysed,
            )
            .unwrap();
            if beside {
                chain = chain.with_simulation_beside();
            }
            match chain.run(&mut [], &mut |_| {}) {
                Err(RunError::Simulation(e)) => assert!(e.to_string().contains("g06"), "{e}"),
                Err(e) => panic!("expected the divergence, got {e}"),
                Ok(_) => panic!("expected the divergence"),
            }
        }
    }

    #[test]
    fn every_position_of_the_four_speed_box_passes_the_engines_power_to_the_load() {
        use ptolife_stages::dynamics::signal::{Quantity, Signal};
        let text = include_str!("../../examples/four-speed-pto.yaml").replace(
            "excitation:",
            "simulation: { duration_s: 0.2, warmup_s: 0.2 }\nstages: [simulate]\nrerun: off\nexcitation:",
        );
        let plan = Plan::from_yaml("four-speed.yaml", &text).unwrap();
        for planned in &plan.modes {
            let signals = ModeChain::new(&plan, planned, 0, &planned.mode.id, OutputSignals::Every)
                .unwrap()
                .collect_signals()
                .unwrap();
            let column = |signal: Signal| signals.column(&signal).unwrap().to_vec();
            let mean_power = |torque: Vec<f64>, speed: Vec<f64>| {
                torque.iter().zip(&speed).map(|(t, w)| t * w).sum::<f64>() / torque.len() as f64
            };
            let engine = mean_power(
                column(Signal::excitation(Quantity::EngineTorque)),
                column(Signal::body("engine", Quantity::Speed)),
            );
            let load = mean_power(
                column(Signal::excitation(Quantity::LoadTorque)),
                column(Signal::body("stub", Quantity::Speed)),
            );
            // The three idle gears' drags, 2 N·m each at their own speeds: about 1 % of the 56 kW
            // of the 540 position.
            let driveline = planned.model.driveline();
            let drags: f64 = driveline
                .drags
                .iter()
                .map(|d| {
                    let speed = column(Signal::body(
                        &driveline.bodies[d.body].name,
                        Quantity::Speed,
                    ));
                    d.torque_nm * speed.iter().map(|w| w.abs()).sum::<f64>() / speed.len() as f64
                })
                .sum();
            // The tooth friction of every mesh, as each mesh's signal says: about 1 % of the
            // power per loaded mesh.
            let friction: f64 = driveline
                .meshes
                .iter()
                .map(|m| {
                    let loss = column(Signal::mesh(&m.name, Quantity::MeshFrictionLoss));
                    loss.iter().sum::<f64>() / loss.len() as f64
                })
                .sum();
            // The rotation's kinetic energy the window ends with over the one it starts with, per
            // second: a 0.1 % swing of the stub's speed is some 80 W.
            let window_s = signals.len() as f64 / plan.settings.sample_rate_hz;
            let stored: f64 = driveline
                .bodies
                .iter()
                .map(|b| {
                    let speed = column(Signal::body(&b.name, Quantity::Speed));
                    let (first, last) = (speed[0], speed[speed.len() - 1]);
                    0.5 * b.inertia_kg_m2 * (last * last - first * first) / window_s
                })
                .sum();
            // What the engine gives, the load takes, less the drags, the tooth friction and the
            // change in kinetic energy: the rest, what the dampers dissipate and what the springs
            // store, is below 0.1 % of the power; a drag, a friction moment or a mesh force of
            // the wrong sign would be a per cent or more.
            let lost = (engine - load - drags - friction - stored) / engine;
            assert!(
                lost.abs() < 1e-3,
                "{}: {engine} W in, {load} W out, {drags} W in the drags, {friction} W in the \
                 teeth, {stored} W stored",
                planned.mode.id
            );
        }
    }

    #[test]
    fn the_timer_adds_each_stages_time_to_its_column() {
        let mut timer = StageTimer::new("m");
        let work = || (0..100_000u64).map(std::hint::black_box).sum::<u64>();
        let x = timer.time(Timed::Damage, work);
        timer.time(Timed::Damage, work);
        assert_eq!(x, 4_999_950_000);
        let t = timer.timings();
        assert_eq!(t.mode_id, "m");
        // Some time went to `damage`, none anywhere else.
        assert!(t.damage_s > 0.0, "{t:?}");
        let others = [
            t.simulate_s,
            t.output_sampling_s,
            t.mesh_force_s,
            t.tooth_stress_rainflow_s,
            t.signals_write_s,
            t.cycles_write_s,
            t.recording_s,
        ];
        assert!(others.iter().all(|&s| s == 0.0), "{t:?}");
    }
}
