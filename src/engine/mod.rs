//! The DEM engine: everything a simulation needs, and nothing of the paper.
//!
//! - [`world`]: the simulation ([`world::World::step`]), built from [`particles`], [`neighbour`]
//!   (linked cells, Verlet lists), [`contacts`] (the contact store), [`walls`] and [`integrator`].
//! - [`material`], [`contact`]: material pairs and the contact laws (Hertz, Mindlin, JKR, rolling,
//!   twisting); the JKR force is [`contact::jkr`].
//! - [`geometry`]: triangle-mesh walls, STL, prescribed motion, force recording, parametric tools.
//! - [`factory`], [`rng`]: particles from a mass-based size distribution, placed without overlap.
//! - [`timestep`]: Rayleigh and Hertz time scales and the stability bound on the step.
//! - [`scenario`]: the one world description: TOML schema, validation, build, the run loop.
//! - [`record`]: VTK snapshots and checkpoints (exact binary state); [`io`]: atomic writes, tables;
//!   [`interrupt`]: the Ctrl-C flag long loops poll.
//! - [`coarse_grain`]: size scaling and the parameter changes that keep a bed similar.
//! - [`bench`]: the `World::step` benchmark on settled beds.

pub mod bench;
pub mod coarse_grain;
pub mod contact;
pub mod contacts;
pub mod error;
pub mod factory;
pub mod geometry;
pub mod integrator;
pub mod interrupt;
pub mod io;
pub mod material;
pub mod neighbour;
pub mod particles;
pub mod record;
pub mod rng;
pub mod scenario;
pub mod timestep;
pub mod walls;
pub mod world;
