//! Recorders: files written from the simulation state between steps.

pub mod binary;
pub mod checkpoint;
pub mod hash;
pub mod pile;
pub mod pvd;
pub mod vtk;
pub mod vtk_read;
pub mod vtu;
pub mod wall_mesh;
