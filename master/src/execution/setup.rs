//! Bringing a system's instances to the start time: instantiate, set parameters and start
//! values, initialize (with the CSV-driven inputs already set), and exchange the first
//! values along the connections.

use std::sync::Mutex;

use super::signals;
use crate::algorithm::{Exchange, exchange_all, lock};
use crate::import::{FmuError, Instance};
use crate::system::{System, Value};

/// Instantiates, parameterizes and initializes every instance of `system`.
pub fn initialize(system: &System, fmu_logging: bool) -> Result<Vec<Mutex<Instance>>, FmuError> {
    let mut instances = Vec::with_capacity(system.instances.len());
    for spec in &system.instances {
        let mut instance = Instance::instantiate(spec.fmu.clone(), &spec.name, fmu_logging)?;
        instance.setup_experiment(system.start_time, Some(system.stop_time))?;
        for start in &spec.start_values {
            let vr = [start.variable.value_reference];
            match &start.value {
                Value::Real(v) => instance.set_real(&vr, &[*v])?,
                Value::Integer(v) => instance.set_integer(&vr, &[*v])?,
                Value::Boolean(v) => instance.set_boolean(&vr, &[*v as i32])?,
                Value::String(v) => instance.set_string(&vr, std::slice::from_ref(v))?,
            }
        }
        instance.enter_initialization_mode()?;
        // CSV signals drive their inputs from initialization on (as FMPy does), so a model
        // that solves its initial equilibrium sees them.
        let index = instances.len();
        for signal in system
            .signals
            .iter()
            .filter(|s| s.variable.instance == index)
        {
            signals::apply(signal, system.start_time, &mut instance)?;
        }
        instance.exit_initialization_mode()?;
        instances.push(Mutex::new(instance));
    }
    Ok(instances)
}

/// The data flow of `system` after the initialized `instances` exchanged their first
/// values: every connected input set from its partner's output when
/// `system.initial_exchange`, otherwise only the outputs read.
pub fn initial_exchange(
    system: &System,
    instances: &[Mutex<Instance>],
) -> Result<Exchange, FmuError> {
    let mut exchange = Exchange::new(system);
    if system.initial_exchange {
        exchange_all(instances, &mut exchange)?;
    } else {
        // Inputs keep their start values for the first step; the outputs are read so a
        // Gauss-Seidel sweep has values for partners it has not stepped yet.
        for (index, instance) in instances.iter().enumerate() {
            exchange.read_outputs(index, &lock(instance))?;
        }
    }
    Ok(exchange)
}
