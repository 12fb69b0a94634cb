//! Resolving names against the FMUs' model descriptions: `instance.variable` paths into
//! [`VariableRef`]s, parameter values into typed [`Value`]s (checked against type and
//! range), and the default recorded variables.

use fmi2::model_description::{
    BaseType, Causality, ScalarVariable, Variability, check::effective_initial,
};

use crate::import::Fmu;
use crate::system::{Connection, InputSignal, InstanceSpec, Value, VariableRef};

/// The model variable `name` of `instance`, which a [`VariableRef`] already names.
pub(super) fn scalar<'a>(instance: &'a InstanceSpec, name: &str) -> &'a ScalarVariable {
    instance
        .fmu
        .description
        .variable(name)
        .expect("resolved before")
}

/// The model variable behind `variable`, one of `instances`.
pub(super) fn scalar_of<'a>(
    instances: &'a [InstanceSpec],
    variable: &VariableRef,
) -> &'a ScalarVariable {
    let name = variable.path.split_once('.').map_or("", |p| p.1);
    scalar(&instances[variable.instance], name)
}

/// The variable `name` of the instance at `index`, or why there is none.
pub(super) fn find_variable(
    instance: &InstanceSpec,
    index: usize,
    name: &str,
) -> Result<VariableRef, String> {
    let Some(variable) = instance.fmu.description.variable(name) else {
        return Err(format!(
            "instance \"{}\" ({}) has no variable \"{name}\"",
            instance.name,
            instance.fmu_path.display()
        ));
    };
    Ok(VariableRef {
        instance: index,
        path: format!("{}.{name}", instance.name),
        value_reference: variable.value_reference,
        kind: variable.kind().expect("checked on import"),
        variability: variable.variability(),
        unit: variable.real.as_ref().and_then(|r| r.unit.clone()),
    })
}

/// The variable `instance.variable` of `path`, or why there is none.
pub(super) fn resolve_path(instances: &[InstanceSpec], path: &str) -> Result<VariableRef, String> {
    let Some((instance, variable)) = path.split_once('.') else {
        return Err(format!("\"{path}\" is not of the form instance.variable"));
    };
    let Some(index) = instances.iter().position(|i| i.name == instance) else {
        return Err(format!("\"{path}\": there is no instance \"{instance}\""));
    };
    find_variable(&instances[index], index, variable)
}

/// Whether `variable` can get a value before initialization (an input, or a variable whose
/// start value is `exact` or `approx`).
pub(super) fn check_settable_before_initialization(
    variable: &VariableRef,
    scalar: &ScalarVariable,
) -> Result<(), String> {
    let settable = scalar.variability() != Variability::Constant
        && (scalar.causality() == Causality::Input
            || matches!(
                effective_initial(scalar),
                Some(
                    fmi2::model_description::Initial::Exact
                        | fmi2::model_description::Initial::Approx
                )
            ));
    if settable {
        Ok(())
    } else {
        Err(format!(
            "\"{}\" ({:?}, {:?}) cannot be given a value before initialization",
            variable.path,
            scalar.causality(),
            scalar.variability()
        ))
    }
}

/// `value` as written in the system file, as a value of `variable`'s type within its range.
pub(super) fn convert(
    variable: &VariableRef,
    scalar: &ScalarVariable,
    fmu: &Fmu,
    value: &toml::Value,
) -> Result<Value, String> {
    let wrong = |expected: &str| {
        format!(
            "\"{}\" is {}: expected {expected}, got {}",
            variable.path,
            variable.kind.xml_name(),
            value
        )
    };
    match variable.kind {
        BaseType::Real => {
            let number = match value {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                _ => return Err(wrong("a number")),
            };
            let attributes = scalar.real.as_ref();
            let min = attributes.and_then(|a| a.min);
            let max = attributes.and_then(|a| a.max);
            if !number.is_finite()
                || min.is_some_and(|m| number < m)
                || max.is_some_and(|m| number > m)
            {
                // Debug, not Display: a bound of 5e-324 (greater than zero) stays short.
                return Err(format!(
                    "\"{}\" = {number:?} is outside its range [{:?}, {:?}]",
                    variable.path,
                    min.unwrap_or(f64::NEG_INFINITY),
                    max.unwrap_or(f64::INFINITY)
                ));
            }
            Ok(Value::Real(number))
        }
        BaseType::Integer => match value {
            toml::Value::Integer(i) => i32::try_from(*i)
                .map(Value::Integer)
                .map_err(|_| format!("\"{}\" = {i} does not fit a 32-bit integer", variable.path)),
            _ => Err(wrong("an integer")),
        },
        BaseType::Enumeration => {
            let declared = scalar
                .enumeration
                .as_ref()
                .map(|e| e.declared_type.as_str())
                .unwrap_or("");
            let items = fmu
                .description
                .type_definitions
                .iter()
                .flat_map(|t| &t.simple_types)
                .find(|t| t.name == declared)
                .and_then(|t| t.enumeration.as_ref())
                .map(|e| e.items.clone())
                .unwrap_or_default();
            let found = match value {
                toml::Value::Integer(i) => items.iter().find(|item| i64::from(item.value) == *i),
                toml::Value::String(s) => items.iter().find(|item| item.name == *s),
                _ => return Err(wrong("an item name or value")),
            };
            found.map(|item| Value::Integer(item.value)).ok_or_else(|| {
                let names: Vec<&str> = items.iter().map(|i| i.name.as_str()).collect();
                format!(
                    "\"{}\" = {value} is not an item of {declared} ({})",
                    variable.path,
                    names.join(", ")
                )
            })
        }
        BaseType::Boolean => match value {
            toml::Value::Boolean(b) => Ok(Value::Boolean(*b)),
            _ => Err(wrong("true or false")),
        },
        BaseType::String => match value {
            toml::Value::String(s) => Ok(Value::String(s.clone())),
            _ => Err(wrong("a string")),
        },
    }
}

/// Every connected or signal-driven variable and every output, in instance order, then
/// variable order.
pub(super) fn default_outputs(
    instances: &[InstanceSpec],
    connections: &[Connection],
    signals: &[InputSignal],
) -> Vec<VariableRef> {
    let mut outputs = Vec::new();
    for (index, instance) in instances.iter().enumerate() {
        for variable in &instance.fmu.description.model_variables.variables {
            let path = format!("{}.{}", instance.name, variable.name);
            let connected = connections
                .iter()
                .any(|c| c.from.path == path || c.to.path == path)
                || signals.iter().any(|s| s.variable.path == path);
            if connected || variable.causality() == Causality::Output {
                if let Ok(reference) = find_variable(instance, index, &variable.name) {
                    outputs.push(reference);
                }
            }
        }
    }
    outputs
}
