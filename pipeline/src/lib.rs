//! `ptolife-pipeline` owns turning a pipeline file into results: the file's types ([`spec`]), the
//! embedded presets ([`presets`]), the plan in two phases — the presets expanded into one complete
//! file, then that file checked into a [`Plan`] with nothing optional left ([`plan`]) — and
//! running it: one rayon task per drive mode, each a [`run::ModeChain`] of named stages over
//! blocks, outputs staged and committed whole ([`run`]), and the Rerun recording of every signal
//! ([`recording`]); several designs of one file compared ([`study`]); a run split into shards
//! for a cluster's job array and merged back ([`shard`]); each gear position's natural modes
//! ([`modes`]). The numerics stay in
//! `ptolife-stages`, the table layout in `ptolife-reports`.
//!
//! Main types: [`Pipeline`] (a [`Plan`] or a [`Study`]), [`PlanError`], [`RunOptions`],
//! [`RunReport`], [`StudyReport`], and for one mode of a plan [`run::ModeChain`].

#![warn(missing_docs)]

pub mod calibrate;
pub mod interrupt;
pub mod locate;
pub mod modes;
pub mod plan;
pub mod presets;
pub mod recording;
pub mod run;
pub mod shard;
pub mod spec;
pub mod starter;
pub mod study;
mod units;

pub use plan::{Plan, PlanCost, PlanError};
pub use run::{run, Reuse, RunError, RunOptions, RunReport, StagingPolicy};
pub use study::{run_study, Pipeline, Study, StudyReport};
