//! `ptolife-stages` owns ptolife's computations, in two halves joined by one value, the engaged
//! pair's mesh force. [`dynamics`] is the driveline: involute geometry, the mesh stiffness by the
//! potential energy method, the lumped-parameter network, its equations of motion, the
//! integrator, the streaming `simulate` stage with its output sampling, the `mesh_force` stage,
//! and the signals all of them exchange ([`dynamics::signal`]). [`fatigue`] is the rating: the
//! tooth stresses by ISO 6336, rainflow counting, from-to matrices, S-N curves and the permissible
//! stresses, and Miner damage per gear, drive mode and duty cycle. Beside them: the statistics the
//! summary and the validation read ([`statistics`]), the distributions and Latin hypercube of an
//! uncertainty study ([`uncertainty`]), the one random stream ([`random::SplitMix64`]), the typed
//! parameter errors ([`parameter`]) and the macro that defines a named vocabulary once
//! ([`vocabulary!`]). It owns no files, YAML,
//! threads or logging: those are the pipeline's.
//!
//! Main types, dynamics: [`dynamics::gear::GearPair`], [`dynamics::mesh_stiffness::MeshStiffness`],
//! [`dynamics::network::DrivelineNetwork`] (a gearbox's bodies and elements with its gear
//! positions), [`dynamics::driveline::Driveline`] (one position's bodies and elements as data),
//! [`dynamics::model::DrivelineModel`] (the assembled equations), [`dynamics::simulate::Simulator`]
//! (the `simulate` stage), [`dynamics::output_sampler::OutputSampler`] (the output rate from the
//! fine grid, the accelerations through the acquisition's anti-aliasing filter),
//! [`dynamics::mesh_force::MeshForceStage`], [`dynamics::signal::Signal`] (owner + quantity, its
//! column name and Rerun path) with [`dynamics::signal::SignalBlock`],
//! [`dynamics::modes::NaturalModes`] (the linearised network's natural modes), and
//! [`dynamics::shao2022::Shao2022Parameters`] (the paper's driveline, documented value by value).
//!
//! Main types, fatigue: [`fatigue::tooth_stress::ToothStressStage`] (every tooth's root and flank
//! stress), [`fatigue::rainflow::RainflowCounter`] (streaming ASTM E1049 / four-point counting)
//! and [`fatigue::tooth_rainflow::ToothRainflow`] (the `rainflow` stage, one counter per tooth),
//! [`fatigue::from_to::FromToMatrix`], [`fatigue::sn_curve::SnCurve`] with
//! [`fatigue::sn_curve::DamageScatter`], [`fatigue::rating::FatigueRating`] (the permissible side
//! of ISO 6336), [`fatigue::damage::rate_gears`] (the `damage` stage: worst tooth, life, safety
//! factor) and [`fatigue::damage::rate_duty_cycle`] (the duty cycle and its limiting row), and
//! the names of [`fatigue::vocabulary`].

#![warn(missing_docs)]

pub mod dynamics;
pub mod fatigue;
pub mod parameter;
pub mod random;
pub mod statistics;
pub mod uncertainty;
pub mod vocabulary;
