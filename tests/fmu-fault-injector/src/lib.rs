//! FaultInjector: a test-only FMU built on the same glue as the real ones. It integrates
//! `y' = gain * u` exactly for a held input and, on request, fails in every way a model can:
//! `fmi2Error`, `fmi2Discard`, a requested end of the run, or a panic. It also has one
//! variable of every FMI type, so the glue's Integer, Boolean, String and Enumeration paths
//! are exercised through the C ABI.
//!
//! A trigger time below zero means "never"; a trigger fires on the first step that starts
//! at or after it (terminate: the first step that reaches it).

#![forbid(unsafe_code)]

use std::borrow::Cow;

use fmi2::{
    DefaultExperimentInfo, EnumerationTypeInfo, InstantiateContext, Logger, ModelInfo, Slave,
    SlaveError, StepOutcome, Variable,
};
use serde::{Deserialize, Serialize};

/// The FaultInjector slave.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FaultInjector {
    /// Step start time (s) from which `fmi2DoStep` returns fmi2Error.
    pub error_at: f64,
    /// Step start time (s) from which `fmi2DoStep` returns fmi2Discard.
    pub discard_at: f64,
    /// Steps longer than this (s) are discarded, as by a solver that cannot take them
    /// (<= 0: no limit).
    pub max_step: f64,
    /// Wall-clock time each step spends busy (s), to stand in for an expensive model.
    pub step_cost: f64,
    /// Time (s) at which the model asks to end the run (fmi2Discard + fmi2Terminated).
    pub terminate_at: f64,
    /// Step start time (s) from which `fmi2DoStep` panics.
    pub panic_at: f64,
    /// Panic in `fmi2ExitInitializationMode`.
    pub panic_in_initialize: bool,
    /// Gain on the input (1/s); tunable between steps.
    pub gain: f64,
    /// Input u.
    pub u: f64,
    /// Output y, the integral of gain * u.
    pub y: f64,
    /// Completed steps.
    pub steps: i32,
    /// A label, echoed through a String parameter (borrowed while it is the default).
    pub label: Cow<'static, str>,
    /// Selects nothing; exists to test Enumeration access (1 = first, 2 = second).
    pub mode: i32,
    /// A Boolean parameter echoed by the `flag_out` output.
    pub flag: bool,
}

impl FaultInjector {
    /// A fresh instance: no fault armed, gain 1, at rest. The variable table's start values
    /// are read from it.
    pub const DEFAULT: Self = FaultInjector {
        error_at: NEVER,
        discard_at: NEVER,
        max_step: 0.0,
        step_cost: 0.0,
        terminate_at: NEVER,
        panic_at: NEVER,
        panic_in_initialize: false,
        gain: 1.0,
        u: 0.0,
        y: 0.0,
        steps: 0,
        label: Cow::Borrowed(LABEL),
        mode: 1,
        flag: true,
    };
}

/// A trigger time that never fires (s).
const NEVER: f64 = -1.0;

/// Where the start values come from.
const START: FaultInjector = FaultInjector::DEFAULT;
/// The label of a fresh instance (`Cow::as_ref` is not const, so the table reads it here).
const LABEL: &str = "fault injector";

/// Value references, named once here and used by the table.
mod vr {
    pub const ERROR_AT: u32 = 0;
    pub const DISCARD_AT: u32 = 1;
    pub const TERMINATE_AT: u32 = 2;
    pub const PANIC_AT: u32 = 3;
    pub const GAIN: u32 = 4;
    pub const U: u32 = 5;
    pub const Y: u32 = 6;
    pub const MAX_STEP: u32 = 7;
    pub const STEP_COST: u32 = 8;
    pub const STEPS: u32 = 0;
    pub const MODE: u32 = 1;
    pub const PANIC_IN_INITIALIZE: u32 = 0;
    pub const FLAG: u32 = 1;
    pub const FLAG_OUT: u32 = 2;
    pub const LABEL: u32 = 0;
}

type V = Variable<FaultInjector>;

fn due(trigger: f64, time: f64) -> bool {
    trigger >= 0.0 && time >= trigger - 1e-12
}

