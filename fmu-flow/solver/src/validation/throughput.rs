//! The lattices of the speed benchmarks, shared by `cargo xtask bench flow`
//! (`benches/throughput.rs`) and the profiling examples (`uniform_profile`,
//! `refined_profile`), so that a profile is taken of the case the bench times.

use crate::body::{Body, Shape};
use crate::collision::Relaxation;
use crate::lattice::Lattice;
use crate::refinement::{Grid, RefinementError, Region};

/// A periodic `side` x `side` lattice streaming at `stream` along x, with the production
/// collision (relaxation time `tau`, Smagorinsky 0.1); lattice units.
pub fn stream_lattice(side: usize, tau: f64, stream: f64) -> Lattice {
    let relaxation = Relaxation {
        tau,
        smagorinsky: 0.1,
    };
    Lattice::filled(side, side, relaxation, |_, _| (1.0, stream, 0.0))
}

/// The bench's refined case: a cylinder of radius `side / 20` heaving at 0.01 across a
/// periodic stream of 0.05 (lattice units) inside two nested refined blocks, on a root
/// lattice of `side / 2` x `side / 2` (tau 0.51), its middle half refined and the middle
/// half of that refined again.
pub struct HeavingInBlocks {
    /// The grid.
    pub grid: Grid,
    /// The innermost block, which holds the cylinder.
    inner: usize,
    /// The cylinder's centre at the start (inner block's cells).
    start: (f64, f64),
    /// Root steps taken.
    steps: usize,
}

impl HeavingInBlocks {
    /// Heave velocity of the cylinder (inner block's lattice units).
    const VELOCITY: (f64, f64) = (0.0, 0.01);

    /// The case for a bench lattice side of `side` cells (the root lattice has half).
    pub fn new(side: usize) -> Result<Self, RefinementError> {
        let scale = side as f64 / 1000.0;
        let root = side / 2;
        let mut grid = Grid::new(stream_lattice(root, 0.51, 0.05));
        let quarter = root / 4;
        let region = Region {
            x0: quarter,
            x1: root - quarter,
            y0: quarter,
            y1: root - quarter,
        };
        let middle = grid.refine(0, region)?;
        let inner = grid.refine(middle, region)?;
        let start = (200.0 * scale, 250.0 * scale + 0.3);
        grid.lattice_mut(inner).add_body(Body {
            velocity: Self::VELOCITY,
            ..Body::at(
                Shape::Circle {
                    radius: 50.0 * scale,
                },
                start,
            )
        });
        Ok(Self {
            grid,
            inner,
            start,
            steps: 0,
        })
    }

    /// One root step, then the cylinder moved to where it is after it (four steps of the
    /// inner block per root step).
    pub fn step(&mut self) {
        self.grid.step();
        self.steps += 1;
        let (start, velocity) = (self.start, Self::VELOCITY);
        let position = (start.0, start.1 + 4.0 * velocity.1 * self.steps as f64);
        self.grid
            .lattice_mut(self.inner)
            .move_body(0, position, 0.0, velocity, 0.0);
    }
}
