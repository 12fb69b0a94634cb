//! The absorbing (sponge) layer in front of the outlet.
//!
//! A density outlet reflects sound: a pressure wave meets a fixed density and returns with
//! the opposite sign. Inside the sponge, after every collision, the populations relax toward
//! the equilibrium of the far-field state (density 1, the row's inflow velocity) with a rate
//! that rises smoothly from 0 at the layer's start to `strength` at the outlet, so waves fade
//! before they reach it and the gentle ramp itself reflects little. An optional layer behind
//! the inlet does the same for waves running upstream (from an impulsive start or a body's
//! wake), which a velocity inlet would otherwise reflect back into the domain.

use serde::{Deserialize, Serialize};

/// An absorbing layer of `width` columns ending at the outlet (right edge), and one of
/// `inlet_width` columns starting at the inlet (left edge).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sponge {
    /// Columns in the layer.
    pub width: usize,
    /// Relaxation rate per step at the outlet (0-1; 0.1-0.3 is usual).
    pub strength: f64,
    /// Columns in the layer behind the inlet (0: none); its rate peaks at the inlet.
    #[serde(default)]
    pub inlet_width: usize,
}

impl Sponge {
    /// The relaxation rate of column `x` in an `nx`-column lattice: 0 outside the layers,
    /// rising with the square of the depth into them.
    pub fn rate(&self, x: usize, nx: usize) -> f64 {
        let start = nx.saturating_sub(1 + self.width);
        let depth = if x > start && self.width > 0 {
            ((x - start) as f64 / self.width as f64).min(1.0)
        } else if x < self.inlet_width {
            (self.inlet_width - x) as f64 / self.inlet_width as f64
        } else {
            return 0.0;
        };
        self.strength * depth * depth
    }
}
