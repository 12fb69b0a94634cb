//! The element and attribute types of `fmiModelDescription` (FMI 2.0, section 2.2).

use serde::{Deserialize, Serialize};

/// The root element `fmiModelDescription`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always `"2.0"` for this standard.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    /// Name of the model.
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// Fingerprint of the model description; `fmi2Instantiate` must receive the same string.
    #[serde(rename = "@guid")]
    pub guid: String,
    /// One-line description.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// Author of the model.
    #[serde(rename = "@author", default, skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    /// Version of the model.
    #[serde(rename = "@version", default, skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    /// Copyright notice.
    #[serde(
        rename = "@copyright",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub copyright: Option<String>,
    /// License text or identifier.
    #[serde(rename = "@license", default, skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    /// Tool that generated the XML.
    #[serde(
        rename = "@generationTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_tool: Option<String>,
    /// Date and time of generation (left out by our generator so builds are reproducible).
    #[serde(
        rename = "@generationDateAndTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    /// `"flat"` or `"structured"`.
    #[serde(
        rename = "@variableNamingConvention",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<String>,
    /// Number of event indicators (Model Exchange only).
    #[serde(
        rename = "@numberOfEventIndicators",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,
    /// Present when the FMU implements Model Exchange (contents not modelled here).
    #[serde(
        rename = "ModelExchange",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub model_exchange: Option<ModelExchange>,
    /// Present when the FMU implements Co-Simulation.
    #[serde(
        rename = "CoSimulation",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub co_simulation: Option<CoSimulation>,
    /// Units used by the variables.
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// Declared types (needed by every Enumeration variable).
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub type_definitions: Option<TypeDefinitions>,
    /// Log categories the FMU understands in `fmi2SetDebugLogging`.
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub log_categories: Option<LogCategories>,
    /// Suggested experiment.
    #[serde(
        rename = "DefaultExperiment",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub default_experiment: Option<DefaultExperiment>,
    /// All exposed variables, in index order (index 1 is the first).
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    /// Outputs, derivatives and initial unknowns with their dependencies.
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// The `ModelExchange` element; only its identifier is kept.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelExchange {
    /// Name of the shared library without extension.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

/// The `CoSimulation` element: identifier and capability flags.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoSimulation {
    /// Name of the shared library (`binaries/<platform>/<modelIdentifier>.so`) and symbol
    /// prefix source.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// The FMU needs an external tool to run.
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    /// The step size may change from step to step.
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    /// Input derivatives set with `fmi2SetRealInputDerivatives` are used.
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    /// Highest order `fmi2GetRealOutputDerivatives` supports (0 = none).
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// `fmi2DoStep` may return `fmi2Pending` (spelled as in the standard).
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    /// Only one instance per process is possible.
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// The FMU ignores the host's memory callbacks.
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    /// `fmi2GetFMUstate`/`fmi2SetFMUstate` work.
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    /// The serialize/deserialize functions work.
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    /// `fmi2GetDirectionalDerivative` works.
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

/// `UnitDefinitions`: a list of units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct UnitDefinitions {
    /// The units.
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

/// One `Unit`, with its expression in SI base units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    /// Unit name as used in `unit=` attributes, for example `"N.m"`.
    #[serde(rename = "@name")]
    pub name: String,
    /// Exponents of the SI base units.
    #[serde(rename = "BaseUnit", default, skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
}

/// `BaseUnit`: exponents of kg, m, s, A, K, mol, cd and rad (absent means 0).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct BaseUnit {
    /// Exponent of kilogram.
    #[serde(rename = "@kg", default, skip_serializing_if = "is_zero")]
    pub kg: i32,
    /// Exponent of metre.
    #[serde(rename = "@m", default, skip_serializing_if = "is_zero")]
    pub m: i32,
    /// Exponent of second.
    #[serde(rename = "@s", default, skip_serializing_if = "is_zero")]
    pub s: i32,
    /// Exponent of ampere.
    #[serde(rename = "@A", default, skip_serializing_if = "is_zero")]
    pub a: i32,
    /// Exponent of kelvin.
    #[serde(rename = "@K", default, skip_serializing_if = "is_zero")]
    pub k: i32,
    /// Exponent of mole.
    #[serde(rename = "@mol", default, skip_serializing_if = "is_zero")]
    pub mol: i32,
    /// Exponent of candela.
    #[serde(rename = "@cd", default, skip_serializing_if = "is_zero")]
    pub cd: i32,
    /// Exponent of radian.
    #[serde(rename = "@rad", default, skip_serializing_if = "is_zero")]
    pub rad: i32,
}

fn is_zero(value: &i32) -> bool {
    *value == 0
}

/// `TypeDefinitions`: declared types referenced by `declaredType`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct TypeDefinitions {
    /// The simple types.
    #[serde(rename = "SimpleType", default)]
    pub simple_types: Vec<SimpleType>,
}

/// `SimpleType`: a named type; only enumeration types are modelled in detail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    /// Type name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Description of the type.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// Items when this is an enumeration type.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationType>,
}

