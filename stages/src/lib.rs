pub mod gear;
pub mod mesh_stiffness;
