//! ptolife's integration tests, in one binary (every extra test binary is another link of the
//! whole dependency tree).

mod build;
mod cli;
mod cluster;
mod docs;
mod driveline;
mod fatigue;
mod field;
mod outputs;
mod paper_validation;
mod recording;
mod report;
mod robustness;
mod variants;
