//! Jacobi: every FMU steps from the outputs of the previous communication point, so the
//! steps are independent and can run on parallel threads with bit-identical results.

use std::sync::Mutex;

use super::{
    CouplingAlgorithm, Exchange, StepError, StepOutcome, StepPool, first_termination, lock,
    write_all_inputs,
};
use crate::import::Instance;

/// Jacobi, stepping the FMUs one after the other on the calling thread.
#[derive(Default)]
pub struct Jacobi;

impl CouplingAlgorithm for Jacobi {
    fn name(&self) -> &'static str {
        "jacobi"
    }

    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError> {
        let mut outcome = StepOutcome::Complete;
        for (index, instance) in instances.iter().enumerate() {
            let mut instance = lock(instance);
            let result = instance.do_step(time, step)?;
            exchange.read_outputs(index, &instance)?;
            if outcome == StepOutcome::Complete {
                outcome = first_termination([(index, result)]);
            }
        }
        if outcome == StepOutcome::Complete {
            write_all_inputs(instances, exchange)?;
        }
        Ok(outcome)
    }
}

/// Jacobi with every FMU stepping on its own thread (the first on the calling thread).
pub struct ParallelJacobi<'pool> {
    pool: &'pool StepPool,
}

impl<'pool> ParallelJacobi<'pool> {
    /// Jacobi on `pool`, whose workers step instances 1.. while the caller steps instance 0.
    pub fn new(pool: &'pool StepPool) -> Self {
        Self { pool }
    }
}

impl CouplingAlgorithm for ParallelJacobi<'_> {
    fn name(&self) -> &'static str {
        "jacobi"
    }

    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError> {
        let outcome = self.pool.step_all(instances, time, step)?;
        for (index, instance) in instances.iter().enumerate() {
            exchange.read_outputs(index, &lock(instance))?;
        }
        if outcome == StepOutcome::Complete {
            write_all_inputs(instances, exchange)?;
        }
        Ok(outcome)
    }
}
