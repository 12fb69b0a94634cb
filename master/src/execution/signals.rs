//! Setting the inputs CSV signals drive to the signals' values at a time.

use std::sync::Mutex;

use fmi2::model_description::BaseType;

use crate::algorithm::lock;
use crate::import::{FmuError, Instance};
use crate::system::{InputSignal, System};

/// Sets every input the system's signals drive to its value at the communication point
/// `time` (s), except on instances inside one of their longer steps (multi-rate), whose
/// inputs hold from the start of that step.
pub fn apply_due(
    system: &System,
    time: f64,
    instances: &[Mutex<Instance>],
) -> Result<(), FmuError> {
    let point = ((time - system.start_time) / system.step).round() as u64;
    for signal in &system.signals {
        let ratio = system.instances[signal.variable.instance].step_ratio;
        if point % ratio != 0 {
            continue;
        }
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
