//! The odd-even (checkerboard) part of a lattice's velocity, as the checkerboard's tests and
//! `examples/flow_checkerboard.rs` measure it.

use crate::lattice::{Cell, Lattice};

/// The filter's weights along each axis: `[1 -2 1] / 4`.
const WEIGHTS: [f64; 3] = [0.25, -0.5, 0.25];

/// The velocity (x, y) at cell `(x, y)` filtered by `[1 -2 1]/4 x [1 -2 1]/4` (lattice
/// units), or `None` unless the cell and its eight neighbours are all fluid.
///
/// The stencil returns the amplitude of a pattern `(-1)^(i + j)` exactly and nothing of a
/// field linear in x or in y; a smooth field gives it `dx^4/16 d4u/dx2dy2`, far below the
/// pattern's for a resolved flow. Unresolved eddies give it something too.
pub fn filtered_velocity(lattice: &Lattice, x: usize, y: usize) -> Option<(f64, f64)> {
    if x == 0 || y == 0 || x + 1 >= lattice.nx() || y + 1 >= lattice.ny() {
        return None;
    }
    let (mut fx, mut fy) = (0.0, 0.0);
    for (b, wb) in WEIGHTS.iter().enumerate() {
        for (a, wa) in WEIGHTS.iter().enumerate() {
            let (i, j) = (x + a - 1, y + b - 1);
            if lattice.cell(i, j) != Cell::Fluid {
                return None;
            }
            let m = lattice.moments(i, j);
            fx += wa * wb * m.ux;
            fy += wa * wb * m.uy;
        }
    }
    Some((fx, fy))
}
