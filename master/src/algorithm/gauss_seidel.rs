//! Gauss-Seidel: FMUs step in a given order, each with the outputs its predecessors have
//! just produced.

use std::sync::Mutex;

use super::{
    CouplingAlgorithm, Exchange, StepError, StepOutcome, first_termination, lock, write_all_inputs,
};
use crate::import::Instance;

/// Gauss-Seidel in a fixed order of instance indices.
pub struct GaussSeidel {
    order: Vec<usize>,
}

impl GaussSeidel {
    /// Steps instances in `order` (every index once).
    pub fn new(order: Vec<usize>) -> Self {
        Self { order }
    }
}

impl CouplingAlgorithm for GaussSeidel {
    fn name(&self) -> &'static str {
        "gauss-seidel"
    }

    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError> {
        let mut outcome = StepOutcome::Complete;
        for (position, &index) in self.order.iter().enumerate() {
            let mut instance = lock(&instances[index]);
            // The first FMU's inputs were set from the outputs at `time` by the last
            // exchange; later ones see their predecessors' outputs at `time + step`.
            if position > 0 {
                exchange.write_inputs(index, &mut instance)?;
            }
            let result = instance.do_step(time, step)?;
            exchange.read_outputs(index, &instance)?;
            if outcome == StepOutcome::Complete {
                outcome = first_termination([(index, result)]);
            }
        }
        // Every output was read right after its step; only the inputs are left to update
        // (not when an FMU ended the run: it takes no more inputs).
        if outcome == StepOutcome::Complete {
            write_all_inputs(instances, exchange)?;
        }
        Ok(outcome)
    }
}
