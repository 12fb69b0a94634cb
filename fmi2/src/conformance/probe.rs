//! Instances for the checks of [`super`], made and driven through the glue's own code: the
//! [`Core`] behind every `fmi2*` function, with a logger that has no host.

use std::ffi::CString;
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::INSTANCE_NAME;
use crate::export::Logger;
use crate::export::entry::panic_message;
use crate::export::instance::{CallError, CallResult, Core, OwnedContext};
use crate::slave::Slave;
use crate::variables::{Value, Variable};

/// A value of any FMI type, compared exactly.
#[derive(Clone, Debug)]
pub(super) enum Scalar {
    /// A Real.
    Real(f64),
    /// An Integer or Enumeration.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
}

impl Scalar {
    /// The declared start of `variable`, if it has one.
    pub(super) fn start_of<S>(variable: &Variable<S>) -> Option<Self> {
        match variable.value {
            Value::Real(v) => v.start.map(Scalar::Real),
            Value::Integer(v) => v.start.map(Scalar::Integer),
            Value::Enumeration(v) => v.start.map(Scalar::Integer),
            Value::Boolean(v) => v.start.map(Scalar::Boolean),
            Value::String(v) => v.start.map(|s| Scalar::String(s.to_owned())),
        }
    }

    /// What the getter of `variable` reads from `slave`.
    pub(super) fn read<S>(variable: &Variable<S>, slave: &S) -> Self {
        match variable.value {
            Value::Real(v) => Scalar::Real((v.get)(slave)),
            Value::Integer(v) => Scalar::Integer((v.get)(slave)),
            Value::Enumeration(v) => Scalar::Integer((v.get)(slave)),
            Value::Boolean(v) => Scalar::Boolean((v.get)(slave)),
            Value::String(v) => Scalar::String((v.get)(slave).to_owned()),
        }
    }

    /// Equal to the last bit (so `0.0` and `-0.0` differ).
    pub(super) fn same(&self, other: &Self) -> bool {
        match (self, other) {
            (Scalar::Real(a), Scalar::Real(b)) => a.to_bits() == b.to_bits(),
            (Scalar::Integer(a), Scalar::Integer(b)) => a == b,
            (Scalar::Boolean(a), Scalar::Boolean(b)) => a == b,
            (Scalar::String(a), Scalar::String(b)) => a == b,
            _ => false,
        }
    }
}

impl fmt::Display for Scalar {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scalar::Real(v) => write!(f, "{v:?}"),
            Scalar::Integer(v) => write!(f, "{v}"),
            Scalar::Boolean(v) => write!(f, "{v}"),
            Scalar::String(v) => write!(f, "{v:?}"),
        }
    }
}

/// What became of a value a host set right after instantiation.
pub(super) enum Outcome {
    /// The host cannot set the variable then (or no instance could be made, which
    /// [`super::findings`] reports once).
    NotSettable,
    /// The set call refused it.
    RefusedBySet(String),
    /// The set call took it and initialization failed (a panic included).
    RefusedAtInitialization(String),
    /// The set call and initialization both took it.
    Accepted,
}

/// One instance as `fmi2Instantiate` makes it: the slave with every start written.
pub(super) struct Probe<S: Slave> {
    core: Core<S>,
}

fn message(error: CallError) -> String {
    match error {
        CallError::Usage(message) | CallError::Model(message) => message,
    }
}

impl<S: Slave> Probe<S> {
    /// A fresh instance, or why `Slave::instantiate` failed.
    pub(super) fn new() -> Result<Self, String> {
        let context = OwnedContext {
            instance_name: INSTANCE_NAME.to_owned(),
            resource_dir: None,
            visible: false,
        };
        let logger = Logger::detached(CString::from(c"conformance"));
        Core::create(context, logger)
            .map(|core| Self { core })
            .map_err(|(message, _)| message)
    }

    /// The slave.
    pub(super) fn slave(&self) -> &S {
        &self.core.slave
    }

    /// Sets `value` (a Real or Integer) on a fresh instance, as `fmi2SetReal` or
    /// `fmi2SetInteger` would, then initializes it as `fmi2EnterInitializationMode` and
    /// `fmi2ExitInitializationMode` would.
    pub(super) fn try_value(variable: &Variable<S>, value: &Scalar) -> Outcome {
        let Ok(mut probe) = Self::new() else {
            return Outcome::NotSettable;
        };
        let core = &mut probe.core;
        if core.check_settable(variable).is_err() {
            return Outcome::NotSettable;
        }
        let vr = [variable.value_reference];
        let set: CallResult = match value {
            Scalar::Real(v) => core.set_real(&vr, &[*v]),
            Scalar::Integer(v) => core.set_integer(&vr, &[*v]),
            Scalar::Boolean(_) | Scalar::String(_) => return Outcome::NotSettable,
        };
        if let Err(error) = set {
            return Outcome::RefusedBySet(message(error));
        }
        let initialized = catch_unwind(AssertUnwindSafe(|| {
            core.enter_initialization_mode()?;
            core.exit_initialization_mode()
        }));
        match initialized {
            Ok(Ok(_)) => Outcome::Accepted,
            Ok(Err(error)) => Outcome::RefusedAtInitialization(message(error)),
            Err(payload) => {
                Outcome::RefusedAtInitialization(format!("panic: {}", panic_message(&*payload)))
            }
        }
    }
}
