//! What an implicit run's iterations did, for `run.json`: iterations per step and the
//! relative change each coupled input still had when its step was accepted.

use serde::Serialize;

/// Iterations and final residuals of an implicit run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImplicitStatistics {
    /// Steps accepted.
    pub steps: u64,
    /// Iterations in all, those of a step that failed or an FMU ended included.
    pub iterations: u64,
    /// The most iterations one step took.
    pub max_iterations: u32,
    /// Steps accepted after `max_iterations` without convergence (`on_max_iterations =
    /// "warn"`).
    pub unconverged_steps: u64,
    /// Per coupled input, `instance.variable` and the largest relative change it had when
    /// a step was accepted.
    pub final_residuals: Vec<(String, f64)>,
    /// The relative changes when the last step was accepted, per input.
    pub last_residuals: Vec<f64>,
}

impl ImplicitStatistics {
    /// No step yet, for the inputs `names`.
    pub fn new(names: Vec<String>) -> Self {
        let count = names.len();
        Self {
            final_residuals: names.into_iter().map(|n| (n, 0.0)).collect(),
            last_residuals: vec![0.0; count],
            ..Self::default()
        }
    }

    /// A step accepted after `iterations`, with each input's relative change `relative` in
    /// its last iteration.
    pub(super) fn record_step(&mut self, iterations: u32, relative: &[f64]) {
        self.steps += 1;
        self.iterations += u64::from(iterations);
        self.max_iterations = self.max_iterations.max(iterations);
        for ((last, (_, largest)), &change) in self
            .last_residuals
            .iter_mut()
            .zip(&mut self.final_residuals)
            .zip(relative)
        {
            *last = change;
            *largest = largest.max(change);
        }
    }

    /// Iterations of a step that was not accepted.
    pub(super) fn iterations_of_unfinished_step(&mut self, iterations: u32) {
        self.iterations += u64::from(iterations);
        self.max_iterations = self.max_iterations.max(iterations);
    }

    /// `instance.variable` of coupled input `index`.
    pub fn input_name(&self, index: usize) -> &str {
        &self.final_residuals[index].0
    }

    /// Mean iterations per accepted step.
    pub fn mean_iterations(&self) -> f64 {
        if self.steps == 0 {
            0.0
        } else {
            self.iterations as f64 / self.steps as f64
        }
    }

    /// The record `run.json` keeps.
    pub fn record(&self) -> ImplicitRecord<'_> {
        ImplicitRecord {
            steps: self.steps,
            iterations: self.iterations,
            iterations_per_step_mean: self.mean_iterations(),
            iterations_per_step_max: self.max_iterations,
            unconverged_steps: self.unconverged_steps,
            final_residual_max: self
                .final_residuals
                .iter()
                .map(|(name, value)| (name.as_str(), *value))
                .collect(),
            final_residual_last: self
                .final_residuals
                .iter()
                .zip(&self.last_residuals)
                .map(|((name, _), value)| (name.as_str(), *value))
                .collect(),
        }
    }
}

/// `implicit` in `run.json`.
#[derive(Serialize)]
pub struct ImplicitRecord<'a> {
    /// Steps accepted.
    steps: u64,
    /// Iterations in all.
    iterations: u64,
    /// Mean iterations per accepted step.
    iterations_per_step_mean: f64,
    /// The most iterations of one step.
    iterations_per_step_max: u32,
    /// Steps accepted without convergence.
    unconverged_steps: u64,
    /// Per input, the largest relative change at acceptance.
    final_residual_max: std::collections::BTreeMap<&'a str, f64>,
    /// Per input, the relative change when the last step was accepted.
    final_residual_last: std::collections::BTreeMap<&'a str, f64>,
}
