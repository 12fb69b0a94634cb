//! Lattice throughput (`cargo xtask bench flow`): million lattice updates per second (MLUPS)
//! of the production step (recursive regularized collision with Smagorinsky, one moving
//! cylinder) on a
//! 1000 x 1000 lattice with 1 and 2 threads, next to the memory-bandwidth limit of the same
//! kernel: a triad loop `a = b + s c` measures the bandwidth in the same run, right before
//! and right after each case, and the limit is that bandwidth over the kernel's bytes per
//! cell update. Each case also gives the memory its lattices hold on the heap per cell
//! (`Lattice::heap_bytes`; a refined grid's cells of every level counted once).
//!
//! Bytes per cell update (the traffic of the interior fast path, which nearly all cells take):
//! nine f32 populations read and nine written (72 B), density and velocity written as f32
//! (12 B). The fast path reads no cell tags (it walks precomputed runs of interior cells); the
//! few cells of the general path (next to the body, the periodic seam) are not counted
//! separately. The populations are streamed in place, over lines the step read a row earlier,
//! so their stores cause no write-allocate reads; those of the three moment arrays (12 B
//! more) are not counted, although the triad's figure counts its own: the limit errs on the
//! high side.
//!
//! Three cases: a cylinder towed through fluid at rest (the case of the figures), the
//! same cylinder heaving across a free stream of 0.05, as the Flow FMU runs its parts, and
//! that heaving cylinder inside two nested refined blocks (a 500 x 500 root lattice, a
//! 250 x 250 region of it refined, and the middle 125 x 125 root cells of that region refined
//! again: 250 000 + 2 x 252 004 + 4 x 252 004 cell updates per root step). Refined MLUPS count
//! the updates of every level, so they compare directly with the uniform lattice's; the
//! difference is the cost of the level coupling and of the smaller blocks.
//! The kernel flushes deviations below `kernel::FLUSH_BELOW`, so the decaying edge of the
//! towed cylinder's sound waves makes no subnormal numbers, which would slow the fluid-at-rest
//! case (`docs/validation.md#solver-speed`).
//!
//! The development machines are virtual and share their host: one run's figures scatter by
//! a factor of up to two, and the bandwidth they get changes over seconds. Each case is
//! therefore timed in blocks of ten steps, and the table gives the best block (the machine's
//! capability: noise only ever slows a block down) and the median; the triad, likewise, is
//! the best of six passes, three right before the case and three right after, so best is
//! compared with best of the same few seconds. (Measured once per thread count after all
//! the cases, the triad once caught a fast spell that none of the cases had: 75 GB/s on two
//! threads against 45 to 54 in the runs before.)
//!
//! Usage: throughput [--steps N] [--side N] (default 100 steps per thread count, a lattice of
//! 1000 x 1000; at a side of about 100 the lattice fits a 1 MB L2 cache, though the body and
//! the edge columns then take a larger share of the updates).

use std::time::Instant;

