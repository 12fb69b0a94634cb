//! Implicit coupling: each communication step is iterated until the coupled Real inputs
//! are a fixed point `x = H(x)`, where `H` steps every FMU from the step's start with the
//! inputs `x` at the step's end and returns the inputs its outputs then give.
//!
//! One iteration saves nothing and restores every FMU to the state saved at the step's
//! start (`fmi2SetFMUstate`), writes the inputs, steps the FMUs (Jacobi or Gauss-Seidel
//! inside, [`InnerScheme`]) and compares. The iterate is held over the step or, for an FMU
//! that interpolates inputs, ramped linearly from the step's start value ([`Waveform`]);
//! the next iterate comes from an [`acceleration`]. Integer, Boolean and String
//! connections go along as the inner scheme moves them and are not iterated.

mod acceleration;
mod least_squares;
mod statistics;

use std::sync::Mutex;

use super::{CouplingAlgorithm, Exchange, StepError, StepOutcome, lock, write_all_inputs};
use crate::import::{Instance, StepResult};
use crate::system::{ImplicitSettings, InnerScheme, OnMaxIterations, System, Waveform};
use acceleration::Accelerator;
pub use statistics::{ImplicitRecord, ImplicitStatistics};

/// An implicit step that did not converge in `max_iterations`.
#[derive(Debug, Clone, thiserror::Error)]
#[error(
    "the implicit coupling did not converge in the step from t = {time} s by {step} s: after {iterations} iterations input \"{input}\" still changes by {residual:.3e} of its magnitude (tolerance {tolerance:e}); raise [implicit] max_iterations or tolerance, shorten the step, or set on_max_iterations = \"warn\""
)]
pub struct NotConverged {
    /// The step's start (s).
    pub time: f64,
    /// The step (s).
    pub step: f64,
    /// The iterations taken.
    pub iterations: u32,
    /// The input with the largest relative change, `instance.variable`.
    pub input: String,
    /// Its relative change in the last iteration.
    pub residual: f64,
    /// The tolerance.
    pub tolerance: f64,
}

/// The implicit scheme with its iterates and memory.
pub struct Implicit {
    /// The settings.
    settings: ImplicitSettings,
    /// The order the FMUs step in within an iteration.
    order: Vec<usize>,
    /// Where each instance's Real inputs start in the flat vectors (one more entry than
    /// instances, the last the total).
    offsets: Vec<usize>,
    /// Per flat input: under Gauss-Seidel, whether its source steps before it in the same
    /// iteration, so it takes the fresh value instead of the iterate.
    fresh: Vec<bool>,
    /// Per instance: whether it gets linear inputs (the waveform asks for them and the FMU
    /// can interpolate).
    ramps: Vec<bool>,
    /// The iterate: the inputs at the step's end.
    x: Vec<f64>,
    /// The inputs at the step's start.
    start: Vec<f64>,
    /// `H(x)`: the inputs the outputs give after an iteration.
    mapped: Vec<f64>,
    /// Per flat input, the largest magnitude at an accepted step: the scale of its residual.
    scale: Vec<f64>,
    /// 1 / the magnitude of each input, for the accelerations' norms.
    weights: Vec<f64>,
    /// Each input's change `|H(x) - x|` over its magnitude in the last iteration.
    relative: Vec<f64>,
    /// Slopes (input unit per s) for ramped inputs, and the order array they need.
    slopes: Vec<f64>,
    orders: Vec<i32>,
    /// The acceleration.
    accelerator: Accelerator,
    /// What the iterations did so far.
    statistics: ImplicitStatistics,
}

impl Implicit {
    /// The implicit scheme for `system` with `settings` and the data flow of `exchange`.
    pub fn new(system: &System, settings: ImplicitSettings, exchange: &Exchange) -> Self {
        let count = system.instances.len();
        let order: Vec<usize> = match settings.inner {
            InnerScheme::GaussSeidel => system.order.clone(),
            InnerScheme::Jacobi => (0..count).collect(),
        };
        let mut position = vec![0; count];
        for (p, &index) in order.iter().enumerate() {
            position[index] = p;
        }
        let mut offsets = vec![0];
        let mut fresh = Vec::new();
        let mut names = Vec::new();
        for index in 0..count {
            for (source, vr) in exchange
                .real_input_sources(index)
                .zip(exchange.real_inputs(index))
            {
                fresh.push(
                    settings.inner == InnerScheme::GaussSeidel
                        && position[source] < position[index],
                );
                names.push(input_name(system, index, *vr));
            }
            offsets.push(fresh.len());
        }
        let ramps = system
            .instances
            .iter()
            .map(|instance| {
                settings.waveform == Waveform::Linear
                    && instance
                        .fmu
                        .description
                        .co_simulation
                        .as_ref()
                        .is_some_and(|cs| cs.can_interpolate_inputs)
            })
            .collect();
        let inputs = fresh.len();
        Self {
            settings,
            order,
            offsets,
            fresh,
            ramps,
            x: vec![0.0; inputs],
            start: vec![0.0; inputs],
            mapped: vec![0.0; inputs],
            scale: vec![0.0; inputs],
            weights: vec![1.0; inputs],
            relative: vec![0.0; inputs],
            slopes: Vec::new(),
            orders: Vec::new(),
            accelerator: Accelerator::new(settings.acceleration, inputs),
            statistics: ImplicitStatistics::new(names),
        }
    }

    /// What the iterations did so far.
    pub fn statistics(&self) -> &ImplicitStatistics {
        &self.statistics
    }

