//! Master overhead: two coupled Oscillator FMUs stepped N times (default 1,000,000) by the
//! master's algorithms, next to a loop that makes the same FMU calls directly through the C
//! ABI with no master, and (optionally) next to FMPy's `FMU2Slave` loop
//! (scripts/bench_fmpy_loop.py, whose JSON result is passed in).
//!
//! Overhead per FMU per step = (master time - direct-loop time) / (2 N): the direct loop is
//! nothing but the FMU calls (fmi2GetReal, fmi2SetReal, fmi2DoStep per FMU per step), so
//! the difference is what the master adds around them. Run with `cargo xtask bench master`.
//!
//! Usage: overhead <Oscillator.fmu> [--steps N] [--fmpy-json FILE]

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use fmi2::ffi::*;
use master::algorithm::{
    CouplingAlgorithm, Exchange, GaussSeidel, Jacobi, ParallelJacobi, StepPool, exchange_all, lock,
};
use master::import::{Fmu, Instance};
use master::load::Overrides;
use master::system::System;

const STEP: f64 = 1e-5;
const KC: f64 = 5.0;

fn system_file(dir: &Path, fmu: &Path, steps: u64) -> Result<PathBuf> {
    let stop = steps as f64 * STEP;
    let text = format!(
        r#"stop_time = {stop}
step = {STEP}
[[instance]]
name = "mass1"
fmu = "{fmu}"
parameters = {{ m = 1.0, k = 15.0, c = 0.1, x0 = 1.0 }}
[[instance]]
name = "mass2"
fmu = "{fmu}"
parameters = {{ m = 2.0, k = 25.0, c = 0.2 }}
[[connection]]
from = "mass2.x"
to = "mass1.force"
gain = {KC}
[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = {KC}
"#,
        fmu = fmu.display()
    );
    let path = dir.join("bench.toml");
    std::fs::write(&path, text)?;
    Ok(path)
}

/// Times the stepping loop with the algorithm it is given.
type Timed<'a> = &'a mut dyn FnMut(&mut dyn CouplingAlgorithm) -> Result<Duration>;
/// Builds an algorithm for the instances and hands it to the timed loop.
type WithAlgorithm<'a> = &'a dyn Fn(&[Mutex<Instance>], Timed<'_>) -> Result<Duration>;

/// Runs `steps` steps with an algorithm; returns the wall time and final x1, x2.
fn master_loop(
    system: &System,
    steps: u64,
    make: WithAlgorithm<'_>,
) -> Result<(Duration, f64, f64)> {
    let instances = master::execution::initialize(system, false)?;
    let mut exchange = Exchange::new(system);
    exchange_all(&instances, &mut exchange)?;
    let elapsed = make(&instances, &mut |algorithm| {
        let started = Instant::now();
        for n in 0..steps {
            algorithm.step(&instances, &mut exchange, n as f64 * STEP, STEP)?;
        }
        Ok(started.elapsed())
    })?;
    let x = |i: usize| -> Result<f64> {
        let mut value = [0.0];
        lock(&instances[i]).get_real(&[6], &mut value)?;
        Ok(value[0])
    };
    Ok((elapsed, x(0)?, x(1)?))
}

/// The same FMU calls with no master: per step and FMU one fmi2GetReal (x), one
/// fmi2SetReal (force) and one fmi2DoStep.
fn direct_loop(fmu: &Fmu, steps: u64) -> Result<(Duration, f64, f64)> {
    let api = fmu.library().api();
    let logger = fmi2::import::Logger::new(NoLog);
    let callbacks = logger.callbacks();
    let guid = std::ffi::CString::new(fmu.description.guid.clone())?;
    let parameters = [[1.0, 15.0, 0.1, 1.0, 0.0], [2.0, 25.0, 0.2, 0.0, 0.0]];
    let mut components = Vec::new();
    for (name, p) in [(c"mass1", parameters[0]), (c"mass2", parameters[1])] {
        // SAFETY: valid arguments; the callbacks outlive the instances.
        let c = unsafe {
            (api.fmi2Instantiate)(
                name.as_ptr(),
                fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            bail!("fmi2Instantiate failed");
        }
        unsafe {
            (api.fmi2SetupExperiment)(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
            (api.fmi2SetReal)(c, [0, 1, 2, 3, 4].as_ptr(), 5, p.as_ptr());
            (api.fmi2EnterInitializationMode)(c);
            (api.fmi2ExitInitializationMode)(c);
        }
        components.push(c);
    }
    let (x_vr, force_vr) = ([6u32], [5u32]);
    let mut x = [[0.0], [0.0]];
    let started = Instant::now();
    unsafe {
        for i in 0..2 {
            (api.fmi2GetReal)(components[i], x_vr.as_ptr(), 1, x[i].as_mut_ptr());
        }
        for n in 0..steps {
            let time = n as f64 * STEP;
            let forces = [[KC * x[1][0]], [KC * x[0][0]]];
            for i in 0..2 {
                (api.fmi2SetReal)(components[i], force_vr.as_ptr(), 1, forces[i].as_ptr());
            }
            for &c in &components {
                if (api.fmi2DoStep)(c, time, STEP, fmi2True) != fmi2Status::OK {
                    bail!("fmi2DoStep failed at step {n}");
                }
            }
            for i in 0..2 {
                (api.fmi2GetReal)(components[i], x_vr.as_ptr(), 1, x[i].as_mut_ptr());
            }
        }
    }
    let elapsed = started.elapsed();
    for c in components {
        unsafe { (api.fmi2FreeInstance)(c) };
    }
    Ok((elapsed, x[0][0], x[1][0]))
}

struct NoLog;
impl fmi2::import::LogSink for NoLog {
    fn log(&self, _: fmi2::import::LogMessage<'_>) {}
}

fn per_fmu_step(elapsed: Duration, steps: u64) -> f64 {
    elapsed.as_secs_f64() * 1e9 / (2.0 * steps as f64)
}

fn main() -> Result<()> {
    let mut args = std::env::args().skip(1).filter(|a| a != "--bench");
    let mut fmu_path = None;
    let mut steps = 1_000_000u64;
    let mut fmpy_json = None;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--steps" => steps = args.next().context("--steps needs a value")?.parse()?,
            "--fmpy-json" => {
                fmpy_json = Some(PathBuf::from(
                    args.next().context("--fmpy-json needs a file")?,
                ))
            }
            other => fmu_path = Some(PathBuf::from(other)),
        }
    }
    let fmu_path =
        fmu_path.context("usage: overhead <Oscillator.fmu> [--steps N] [--fmpy-json FILE]")?;
    let fmu_path = fmu_path
        .canonicalize()
        .with_context(|| format!("{}", fmu_path.display()))?;
    let dir = tempfile::tempdir()?;
    let system = System::load(
        &system_file(dir.path(), &fmu_path, steps)?,
        &Overrides::default(),
    )?;
    let fmu = Fmu::load(&fmu_path)?;

    println!(
        "Two coupled Oscillator FMUs, {steps} communication steps of {STEP} s (2 FMUs per step)\n"
    );
    let (direct, dx1, dx2) = direct_loop(&fmu, steps)?;
    let direct_ns = per_fmu_step(direct, steps);
    println!(
        "{:<38} {:>12} {:>16} {:>14}",
        "loop", "total (s)", "ns / FMU / step", "overhead (ns)"
    );
    println!(
        "{:<38} {:>12.3} {:>16.1} {:>14}",
        "direct C-ABI calls, no master",
        direct.as_secs_f64(),
        direct_ns,
        "-"
    );

    let jacobi = master_loop(&system, steps, &|_, go| go(&mut Jacobi))?;
    let gauss_seidel = master_loop(&system, steps, &|_, go| {
        go(&mut GaussSeidel::new(vec![0, 1]))
    })?;
    let parallel = master_loop(&system, steps, &|instances, go| {
        std::thread::scope(|scope| {
            let pool = StepPool::start(scope, instances)?;
            go(&mut ParallelJacobi::new(&pool))
        })
    })?;
    let mut overheads = Vec::new();
    for (name, (elapsed, _, _)) in [
        ("master, Jacobi (default: one thread)", &jacobi),
        ("master, Gauss-Seidel", &gauss_seidel),
        ("master, Jacobi (forced: thread per FMU)", &parallel),
    ] {
        let ns = per_fmu_step(*elapsed, steps);
        overheads.push(ns - direct_ns);
        println!(
            "{name:<38} {:>12.3} {:>16.1} {:>14.1}",
            elapsed.as_secs_f64(),
            ns,
            ns - direct_ns
        );
    }
    if let Some(file) = fmpy_json {
        let text = std::fs::read_to_string(&file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let fmpy: serde_json::Value = serde_json::from_str(&text)?;
        let fmpy_ns = fmpy["ns_per_fmu_step"]
            .as_f64()
            .context("ns_per_fmu_step")?;
        let fmpy_steps = fmpy["steps"].as_u64().unwrap_or(0);
        println!(
            "{:<38} {:>12.3} {:>16.1} {:>14}",
            format!("FMPy FMU2Slave loop ({fmpy_steps} steps)"),
            fmpy["seconds"].as_f64().unwrap_or(0.0),
            fmpy_ns,
            "-"
        );
        let master_ns = per_fmu_step(jacobi.0, steps);
        println!(
            "\nmaster (sequential Jacobi) is {:.0} times faster than the FMPy loop",
            fmpy_ns / master_ns
        );
    }
    println!(
        "\nfinal x1, x2: direct {dx1:.15}, {dx2:.15}; master Jacobi {:.15}, {:.15} ({})",
        jacobi.1,
        jacobi.2,
        if (dx1, dx2) == (jacobi.1, jacobi.2) {
            "bit-identical"
        } else {
            "DIFFERENT"
        }
    );
    println!(
        "target: overhead <= 300 ns per FMU per step; worst measured {:.1} ns",
        overheads.iter().cloned().fold(f64::MIN, f64::max)
    );
    Ok(())
}
