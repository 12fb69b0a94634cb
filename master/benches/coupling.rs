//! What implicit coupling costs and buys.
//!
//! 1. The stiff Oscillator pair of `master/tests/implicit.rs` (kc = 1e3 N/m, 1 s): the
//!    implicit scheme (its defaults: Gauss-Seidel inside, IQN-ILS, linear waveforms) at a
//!    4 ms step, then Gauss-Seidel at halved steps until its error against the
//!    matrix-exponential solution is no larger. Printed: wall time, FMU steps and error of
//!    each, and the ratio of Gauss-Seidel's wall time to the implicit scheme's at equal
//!    error (above 1: implicit is cheaper).
//! 2. The coarse beam rig (`scenarios/beam-rig-coarse.toml`, 0.5 s) coupled by
//!    Gauss-Seidel and implicitly: wall time, iterations per step, and how far the beam's
//!    heave moves between the two.
//!
//! Run with `cargo xtask bench master`. Usage:
//! `coupling <Oscillator.fmu> [<beam-rig-coarse.toml>]`.

// The master's tests' helpers, for their two-mass reference solution.
#[path = "../tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use master::execution::Execution;
use master::load::Overrides;
use master::observer::{Observer, Point, StopError};
use master::system::{AlgorithmKind, System};

const M1: f64 = 1.0;
const M2: f64 = 2.0;
const K1: f64 = 10.0;
const K2: f64 = 20.0;
const KC: f64 = 1e3;
const STOP: f64 = 1.0;
/// The implicit scheme's step (s).
const IMPLICIT_STEP: f64 = 0.004;

/// Records one Real output of every instance it is given at every point.
struct Trace {
    /// (instance, value reference) to read.
    variables: Vec<(usize, u32)>,
    /// (time, values) per point.
    rows: Vec<(f64, Vec<f64>)>,
}

impl Observer for Trace {
    fn started(&mut self, point: &Point<'_>) -> Result<(), StopError> {
        self.step_completed(point)
    }

    fn step_completed(&mut self, point: &Point<'_>) -> Result<(), StopError> {
        let mut values = Vec::with_capacity(self.variables.len());
        for &(instance, vr) in &self.variables {
            let mut value = [0.0];
            master::algorithm::lock(&point.instances[instance]).get_real(&[vr], &mut value)?;
            values.push(value[0]);
        }
        self.rows.push((point.time, values));
        Ok(())
    }
}

/// What one run did.
struct Measured {
    wall: Duration,
    do_steps: u64,
    rows: Vec<(f64, Vec<f64>)>,
}

/// Runs of the Oscillator pair, whose fastest take well under a millisecond: the wall time
/// is the least of this many.
const REPEATS: usize = 20;

/// Runs `system` `repeats` times, tracing `variables`; the wall time is the least.
fn measure_best(system: &System, variables: &[(usize, u32)], repeats: usize) -> Result<Measured> {
    let mut best = measure(system, variables.to_vec())?;
    for _ in 1..repeats {
        let again = measure(system, variables.to_vec())?;
        best.wall = best.wall.min(again.wall);
    }
    Ok(best)
}

/// Runs `system`, tracing `variables`.
fn measure(system: &System, variables: Vec<(usize, u32)>) -> Result<Measured> {
    let began = Instant::now();
    let mut execution = Execution::new(system, false)?;
    let mut trace = Trace {
        variables,
        rows: Vec::new(),
    };
    let result = execution.run(&mut trace);
    let timings = execution.finish(&result, &mut trace)?;
    result?;
    Ok(Measured {
        wall: began.elapsed(),
        do_steps: timings.iter().map(|t| t.calls).sum(),
        rows: trace.rows,
    })
}

/// The value reference of `instance.variable` in `system`.
fn vr(system: &System, path: &str) -> Result<(usize, u32)> {
    let (instance, variable) = path.split_once('.').context("instance.variable")?;
    let index = system
        .instance_index(instance)
        .with_context(|| format!("no instance {instance}"))?;
    let scalar = system.instances[index]
        .fmu
        .description
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == variable)
        .with_context(|| format!("no variable {path}"))?;
    Ok((index, scalar.value_reference))
}

/// The undivided pair, the tests' reference.
const PAIR: common::TwoMasses = common::TwoMasses {
    masses: (M1, M2),
    springs: (K1, K2),
    coupling: KC,
    dampers: (0.0, 0.0),
};

/// The largest deviation of traced (x1, x2) from the exact solution.
fn error(rows: &[(f64, Vec<f64>)]) -> f64 {
    rows.iter()
        .map(|(t, x)| {
            let (x1, x2) = PAIR.exact(*t);
            (x[0] - x1).abs().max((x[1] - x2).abs())
        })
        .fold(0.0, f64::max)
}