    /// One iteration: every FMU from the step's start with the iterate `x`; `mapped`
    /// then holds `H(x)`. `Some` with the instance that ended the run.
    fn iterate(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<Option<usize>, StepError> {
        for &index in &self.order {
            let inputs = self.offsets[index]..self.offsets[index + 1];
            // Inputs whose source already stepped in this iteration take its fresh value.
            if self.fresh[inputs.clone()].iter().any(|f| *f) {
                exchange.coupled_reals(index, &mut self.mapped[inputs.clone()]);
                for j in inputs.clone() {
                    if self.fresh[j] {
                        self.x[j] = self.mapped[j];
                    }
                }
            }
            let mut instance = lock(&instances[index]);
            if self.ramps[index] && !inputs.is_empty() {
                exchange.write_inputs_with(index, &mut instance, &self.start[inputs.clone()])?;
                self.slopes.clear();
                self.slopes.extend(
                    self.x[inputs.clone()]
                        .iter()
                        .zip(&self.start[inputs.clone()])
                        .map(|(end, start)| (end - start) / step),
                );
                instance.set_real_input_slopes(
                    exchange.real_inputs(index),
                    &self.slopes,
                    &mut self.orders,
                )?;
            } else {
                exchange.write_inputs_with(index, &mut instance, &self.x[inputs])?;
            }
            match instance.do_step(time, step)? {
                StepResult::Complete => {}
                StepResult::Terminated { at } => {
                    log::info!(
                        "instance \"{}\" ended the run at t = {at} s inside an iteration of the implicit step from t = {time} s; the run ends at the last converged point",
                        instance.name()
                    );
                    return Ok(Some(index));
                }
            }
            exchange.read_outputs(index, &instance)?;
        }
        coupled_all(exchange, &self.offsets, &mut self.mapped);
        Ok(None)
    }

    /// The largest relative change `|H(x) - x| / magnitude` over the inputs, and which
    /// input has it; also sets each input's relative change and its weight, 1 / magnitude.
    fn residual(&mut self) -> (f64, usize) {
        let mut worst = (0.0, 0);
        for j in 0..self.x.len() {
            let magnitude = self.scale[j].max(self.mapped[j].abs());
            let change = (self.mapped[j] - self.x[j]).abs();
            self.relative[j] = if magnitude > 0.0 {
                change / magnitude
            } else if change > 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            self.weights[j] = if magnitude > 0.0 {
                1.0 / magnitude
            } else {
                1.0
            };
            if self.relative[j] > worst.0 {
                worst = (self.relative[j], j);
            }
        }
        worst
    }
}

/// Every instance's connected Real inputs as the outputs read last give them, into the
/// flat `values`, instance `i`'s at `offsets[i]..offsets[i + 1]`.
fn coupled_all(exchange: &Exchange, offsets: &[usize], values: &mut [f64]) {
    for (index, bounds) in offsets.windows(2).enumerate() {
        exchange.coupled_reals(index, &mut values[bounds[0]..bounds[1]]);
    }
}

impl CouplingAlgorithm for Implicit {
    fn name(&self) -> &'static str {
        "implicit"
    }

    fn step(
        &mut self,
        instances: &[Mutex<Instance>],
        exchange: &mut Exchange,
        time: f64,
        step: f64,
    ) -> Result<StepOutcome, StepError> {
        for instance in instances {
            lock(instance).save_state()?;
        }
        // The step starts from the inputs the outputs at `time` give, and guesses them for
        // its end too.
        coupled_all(exchange, &self.offsets, &mut self.start);
        self.x.copy_from_slice(&self.start);
        self.accelerator.start_step();
        let mut iterations = 0;
        loop {
            if iterations > 0 {
                for instance in instances {
                    lock(instance).restore_state(time)?;
                }
            }
            iterations += 1;
            if let Some(ended) = self.iterate(instances, exchange, time, step)? {
                self.statistics.iterations_of_unfinished_step(iterations);
                return Ok(StepOutcome::Terminated {
                    instance: ended,
                    at: time,
                });
            }
            let (residual, worst) = self.residual();
            if residual <= self.settings.tolerance {
                break;
            }
            if iterations >= self.settings.max_iterations {
                let error = NotConverged {
                    time,
                    step,
                    iterations,
                    input: self.statistics.input_name(worst).to_owned(),
                    residual,
                    tolerance: self.settings.tolerance,
                };
                match self.settings.on_max_iterations {
                    OnMaxIterations::Error => {
                        self.statistics.iterations_of_unfinished_step(iterations);
                        return Err(error.into());
                    }
                    OnMaxIterations::Warn => {
                        if self.statistics.unconverged_steps == 0 {
                            log::warn!(
                                "{error} (accepted; later steps that do not converge are counted in run.json)"
                            );
                        }
                        self.statistics.unconverged_steps += 1;
                        break;
                    }
                }
            }
            self.accelerator
                .next(&mut self.x, &self.mapped, &self.weights);
        }
        self.statistics.record_step(iterations, &self.relative);
        for (scale, value) in self.scale.iter_mut().zip(&self.mapped) {
            *scale = scale.max(value.abs());
        }
        self.accelerator.end_step();
        write_all_inputs(instances, exchange)?;
        Ok(StepOutcome::Complete)
    }
}

/// `instance.variable` of instance `index`'s Real input `vr`.
fn input_name(system: &System, index: usize, vr: u32) -> String {
    system
        .connections
        .iter()
        .find(|c| {
            c.to.instance == index
                && c.to.value_reference == vr
                && c.to.kind == fmi2::model_description::BaseType::Real
        })
        .map(|c| c.to.path.clone())
        .unwrap_or_else(|| format!("{}.#{vr}", system.instances[index].name))
}
