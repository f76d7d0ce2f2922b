//! `ptolife-stages` owns ptolife's computations: the involute gear geometry, the time-varying mesh
//! stiffness by the potential energy method, the lumped-parameter driveline network and its
//! equations of motion, the time integrator and the streaming `simulate` stage, the fatigue chain
//! (tooth stress, rainflow counting, S-N curves, Miner damage), and the signal statistics the
//! validation reads. It owns no files, YAML, threads or logging: those are the pipeline's.
//!
//! Main types: [`gear::GearPair`], [`mesh_stiffness::MeshStiffness`], [`driveline::Driveline`]
//! (bodies and elements as data), [`model::DrivelineModel`] (the assembled equations),
//! [`simulate::Simulator`] (the `simulate` stage, yielding [`simulate::SignalBlock`]s),
//! [`output_sampler::OutputSampler`] (the output rate from the fine grid, the accelerations
//! through a data acquisition's anti-aliasing filter),
//! [`mesh_force::MeshForceStage`] (the `mesh_force` stage: the engaged pair's force and vibration),
//! [`rainflow::RainflowCounter`] (streaming ASTM E1049 counting with residue policies) and
//! [`rainflow::RainflowMatrix`], [`sn_curve::SnCurve`] with [`sn_curve::MinerRule`] (damage and the
//! safety factor on stress) and [`sn_curve::DamageScatter`] (failure probability),
//! [`rating::FatigueRating`] (the permissible side of ISO 6336: the strength factors of every gear
//! and its [`rating::PermissibleCurve`]s),
//! [`tooth_stress::ToothStressStage`] (the `tooth_stress` stage: every tooth's root and flank
//! stress by ISO 6336-3 method B and ISO 6336-2), [`damage::ToothRainflow`] (the `rainflow`
//! stage, one counter per tooth) and [`damage::rate_gears`] (the `damage` stage: worst tooth,
//! life, safety factor) with [`damage::rate_duty_cycle`], [`load_spectrum::LoadSpectrumStage`]
//! (time at level and the rainflow matrix of PTO torque and mesh force, in bounded memory),
//! [`shao2022::Shao2022Parameters`] (the paper's driveline presets), [`statistics::SummaryStatistics`],
//! [`statistics::StreamingPercentiles`] (percentiles in fixed memory, with their error bound) and
//! [`statistics::welch_psd`].

pub mod dynamics;
pub mod fatigue;
pub mod parameter;
pub mod statistics;
pub mod vocabulary;
