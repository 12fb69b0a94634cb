//! Writing SSP 1.0 (System Structure and Parameterization) packages: `cosim export-ssp`
//! writes a system as `SystemStructure.ssd` plus its FMUs under `resources/` (reading them
//! back is [`crate::load`]'s). Parameters travel as inline parameter sets of each
//! component, connection gains as `ssc:LinearTransformation`, start and stop time as the
//! `ssd:DefaultExperiment`; the communication step and the algorithm, which SSP does not
//! standardize, as an annotation of type [`SETTINGS_ANNOTATION`].

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use fmi2::model_description::BaseType;

use crate::system::{System, Value};

/// The annotation type that carries `cosim`'s own settings.
pub const SETTINGS_ANNOTATION: &str = "org.fmi-cosim.settings";

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn type_element(kind: BaseType, unit: Option<&str>) -> String {
    match kind {
        BaseType::Real => match unit {
            Some(unit) => format!("<ssc:Real unit=\"{}\"/>", escape(unit)),
            None => "<ssc:Real/>".into(),
        },
        BaseType::Integer => "<ssc:Integer/>".into(),
        BaseType::Enumeration => "<ssc:Integer/>".into(),
        BaseType::Boolean => "<ssc:Boolean/>".into(),
        BaseType::String => "<ssc:String/>".into(),
    }
}

/// The `SystemStructure.ssd` of `system`, with `sources[i]` the archive path of instance i's
/// FMU.
fn ssd(system: &System, sources: &[String]) -> String {
    let name = system
        .file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    xml.push_str(&format!(
        "<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"{}\">\n",
        escape(&name)
    ));
    xml.push_str(&format!(
        "  <ssd:System name=\"{}\">\n    <ssd:Elements>\n",
        escape(&name)
    ));
    for (index, instance) in system.instances.iter().enumerate() {
        xml.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"{}\">\n",
            escape(&instance.name),
            escape(&sources[index])
        ));
        // Connectors: every variable a connection uses.
        let mut connectors: BTreeMap<String, (&str, String)> = BTreeMap::new();
        for connection in &system.connections {
            for (end, kind) in [(&connection.from, "output"), (&connection.to, "input")] {
                if end.instance == index {
                    let variable = end.path.split_once('.').map_or("", |p| p.1).to_owned();
                    connectors.insert(
                        variable,
                        (kind, type_element(end.kind, end.unit.as_deref())),
                    );
                }
            }
        }
        if !connectors.is_empty() {
            xml.push_str("        <ssd:Connectors>\n");
            for (variable, (kind, element)) in &connectors {
                xml.push_str(&format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{kind}\">{element}</ssd:Connector>\n",
                    escape(variable)
                ));
            }
            xml.push_str("        </ssd:Connectors>\n");
        }
        if !instance.start_values.is_empty() {
            xml.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            xml.push_str("              <ssv:ParameterSet version=\"1.0\" name=\"parameters\">\n                <ssv:Parameters>\n");
            for start in &instance.start_values {
                let variable = start.variable.path.split_once('.').map_or("", |p| p.1);
                let value = match &start.value {
                    Value::Real(v) => format!("<ssv:Real value=\"{v:?}\"/>"),
                    Value::Integer(v) => format!("<ssv:Integer value=\"{v}\"/>"),
                    Value::Boolean(v) => format!("<ssv:Boolean value=\"{v}\"/>"),
                    Value::String(v) => format!("<ssv:String value=\"{}\"/>", escape(v)),
                };
                xml.push_str(&format!(
                    "                  <ssv:Parameter name=\"{}\">{value}</ssv:Parameter>\n",
                    escape(variable)
                ));
            }
            xml.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n");
            xml.push_str("            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        xml.push_str("      </ssd:Component>\n");
    }
    xml.push_str("    </ssd:Elements>\n");
    if !system.connections.is_empty() {
        xml.push_str("    <ssd:Connections>\n");
        for c in &system.connections {
            let split = |path: &str| {
                path.split_once('.')
                    .map(|(a, b)| (a.to_owned(), b.to_owned()))
                    .unwrap_or_default()
            };
            let ((from_element, from_connector), (to_element, to_connector)) =
                (split(&c.from.path), split(&c.to.path));
            let attributes = format!(
                "startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"",
                escape(&from_element),
                escape(&from_connector),
                escape(&to_element),
                escape(&to_connector)
            );
            // A unit-changing connection keeps its (possibly unit) factor, which says the
            // conversion is intended.
            if c.gain != 1.0 || c.offset != 0.0 || c.from.unit != c.to.unit {
                xml.push_str(&format!(
                    "      <ssd:Connection {attributes}>\n        <ssc:LinearTransformation factor=\"{:?}\" offset=\"{:?}\"/>\n      </ssd:Connection>\n",
                    c.gain, c.offset
                ));
            } else {
                xml.push_str(&format!("      <ssd:Connection {attributes}/>\n"));
            }
        }
        xml.push_str("    </ssd:Connections>\n");
    }
    xml.push_str("  </ssd:System>\n");
    xml.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"{:?}\" stopTime=\"{:?}\">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"{SETTINGS_ANNOTATION}\">\n        <settings step=\"{:?}\"{} algorithm=\"{}\" order=\"{}\" initial_exchange=\"{}\"/>\n{}      </ssc:Annotation>\n    </ssd:Annotations>\n  </ssd:DefaultExperiment>\n",
        system.start_time,
        system.stop_time,
        system.step,
        system
            .min_step
            .map(|m| format!(" min_step=\"{m:?}\""))
            .unwrap_or_default(),
        system.algorithm.name(),
        escape(&system.order.iter().map(|&i| system.instances[i].name.as_str()).collect::<Vec<_>>().join(" ")),
        system.initial_exchange,
        system.implicit.as_ref().map(implicit_element).unwrap_or_default()
            + &multi_rate_elements(system),
    ));
    xml.push_str("</ssd:SystemStructureDescription>\n");
    xml
}

