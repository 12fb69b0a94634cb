//! Which algorithm steps a run: Gauss-Seidel in the system's order, Jacobi on one thread
//! or on one thread per FMU (the same bits either way), the implicit scheme, or either
//! explicit scheme multi-rate. With `parallel = "auto"`, Jacobi
//! takes its first steps on one thread to time the FMUs, then continues on threads only if
//! a step is long enough to pay for the hand-offs.

use std::sync::Mutex;
use std::time::Duration;

use super::Stepper;
use crate::algorithm::{GaussSeidel, Implicit, Jacobi, MultiRate, ParallelJacobi, StepPool, lock};
use crate::import::Instance;
use crate::observer::{Observer, Outcome, StopError};
use crate::system::{AlgorithmKind, Threads};

/// Mean time inside `fmi2DoStep` (s) at or above which `parallel = "auto"` steps Jacobi FMUs
/// on their own threads: a step then costs at least 20 times the two thread hand-offs
/// (about 1 us on a 2-core machine, see `cargo xtask bench master`).
pub const THREADS_PAY_OFF: Duration = Duration::from_micros(20);

/// Steps `parallel = "auto"` takes on one thread to time the FMUs.
const PROBE_STEPS: u64 = 20;

/// Steps `stepper` to the end of the run with the system's algorithm.
pub(super) fn run_to_end(
    stepper: &mut Stepper<'_>,
    instances: &[Mutex<Instance>],
    observer: &mut dyn Observer,
) -> Result<Outcome, StopError> {
    let system = stepper.system;
    if system.is_multi_rate() {
        // Checked when the system was read: multi-rate runs are explicit.
        let gauss_seidel = system.algorithm == AlgorithmKind::GaussSeidel;
        let mut algorithm = MultiRate::new(system, gauss_seidel);
        let outcome = stepper.advance(instances, &mut algorithm, observer, u64::MAX)?;
        return Ok(outcome.unwrap_or(Outcome::Completed));
    }
    let outcome = match system.algorithm {
        AlgorithmKind::GaussSeidel => {
            let mut algorithm = GaussSeidel::new(system.order.clone());
            stepper.advance(instances, &mut algorithm, observer, u64::MAX)?
        }
        AlgorithmKind::Implicit => {
            let settings = system
                .implicit
                .unwrap_or(crate::system::ImplicitSettings::DEFAULT);
            let mut algorithm = Implicit::new(system, settings, &stepper.exchange);
            let result = stepper.advance(instances, &mut algorithm, observer, u64::MAX);
            // Kept however the run ended, for run.json.
            stepper.implicit = Some(algorithm.statistics().clone());
            result?
        }
        AlgorithmKind::Jacobi => {
            let threads = match system.parallel {
                Threads::Never => false,
                Threads::Always => instances.len() > 1,
                Threads::Auto if instances.len() < 2 => false,
                Threads::Auto => {
                    // Sequential and threaded Jacobi give the same bits, so the first
                    // steps can time the FMUs on one thread.
                    let probe = stepper.advance(instances, &mut Jacobi, observer, PROBE_STEPS)?;
                    if let Some(outcome) = probe {
                        return Ok(outcome);
                    }
                    threads_pay_off(instances)
                }
            };
            stepper.threads = threads;
            if threads {
                std::thread::scope(|scope| match StepPool::start(scope, instances) {
                    Ok(pool) => {
                        let mut algorithm = ParallelJacobi::new(&pool);
                        stepper.advance(instances, &mut algorithm, observer, u64::MAX)
                    }
                    Err(e) => {
                        log::warn!("cannot start worker threads ({e}); stepping on one thread");
                        stepper.threads = false;
                        stepper.advance(instances, &mut Jacobi, observer, u64::MAX)
                    }
                })?
            } else {
                stepper.advance(instances, &mut Jacobi, observer, u64::MAX)?
            }
        }
    };
    Ok(outcome.unwrap_or(Outcome::Completed))
}

/// Whether the steps timed so far make one thread per FMU worth it: the slowest FMU's
/// mean step reaches [`THREADS_PAY_OFF`], and there are no more FMUs than cores (more busy
/// threads than cores would only take turns).
fn threads_pay_off(instances: &[Mutex<Instance>]) -> bool {
    let slowest = slowest_mean_step(instances);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = slowest >= THREADS_PAY_OFF && instances.len() <= cores;
    log::info!(
        "slowest mean fmi2DoStep {:.1} us: Jacobi continues on {}",
        slowest.as_secs_f64() * 1e6,
        if threads {
            "one thread per FMU"
        } else {
            "one thread"
        }
    );
    threads
}

/// The largest mean time inside `fmi2DoStep` over the instances.
fn slowest_mean_step(instances: &[Mutex<Instance>]) -> Duration {
    instances
        .iter()
        .map(|i| {
            let (total, calls) = lock(i).do_step_statistics();
            total / calls.max(1) as u32
        })
        .max()
        .unwrap_or_default()
}
