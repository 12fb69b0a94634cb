//! System files (TOML): which FMUs, their parameters, how they are connected, how to run.
//!
//! ```toml
//! stop_time = 10.0          # s (required here or with --stop-time)
//! step = 0.01               # s, communication step (required here or with --step)
//! start_time = 0.0          # s (default 0)
//! algorithm = "jacobi"      # or "gauss-seidel" (default jacobi)
//! parallel = "auto"         # Jacobi: one thread per FMU: true, false, or "auto" (default:
//!                           # threads when an FMU step takes long enough to pay for them)
//! order = ["mass1", "mass2"]  # Gauss-Seidel order (default: the order below)
//! outputs = ["mass1.x"]     # recorded variables (default: every connected variable and
//!                           # every output)
//!
//! [[instance]]
//! name = "mass1"
//! fmu = "../target/fmu/Oscillator.fmu"   # relative to this file
//! parameters = { m = 1.0, k = 15.0, x0 = 1.0 }
//!
//! [[connection]]
//! from = "mass2.x"
//! to = "mass1.force"
//! gain = 5.0                # optional: to = gain * from + offset (Real only)
//!
//! [[input]]
//! file = "forces.csv"       # time, then instance.variable columns (see crate::signals)
//! ```

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi2::model_description::{
    BaseType, Causality, ScalarVariable, Variability, check::effective_initial,
};
use serde::{Deserialize, Serialize};

use crate::import::Fmu;
use crate::signals::InputSignal;

/// A problem with a system file, named by file and culprit.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct SystemError {
    /// The system file.
    pub file: PathBuf,
    /// What is wrong, naming the instance, variable or value.
    pub message: String,
}

/// The coupling scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlgorithmKind {
    /// Every FMU steps from the outputs of the previous communication point.
    Jacobi,
    /// FMUs step in order, each with the freshest outputs.
    GaussSeidel,
}

impl std::str::FromStr for AlgorithmKind {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "jacobi" => Ok(AlgorithmKind::Jacobi),
            "gauss-seidel" => Ok(AlgorithmKind::GaussSeidel),
            other => Err(format!(
                "unknown algorithm \"{other}\" (use jacobi or gauss-seidel)"
            )),
        }
    }
}

/// Whether Jacobi steps the FMUs on their own threads (one per FMU; the results are the
/// same bits either way).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Threads {
    /// Threads once the first steps show an FMU step is long enough to pay for the
    /// hand-offs ([`crate::run::THREADS_PAY_OFF`]); otherwise one thread.
    Auto,
    /// Always one thread per FMU.
    Always,
    /// Always one thread.
    Never,
}

/// The system file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SystemFile {
    start_time: Option<f64>,
    stop_time: Option<f64>,
    step: Option<f64>,
    algorithm: Option<String>,
    parallel: Option<toml::Value>,
    initial_exchange: Option<bool>,
    order: Option<Vec<String>>,
    outputs: Option<Vec<String>>,
    #[serde(default, rename = "instance")]
    instances: Vec<InstanceFile>,
    #[serde(default, rename = "connection")]
    connections: Vec<ConnectionFile>,
    #[serde(default, rename = "input")]
    inputs: Vec<InputFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InputFile {
    file: PathBuf,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceFile {
    name: String,
    fmu: PathBuf,
    #[serde(default)]
    parameters: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConnectionFile {
    from: String,
    to: String,
    gain: Option<f64>,
    offset: Option<f64>,
}

/// Command-line settings that take precedence over the file.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// `--stop-time` (s).
    pub stop_time: Option<f64>,
    /// `--step` (s).
    pub step: Option<f64>,
    /// `--algorithm`.
    pub algorithm: Option<AlgorithmKind>,
    /// `--sequential` / `--parallel`: overrides `parallel`.
    pub threads: Option<Threads>,
    /// `--set instance.variable=value`: parameters and start values that replace (or add to)
    /// the file's, in the order given.
    pub parameters: Vec<ParameterOverride>,
}

/// One `--set instance.variable=value` of the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterOverride {
    /// The instance's name.
    pub instance: String,
    /// The variable's name.
    pub variable: String,
    /// The value, as TOML would read it (`0.025`, `true`, `"car"`); text that is not a TOML
    /// value is taken as a string.
    pub value: toml::Value,
}