use flow_solver::body::{Body, Shape};
use flow_solver::geometry::car::DEFAULT_RESOLUTION;
use flow_solver::prescribed_stop::{STEP, car_settings, prescribed_stop};
use flow_solver::simulation::FlowSimulation;
use flow_solver::validation::square::square_cylinder;
use flow_solver::validation::throughput::{HeavingInBlocks, stream_lattice};
use rayon::prelude::*;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let steps = match args.iter().position(|a| a == "--steps") {
        Some(i) => match args.get(i + 1).and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if n > 0 => n,
            _ => {
                eprintln!("--steps needs a positive whole number");
                std::process::exit(2);
            }
        },
        None => 100,
    };
    let side = match args.iter().position(|a| a == "--side") {
        Some(i) => match args.get(i + 1).and_then(|n| n.parse::<usize>().ok()) {
            Some(n) if n >= 80 => n,
            _ => {
                eprintln!("--side needs a whole number of at least 80");
                std::process::exit(2);
            }
        },
        None => 1000,
    };
    let bytes_per_update = (18 * 4 + 3 * 4) as f64;
    println!(
        "flow lattice {side} x {side}, recursive regularized + Smagorinsky, one moving cylinder, {steps} steps"
    );
    println!("kernel traffic: {bytes_per_update} B per cell update");
    println!(
        "{:>8} {:>20} {:>12} {:>12} {:>11} {:>12} {:>9} {:>9} {:>7}",
        "threads",
        "case",
        "MLUPS best",
        "MLUPS median",
        "triad GB/s",
        "limit MLUPS",
        "best %",
        "median %",
        "B/cell"
    );
    let mut squares = Vec::new();
    for threads in [1, 2] {
        let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
            Ok(pool) => pool,
            Err(error) => {
                eprintln!("cannot start {threads} threads: {error}");
                std::process::exit(1);
            }
        };
        let (cases, square) = pool.install(|| {
            let mut triad = Triad::new();
            let at_rest = triad.beside(|| Ok(lattice_mlups(side, steps, 0.0)));
            let in_stream = triad.beside(|| Ok(lattice_mlups(side, steps, 0.05)));
            let refined = triad.beside(|| refined_mlups(side, steps));
            let car = triad.beside(|| car_mlups(steps));
            let cases = [
                ("towed, fluid at rest", at_rest),
                ("heaving in a stream", in_stream),
                ("heaving, 2 levels", refined),
                ("car braking, 4 levels", car),
            ];
            (cases, square_seconds_per_convective_time())
        });
        for (case, measured) in cases {
            let (
                Measured {
                    best,
                    median,
                    bytes_per_cell,
                },
                bandwidth,
            ) = match measured {
                Ok(measured) => measured,
                Err(error) => {
                    eprintln!("cannot run the flow: {error}");
                    std::process::exit(1);
                }
            };
            let limit = bandwidth / bytes_per_update / 1e6;
            println!(
                "{threads:>8} {case:>20} {best:>12.1} {median:>12.1} {:>11.2} {limit:>12.1} {:>8.1}% {:>8.1}% {bytes_per_cell:>7.1}",
                bandwidth / 1e9,
                100.0 * best / limit,
                100.0 * median / limit
            );
        }
        let square = match square {
            Ok(square) => square,
            Err(error) => {
                eprintln!("cannot run the flow: {error}");
                std::process::exit(1);
            }
        };
        squares.push((threads, square));
    }
    for (threads, seconds) in squares {
        println!(
            "square cylinder at Re 100, 20 cells per edge (validate-flow's case), {threads} thread(s): {seconds:.2} s of wall time per D/U"
        );
    }
    match cars_side_by_side(steps) {
        Ok(rates) => {
            let each: Vec<String> = rates.iter().map(|rate| format!("{rate:.1}")).collect();
            println!(
                "car braking, two runs side by side on one thread each: {} MLUPS (median), {:.1} together",
                each.join(" and "),
                rates.iter().sum::<f64>()
            );
        }
        Err(error) => {
            eprintln!("cannot run the car twice side by side: {error}");
            std::process::exit(1);
        }
    }
}

/// The median MLUPS of two runs of [`car_mlups`] at the same time, each on a thread pool of
/// its own with one thread: what two scenarios or two sweep cases on two cores get.
fn cars_side_by_side(steps: usize) -> anyhow::Result<Vec<f64>> {
    let run = || -> anyhow::Result<f64> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
        Ok(pool.install(|| car_mlups(steps))?.median)
    };
    std::thread::scope(|scope| {
        let runs = [scope.spawn(run), scope.spawn(run)];
        runs.into_iter()
            .map(|handle| match handle.join() {
                Ok(result) => result,
                Err(_) => anyhow::bail!("a run of the car panicked"),
            })
            .collect()
    })
}

/// Convective times (D/U) the square cylinder is timed over: developing from rest (its
/// cost per step does not depend on the state of the flow).
const SQUARE_CONVECTIVE_TIMES: f64 = 3.0;

