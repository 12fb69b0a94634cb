//! Semantic checks of a model description beyond its XML shape (FMI 2.0, sections 2.2.7
//! and 2.2.8): what `fmpy validate` and careful importers check, so our generator and the
//! master's importer apply the same rules.

use std::collections::{BTreeSet, HashMap, HashSet};

use super::{BaseType, Causality, Initial, ModelDescription, ScalarVariable, Variability};

/// One rule the model description breaks, with the variable it concerns where there is one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// Name of the variable concerned, if the problem is about one.
    pub variable: Option<String>,
    /// What is wrong, in words.
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.variable {
            Some(name) => write!(f, "variable \"{name}\": {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

fn problem(variable: Option<&ScalarVariable>, message: impl Into<String>) -> Problem {
    Problem {
        variable: variable.map(|v| v.name.clone()),
        message: message.into(),
    }
}

/// The combinations of causality and variability the standard allows (section 2.2.7 table),
/// with the `initial` values allowed for each and the default when `initial` is absent.
/// `None` means the combination is illegal.
pub fn allowed_initials(
    causality: Causality,
    variability: Variability,
) -> Option<(&'static [Initial], Option<Initial>)> {
    use Causality as C;
    use Initial::*;
    use Variability as V;
    const EXACT: &[Initial] = &[Exact];
    const APPROX_CALCULATED: &[Initial] = &[Approx, Calculated];
    const ANY: &[Initial] = &[Exact, Approx, Calculated];
    const NONE: &[Initial] = &[];
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) => Some((EXACT, Some(Exact))),
        (C::Parameter, V::Fixed | V::Tunable) => Some((EXACT, Some(Exact))),
        (C::CalculatedParameter, V::Fixed | V::Tunable) => {
            Some((APPROX_CALCULATED, Some(Calculated)))
        }
        (C::Local, V::Fixed | V::Tunable) => Some((APPROX_CALCULATED, Some(Calculated))),
        (C::Input, V::Discrete | V::Continuous) => Some((NONE, None)),
        (C::Output | C::Local, V::Discrete | V::Continuous) => Some((ANY, Some(Calculated))),
        (C::Independent, V::Continuous) => Some((NONE, None)),
        _ => None,
    }
}

/// The effective `initial` of a variable: the given one or the standard's default.
pub fn effective_initial(variable: &ScalarVariable) -> Option<Initial> {
    variable.initial.or_else(|| {
        allowed_initials(variable.causality(), variable.variability()).and_then(|(_, d)| d)
    })
}

/// Checks everything this crate knows about a model description; empty means valid.
pub fn check(description: &ModelDescription) -> Vec<Problem> {
    let mut problems = Vec::new();
    if description.fmi_version != "2.0" {
        problems.push(problem(
            None,
            format!(
                "fmiVersion is \"{}\", expected \"2.0\"",
                description.fmi_version
            ),
        ));
    }
    if description.co_simulation.is_none() {
        problems.push(problem(None, "no CoSimulation element"));
    }
    let variables = &description.model_variables.variables;
    check_names_and_references(variables, &mut problems);
    for variable in variables {
        check_variable(description, variable, &mut problems);
    }
    check_model_structure(description, &mut problems);
    problems
}

fn check_names_and_references(variables: &[ScalarVariable], problems: &mut Vec<Problem>) {
    let mut names = HashSet::new();
    let mut references: HashMap<(u8, u32), &str> = HashMap::new();
    for variable in variables {
        if !names.insert(variable.name.as_str()) {
            problems.push(problem(Some(variable), "name is not unique"));
        }
        let Some(kind) = variable.kind() else {
            problems.push(problem(
                Some(variable),
                "needs exactly one of Real, Integer, Boolean, String, Enumeration",
            ));
            continue;
        };
        let key = (value_reference_family(kind), variable.value_reference);
        if let Some(previous) = references.insert(key, &variable.name) {
            problems.push(problem(
                Some(variable),
                format!(
                    "value reference {} of type {} is also used by \"{previous}\"",
                    variable.value_reference,
                    kind.xml_name()
                ),
            ));
        }
    }
}

