//! `ptolife` predicts the fatigue life of the gears of a tractor's PTO driveline from simulated
//! mesh forces. This facade re-exports the workspace's libraries so that tests and users have one
//! entry point: [`stages`] (the computations), [`load_spectra`] (drive modes and excitation),
//! [`pipeline`] (running drive modes) and [`reports`] (tables for people).

#![warn(missing_docs)]

pub use ptolife_load_spectra as load_spectra;
pub use ptolife_pipeline as pipeline;
pub use ptolife_reports as reports;
pub use ptolife_stages as stages;
