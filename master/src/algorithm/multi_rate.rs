//! Multi-rate explicit coupling: each instance steps at its own integer multiple `r` of the
//! system's base step, Jacobi or Gauss-Seidel at each base step among those that step.
//!
//! A slow instance's window runs from `t0` to `t0 + r h`. Its inputs are set at `t0` and
//! held; it is stepped over the whole window at the base step that ends it, so until then
//! its outputs (and its recorded values) are those at `t0`. The faster instances read
//! those outputs held, or extrapolated linearly through the slow instance's outputs at
//! the starts of its last two windows ([`SlowOutputs`]).

use std::sync::Mutex;

use super::{CouplingAlgorithm, Exchange, StepError, StepOutcome, first_termination, lock};
use crate::import::Instance;
use crate::system::{SlowOutputs, System};

/// Multi-rate Jacobi or Gauss-Seidel.
pub struct MultiRate {
    /// The order instances step in at a base step; Gauss-Seidel passes fresh outputs along it.
    order: Vec<usize>,
    /// Whether an instance takes the outputs of those stepped before it at the same base
    /// step (Gauss-Seidel) or those of the previous point (Jacobi).
    gauss_seidel: bool,
    /// Each instance's step as a multiple of the base step.
    ratios: Vec<u64>,
    /// The base step (s) and the start time (s).
    base: f64,
    start: f64,
    /// How slow outputs reach faster instances.
    slow_outputs: SlowOutputs,
    /// Per instance, its Real outputs at the start of its previous window (empty before its
    /// second window).
    previous: Vec<Vec<f64>>,
    /// Per instance, the base point its outputs read last belong to.
    outputs_at: Vec<u64>,
    /// Scratch for one instance's Real inputs.
    reals: Vec<f64>,
}

impl MultiRate {
    /// Multi-rate coupling of `system` (whose instances carry their step ratios), Gauss-Seidel
    /// in the system's order when `gauss_seidel`, Jacobi otherwise.
    pub fn new(system: &System, gauss_seidel: bool) -> Self {
        Self {
            order: if gauss_seidel {
                system.order.clone()
            } else {
                (0..system.instances.len()).collect()
            },
            gauss_seidel,
            ratios: system.instances.iter().map(|i| i.step_ratio).collect(),
            base: system.step,
            start: system.start_time,
            slow_outputs: system.slow_outputs.unwrap_or(SlowOutputs::Hold),
            previous: vec![Vec::new(); system.instances.len()],
            outputs_at: vec![0; system.instances.len()],
            reals: Vec::new(),
        }
    }

    /// Writes instance `index`'s inputs for base point `point` (a count of base steps from
    /// the start): the outputs of an instance that is at an earlier point are held, or
    /// extrapolated to `point` along the line through its last two window starts.
    fn write_inputs(
        &mut self,
        exchange: &mut Exchange,
        index: usize,
        instance: &mut Instance,
        point: u64,
    ) -> Result<(), StepError> {
        self.reals.clear();
        self.reals.resize(exchange.real_inputs(index).len(), 0.0);
        let (ratios, previous, outputs_at) = (&self.ratios, &self.previous, &self.outputs_at);
        let extrapolate = self.slow_outputs == SlowOutputs::Extrapolate;
        exchange.coupled_reals_by(index, &mut self.reals, |source, slot, raw| {
            let ahead = point.saturating_sub(outputs_at[source]);
            match previous[source].get(slot) {
                Some(before) if extrapolate && ahead > 0 => {
                    raw + (raw - before) * ahead as f64 / ratios[source] as f64
                }
                _ => raw,
            }
        });
        exchange.write_inputs_with(index, instance, &self.reals)?;
        Ok(())
    }
}

impl CouplingAlgorithm for MultiRate {
    fn name(&self) -> &'static str {
        if self.gauss_seidel {
            "gauss-seidel"
        } else {
            "jacobi"
        }
    }

    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError> {
        // The base steps from the start to the end of this one (a whole number: checked when
        // the system was read).
        let end_point = ((time + step - self.start) / self.base).round() as u64;
        let mut outcome = StepOutcome::Complete;
        for position in 0..self.order.len() {
            let index = self.order[position];
            let ratio = self.ratios[index];
            if end_point % ratio != 0 {
                continue;
            }
            let mut instance = lock(&instances[index]);
            // An instance stepping every base step takes the outputs of its predecessors
            // under Gauss-Seidel; a slower one has held its inputs since its window began.
            if self.gauss_seidel && position > 0 && ratio == 1 {
                self.write_inputs(exchange, index, &mut instance, end_point)?;
            }
            if ratio > 1 {
                self.previous[index].clear();
                self.previous[index].extend_from_slice(exchange.real_outputs(index));
            }
            let window = ratio as f64 * self.base;
            let window_start = self.start + (end_point - ratio) as f64 * self.base;
            let result = instance.do_step(window_start, window)?;
            exchange.read_outputs(index, &instance)?;
            self.outputs_at[index] = end_point;
            if outcome == StepOutcome::Complete {
                outcome = first_termination([(index, result)]);
            }
        }
        if outcome != StepOutcome::Complete {
            return Ok(outcome);
        }
        // The inputs of every instance whose window begins at the new point.
        for (index, instance) in instances.iter().enumerate() {
            if end_point % self.ratios[index] == 0 {
                self.write_inputs(exchange, index, &mut lock(instance), end_point)?;
            }
        }
        Ok(StepOutcome::Complete)
    }
}
