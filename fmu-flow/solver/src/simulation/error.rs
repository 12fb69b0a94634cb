//! Why a running flow could not advance.

use super::settings::MAX_MACH;

/// Why the flow could not advance.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// The solution blew up (non-finite or far from the reference density).
    #[error(
        "the flow solution diverged at t = {time} s (density {density} at cell ({x}, {y}) of a grid {depth} levels below the base); refine the grid (resolution) or lower mach_limit"
    )]
    Diverged {
        /// Time (s).
        time: f64,
        /// The offending lattice density.
        density: f64,
        /// Cell column.
        x: usize,
        /// Cell row.
        y: usize,
        /// Refinement levels below the base grid (0: the base grid).
        depth: u32,
    },
    /// The loads are not finite.
    #[error(
        "the loads are not finite at t = {time} s; refine the grid (resolution) or lower mach_limit"
    )]
    NonFiniteLoads {
        /// Time (s).
        time: f64,
    },
    /// The free stream runs backward, which the velocity inlet ahead cannot carry.
    #[error("speed = {speed} m/s at t = {time} s is negative: the flow must come from ahead")]
    Backward {
        /// The speed (m/s).
        speed: f64,
        /// Time (s).
        time: f64,
    },
    /// The free stream is too fast for the time step chosen at initialization.
    #[error(
        "speed = {speed} m/s at t = {time} s is too fast for the time step (lattice Mach {mach:.2} > {MAX_MACH}); set max_speed to the fastest speed of the run"
    )]
    TooFast {
        /// The speed (m/s).
        speed: f64,
        /// Its lattice Mach number.
        mach: f64,
        /// Time (s).
        time: f64,
    },
    /// A part left the lattice.
    #[error("part \"{part}\" left the flow domain at t = {time} s (heave or pitch too large)")]
    LeftDomain {
        /// The part.
        part: String,
        /// Time (s).
        time: f64,
    },
}