/// An enumeration type's `Enumeration` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct EnumerationType {
    /// The named values.
    #[serde(rename = "Item", default)]
    pub items: Vec<EnumerationItem>,
}

/// One `Item` of an enumeration type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnumerationItem {
    /// Item name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Integer value of the item.
    #[serde(rename = "@value")]
    pub value: i32,
    /// What the item means.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `LogCategories`: the categories `fmi2SetDebugLogging` accepts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct LogCategories {
    /// The categories.
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

/// One log `Category`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Category {
    /// Category name as passed to `fmi2SetDebugLogging` and the logger.
    #[serde(rename = "@name")]
    pub name: String,
    /// What is logged under it.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
}

/// `DefaultExperiment`: the experiment the model was made for (s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct DefaultExperiment {
    /// Start time (s).
    #[serde(
        rename = "@startTime",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub start_time: Option<f64>,
    /// Stop time (s).
    #[serde(rename = "@stopTime", default, skip_serializing_if = "Option::is_none")]
    pub stop_time: Option<f64>,
    /// Relative tolerance.
    #[serde(
        rename = "@tolerance",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub tolerance: Option<f64>,
    /// Suggested communication step (s).
    #[serde(rename = "@stepSize", default, skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
}

/// `ModelVariables`: the ordered list of `ScalarVariable`s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ModelVariables {
    /// Variables; the 1-based position is the index `ModelStructure` refers to.
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// How a variable is seen from outside the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "camelCase")]
pub enum Causality {
    /// Set by the environment before initialization; constant or tunable afterwards.
    Parameter,
    /// Computed from parameters during initialization.
    CalculatedParameter,
    /// Set by the environment during simulation.
    Input,
    /// Computed by the FMU and visible to the environment.
    Output,
    /// Internal, visible for inspection only (the default).
    #[default]
    Local,
    /// The independent variable (time); at most one.
    Independent,
}

/// How a variable changes over time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "camelCase")]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May change at event instants (set by the environment between steps).
    Tunable,
    /// Changes only at events.
    Discrete,
    /// Can change at any time (Real only; the default).
    #[default]
    Continuous,
}

/// How the start value is to be interpreted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "camelCase")]
pub enum Initial {
    /// The start value is the initial value.
    Exact,
    /// The start value is an iteration start value.
    Approx,
    /// The value is computed during initialization; no start value.
    Calculated,
}

/// One `ScalarVariable`. Exactly one of the type elements is present (see [`Self::kind`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    /// Unique name.
    #[serde(rename = "@name")]
    pub name: String,
    /// Value reference, unique within the variable's base type.
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    /// What the variable is.
    #[serde(
        rename = "@description",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub description: Option<String>,
    /// Causality (absent means local).
    #[serde(
        rename = "@causality",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub causality: Option<Causality>,
    /// Variability (absent means continuous).
    #[serde(
        rename = "@variability",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub variability: Option<Variability>,
    /// Initial (absent means the default of the causality/variability combination).
    #[serde(rename = "@initial", default, skip_serializing_if = "Option::is_none")]
    pub initial: Option<Initial>,
    /// A `Real` variable's attributes.
    #[serde(rename = "Real", default, skip_serializing_if = "Option::is_none")]
    pub real: Option<RealAttributes>,
    /// An `Integer` variable's attributes.
    #[serde(rename = "Integer", default, skip_serializing_if = "Option::is_none")]
    pub integer: Option<IntegerAttributes>,
    /// A `Boolean` variable's attributes.
    #[serde(rename = "Boolean", default, skip_serializing_if = "Option::is_none")]
    pub boolean: Option<BooleanAttributes>,
    /// A `String` variable's attributes.
    #[serde(rename = "String", default, skip_serializing_if = "Option::is_none")]
    pub string: Option<StringAttributes>,
    /// An `Enumeration` variable's attributes.
    #[serde(
        rename = "Enumeration",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub enumeration: Option<EnumerationAttributes>,
}

/// The base type of a variable, which selects the `fmi2Get*`/`fmi2Set*` family.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
    /// Enumerations are accessed as `fmi2Integer`.
    Enumeration,
}

impl BaseType {
    /// The element name in the XML.
    pub fn xml_name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
            BaseType::Enumeration => "Enumeration",
        }
    }
}

impl ScalarVariable {
    /// The variable's base type, or `None` when the XML has none or several type elements.
    pub fn kind(&self) -> Option<BaseType> {
        let present = [
            (self.real.is_some(), BaseType::Real),
            (self.integer.is_some(), BaseType::Integer),
            (self.boolean.is_some(), BaseType::Boolean),
            (self.string.is_some(), BaseType::String),
            (self.enumeration.is_some(), BaseType::Enumeration),
        ];
        let mut found = present.iter().filter(|(is, _)| *is).map(|(_, kind)| *kind);
        match (found.next(), found.next()) {
            (Some(kind), None) => Some(kind),
            _ => None,
        }
    }

    /// Causality with the standard's default (`local`) applied.
    pub fn causality(&self) -> Causality {
        self.causality.unwrap_or_default()
    }

