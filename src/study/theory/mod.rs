//! Closed-form theory of the paper: the soil calculators of §3.2.1 (eqs 3–4, texture) and the
//! wedge–soil force balance of §4.2 (eqs 6–10). No simulation, no I/O.

pub mod soil;
pub mod wedge_balance;