/// Wall seconds per convective time D/U of `validate-flow`'s square cylinder at Re 100 with
/// 20 cells per edge (lattice Mach 0.1, uniform grid), set-up included, so that the figure
/// can be set next to other solvers'.
fn square_seconds_per_convective_time() -> anyhow::Result<f64> {
    let began = Instant::now();
    square_cylinder(20, 0, 0.1, None, SQUARE_CONVECTIVE_TIMES - 1.0, 1.0)?;
    Ok(began.elapsed().as_secs_f64() / SQUARE_CONVECTIVE_TIMES)
}

/// Steps per timed block.
const BLOCK: usize = 10;

/// The best and the median MLUPS over blocks of [`BLOCK`] production steps (`steps` in all,
/// after two untimed ones) on a `side` x `side` lattice with a cylinder of radius `side / 20`
/// moved every step: towed across fluid at rest at 0.05 when `stream` is 0, else heaving
/// across at 0.01 in a periodic stream of `stream` (lattice units).
fn lattice_mlups(side: usize, steps: usize, stream: f64) -> Measured {
    let mut lattice = stream_lattice(side, 0.52, stream);
    let velocity = if stream == 0.0 {
        (0.05, 0.0)
    } else {
        (0.0, 0.01)
    };
    let scale = side as f64 / 1000.0;
    let start = (300.0 * scale, 500.0 * scale + 0.3);
    lattice.add_body(Body {
        velocity,
        ..Body::at(
            Shape::Circle {
                radius: 50.0 * scale,
            },
            start,
        )
    });
    // Two untimed steps, so that both population buffers have been written once: the first
    // write to each page of a fresh allocation faults it in (20-40 ms for the 36 MB buffer
    // on the development VM, two or three steps' worth), a cost of the allocation, not of the
    // step.
    lattice.step();
    lattice.step();
    let mut rates = Vec::new();
    let mut n = 0;
    for _ in 0..steps.div_ceil(BLOCK) {
        let began = Instant::now();
        for _ in 0..BLOCK {
            n += 1;
            lattice.step();
            let position = (
                start.0 + velocity.0 * n as f64,
                start.1 + velocity.1 * n as f64,
            );
            lattice.move_body(0, position, 0.0, velocity, 0.0);
        }
        let seconds = began.elapsed().as_secs_f64();
        rates.push((side * side * BLOCK) as f64 / seconds / 1e6);
    }
    std::hint::black_box(&lattice.body_loads);
    Measured::of(rates, lattice.heap_bytes(), side * side)
}

/// The best and the median MLUPS (updates of all levels) over blocks of [`BLOCK`] root steps
/// of the cylinder heaving across a stream of 0.05 inside two nested refined blocks, on a
/// root lattice of `side / 2` x `side / 2`.
fn refined_mlups(side: usize, steps: usize) -> anyhow::Result<Measured> {
    let mut case = HeavingInBlocks::new(side)?;
    // Two untimed steps, as on the uniform lattice.
    case.step();
    case.step();
    let updates = case.grid.updates_per_step();
    let mut rates = Vec::new();
    for _ in 0..steps.div_ceil(BLOCK) {
        let began = Instant::now();
        for _ in 0..BLOCK {
            case.step();
        }
        let seconds = began.elapsed().as_secs_f64();
        rates.push((updates * BLOCK) as f64 / seconds / 1e6);
    }
    Ok(Measured::of(
        rates,
        case.grid.heap_bytes(),
        case.grid.cell_count(),
    ))
}

