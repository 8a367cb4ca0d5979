//! Argument definitions and dispatch for each `sandfish` subcommand, one file per command group.
//! Every command only parses, calls the library and prints.

pub mod bench;
pub mod calibrate;
pub mod checks;
pub mod geometry;
pub mod plain;
pub mod progress;
pub mod repose;
pub mod repose_run;
pub mod rsm;
pub mod run;
pub mod soil;
pub mod tools;