impl std::str::FromStr for ParameterOverride {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        let (path, value) = text
            .split_once('=')
            .ok_or_else(|| format!("\"{text}\" is not instance.variable=value"))?;
        let (instance, variable) = path
            .trim()
            .split_once('.')
            .filter(|(i, v)| !i.is_empty() && !v.is_empty())
            .ok_or_else(|| format!("\"{path}\" in \"{text}\" is not instance.variable"))?;
        let value = value.trim();
        let value = toml::from_str::<toml::Table>(&format!("v = {value}"))
            .ok()
            .and_then(|mut table| table.remove("v"))
            .unwrap_or_else(|| toml::Value::String(value.to_owned()));
        Ok(ParameterOverride {
            instance: instance.to_owned(),
            variable: variable.to_owned(),
            value,
        })
    }
}

/// A variable of one instance, resolved against its model description.
#[derive(Clone, Debug, Serialize)]
pub struct VariableRef {
    /// Index of the instance in [`System::instances`].
    #[serde(skip)]
    pub instance: usize,
    /// `instance.variable`.
    pub path: String,
    /// Value reference.
    #[serde(skip)]
    pub value_reference: u32,
    /// Base type.
    #[serde(skip)]
    pub kind: BaseType,
    /// Unit of a Real variable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

/// A value given in the system file.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// Real.
    Real(f64),
    /// Integer or enumeration.
    Integer(i32),
    /// Boolean.
    Boolean(bool),
    /// String.
    String(String),
}

/// A parameter or start value to set before initialization.
#[derive(Clone, Debug, Serialize)]
pub struct StartValue {
    /// The variable.
    pub variable: VariableRef,
    /// Its value.
    pub value: Value,
}

/// One FMU instance of the system.
#[derive(Clone, Serialize)]
pub struct InstanceSpec {
    /// Unique name.
    pub name: String,
    /// The `.fmu` file, resolved against the system file.
    pub fmu_path: PathBuf,
    /// The loaded FMU (shared by instances of the same file).
    #[serde(skip)]
    pub fmu: Arc<Fmu>,
    /// Values to set before initialization.
    pub start_values: Vec<StartValue>,
}

/// An output feeding an input: `to = gain * from + offset`.
#[derive(Clone, Debug, Serialize)]
pub struct Connection {
    /// The output.
    pub from: VariableRef,
    /// The input.
    pub to: VariableRef,
    /// Factor (1 unless given; Real only).
    pub gain: f64,
    /// Offset (0 unless given; Real only).
    pub offset: f64,
}

/// A system ready to run: every name resolved, every rule checked.
#[derive(Clone, Serialize)]
pub struct System {
    /// The system file.
    pub file: PathBuf,
    /// Start time (s).
    pub start_time: f64,
    /// Stop time (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step: f64,
    /// Coupling scheme.
    pub algorithm: AlgorithmKind,
    /// Jacobi: whether FMUs step on their own threads.
    pub parallel: Threads,
    /// Gauss-Seidel order, as indices into `instances`.
    #[serde(skip)]
    pub order: Vec<usize>,
    /// The instances.
    pub instances: Vec<InstanceSpec>,
    /// The connections.
    pub connections: Vec<Connection>,
    /// Recorded variables, in column order.
    pub outputs: Vec<VariableRef>,
    /// Inputs driven by CSV signals.
    pub signals: Vec<InputSignal>,
    /// Whether inputs get their partners' outputs right after initialization (true, the
    /// default) or keep their start values for the first step (as FMPy's SSP loop does).
    pub initial_exchange: bool,
    /// The unpacked SSP package the FMU paths point into, kept while the system lives.
    #[serde(skip)]
    pub package: Option<Arc<tempfile::TempDir>>,
}

