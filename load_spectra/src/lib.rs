//! `ptolife-load-spectra` owns what drives the driveline model: the drive modes (the paper's
//! Table 5 and user lists), the engine torque with the firing pulses of a six-cylinder four-stroke
//! diesel, and the machinery load at the PTO. It does not own the model itself (that is
//! `ptolife-stages`), nor files or YAML.
//!
//! Main types: [`DriveMode`], [`EngineTorque`], [`LoadTorque`], and [`DriveExcitation`], which
//! implements the model's [`ptolife_stages::simulate::Excitation`].

pub mod drive_mode;
pub mod excitation;

pub use drive_mode::{table5, DriveMode, DriveModeError};
pub use excitation::{DriveExcitation, EngineTorque, FiringHarmonic, LoadTorque};
pub use ptolife_stages::shao2022::GearPosition;
