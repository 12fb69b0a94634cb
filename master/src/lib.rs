//! `cosim`, a headless FMI 2.0 Co-Simulation master: import any FMI 2.0 CS FMU
//! ([`import`]), describe a system of coupled FMUs ([`system`]) in TOML or SSP ([`load`]),
//! couple them at a
//! fixed communication step with Jacobi or Gauss-Seidel ([`algorithm`]), and record the
//! results ([`results`], [`run`]).

pub mod algorithm;
pub mod communication;
pub mod import;
pub mod info;
pub mod load;
pub mod results;
pub mod run;
pub mod ssp;
pub mod system;