impl System {
    /// Reads, resolves and checks a system file, loading every FMU it names.
    pub fn load(file: &Path, overrides: &Overrides) -> Result<Self, SystemError> {
        let error = |message: String| SystemError {
            file: file.to_path_buf(),
            message,
        };
        if file.extension().is_some_and(|e| e == "ssp") {
            // An SSP package: unpack, translate its SSD, resolve against the unpacked files,
            // which the system keeps (an exported package refers to them).
            let dir = crate::import::archive::unpack(file).map_err(|e| error(e.to_string()))?;
            let text = crate::ssp::system_toml(dir.path(), file).map_err(error)?;
            let parsed: SystemFile = toml::from_str(&text)
                .map_err(|e| error(format!("the SSD does not map to a system: {}", e.message())))?;
            let mut system = Resolver {
                file,
                base: dir.path(),
                fmus: HashMap::new(),
            }
            .resolve(parsed, overrides)
            .map_err(error)?;
            system.package = Some(Arc::new(dir));
            return Ok(system);
        }
        let text = std::fs::read_to_string(file).map_err(|e| error(format!("cannot read: {e}")))?;
        let parsed: SystemFile = toml::from_str(&text)
            .map_err(|e| error(format!("not a valid system file: {}", e.message())))?;
        let base = file.parent().unwrap_or(Path::new("."));
        Resolver {
            file,
            base,
            fmus: HashMap::new(),
        }
        .resolve(parsed, overrides)
        .map_err(error)
    }

    /// The instance index with this name.
    pub fn instance_index(&self, name: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.name == name)
    }
}

struct Resolver<'a> {
    file: &'a Path,
    base: &'a Path,
    fmus: HashMap<PathBuf, Arc<Fmu>>,
}

