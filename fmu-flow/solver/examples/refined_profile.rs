//! The refined case of `cargo xtask bench flow` alone, for profilers and for comparing builds
//! side by side (`flow_solver::validation::throughput::HeavingInBlocks`: a cylinder heaving
//! across a periodic stream inside two nested refined blocks), stepped in blocks of three root
//! steps. It prints the best block's rate in million cell updates per second, every level's
//! updates counted (`docs/performance.md`).
//!
//! Usage: refined_profile [side] [blocks] [threads] (defaults: 1000, 15 blocks, 1 thread;
//! the root lattice has half the side).

mod lattice_args;
mod profile_args;

use std::time::Instant;

use flow_solver::validation::throughput::HeavingInBlocks;

/// Root steps per timed block.
const BLOCK: usize = 3;

fn main() -> anyhow::Result<()> {
    let args = lattice_args::LatticeArgs::of_args()?;
    let best = args.pool()?.install(|| -> anyhow::Result<f64> {
        let mut case = HeavingInBlocks::new(args.side)?;
        case.step();
        let updates = case.grid.updates_per_step();
        let mut best = 0.0f64;
        for _ in 0..args.blocks {
            let began = Instant::now();
            for _ in 0..BLOCK {
                case.step();
            }
            let rate = (updates * BLOCK) as f64 / began.elapsed().as_secs_f64() / 1e6;
            best = best.max(rate);
        }
        Ok(best)
    })?;
    let (root, blocks, threads) = (args.side / 2, args.blocks, args.threads);
    println!(
        "refined, root {root} x {root}, {threads} thread(s): best of {blocks} blocks of {BLOCK} root steps {best:.1} MLUPS"
    );
    Ok(())
}
