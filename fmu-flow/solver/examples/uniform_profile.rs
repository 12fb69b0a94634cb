//! The uniform lattice's step alone, for comparing builds of the kernel side by side: a
//! periodic `side` x `side` lattice in a stream of 0.05 (lattice units; no body), the
//! recursive regularized collision with Smagorinsky, stepped in blocks of three steps. It
//! prints the best block's rate in million cell updates per second: the development VMs'
//! neighbours only ever slow a block down, so the best block is the build's capability, and
//! two builds run one after the other, several times over, compare on it
//! (`docs/performance.md`, "Prefetching the streams").
//!
//! Usage: uniform_profile [side] [blocks] [threads] (defaults: 1000, 15 blocks, 1 thread).
//! The first step, which touches the second population buffer for the first time, is not
//! timed.

mod lattice_args;
mod profile_args;

use std::time::Instant;

use flow_solver::validation::throughput::stream_lattice;

/// Steps per timed block.
const BLOCK: usize = 3;

fn main() -> anyhow::Result<()> {
    let args = lattice_args::LatticeArgs::of_args()?;
    let (side, blocks, threads) = (args.side, args.blocks, args.threads);
    let best = args.pool()?.install(|| {
        let mut lattice = stream_lattice(side, 0.52, 0.05);
        lattice.step();
        let mut best = 0.0f64;
        for _ in 0..blocks {
            let began = Instant::now();
            for _ in 0..BLOCK {
                lattice.step();
            }
            let rate = (side * side * BLOCK) as f64 / began.elapsed().as_secs_f64() / 1e6;
            best = best.max(rate);
        }
        best
    });
    println!(
        "{side} x {side}, {threads} thread(s): best of {blocks} blocks of {BLOCK} steps {best:.1} MLUPS"
    );
    Ok(())
}