    /// Variability with the standard's default (`continuous`) applied.
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or_default()
    }

    /// Whether the XML gives a start value.
    pub fn has_start(&self) -> bool {
        self.real.as_ref().is_some_and(|a| a.start.is_some())
            || self.integer.as_ref().is_some_and(|a| a.start.is_some())
            || self.boolean.as_ref().is_some_and(|a| a.start.is_some())
            || self.string.as_ref().is_some_and(|a| a.start.is_some())
            || self.enumeration.as_ref().is_some_and(|a| a.start.is_some())
    }
}

/// Writes a Real attribute as Rust writes the number (the shortest text that reads back
/// as the same `f64`), in exponent form when the plain decimal would be longer than 24
/// characters: `5e-324`, not `0.000…0005` with 323 zeros.
fn real_attribute<S: serde::Serializer>(
    value: &Option<f64>,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    match value {
        Some(value) => serializer.serialize_str(&real_text(*value)),
        None => serializer.serialize_none(),
    }
}

/// A Real as the modelDescription writes it (see `real_attribute`); the glue's messages use
/// it too, so a bound reads the same in the XML and in the log.
pub(crate) fn real_text(value: f64) -> String {
    let plain = value.to_string();
    if plain.len() > 24 {
        format!("{value:e}")
    } else {
        plain
    }
}

/// Attributes of a `Real` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct RealAttributes {
    /// Name of a `SimpleType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// Physical quantity, for example `"Force"`.
    #[serde(rename = "@quantity", default, skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    /// Unit, defined in `UnitDefinitions`.
    #[serde(rename = "@unit", default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Smallest allowed value.
    #[serde(
        rename = "@min",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "real_attribute"
    )]
    pub min: Option<f64>,
    /// Largest allowed value.
    #[serde(
        rename = "@max",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "real_attribute"
    )]
    pub max: Option<f64>,
    /// Nominal magnitude, for scaling.
    #[serde(
        rename = "@nominal",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "real_attribute"
    )]
    pub nominal: Option<f64>,
    /// Start value.
    #[serde(
        rename = "@start",
        default,
        skip_serializing_if = "Option::is_none",
        serialize_with = "real_attribute"
    )]
    pub start: Option<f64>,
    /// Index of the state this variable is the derivative of (Model Exchange).
    #[serde(
        rename = "@derivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivative: Option<u32>,
}

/// Attributes of an `Integer` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct IntegerAttributes {
    /// Name of a `SimpleType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// Smallest allowed value.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// Largest allowed value.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// Start value.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// Attributes of a `Boolean` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct BooleanAttributes {
    /// Name of a `SimpleType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// Start value.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// Attributes of a `String` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct StringAttributes {
    /// Name of a `SimpleType`.
    #[serde(
        rename = "@declaredType",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub declared_type: Option<String>,
    /// Start value.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// Attributes of an `Enumeration` element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct EnumerationAttributes {
    /// Name of the enumeration `SimpleType` (required by the standard).
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    /// Smallest allowed value.
    #[serde(rename = "@min", default, skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    /// Largest allowed value.
    #[serde(rename = "@max", default, skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    /// Start value.
    #[serde(rename = "@start", default, skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `ModelStructure`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct ModelStructure {
    /// Every variable with causality `output`, in order.
    #[serde(rename = "Outputs", default, skip_serializing_if = "Option::is_none")]
    pub outputs: Option<UnknownList>,
    /// State derivatives (Model Exchange; empty for our Co-Simulation FMUs).
    #[serde(
        rename = "Derivatives",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub derivatives: Option<UnknownList>,
    /// Unknowns computed during initialization.
    #[serde(
        rename = "InitialUnknowns",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub initial_unknowns: Option<UnknownList>,
}

/// A list of `Unknown` elements.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct UnknownList {
    /// The unknowns.
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

/// One `Unknown`: a variable index (1-based into `ModelVariables`) and what it depends on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    /// 1-based index into `ModelVariables`.
    #[serde(rename = "@index")]
    pub index: u32,
    /// Space-separated indices of the knowns it depends on; absent means "all", empty "none".
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies: Option<String>,
    /// Space-separated kinds of the dependencies.
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<String>,
}

impl ModelDescription {
    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.model_variables
            .variables
            .iter()
            .find(|v| v.name == name)
    }

    /// The 1-based `ModelStructure` index of the variable with this name.
    pub fn index_of(&self, name: &str) -> Option<u32> {
        self.model_variables
            .variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::real_text;

    #[test]
    fn real_attributes_are_short_and_read_back_exactly() {
        let tiny = 0.0_f64.next_up();
        assert_eq!(real_text(tiny), "5e-324");
        assert_eq!(real_text(1.0), "1");
        assert_eq!(real_text(2.0e-4), "0.0002");
        assert_eq!(real_text(0.8726646259971648), "0.8726646259971648");
        for value in [tiny, f64::MAX, -f64::MIN_POSITIVE, 1.5e-5, 40.31] {
            let read: f64 = real_text(value).parse().expect("a number");
            assert_eq!(read.to_bits(), value.to_bits(), "{value:e}");
        }
    }
}