/// The stiff pair's system file in `dir`, with `algorithm`.
fn stiff_pair(dir: &Path, fmu: &Path, algorithm: &str) -> Result<PathBuf> {
    let text = format!(
        r#"stop_time = {STOP:?}
step = {IMPLICIT_STEP:?}
algorithm = "{algorithm}"
[[instance]]
name = "mass1"
fmu = "{fmu}"
parameters = {{ m = {M1:?}, k = {k1:?}, x0 = 1.0 }}
[[instance]]
name = "mass2"
fmu = "{fmu}"
parameters = {{ m = {M2:?}, k = {k2:?} }}
[[connection]]
from = "mass2.x"
to = "mass1.force"
gain = {KC:?}
[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = {KC:?}
"#,
        fmu = fmu.display(),
        k1 = K1 + KC,
        k2 = K2 + KC,
    );
    let path = dir.join(format!("stiff-{algorithm}.toml"));
    std::fs::write(&path, text)?;
    Ok(path)
}

fn stiff_pair_at_equal_error(fmu: &Path) -> Result<()> {
    let dir = tempfile::tempdir()?;
    let implicit_file = stiff_pair(dir.path(), fmu, "implicit")?;
    let implicit = System::load(&implicit_file, &Overrides::default())?;
    let positions = vec![vr(&implicit, "mass1.x")?, vr(&implicit, "mass2.x")?];
    let ours = measure_best(&implicit, &positions, REPEATS)?;
    let target = error(&ours.rows);
    println!(
        "Stiff Oscillator pair (kc = {KC} N/m), {STOP} s, error = largest |x - exact| (m), wall = least of {REPEATS} runs\n"
    );
    println!(
        "{:<34} {:>10} {:>12} {:>11} {:>10} {:>12}",
        "scheme", "step (s)", "fmi2DoStep", "iter/step", "wall (s)", "error (m)"
    );
    let steps = (STOP / IMPLICIT_STEP).round();
    println!(
        "{:<34} {:>10} {:>12} {:>11.2} {:>10.4} {:>12.3e}",
        "implicit (IQN-ILS, linear inputs)",
        IMPLICIT_STEP,
        ours.do_steps,
        ours.do_steps as f64 / (2.0 * steps),
        ours.wall.as_secs_f64(),
        target
    );
    let explicit_file = stiff_pair(dir.path(), fmu, "gauss-seidel")?;
    let mut step = IMPLICIT_STEP;
    loop {
        let overrides = Overrides {
            step: Some(step),
            ..Overrides::default()
        };
        let system = System::load(&explicit_file, &overrides)?;
        let theirs = measure_best(&system, &positions, REPEATS)?;
        let reached = error(&theirs.rows);
        println!(
            "{:<34} {:>10} {:>12} {:>11} {:>10.4} {:>12.3e}",
            "gauss-seidel",
            step,
            theirs.do_steps,
            1,
            theirs.wall.as_secs_f64(),
            reached
        );
        if reached <= target {
            println!(
                "\nat equal error: Gauss-Seidel / implicit wall time = {:.1}, fmi2DoStep calls = {:.1}\n",
                theirs.wall.as_secs_f64() / ours.wall.as_secs_f64(),
                theirs.do_steps as f64 / ours.do_steps as f64
            );
            return Ok(());
        }
        if step < 1e-7 {
            println!("\nGauss-Seidel did not reach the implicit error down to {step} s\n");
            return Ok(());
        }
        step /= 2.0;
    }
}

fn beam_rig(scenario: &Path) -> Result<()> {
    println!("Coarse beam rig ({}), 0.5 s\n", scenario.display());
    println!(
        "{:<14} {:>10} {:>14} {:>18}",
        "scheme", "wall (s)", "fmi2DoStep", "iterations/step"
    );
    let mut heaves = Vec::new();
    for algorithm in [AlgorithmKind::GaussSeidel, AlgorithmKind::Implicit] {
        let overrides = Overrides {
            stop_time: Some(0.5),
            algorithm: Some(algorithm),
            ..Overrides::default()
        };
        let system = System::load(scenario, &overrides)?;
        let measured = measure(&system, vec![vr(&system, "beam.x")?])?;
        let steps = measured.rows.len() as f64 - 1.0;
        let instances = system.instances.len() as f64;
        println!(
            "{:<14} {:>10.2} {:>14} {:>18.2}",
            algorithm.name(),
            measured.wall.as_secs_f64(),
            measured.do_steps,
            measured.do_steps as f64 / (instances * steps)
        );
        heaves.push(measured.rows);
    }
    let amplitude = heaves[0]
        .iter()
        .map(|(_, x)| x[0].abs())
        .fold(0.0, f64::max);
    let difference = heaves[0]
        .iter()
        .zip(&heaves[1])
        .map(|((_, a), (_, b))| (a[0] - b[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "\nlargest heave difference, implicit against Gauss-Seidel: {difference:.3e} m ({:.2} % of the largest heave, {amplitude:.3e} m)",
        100.0 * difference / amplitude
    );
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let fmu = args
        .first()
        .context("usage: coupling <Oscillator.fmu> [<beam-rig-coarse.toml>]")?;
    let fmu = PathBuf::from(fmu)
        .canonicalize()
        .with_context(|| fmu.clone())?;
    stiff_pair_at_equal_error(&fmu)?;
    if let Some(scenario) = args.get(1) {
        beam_rig(Path::new(scenario))?;
    }
    Ok(())
}
