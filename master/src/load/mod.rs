//! Loading a [`System`]: from a TOML system file ([`toml_file`]) or an SSP package
//! ([`ssp`], translated into the same TOML), with CSV input signals ([`signals`]), every
//! name resolved and every rule checked (`resolve`, with a warning for algebraic loops,
//! `loops`), and the command line's settings
//! ([`Overrides`]) on top.

mod connections;
mod implicit;
mod loops;
mod multi_rate;
mod resolve;
pub mod signals;
pub mod ssp;
pub mod toml_file;
mod variables;

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::system::{AlgorithmKind, System, Threads};
use resolve::Resolver;
use toml_file::SystemFile;

/// A problem with a system file, named by file and culprit.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct SystemError {
    /// The system file.
    pub file: PathBuf,
    /// What is wrong, naming the instance, variable or value.
    pub message: String,
}

/// Command-line settings that take precedence over the file.
#[derive(Clone, Debug, Default)]
pub struct Overrides {
    /// `--stop-time` (s).
    pub stop_time: Option<f64>,
    /// `--step` (s).
    pub step: Option<f64>,
    /// `--min-step` (s).
    pub min_step: Option<f64>,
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
            let text = ssp::system_toml(dir.path(), file).map_err(error)?;
            let mut system = parse_and_resolve(
                file,
                dir.path(),
                &text,
                "the SSD does not map to a system",
                overrides,
            )
            .map_err(error)?;
            system.package = Some(Arc::new(dir));
            return Ok(system);
        }
        let text = std::fs::read_to_string(file).map_err(|e| error(format!("cannot read: {e}")))?;
        let base = file.parent().unwrap_or(Path::new("."));
        parse_and_resolve(file, base, &text, "not a valid system file", overrides).map_err(error)
    }
}

impl System {
    /// Whether `setting` could be applied to this system with `--set`: the instance and
    /// variable exist, the variable takes a value before initialization, and the value has
    /// its type and lies in its range. The error names the variable and the value.
    pub fn check_setting(&self, setting: &ParameterOverride) -> Result<(), String> {
        let Some(index) = self.instance_index(&setting.instance) else {
            return Err(format!(
                "{}.{}: there is no instance \"{}\"",
                setting.instance, setting.variable, setting.instance
            ));
        };
        let instance = &self.instances[index];
        let variable = variables::find_variable(instance, index, &setting.variable)?;
        let scalar = variables::scalar(instance, &setting.variable);
        variables::check_settable_before_initialization(&variable, scalar)?;
        variables::convert(&variable, scalar, &instance.fmu, &setting.value).map(|_| ())
    }
}

/// Parses `text` as the system file `file` (with relative paths from `base`) and resolves
/// it; a parse error is `what: the parser's message`.
fn parse_and_resolve(
    file: &Path,
    base: &Path,
    text: &str,
    what: &str,
    overrides: &Overrides,
) -> Result<System, String> {
    let parsed: SystemFile =
        toml::from_str(text).map_err(|e| format!("{what}: {}", e.message()))?;
    Resolver {
        file,
        base,
        fmus: HashMap::new(),
    }
    .resolve(parsed, overrides)
}