/// The best and the median MLUPS (updates of all levels) over communication steps of the
/// Flow FMU's car on its default grid and refinement through the start of the prescribed
/// stop (wing swinging out, body diving), `steps` lattice steps of the base level in all
/// (rounded up to whole communication steps). The flow starts undeveloped: the cost per
/// update depends on the geometry (the cells next to the parts, the levels' interfaces), not
/// on the state of the flow.
fn car_mlups(steps: usize) -> anyhow::Result<Measured> {
    let settings = car_settings(DEFAULT_RESOLUTION)?;
    let mut flow = FlowSimulation::new(settings, prescribed_stop(0.0, STEP), 0.0)?;
    let per_base_step = flow.grid().updates_per_step() as f64;
    let base_steps = (STEP / flow.scaling().dt).round();
    let mut rates = Vec::new();
    for n in 0..(steps as f64 / base_steps).ceil().max(2.0) as usize {
        let t = n as f64 * STEP;
        let began = Instant::now();
        flow.advance(&prescribed_stop(t, STEP), t, STEP)?;
        let seconds = began.elapsed().as_secs_f64();
        // The first step pays for first touches of the buffers.
        if n > 0 {
            rates.push(per_base_step * base_steps / seconds / 1e6);
        }
    }
    let grid = flow.grid();
    Ok(Measured::of(rates, grid.heap_bytes(), grid.cell_count()))
}

/// One case's rates and memory.
#[derive(Clone, Copy)]
struct Measured {
    /// The best block's rate (MLUPS).
    best: f64,
    /// The median block's rate (MLUPS).
    median: f64,
    /// Bytes the lattices hold on the heap per cell, every level's cells counted once.
    bytes_per_cell: f64,
}

impl Measured {
    /// The best and median of `rates` (MLUPS), and `bytes` over `cells`.
    fn of(rates: Vec<f64>, bytes: usize, cells: usize) -> Self {
        let (best, median) = best_and_median(rates);
        Self {
            best,
            median,
            bytes_per_cell: bytes as f64 / cells as f64,
        }
    }
}

/// The best and the median of the blocks' rates.
fn best_and_median(mut rates: Vec<f64>) -> (f64, f64) {
    rates.sort_by(f64::total_cmp);
    (rates[rates.len() - 1], rates[rates.len() / 2])
}

/// The triad `a = b + s c` on f32 arrays of 32 M elements (128 MB each, far beyond the
/// caches), for the memory bandwidth beside each case.
struct Triad {
    a: Vec<f32>,
    b: Vec<f32>,
    c: Vec<f32>,
    /// Passes so far, for the factor `s`.
    passes: usize,
}

impl Triad {
    /// Passes before and after a case.
    const PASSES: usize = 3;

    /// The arrays, written once so that their pages are in place.
    fn new() -> Self {
        let n = 32 << 20;
        let mut triad = Self {
            a: vec![0.0; n],
            b: vec![1.0; n],
            c: vec![2.0; n],
            passes: 0,
        };
        triad.bandwidth();
        triad
    }

    /// `case`'s result and the best bandwidth (B/s) of [`Triad::PASSES`] passes right before
    /// it and as many right after it.
    fn beside<T>(&mut self, case: impl FnOnce() -> anyhow::Result<T>) -> anyhow::Result<(T, f64)> {
        let before = self.bandwidth();
        let result = case()?;
        Ok((result, before.max(self.bandwidth())))
    }

    /// The best of [`Triad::PASSES`] passes in bytes per second, counting the write-allocate
    /// read of `a`: 16 B per element.
    fn bandwidth(&mut self) -> f64 {
        let chunk = 1 << 16;
        let mut best = f64::MAX;
        for _ in 0..Self::PASSES {
            self.passes += 1;
            let s = 0.5 + self.passes as f32;
            let began = Instant::now();
            self.a
                .par_chunks_mut(chunk)
                .zip(self.b.par_chunks(chunk).zip(self.c.par_chunks(chunk)))
                .for_each(|(a, (b, c))| {
                    for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                        *a = b + s * c;
                    }
                });
            best = best.min(began.elapsed().as_secs_f64());
            std::hint::black_box(&self.a);
        }
        16.0 * self.a.len() as f64 / best
    }
}
