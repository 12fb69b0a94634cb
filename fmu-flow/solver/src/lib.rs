//! Two-dimensional unsteady CFD of bodies moving through air, by a weakly compressible
//! lattice Boltzmann method on the D2Q9 lattice: the solver inside the Flow FMU.
//!
//! Solver core: the lattice with fused pull-streaming and collision ([`lattice`]), the
//! regularized collision with a Smagorinsky subgrid model and Guo body forcing
//! ([`collision`]), rigid polygon bodies ([`body`]) by interpolated bounce-back with
//! Galilean-invariant momentum-exchange forces and refilling of uncovered nodes, velocity
//! inlet, density outlet with an absorbing [`sponge`], a non-reflecting open top, moving and
//! free-slip walls, and nested refined blocks ([`refinement`]); [`finite_wing`] turns a wing
//! section's loads into a finite wing's.
//!
//! Configurations: [`geometry`] holds the parts and domains (the study's square beam and its
//! car), [`kinematics`] the motion the FMU's inputs give them, and [`simulation`] runs a
//! configuration's flow in physical units ([`units`]); [`quasi_steady`] is the coefficient-map
//! alternative to solving the flow, and [`output`] writes flow-field pictures and VTK files.
//!
//! With the `validation` feature (the tests, the examples and `cargo xtask validate-flow`),
//! `validation` holds the benchmark cases (analytic flows, the DFG cylinder benchmarks,
//! moving-body and refinement checks) and `prescribed_stop` a braking car's input history;
//! the shipped FMU is built without them.

#![forbid(unsafe_code)]

pub mod body;
pub mod collision;
pub mod finite_wing;
pub mod geometry;
mod kernel;
pub mod kinematics;
pub mod lattice;
mod links;
pub mod output;
mod prefetch;
#[cfg(feature = "validation")]
pub mod prescribed_stop;
pub mod quasi_steady;
pub mod refinement;
pub mod simulation;
pub mod sponge;
pub mod turbulence;
pub mod units;
#[cfg(feature = "validation")]
pub mod validation;
pub mod wall_function;
