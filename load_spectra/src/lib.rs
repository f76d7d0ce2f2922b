//! `ptolife-load-spectra` owns what drives the driveline model: the drive modes (the paper's
//! Table 5 and user lists), the engine torque with the firing pulses of a six-cylinder four-stroke
//! diesel, and the machinery load at the PTO: constant, a rotary tiller with blade impacts and a
//! random soil component, or a measured record played back — and the spectra of those loads:
//! time at level and the from-to matrix of the PTO torque and the mesh force
//! ([`load_spectrum::LoadSpectrumStage`]). It does not own the model itself (that is
//! `ptolife-stages`), nor files or YAML: a measured record arrives as checked columns.
//!
//! Main types: [`DriveMode`], [`EngineTorque`], [`LoadTorque`] ([`RotaryTillerLoad`],
//! [`MeasuredLoad`]), and [`DriveExcitation`], which implements the model's
//! [`ptolife_stages::dynamics::simulate::Excitation`].

#![warn(missing_docs)]

pub mod drive_mode;
pub mod excitation;
pub mod load_spectrum;
pub mod measured;
pub mod random;
pub mod rotary_tiller;
pub mod soil;

pub use drive_mode::{table5, DriveMode, DriveModeError};
pub use excitation::{DriveExcitation, EngineField, EngineTorque, FiringHarmonic, LoadTorque};
pub use measured::{MeasuredLoad, MeasuredRecord, Playback, RecordColumn, RecordError};
pub use random::derive_seed;
pub use rotary_tiller::{RotaryTiller, RotaryTillerLoad, TillerField};
pub use soil::{SoilProcess, SoilSpectrum};
