//! Coupling algorithms behind one trait: explicit Jacobi and Gauss-Seidel, and the
//! implicit scheme that iterates each step to a fixed point ([`implicit`]).
//!
//! Every algorithm gets the instances with their inputs set for the communication point
//! `time` and must leave them stepped to `time + step`, with every connected input set from
//! the outputs at `time + step` (so what is recorded at a communication point is
//! consistent, and the next step starts from it). When an FMU ends the run, the inputs are
//! left as they were: a terminated FMU takes no more inputs.

mod exchange;
mod gauss_seidel;
pub mod implicit;
mod jacobi;
mod multi_rate;
mod pool;

use std::sync::Mutex;

pub use exchange::Exchange;
pub use gauss_seidel::GaussSeidel;
pub use implicit::{Implicit, ImplicitStatistics, NotConverged};
pub use jacobi::{Jacobi, ParallelJacobi};
pub use multi_rate::MultiRate;
pub use pool::StepPool;

use crate::import::{FmuError, Instance, StepResult};

/// How a communication step ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepOutcome {
    /// Every FMU reached `time + step`.
    Complete,
    /// An FMU asked to end the run (fmi2Discard + fmi2Terminated) at `at` (s).
    Terminated {
        /// Index of the instance.
        instance: usize,
        /// Its `fmi2LastSuccessfulTime` (s).
        at: f64,
    },
}

/// Why a communication step failed.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    /// An FMU call failed.
    #[error(transparent)]
    Fmu(#[from] FmuError),
    /// An implicit step did not converge in its iterations.
    #[error(transparent)]
    NotConverged(#[from] NotConverged),
}

/// A fixed-step coupling scheme.
pub trait CouplingAlgorithm {
    /// Name for reports.
    fn name(&self) -> &'static str;

    /// Steps every instance from `time` to `time + step` and exchanges the new outputs.
    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError>;
}

/// Locks an instance. Instances are locked by one thread at a time by construction, so a
/// poisoned lock (a panic while holding it) is still usable.
pub fn lock(instance: &Mutex<Instance>) -> std::sync::MutexGuard<'_, Instance> {
    instance
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Reads every instance's outputs, then writes every instance's inputs.
pub fn exchange_all(
    instances: &[Mutex<Instance>],
    exchange: &mut Exchange,
) -> Result<(), FmuError> {
    for (index, instance) in instances.iter().enumerate() {
        exchange.read_outputs(index, &lock(instance))?;
    }
    for (index, instance) in instances.iter().enumerate() {
        exchange.write_inputs(index, &mut lock(instance))?;
    }
    Ok(())
}

/// Writes every instance's inputs from the outputs read last.
pub fn write_all_inputs(
    instances: &[Mutex<Instance>],
    exchange: &mut Exchange,
) -> Result<(), FmuError> {
    for (index, instance) in instances.iter().enumerate() {
        exchange.write_inputs(index, &mut lock(instance))?;
    }
    Ok(())
}

/// The first terminated step in instance order, if any.
fn first_termination(results: impl IntoIterator<Item = (usize, StepResult)>) -> StepOutcome {
    results
        .into_iter()
        .find_map(|(instance, result)| match result {
            StepResult::Terminated { at } => Some(StepOutcome::Terminated { instance, at }),
            StepResult::Complete => None,
        })
        .unwrap_or(StepOutcome::Complete)
}
