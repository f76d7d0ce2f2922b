//! One drive mode end to end, for the validation tests and the benchmark: the driveline for the
//! mode's gear position at its operating point, its excitation, and the `simulate` stage streamed
//! block by block through the output sampling into the whole signal record.

use ptolife_load_spectra::{DriveExcitation, DriveMode, EngineTorque, LoadTorque};
use ptolife_stages::dynamics::driveline::ParameterError;
use ptolife_stages::dynamics::model::{DrivelineModel, OperatingPoint};
use ptolife_stages::dynamics::output_sampler::{AntiAliasing, AntiAliasingFilter, OutputSampler};
use ptolife_stages::dynamics::shao2022::Network;
use ptolife_stages::dynamics::shao2022::Shao2022Parameters;
use ptolife_stages::dynamics::signal::{SignalBlock, SignalLayout};
use ptolife_stages::dynamics::simulate::{
    Excitation, Governor, SimulationError, SimulationSettings, Simulator,
};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How the engine torque is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineModel {
    /// Constant torque.
    Constant,
    /// `diesel-6cyl`: firing pulses of orders 3, 6, 9 ([`EngineTorque::diesel_6cyl`]).
    Diesel6Cyl,
}

impl EngineModel {
    /// The engine torque with mean `mean_nm`.
    pub fn torque(self, mean_nm: f64) -> EngineTorque {
        match self {
            EngineModel::Constant => EngineTorque::constant(mean_nm),
            EngineModel::Diesel6Cyl => EngineTorque::diesel_6cyl(mean_nm),
        }
    }
}

/// Why a mode could not be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModeError {
    /// A bad parameter, found before integrating.
    #[error("drive mode {mode_id}: {source}")]
    Parameter {
        /// The mode.
        mode_id: String,
        /// What is wrong.
        source: ParameterError,
    },
    /// The simulation failed (diverged).
    #[error("drive mode {mode_id}: {source}")]
    Simulation {
        /// The mode.
        mode_id: String,
        /// What happened.
        source: SimulationError,
    },
}

/// The simulated signals of one drive mode and what it took.
#[derive(Debug, Clone)]
pub struct ModeRun {
    /// The drive mode.
    pub mode: DriveMode,
    /// Engine speed at the nominal PTO speed \[rad/s\].
    pub engine_speed_rad_per_s: f64,
    /// Mean engine torque \[N·m\].
    pub engine_torque_nm: f64,
    /// Mesh frequency of the engaged pair \[Hz\].
    pub mesh_frequency_hz: f64,
    /// Name of the engaged pair, `2-4` or `1-3`.
    pub engaged_pair: String,
    /// All samples of the analysed window.
    pub signals: SignalBlock,
    /// Wall time of the `simulate` stage (warm-up included).
    pub simulate_time: Duration,
}

/// Everything needed to run one drive mode.
#[derive(Debug, Clone)]
pub struct ModeSetup {
    /// The network the parameters build.
    pub network: Network,
    /// Its parameters.
    pub parameters: Shao2022Parameters,
    /// Engine torque model.
    pub engine: EngineModel,
    /// Simulation settings.
    pub settings: SimulationSettings,
    /// Governor gains.
    pub governor: Governor,
    /// Output samples per streamed block (default: 0.1 s of samples, the pipeline's
    /// `simulation.block_s`).
    pub block_samples: usize,
    /// The acquisition's low-pass on the accelerations (default: the sigma-delta-like filter of
    /// the pipeline's default), or none for instantaneous samples.
    pub anti_aliasing: Option<AntiAliasing>,
    /// The fine grid the filter reads, as a multiple of the output rate (default 5, the
    /// pipeline's `fatigue.oversampling`); a divisor of the steps per sample.
    pub oversampling: u32,
}

impl Default for ModeSetup {
    fn default() -> Self {
        let settings = SimulationSettings::default();
        Self {
            network: Network::Shao2022,
            parameters: Shao2022Parameters::default(),
            engine: EngineModel::Diesel6Cyl,
            block_samples: settings.sample_rate_hz as usize / 10,
            settings,
            governor: Governor::default(),
            anti_aliasing: Some(AntiAliasing::default()),
            oversampling: 5,
        }
    }
}

/// Pull every block out of `simulator` through `sampler`, handing each output block to
/// `on_block` as it is made.
pub fn stream_sampled<E: Excitation>(
    simulator: Simulator<E>,
    mut sampler: OutputSampler,
    block_samples: usize,
    mut on_block: impl FnMut(&SignalBlock),
) -> Result<(), SimulationError> {
    stream_blocks(simulator, block_samples, |fine| {
        on_block(&sampler.push(fine))
    })
}

/// Pull every block out of `simulator`, handing each to `on_block` as it is made.
pub fn stream_blocks<E: Excitation>(
    mut simulator: Simulator<E>,
    block_samples: usize,
    mut on_block: impl FnMut(&SignalBlock),
) -> Result<(), SimulationError> {
    while let Some(block) = simulator.next_block(block_samples.max(1))? {
        on_block(&block);
    }
    Ok(())
}

