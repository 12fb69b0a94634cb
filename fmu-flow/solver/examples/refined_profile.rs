//! The refined case of `cargo xtask bench flow` alone, for profilers and for comparing builds
//! side by side: a cylinder heaving at 0.01 across a periodic stream of 0.05 (lattice units)
//! inside two nested refined blocks (a `side / 2` square root lattice, its middle half refined
//! and the middle half of that refined again), stepped in blocks of three root steps. It
//! prints the best block's rate in million cell updates per second, every level's updates
//! counted (`docs/performance.md`).
//!
//! Usage: refined_profile [side] [blocks] [threads] (defaults: 1000, 15 blocks, 1 thread).

mod profile_args;

use std::time::Instant;

use flow_solver::body::{Body, Shape};
use flow_solver::collision::Relaxation;
use flow_solver::lattice::Lattice;
use flow_solver::refinement::{Grid, Region};

/// Root steps per timed block.
const BLOCK: usize = 3;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let side = profile_args::count(&args, 0, 1000, "the lattice's side")?;
    let blocks = profile_args::count(&args, 1, 15, "the number of blocks")?;
    let threads = profile_args::count(&args, 2, 1, "the number of threads")?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let best = pool.install(|| -> anyhow::Result<f64> {
        let scale = side as f64 / 1000.0;
        let root = side / 2;
        let relaxation = Relaxation {
            tau: 0.51,
            smagorinsky: 0.1,
        };
        let mut grid = Grid::new(Lattice::filled(root, root, relaxation, |_, _| {
            (1.0, 0.05, 0.0)
        }));
        let quarter = root / 4;
        let region = Region {
            x0: quarter,
            x1: root - quarter,
            y0: quarter,
            y1: root - quarter,
        };
        let middle = grid.refine(0, region)?;
        let inner = grid.refine(middle, region)?;
        let (velocity, start) = ((0.0, 0.01), (200.0 * scale, 250.0 * scale + 0.3));
        grid.lattice_mut(inner).add_body(Body {
            velocity,
            ..Body::at(
                Shape::Circle {
                    radius: 50.0 * scale,
                },
                start,
            )
        });
        grid.step();
        let updates = grid.updates_per_step();
        let mut best = 0.0f64;
        let mut n = 0;
        for _ in 0..blocks {
            let began = Instant::now();
            for _ in 0..BLOCK {
                n += 1;
                grid.step();
                // Four steps of the inner block per root step.
                let position = (start.0, start.1 + 4.0 * velocity.1 * n as f64);
                grid.lattice_mut(inner)
                    .move_body(0, position, 0.0, velocity, 0.0);
            }
            let rate = (updates * BLOCK) as f64 / began.elapsed().as_secs_f64() / 1e6;
            best = best.max(rate);
        }
        Ok(best)
    })?;
    println!(
        "refined, root {} x {}, {threads} thread(s): best of {blocks} blocks of {BLOCK} root steps {best:.1} MLUPS",
        side / 2,
        side / 2
    );
    Ok(())
}
