//! Recorders: files written from the simulation state between steps.

pub mod binary;
pub mod checkpoint;
pub mod hash;
pub mod vtk;