/// Run `mode` with a constant PTO load: engine torque = PTO torque / ratio, speed from the PTO
/// speed, simulated in blocks of `setup.block_samples`.
pub fn run_drive_mode(setup: &ModeSetup, mode: &DriveMode) -> Result<ModeRun, ModeError> {
    let parameter = |source: ParameterError| ModeError::Parameter {
        mode_id: mode.id.clone(),
        source,
    };
    mode.validate().map_err(|e| {
        parameter(ParameterError::new(
            format!("drive_modes[{}].{}", e.id, e.source.field),
            e.source.reason,
        ))
    })?;
    let driveline = setup
        .network
        .driveline(&setup.parameters, mode.gear_position)
        .ok_or_else(|| {
            parameter(ParameterError::new(
                "driveline.preset",
                "shao2022-reduced models the 1000 position only (paper Eq. 12); use shao2022 for 540 modes",
            ))
        })?;
    let ratio = driveline.transmission_ratio().map_err(parameter)?;
    let engaged_pair = driveline.meshes[driveline.engaged_mesh].name.clone();
    let engaged_index = driveline.engaged_mesh;
    let engine_speed = mode.engine_speed_rad_per_s(ratio);
    let engine_torque = mode.engine_torque_nm(ratio);
    let model = Arc::new(
        DrivelineModel::new(driveline)
            .and_then(|m| {
                m.at_operating_point(&OperatingPoint {
                    engine_speed_rad_per_s: engine_speed,
                    engine_torque_nm: engine_torque,
                    load_torque_nm: mode.pto_torque_nm,
                })
            })
            .map_err(parameter)?,
    );
    let excitation = DriveExcitation::new(
        setup.engine.torque(engine_torque),
        LoadTorque::Constant {
            torque_nm: mode.pto_torque_nm,
        },
    )
    .map_err(|e| parameter(ParameterError::new("excitation.engine", e.to_string())))?;
    let mesh_frequency_hz = model.mesh_frequency_hz(engaged_index, engine_speed);
    let simulation = |source: SimulationError| match source {
        SimulationError::Parameter(p) => parameter(p),
        other => ModeError::Simulation {
            mode_id: mode.id.clone(),
            source: other,
        },
    };
    let started = Instant::now();
    let mut signals: Option<SignalBlock> = None;
    let factor = if setup.anti_aliasing.is_some() {
        setup.oversampling.max(1)
    } else {
        1
    };
    let sampler = OutputSampler::new(
        &Arc::new(SignalLayout::of(&model)),
        factor as usize,
        setup.settings.sample_count(),
        setup
            .anti_aliasing
            .map(|a| AntiAliasingFilter::design(&a, factor as usize)),
    );
    let fine = SimulationSettings {
        sample_rate_hz: setup.settings.sample_rate_hz * f64::from(factor),
        steps_per_sample: (setup.settings.steps_per_sample / factor).max(1),
        margin_samples: sampler.margin_samples(),
        ..setup.settings
    };
    let simulator = Simulator::new(
        mode.id.clone(),
        model,
        excitation,
        setup.governor,
        engine_speed,
        fine,
    )
    .map_err(simulation)?;
    stream_sampled(
        simulator,
        sampler,
        setup.block_samples * factor as usize,
        |block| match &mut signals {
            Some(all) => all.append(block),
            None => signals = Some(block.clone()),
        },
    )
    .map_err(simulation)?;
    let signals = signals.ok_or_else(|| {
        parameter(ParameterError::new(
            "simulation.duration_s",
            "gives no output sample",
        ))
    })?;
    Ok(ModeRun {
        mode: mode.clone(),
        engine_speed_rad_per_s: engine_speed,
        engine_torque_nm: engine_torque,
        mesh_frequency_hz,
        engaged_pair,
        signals,
        simulate_time: started.elapsed(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ptolife_load_spectra::table5;

    fn short() -> ModeSetup {
        ModeSetup {
            settings: SimulationSettings {
                duration_s: 0.05,
                warmup_s: 0.05,
                ..Default::default()
            },
            ..Default::default()
        }
    }

    #[test]
    fn the_reduced_preset_refuses_540_modes() {
        let setup = ModeSetup {
            network: Network::Shao2022Reduced,
            ..short()
        };
        let err = run_drive_mode(&setup, &table5()[0]).unwrap_err();
        assert!(err.to_string().contains("driveline.preset"), "{err}");
    }

    #[test]
    fn a_run_has_the_requested_samples_and_the_engaged_pair() {
        let run = run_drive_mode(&short(), &table5()[17]).unwrap();
        assert_eq!(run.signals.len(), 300);
        assert_eq!(run.engaged_pair, "2-4");
        assert!((run.mesh_frequency_hz - 683.33).abs() < 0.01);
    }

    #[test]
    fn results_do_not_depend_on_the_block_size() {
        let mode = &table5()[17];
        let whole = run_drive_mode(
            &ModeSetup {
                block_samples: usize::MAX,
                ..short()
            },
            mode,
        )
        .unwrap();
        for block_samples in [1, 7, 64] {
            let pieces = run_drive_mode(
                &ModeSetup {
                    block_samples,
                    ..short()
                },
                mode,
            )
            .unwrap();
            assert_eq!(pieces.signals, whole.signals, "block of {block_samples}");
        }
    }
}