impl Resolver<'_> {
    fn resolve(mut self, parsed: SystemFile, overrides: &Overrides) -> Result<System, String> {
        if parsed.instances.is_empty() {
            return Err("no [[instance]]: a system needs at least one FMU".into());
        }
        let mut instances: Vec<InstanceSpec> = Vec::new();
        for (index, instance) in parsed.instances.iter().enumerate() {
            if instance.name.is_empty() || instance.name.contains('.') {
                return Err(format!(
                    "instance name \"{}\" must be non-empty and without '.'",
                    instance.name
                ));
            }
            if instances.iter().any(|i| i.name == instance.name) {
                return Err(format!("instance name \"{}\" is used twice", instance.name));
            }
            let fmu_path = self.base.join(&instance.fmu);
            let fmu = self.load_fmu(&fmu_path, &instance.name)?;
            let mut spec = InstanceSpec {
                name: instance.name.clone(),
                fmu_path,
                fmu,
                start_values: Vec::new(),
            };
            let set_here = overrides
                .parameters
                .iter()
                .filter(|o| o.instance == instance.name)
                .map(|o| (&o.variable, &o.value));
            for (name, value) in instance.parameters.iter().chain(set_here) {
                let variable = find_variable(&spec, index, name)?;
                let scalar = scalar(&spec, name);
                check_settable_before_initialization(&variable, scalar)?;
                let value = convert(&variable, scalar, &spec.fmu, value)?;
                spec.start_values
                    .retain(|s| s.variable.path != variable.path);
                spec.start_values.push(StartValue { variable, value });
            }
            instances.push(spec);
        }
        if let Some(unknown) = overrides
            .parameters
            .iter()
            .find(|o| !instances.iter().any(|i| i.name == o.instance))
        {
            return Err(format!(
                "--set {}.{}: no instance \"{}\"",
                unknown.instance, unknown.variable, unknown.instance
            ));
        }
        let connections = resolve_connections(&instances, &parsed.connections)?;
        let mut signals: Vec<InputSignal> = Vec::new();
        for input in &parsed.inputs {
            let mut resolve = |name: &str| -> Result<VariableRef, String> {
                let variable = resolve_path(&instances, name)?;
                let scalar = scalar(
                    &instances[variable.instance],
                    name.split_once('.').map_or("", |p| p.1),
                );
                if scalar.causality() != Causality::Input {
                    return Err(format!(
                        "column {name}: not an input ({:?})",
                        scalar.causality()
                    ));
                }
                if let Some(c) = connections.iter().find(|c| c.to.path == variable.path) {
                    return Err(format!(
                        "column {name}: {} already comes from {}",
                        variable.path, c.from.path
                    ));
                }
                Ok(variable)
            };
            for signal in crate::signals::read(self.base, &input.file, &mut resolve)? {
                if signals
                    .iter()
                    .any(|s| s.variable.path == signal.variable.path)
                {
                    return Err(format!("{} has two input signals", signal.variable.path));
                }
                signals.push(signal);
            }
        }
        let outputs = match &parsed.outputs {
            Some(names) => names
                .iter()
                .map(|path| resolve_path(&instances, path))
                .collect::<Result<Vec<_>, _>>()?,
            None => default_outputs(&instances, &connections, &signals),
        };
        let order = match &parsed.order {
            None => (0..instances.len()).collect(),
            Some(names) => resolve_order(&instances, names)?,
        };
        let first_experiment = instances[0]
            .fmu
            .description
            .default_experiment
            .clone()
            .unwrap_or_default();
        let start_time = parsed
            .start_time
            .or(first_experiment.start_time)
            .unwrap_or(0.0);
        let stop_time = overrides
            .stop_time
            .or(parsed.stop_time)
            .ok_or("stop_time is missing (give it in the file or with --stop-time)")?;
        let step = overrides
            .step
            .or(parsed.step)
            .ok_or("step is missing (give it in the file or with --step)")?;
        if !(start_time.is_finite() && stop_time.is_finite() && stop_time > start_time) {
            return Err(format!(
                "stop_time = {stop_time} s must be finite and after start_time = {start_time} s"
            ));
        }
        if !(step.is_finite() && step > 0.0 && step <= stop_time - start_time) {
            return Err(format!(
                "step = {step} s must be > 0 and no longer than the run"
            ));
        }
        let whole_steps = crate::communication::communication_points(start_time, stop_time, step)
            .all(|(_, h)| (h - step).abs() <= 1e-9 * step);
        for instance in &instances {
            let cs = instance.fmu.description.co_simulation.as_ref();
            if !whole_steps && !cs.is_some_and(|cs| cs.can_handle_variable_communication_step_size)
            {
                return Err(format!(
                    "the run is not a whole number of {step} s steps, and instance \"{}\" cannot change its step (canHandleVariableCommunicationStepSize = false)",
                    instance.name
                ));
            }
            let once = cs.is_some_and(|cs| cs.can_be_instantiated_only_once_per_process);
            let sharing = instances
                .iter()
                .filter(|other| Arc::ptr_eq(&other.fmu, &instance.fmu))
                .count();
            if once && sharing > 1 {
                return Err(format!(
                    "{} can be instantiated only once per process (canBeInstantiatedOnlyOncePerProcess), but {sharing} instances use it",
                    instance.fmu_path.display()
                ));
            }
        }
        let algorithm = match (overrides.algorithm, &parsed.algorithm) {
            (Some(kind), _) => kind,
            (None, Some(text)) => text.parse()?,
            (None, None) => AlgorithmKind::Jacobi,
        };
        Ok(System {
            file: self.file.to_path_buf(),
            start_time,
            stop_time,
            step,
            algorithm,
            parallel: match (overrides.threads, &parsed.parallel) {
                (Some(threads), _) => threads,
                (None, None) => Threads::Auto,
                (None, Some(toml::Value::Boolean(true))) => Threads::Always,
                (None, Some(toml::Value::Boolean(false))) => Threads::Never,
                (None, Some(toml::Value::String(text))) if text == "auto" => Threads::Auto,
                (None, Some(other)) => {
                    return Err(format!("parallel = {other}: use true, false or \"auto\""));
                }
            },
            order,
            instances,
            connections,
            outputs,
            signals,
            initial_exchange: parsed.initial_exchange.unwrap_or(true),
            package: None,
        })
    }

    fn load_fmu(&mut self, path: &Path, instance: &str) -> Result<Arc<Fmu>, String> {
        let key = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        if let Some(fmu) = self.fmus.get(&key) {
            return Ok(fmu.clone());
        }
        if !path.exists() {
            return Err(format!(
                "instance \"{instance}\": FMU file {} does not exist",
                path.display()
            ));
        }
        let fmu = Arc::new(Fmu::load(path).map_err(|e| format!("instance \"{instance}\": {e}"))?);
        for warning in &fmu.warnings {
            log::warn!(
                "{}: {warning} (loading anyway: this does not affect a run)",
                path.display()
            );
        }
        self.fmus.insert(key, fmu.clone());
        Ok(fmu)
    }
}

fn scalar<'a>(instance: &'a InstanceSpec, name: &str) -> &'a ScalarVariable {
    instance
        .fmu
        .description
        .variable(name)
        .expect("resolved before")
}

