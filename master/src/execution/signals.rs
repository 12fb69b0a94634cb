//! Setting the inputs CSV signals drive to the signals' values at a time.

use std::sync::Mutex;

use fmi2::model_description::BaseType;

use crate::algorithm::lock;
use crate::import::{FmuError, Instance};
use crate::system::InputSignal;

/// Sets every input of `signals` to its value at `time` (s).
pub fn apply_all(
    signals: &[InputSignal],
    time: f64,
    instances: &[Mutex<Instance>],
) -> Result<(), FmuError> {
    for signal in signals {
        apply(
            signal,
            time,
            &mut lock(&instances[signal.variable.instance]),
        )?;
    }
    Ok(())
}

/// Sets `signal`'s input on `instance` (its own instance) to the value at `time` (s).
pub fn apply(signal: &InputSignal, time: f64, instance: &mut Instance) -> Result<(), FmuError> {
    let value = signal.value_at(time);
    let vr = [signal.variable.value_reference];
    match signal.variable.kind {
        BaseType::Real => instance.set_real(&vr, &[value]),
        BaseType::Integer | BaseType::Enumeration => {
            instance.set_integer(&vr, &[value.round() as i32])
        }
        BaseType::Boolean => instance.set_boolean(&vr, &[(value != 0.0) as i32]),
        BaseType::String => unreachable!("String inputs are refused when the system is read"),
    }
}
