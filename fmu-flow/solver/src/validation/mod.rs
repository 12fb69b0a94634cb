//! Benchmark cases with published or analytic references, shared by the tests (coarse grids)
//! and `cargo xtask validate-flow` (finer grids): each returns what it measured, and the
//! caller compares it with the reference.

pub mod analytic;
pub mod checkerboard;
pub mod dfg;
pub mod galloping;
pub mod moving;
pub mod refinement;
pub mod square;
pub mod throughput;

pub use dfg::{
    DFG_2D1_BOUNDS, DFG_2D2_BOUNDS, DFG_2D3_BOUNDS, PeriodicResult, RefinedSpan,
    channel_relaxation, dfg_2d1, dfg_2d2, dfg_2d3,
};
pub use square::{CaseError, SQUARE_RE100_BOUNDS, SquareCylinderResult, square_cylinder};