fn find_variable(instance: &InstanceSpec, index: usize, name: &str) -> Result<VariableRef, String> {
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
        unit: variable.real.as_ref().and_then(|r| r.unit.clone()),
    })
}

fn resolve_path(instances: &[InstanceSpec], path: &str) -> Result<VariableRef, String> {
    let Some((instance, variable)) = path.split_once('.') else {
        return Err(format!("\"{path}\" is not of the form instance.variable"));
    };
    let Some(index) = instances.iter().position(|i| i.name == instance) else {
        return Err(format!("\"{path}\": there is no instance \"{instance}\""));
    };
    find_variable(&instances[index], index, variable)
}

fn check_settable_before_initialization(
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

fn convert(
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
                return Err(format!(
                    "\"{}\" = {number} is outside its range [{}, {}]",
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

fn resolve_connections(
    instances: &[InstanceSpec],
    connections: &[ConnectionFile],
) -> Result<Vec<Connection>, String> {
    let mut resolved = Vec::with_capacity(connections.len());
    let mut sources: BTreeMap<String, String> = BTreeMap::new();
    for connection in connections {
        let from = resolve_path(instances, &connection.from)?;
        let to = resolve_path(instances, &connection.to)?;
        let from_scalar = scalar(
            &instances[from.instance],
            connection.from.split_once('.').map_or("", |p| p.1),
        );
        let to_scalar = scalar(
            &instances[to.instance],
            connection.to.split_once('.').map_or("", |p| p.1),
        );
        let what = format!("connection {} -> {}", from.path, to.path);
        if from_scalar.causality() != Causality::Output {
            return Err(format!(
                "{what}: {} is not an output ({:?})",
                from.path,
                from_scalar.causality()
            ));
        }
        if to_scalar.causality() != Causality::Input {
            return Err(format!(
                "{what}: {} is not an input ({:?})",
                to.path,
                to_scalar.causality()
            ));
        }
        let family = |kind: BaseType| match kind {
            BaseType::Enumeration => BaseType::Integer,
            other => other,
        };
        if family(from.kind) != family(to.kind) {
            return Err(format!(
                "{what}: type mismatch, {} is {} but {} is {}",
                from.path,
                from.kind.xml_name(),
                to.path,
                to.kind.xml_name()
            ));
        }
        let transformed = connection.gain.is_some() || connection.offset.is_some();
        if transformed && from.kind != BaseType::Real {
            return Err(format!(
                "{what}: gain and offset apply to Real connections only"
            ));
        }
        if let (Some(a), Some(b), false) = (&from.unit, &to.unit, transformed) {
            if a != b {
                return Err(format!(
                    "{what}: unit mismatch, {a} -> {b} (add a gain to convert, for example a stiffness in {b}/{a})"
                ));
            }
        }
        for (label, number) in [("gain", connection.gain), ("offset", connection.offset)] {
            if number.is_some_and(|n| !n.is_finite()) {
                return Err(format!("{what}: {label} must be finite"));
            }
        }
        if let Some(previous) = sources.insert(to.path.clone(), from.path.clone()) {
            return Err(format!(
                "{} has two sources: {previous} and {}",
                to.path, from.path
            ));
        }
        resolved.push(Connection {
            from,
            to,
            gain: connection.gain.unwrap_or(1.0),
            offset: connection.offset.unwrap_or(0.0),
        });
    }
    Ok(resolved)
}

fn resolve_order(instances: &[InstanceSpec], names: &[String]) -> Result<Vec<usize>, String> {
    let mut order = Vec::with_capacity(names.len());
    for name in names {
        let index = instances
            .iter()
            .position(|i| i.name == *name)
            .ok_or_else(|| format!("order names \"{name}\", which is not an instance"))?;
        if order.contains(&index) {
            return Err(format!("order names \"{name}\" twice"));
        }
        order.push(index);
    }
    if order.len() != instances.len() {
        let missing: Vec<&str> = instances
            .iter()
            .enumerate()
            .filter(|(i, _)| !order.contains(i))
            .map(|(_, s)| s.name.as_str())
            .collect();
        return Err(format!(
            "order must name every instance; missing: {}",
            missing.join(", ")
        ));
    }
    Ok(order)
}

/// Every connected or signal-driven variable and every output, in instance order, then
/// variable order.
fn default_outputs(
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