/// The `<implicit>` element of the settings annotation: every setting of an implicit
/// system, so a package runs as its TOML file does.
fn implicit_element(settings: &crate::system::ImplicitSettings) -> String {
    use crate::system::Acceleration;
    let acceleration = match settings.acceleration {
        Acceleration::IqnIls { reuse, filter, .. } => {
            format!(" reuse=\"{reuse}\" filter=\"{filter:?}\"")
        }
        Acceleration::Constant { .. } | Acceleration::Aitken { .. } => String::new(),
    };
    format!(
        "        <implicit inner=\"{}\" tolerance=\"{:?}\" max_iterations=\"{}\" on_max_iterations=\"{}\" acceleration=\"{}\" relaxation=\"{:?}\"{acceleration} waveform=\"{}\"/>\n",
        settings.inner.name(),
        settings.tolerance,
        settings.max_iterations,
        settings.on_max_iterations.name(),
        settings.acceleration.name(),
        settings.acceleration.relaxation(),
        settings.waveform.name(),
    )
}

/// The `<multi_rate>` element of the settings annotation: what faster instances read, and
/// each slower instance's own step.
fn multi_rate_elements(system: &System) -> String {
    let Some(slow_outputs) = system.slow_outputs else {
        return String::new();
    };
    let mut xml = format!(
        "        <multi_rate slow_outputs=\"{}\">\n",
        slow_outputs.name()
    );
    for instance in system.instances.iter().filter(|i| i.step_ratio > 1) {
        xml += &format!(
            "          <instance name=\"{}\" step=\"{:?}\"/>\n",
            escape(&instance.name),
            instance.step_ratio as f64 * system.step
        );
    }
    xml + "        </multi_rate>\n"
}

/// Why an SSP could not be written or read.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct SspError {
    /// The package.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// Writes `system` as an SSP 1.0 package at `out` (CSV input signals have no SSP form and are
/// refused).
pub fn export(system: &System, out: &Path) -> Result<(), SspError> {
    let error = |message: String| SspError {
        path: out.to_path_buf(),
        message,
    };
    if !system.signals.is_empty() {
        return Err(error(
            "input signals from CSV files have no SSP 1.0 form; remove the [[input]] tables".into(),
        ));
    }
    let mut sources: Vec<String> = Vec::new();
    let mut files: Vec<(String, PathBuf)> = Vec::new();
    for instance in &system.instances {
        let existing = files
            .iter()
            .find(|(_, path)| *path == instance.fmu_path)
            .map(|(s, _)| s.clone());
        let source = existing.unwrap_or_else(|| {
            let stem = instance
                .fmu_path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let source = format!("resources/{}_{stem}", files.len());
            files.push((source.clone(), instance.fmu_path.clone()));
            source
        });
        sources.push(source);
    }
    let file = std::fs::File::create(out).map_err(|e| error(e.to_string()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options =
        zip::write::SimpleFileOptions::default().last_modified_time(zip::DateTime::default());
    zip.start_file("SystemStructure.ssd", options)
        .map_err(|e| error(e.to_string()))?;
    zip.write_all(ssd(system, &sources).as_bytes())
        .map_err(|e| error(e.to_string()))?;
    for (source, path) in files {
        let bytes = std::fs::read(&path).map_err(|e| error(format!("{}: {e}", path.display())))?;
        zip.start_file(source.as_str(), options)
            .map_err(|e| error(e.to_string()))?;
        zip.write_all(&bytes).map_err(|e| error(e.to_string()))?;
    }
    zip.finish().map_err(|e| error(e.to_string()))?;
    Ok(())
}
