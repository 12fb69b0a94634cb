//! The safe Rust side of an FMU: what a model implements so the glue can export it.

use std::path::Path;

use serde::{Serialize, de::DeserializeOwned};

use crate::Variable;
use crate::export::Logger;

/// Static facts about a model, written into its modelDescription.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the shared library's file name (without `.so`).
    pub model_identifier: &'static str,
    /// `guid`: change it whenever the variables change.
    pub guid: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Model version.
    pub version: &'static str,
    /// Suggested experiment: start, stop and communication step (s).
    pub default_experiment: DefaultExperimentInfo,
    /// Whether `fmi2SetRealInputDerivatives` is honoured (order 1).
    pub can_interpolate_inputs: bool,
    /// Highest order `fmi2GetRealOutputDerivatives` supports (0 = none).
    pub max_output_derivative_order: u32,
    /// Enumeration types the variables refer to.
    pub enumeration_types: &'static [EnumerationTypeInfo],
}

/// The `DefaultExperiment` of a model (s).
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperimentInfo {
    /// Start time (s).
    pub start_time: f64,
    /// Stop time (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step_size: f64,
}

/// An enumeration type: name, description and `(item name, value, description)` items.
#[derive(Clone, Copy, Debug)]
pub struct EnumerationTypeInfo {
    /// Type name used as `declaredType`.
    pub name: &'static str,
    /// What the type means.
    pub description: &'static str,
    /// The items.
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// What the host tells a slave when it is created.
#[derive(Clone, Copy, Debug)]
pub struct InstantiateContext<'a> {
    /// The host's name for the instance.
    pub instance_name: &'a str,
    /// The FMU's unpacked `resources/` directory, when the host gave one.
    pub resource_dir: Option<&'a Path>,
    /// Whether the host allows interaction with the user.
    pub visible: bool,
}

/// A model-level failure, with a message for the host's log.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct SlaveError {
    message: String,
}

impl SlaveError {
    /// An error with this message (name the variable and value where there is one).
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// How a step ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// The step reached `time + step`.
    Complete,
    /// The step could not be completed and had no effect; the host may retry (for example
    /// with a smaller step after restoring a saved state). Returned as `fmi2Discard`.
    Discard {
        /// Why, for the log.
        reason: String,
    },
    /// The model reached its natural end (for example the car has stopped) at `time` within
    /// the step and asks the host to end the run: `fmi2Discard`, with `fmi2Terminated` true
    /// and `fmi2LastSuccessfulTime` = `time`.
    Terminate {
        /// The time the model reached (s).
        time: f64,
        /// Why, for the log.
        reason: String,
    },
}

/// A model the glue can export as an FMI 2.0 Co-Simulation FMU.
///
/// The glue owns everything FMI: the state machine, argument checks, value-reference lookup,
/// start values, logging, saved states and panics. A slave is plain data plus physics.
/// `Clone` gives `fmi2GetFMUstate`; serde gives `fmi2SerializeFMUstate`; `Send` because
/// hosts may call an instance from different threads (one at a time).
pub trait Slave: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// Static facts about the model.
    const MODEL: ModelInfo;
    /// The variable table: the single source of truth for the modelDescription.
    const VARIABLES: &'static [Variable<Self>];

    /// Creates a slave in its default state. The glue then writes every start value through
    /// the table's setters; the default state must already hold those values (read them
    /// from the same constants), so writing them changes nothing.
    /// [`crate::conformance::assert_conforms`] checks it.
    fn instantiate(context: &InstantiateContext) -> Result<Self, SlaveError>;

    /// Leaves initialization mode: parameters and inputs are final for time `start_time`
    /// (s); check them and compute the initial state.
    fn initialize(&mut self, start_time: f64, log: &Logger) -> Result<(), SlaveError>;

    /// Advances from `time` by `step` (s, > 0), with the inputs as last set.
    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<StepOutcome, SlaveError>;

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative of input `vr` for the
    /// coming step. Only called when [`ModelInfo::can_interpolate_inputs`] is true.
    fn set_real_input_derivative(
        &mut self,
        vr: u32,
        order: i32,
        value: f64,
    ) -> Result<(), SlaveError> {
        let _ = value;
        Err(SlaveError::new(format!(
            "input derivative of order {order} for value reference {vr} is not supported"
        )))
    }

    /// `fmi2GetRealOutputDerivatives`: the `order`-th time derivative of output `vr` at the
    /// current time. Only called for 1 <= order <= [`ModelInfo::max_output_derivative_order`].
    fn real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, SlaveError> {
        Err(SlaveError::new(format!(
            "output derivative of order {order} for value reference {vr} is not supported"
        )))
    }
}