/// Value references are unique per getter family; enumerations share Integer's.
fn value_reference_family(kind: BaseType) -> u8 {
    match kind {
        BaseType::Real => 0,
        BaseType::Integer | BaseType::Enumeration => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

fn check_variable(
    description: &ModelDescription,
    variable: &ScalarVariable,
    problems: &mut Vec<Problem>,
) {
    let causality = variable.causality();
    let variability = variable.variability();
    let Some((allowed, _)) = allowed_initials(causality, variability) else {
        problems.push(problem(
            Some(variable),
            format!("causality {causality:?} with variability {variability:?} is not allowed"),
        ));
        return;
    };
    if let Some(initial) = variable.initial {
        if !allowed.contains(&initial) {
            problems.push(problem(
                Some(variable),
                format!(
                    "initial {initial:?} is not allowed for causality {causality:?}, variability {variability:?}"
                ),
            ));
        }
    }
    let kind = variable.kind();
    if variability == Variability::Continuous && kind.is_some_and(|k| k != BaseType::Real) {
        problems.push(problem(
            Some(variable),
            "only Real variables can be continuous",
        ));
    }
    let needs_start = causality == Causality::Input
        || matches!(
            effective_initial(variable),
            Some(Initial::Exact | Initial::Approx)
        );
    let forbids_start = causality == Causality::Independent
        || effective_initial(variable) == Some(Initial::Calculated);
    if needs_start && !variable.has_start() {
        problems.push(problem(Some(variable), "needs a start value"));
    }
    if forbids_start && variable.has_start() {
        problems.push(problem(Some(variable), "must not have a start value"));
    }
    check_declared_types_and_units(description, variable, problems);
    if let Some(real) = &variable.real {
        let finite = [real.start, real.min, real.max, real.nominal];
        if finite.iter().flatten().any(|v| !v.is_finite()) {
            problems.push(problem(
                Some(variable),
                "start, min, max and nominal must be finite",
            ));
        }
        if let (Some(min), Some(max)) = (real.min, real.max) {
            if min > max {
                problems.push(problem(Some(variable), format!("min {min} > max {max}")));
            }
        }
        if let Some(start) = real.start {
            if real.min.is_some_and(|min| start < min) || real.max.is_some_and(|max| start > max) {
                problems.push(problem(
                    Some(variable),
                    format!("start {start} outside [min, max]"),
                ));
            }
        }
    }
}

fn check_declared_types_and_units(
    description: &ModelDescription,
    variable: &ScalarVariable,
    problems: &mut Vec<Problem>,
) {
    let simple_types = description
        .type_definitions
        .as_ref()
        .map(|t| t.simple_types.as_slice())
        .unwrap_or_default();
    let declared = variable
        .real
        .as_ref()
        .and_then(|a| a.declared_type.as_deref())
        .or(variable
            .integer
            .as_ref()
            .and_then(|a| a.declared_type.as_deref()))
        .or(variable
            .boolean
            .as_ref()
            .and_then(|a| a.declared_type.as_deref()))
        .or(variable
            .string
            .as_ref()
            .and_then(|a| a.declared_type.as_deref()))
        .or(variable
            .enumeration
            .as_ref()
            .map(|a| a.declared_type.as_str()));
    if let Some(name) = declared {
        match simple_types.iter().find(|t| t.name == name) {
            None => problems.push(problem(
                Some(variable),
                format!("declaredType \"{name}\" is not in TypeDefinitions"),
            )),
            Some(simple) if variable.enumeration.is_some() && simple.enumeration.is_none() => {
                problems.push(problem(
                    Some(variable),
                    format!("declaredType \"{name}\" is not an enumeration type"),
                ))
            }
            Some(_) => {}
        }
    }
    if let Some(unit) = variable.real.as_ref().and_then(|a| a.unit.as_deref()) {
        let defined = description
            .unit_definitions
            .as_ref()
            .is_some_and(|d| d.units.iter().any(|u| u.name == unit));
        if !defined {
            problems.push(problem(
                Some(variable),
                format!("unit \"{unit}\" is not in UnitDefinitions"),
            ));
        }
    }
}

/// The 1-based indices `ModelStructure/Outputs` must list: every output, in order.
pub fn required_outputs(description: &ModelDescription) -> Vec<u32> {
    indices_where(description, |v| v.causality() == Causality::Output)
}

/// The 1-based indices `ModelStructure/InitialUnknowns` must list (section 2.2.8), in
/// ascending order: outputs with initial approx or calculated, calculated parameters, and
/// the continuous-time states and state derivatives with initial approx or calculated. The
/// states and derivatives are those of `ModelStructure/Derivatives` (each derivative names
/// its state with the `derivative` attribute), so a description without `Derivatives`
/// contributes none.
pub fn required_initial_unknowns(description: &ModelDescription) -> Vec<u32> {
    let variables = &description.model_variables.variables;
    let approx_or_calculated = |v: &ScalarVariable| {
        matches!(
            effective_initial(v),
            Some(Initial::Approx | Initial::Calculated)
        )
    };
    let mut required: BTreeSet<u32> = indices_where(description, |v| match v.causality() {
        Causality::Output => approx_or_calculated(v),
        Causality::CalculatedParameter => true,
        _ => false,
    })
    .into_iter()
    .collect();
    for derivative in listed(&description.model_structure.derivatives) {
        let state = variable_at(variables, derivative)
            .and_then(|v| v.real.as_ref())
            .and_then(|r| r.derivative);
        for index in std::iter::once(derivative).chain(state) {
            if variable_at(variables, index).is_some_and(approx_or_calculated) {
                required.insert(index);
            }
        }
    }
    required.into_iter().collect()
}

/// The variable at a 1-based `ModelStructure` index, if there is one.
fn variable_at(variables: &[ScalarVariable], index: u32) -> Option<&ScalarVariable> {
    (index as usize)
        .checked_sub(1)
        .and_then(|i| variables.get(i))
}

/// The indices an optional `ModelStructure` list holds, in the order given.
fn listed(list: &Option<super::UnknownList>) -> Vec<u32> {
    list.iter()
        .flat_map(|l| l.unknowns.iter().map(|u| u.index))
        .collect()
}

fn indices_where(
    description: &ModelDescription,
    predicate: impl Fn(&ScalarVariable) -> bool,
) -> Vec<u32> {
    description
        .model_variables
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| predicate(v))
        .map(|(i, _)| i as u32 + 1)
        .collect()
}

fn check_model_structure(description: &ModelDescription, problems: &mut Vec<Problem>) {
    let structure = &description.model_structure;
    let count = description.model_variables.variables.len() as u32;
    let lists = [
        ("Outputs", &structure.outputs),
        ("Derivatives", &structure.derivatives),
        ("InitialUnknowns", &structure.initial_unknowns),
    ];
    for (name, list) in lists {
        for unknown in list.iter().flat_map(|l| &l.unknowns) {
            if unknown.index == 0 || unknown.index > count {
                problems.push(problem(
                    None,
                    format!(
                        "ModelStructure/{name}: index {} is out of range",
                        unknown.index
                    ),
                ));
            }
            if let Some(deps) = &unknown.dependencies {
                for dep in deps.split_whitespace() {
                    if !dep.parse::<u32>().is_ok_and(|d| d >= 1 && d <= count) {
                        problems.push(problem(
                            None,
                            format!("ModelStructure/{name}: dependency \"{dep}\" of index {} is not a variable index", unknown.index),
                        ));
                    }
                }
            }
        }
    }
    check_derivatives(description, problems);
    let expect = [
        (
            "Outputs",
            listed(&structure.outputs),
            required_outputs(description),
        ),
        (
            "InitialUnknowns",
            listed(&structure.initial_unknowns),
            required_initial_unknowns(description),
        ),
    ];
    for (name, got, want) in expect {
        if got != want {
            let got_set: BTreeSet<_> = got.iter().collect();
            let want_set: BTreeSet<_> = want.iter().collect();
            let message = if got_set == want_set {
                format!(
                    "ModelStructure/{name} must list indices in ascending order {want:?}, found {got:?}"
                )
            } else {
                format!(
                    "ModelStructure/{name} must list exactly the indices {want:?}, found {got:?}"
                )
            };
            problems.push(problem(None, message));
        }
    }
}

/// Each variable under `ModelStructure/Derivatives` must name its state with a `derivative`
/// attribute that is a variable index (section 2.2.8).
fn check_derivatives(description: &ModelDescription, problems: &mut Vec<Problem>) {
    let variables = &description.model_variables.variables;
    for index in listed(&description.model_structure.derivatives) {
        let Some(variable) = variable_at(variables, index) else {
            continue; // reported as out of range
        };
        match variable.real.as_ref().and_then(|r| r.derivative) {
            None => problems.push(problem(
                Some(variable),
                "listed under ModelStructure/Derivatives but has no derivative attribute",
            )),
            Some(state) if variable_at(variables, state).is_none() => problems.push(problem(
                Some(variable),
                format!("derivative {state} is not a variable index"),
            )),
            Some(_) => {}
        }
    }
}
