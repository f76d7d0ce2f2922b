//! The dynamics half: the involute gear geometry, the teeth's compliances (`tooth_compliance`), the
//! time-varying mesh stiffness, its tables for the integrator (`phase_table`) and its tooth pairs
//! one by one for the instantaneous contact (`pair_contact`), the
//! lumped-parameter driveline network with its gear positions (`network`) and its equations of
//! motion with each mesh's place in the housing (`placement`), the natural modes (`modes`), the integrator, the streaming `simulate` stage and its
//! output sampling, the step RK4 can take on the network (`stability`), and the `mesh_force`
//! stage that summarises what the simulation gives.

pub mod driveline;
pub mod gear;
pub mod integrator;
pub mod mesh_force;
pub mod mesh_stiffness;
pub mod model;
pub mod modes;
pub mod network;
pub mod output_sampler;
pub mod pair_contact;
pub mod phase_table;
pub mod placement;
pub mod shao2022;
pub mod signal;
pub mod simulate;
pub mod speed;
pub mod stability;
pub mod tooth_compliance;
pub mod transmission_error;