impl Slave for FaultInjector {
    const MODEL: ModelInfo = ModelInfo {
        model_name: "FaultInjector",
        model_identifier: "FaultInjector",
        guid: "{0f4b6a55-93c2-4e8e-b7d1-6a2c9e1f7d30}",
        description: "Test FMU: y' = gain * u, failing on request (error, discard, terminate, panic)",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperimentInfo {
            start_time: 0.0,
            stop_time: 2.0,
            step_size: 0.1,
        },
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        enumeration_types: &[EnumerationTypeInfo {
            name: "Mode",
            description: "Test enumeration",
            items: &[
                ("first", 1, "The first item"),
                ("second", 2, "The second item"),
            ],
        }],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter(
            "error_at",
            vr::ERROR_AT,
            |s| s.error_at,
            |s, v| s.error_at = v,
        )
        .describe("fmi2DoStep returns fmi2Error from this step start time on (< 0: never)")
        .unit("s")
        .start(START.error_at),
        V::real_parameter(
            "discard_at",
            vr::DISCARD_AT,
            |s| s.discard_at,
            |s, v| s.discard_at = v,
        )
        .describe("fmi2DoStep returns fmi2Discard from this step start time on (< 0: never)")
        .unit("s")
        .start(START.discard_at),
        V::real_parameter(
            "step_cost",
            vr::STEP_COST,
            |s| s.step_cost,
            |s, v| s.step_cost = v,
        )
        .describe("Wall-clock time each step spends busy, standing in for an expensive model")
        .unit("s")
        .min(0.0)
        .max(1.0)
        .start(START.step_cost),
        V::real_parameter(
            "max_step",
            vr::MAX_STEP,
            |s| s.max_step,
            |s, v| s.max_step = v,
        )
        .describe("fmi2DoStep discards steps longer than this (<= 0: no limit)")
        .unit("s")
        .start(START.max_step),
        V::real_parameter(
            "terminate_at",
            vr::TERMINATE_AT,
            |s| s.terminate_at,
            |s, v| s.terminate_at = v,
        )
        .describe("The model asks to end the run when it reaches this time (< 0: never)")
        .unit("s")
        .start(START.terminate_at),
        V::real_parameter(
            "panic_at",
            vr::PANIC_AT,
            |s| s.panic_at,
            |s, v| s.panic_at = v,
        )
        .describe("fmi2DoStep panics from this step start time on (< 0: never)")
        .unit("s")
        .start(START.panic_at),
        V::real_parameter("gain", vr::GAIN, |s| s.gain, |s, v| s.gain = v)
            .describe("Gain on u")
            .unit("Hz")
            .min(-1000.0)
            .max(1000.0)
            .start(START.gain)
            .tunable(),
        V::real_input("u", vr::U, |s| s.u, |s, v| s.u = v)
            .describe("Input, held over each step")
            .start(START.u),
        V::real_output("y", vr::Y, |s| s.y)
            .describe("Integral of gain * u")
            .depends_on(&[]),
        V::integer_output("steps", vr::STEPS, |s| s.steps).describe("Completed steps"),
        V::enumeration_parameter("mode", vr::MODE, "Mode", |s| s.mode, |s, v| s.mode = v)
            .describe("An enumeration parameter")
            .start_integer(START.mode),
        V::boolean_parameter(
            "panic_in_initialize",
            vr::PANIC_IN_INITIALIZE,
            |s| s.panic_in_initialize,
            |s, v| s.panic_in_initialize = v,
        )
        .describe("Panic in fmi2ExitInitializationMode")
        .start_boolean(START.panic_in_initialize),
        V::boolean_parameter("flag", vr::FLAG, |s| s.flag, |s, v| s.flag = v)
            .describe("A Boolean parameter")
            .start_boolean(START.flag),
        V::boolean_output("flag_out", vr::FLAG_OUT, |s| s.flag).describe("Echo of flag"),
        V::string_parameter(
            "label",
            vr::LABEL,
            |s| &s.label,
            |s, v| s.label = Cow::Owned(v.to_owned()),
        )
        .describe("A String parameter")
        .start_string(LABEL),
    ];

    fn instantiate(_context: &InstantiateContext) -> Result<Self, SlaveError> {
        Ok(FaultInjector::DEFAULT)
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), SlaveError> {
        if self.panic_in_initialize {
            panic!("injected panic in initialization");
        }
        self.y = 0.0;
        self.steps = 0;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<StepOutcome, SlaveError> {
        if self.step_cost > 0.0 {
            let busy = std::time::Duration::from_secs_f64(self.step_cost);
            let started = std::time::Instant::now();
            while started.elapsed() < busy {
                std::hint::spin_loop();
            }
        }
        if due(self.panic_at, time) {
            panic!("injected panic at t = {time} s");
        }
        if due(self.error_at, time) {
            return Err(SlaveError::new(format!("injected error at t = {time} s")));
        }
        if due(self.discard_at, time) {
            return Ok(StepOutcome::Discard {
                reason: format!("injected discard at t = {time} s"),
            });
        }
        if self.max_step > 0.0 && step > self.max_step {
            return Ok(StepOutcome::Discard {
                reason: format!(
                    "step {step} s is longer than max_step = {} s",
                    self.max_step
                ),
            });
        }
        let end = time + step;
        if self.terminate_at >= 0.0 && end >= self.terminate_at - 1e-12 {
            let reached = self.terminate_at.max(time);
            self.y += self.gain * self.u * (reached - time);
            self.steps += 1;
            log.event("terminate_at reached");
            return Ok(StepOutcome::Terminate {
                time: reached,
                reason: format!("terminate_at = {} s reached", self.terminate_at),
            });
        }
        self.y += self.gain * self.u * step;
        self.steps += 1;
        Ok(StepOutcome::Complete)
    }
}

fmi2::export_fmi2!(FaultInjector);
