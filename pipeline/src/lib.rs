//! `ptolife-pipeline` owns turning a pipeline file into results: the YAML schema ([`spec`]), the
//! embedded presets ([`presets`]), resolution and checking into a [`Plan`] with every parameter
//! explicit ([`plan`]), and running it — one rayon task per drive mode, blocks streamed through
//! the stages, outputs staged and committed whole ([`run`]) — and the Rerun recording of every
//! signal ([`recording`]). The numerics stay in
//! `ptolife-stages`, the table layout in `ptolife-reports`.
//!
//! Main types: [`Plan`], [`PlanError`], [`RunOptions`], [`RunReport`], and for one mode of a
//! plan [`run::ModeChain`].

pub mod locate;
pub mod plan;
pub mod presets;
pub mod recording;
pub mod run;
pub mod spec;
mod units;

pub use plan::{Plan, PlanError};
pub use run::{run, RunError, RunOptions, RunReport};
