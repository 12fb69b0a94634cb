//! Reading SSP 1.0 packages: the `SystemStructure.ssd` of an unpacked package, translated
//! into the equivalent TOML system file, which the TOML loader then resolves. Components
//! become instances with their inline parameter sets, connections keep their
//! `ssc:LinearTransformation` as gain and offset, the `ssd:DefaultExperiment` gives start
//! and stop time, and the [`SETTINGS_ANNOTATION`] the step, algorithm and order.

use std::path::Path;

use serde::Deserialize;

use crate::ssp::SETTINGS_ANNOTATION;

#[derive(Debug, Deserialize)]
struct Ssd {
    #[serde(rename = "System")]
    system: SsdSystem,
    #[serde(rename = "DefaultExperiment", default)]
    experiment: Option<SsdExperiment>,
}

#[derive(Debug, Deserialize)]
struct SsdSystem {
    #[serde(rename = "Elements", default)]
    elements: Option<SsdElements>,
    #[serde(rename = "Connections", default)]
    connections: Option<SsdConnections>,
}

#[derive(Debug, Deserialize)]
struct SsdElements {
    #[serde(rename = "Component", default)]
    components: Vec<SsdComponent>,
}

#[derive(Debug, Deserialize)]
struct SsdComponent {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "ParameterBindings", default)]
    bindings: Option<SsdBindings>,
}

#[derive(Debug, Deserialize)]
struct SsdBindings {
    #[serde(rename = "ParameterBinding", default)]
    bindings: Vec<SsdBinding>,
}

#[derive(Debug, Deserialize)]
struct SsdBinding {
    #[serde(rename = "ParameterValues", default)]
    values: Option<SsdParameterValues>,
}

#[derive(Debug, Deserialize)]
struct SsdParameterValues {
    #[serde(rename = "ParameterSet", default)]
    sets: Vec<SsvParameterSet>,
}

#[derive(Debug, Deserialize)]
struct SsvParameterSet {
    #[serde(rename = "Parameters", default)]
    parameters: Option<SsvParameters>,
}

#[derive(Debug, Deserialize)]
struct SsvParameters {
    #[serde(rename = "Parameter", default)]
    parameters: Vec<SsvParameter>,
}

#[derive(Debug, Deserialize)]
struct SsvParameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Real", default)]
    real: Option<SsvValue>,
    #[serde(rename = "Integer", default)]
    integer: Option<SsvValue>,
    #[serde(rename = "Boolean", default)]
    boolean: Option<SsvValue>,
    #[serde(rename = "String", default)]
    string: Option<SsvValue>,
}

#[derive(Debug, Deserialize)]
struct SsvValue {
    #[serde(rename = "@value")]
    value: String,
}

#[derive(Debug, Deserialize)]
struct SsdConnections {
    #[serde(rename = "Connection", default)]
    connections: Vec<SsdConnection>,
}

#[derive(Debug, Deserialize)]
struct SsdConnection {
    #[serde(rename = "@startElement")]
    start_element: String,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: String,
    #[serde(rename = "@endConnector")]
    end_connector: String,
    #[serde(rename = "LinearTransformation", default)]
    transformation: Option<SsdTransformation>,
}

#[derive(Debug, Deserialize)]
struct SsdTransformation {
    #[serde(rename = "@factor", default)]
    factor: Option<f64>,
    #[serde(rename = "@offset", default)]
    offset: Option<f64>,
}

#[derive(Debug, Deserialize)]
struct SsdExperiment {
    #[serde(rename = "@startTime", default)]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime", default)]
    stop_time: Option<f64>,
    #[serde(rename = "Annotations", default)]
    annotations: Option<SscAnnotations>,
}

#[derive(Debug, Deserialize)]
struct SscAnnotations {
    #[serde(rename = "Annotation", default)]
    annotations: Vec<SscAnnotation>,
}

#[derive(Debug, Deserialize)]
struct SscAnnotation {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "settings", default)]
    settings: Option<CosimSettings>,
    #[serde(rename = "implicit", default)]
    implicit: Option<ImplicitSettings>,
    #[serde(rename = "multi_rate", default)]
    multi_rate: Option<MultiRateSettings>,
}

/// The `<multi_rate>` element: `slow_outputs` and the instances on their own steps.
#[derive(Debug, Deserialize)]
struct MultiRateSettings {
    #[serde(rename = "@slow_outputs", default)]
    slow_outputs: Option<String>,
    #[serde(rename = "instance", default)]
    instances: Vec<InstanceStep>,
}

/// One `<instance name=".." step=".."/>` of `<multi_rate>`.
#[derive(Debug, Deserialize)]
struct InstanceStep {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@step")]
    step: f64,
}

/// The `<implicit>` element: the `[implicit]` table's keys as attributes, passed on as
/// text for the TOML loader to check.
#[derive(Debug, Deserialize)]
struct ImplicitSettings {
    #[serde(rename = "@inner", default)]
    inner: Option<String>,
    #[serde(rename = "@tolerance", default)]
    tolerance: Option<f64>,
    #[serde(rename = "@max_iterations", default)]
    max_iterations: Option<i64>,
    #[serde(rename = "@on_max_iterations", default)]
    on_max_iterations: Option<String>,
    #[serde(rename = "@acceleration", default)]
    acceleration: Option<String>,
    #[serde(rename = "@relaxation", default)]
    relaxation: Option<f64>,
    #[serde(rename = "@reuse", default)]
    reuse: Option<i64>,
    #[serde(rename = "@filter", default)]
    filter: Option<f64>,
    #[serde(rename = "@waveform", default)]
    waveform: Option<String>,
}

#[derive(Debug, Deserialize)]
struct CosimSettings {
    #[serde(rename = "@step", default)]
    step: Option<f64>,
    #[serde(rename = "@min_step", default)]
    min_step: Option<f64>,
    #[serde(rename = "@algorithm", default)]
    algorithm: Option<String>,
    #[serde(rename = "@order", default)]
    order: Option<String>,
    #[serde(rename = "@initial_exchange", default)]
    initial_exchange: Option<bool>,
}

/// The TOML system file equivalent to the SSD in the unpacked package `dir`, for the TOML
/// loader; FMU paths point into `dir`.
pub fn system_toml(dir: &Path, package: &Path) -> Result<String, String> {
    let path = dir.join("SystemStructure.ssd");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("no SystemStructure.ssd in {}: {e}", package.display()))?;
    let ssd: Ssd =
        quick_xml::de::from_str(&text).map_err(|e| format!("SystemStructure.ssd: {e}"))?;
    let quote = |text: &str| toml::Value::String(text.to_owned()).to_string();
    // TOML's own spelling (`nan`, `inf`, `1.0`), which Rust's `{:?}` does not always give.
    let float = |value: f64| toml::Value::Float(value).to_string();
    let mut out = String::new();
    let experiment = ssd.experiment.as_ref();
    let annotation = experiment
        .and_then(|e| e.annotations.as_ref())
        .and_then(|a| a.annotations.iter().find(|a| a.kind == SETTINGS_ANNOTATION));
    let settings = annotation.and_then(|a| a.settings.as_ref());
    if let Some(start) = experiment.and_then(|e| e.start_time) {
        out += &format!("start_time = {}\n", float(start));
    }
    if let Some(stop) = experiment.and_then(|e| e.stop_time) {
        out += &format!("stop_time = {}\n", float(stop));
    }
    if let Some(settings) = settings {
        if let Some(step) = settings.step {
            out += &format!("step = {}\n", float(step));
        }
        if let Some(min_step) = settings.min_step {
            out += &format!("min_step = {}\n", float(min_step));
        }
        if let Some(algorithm) = &settings.algorithm {
            out += &format!("algorithm = {}\n", quote(algorithm));
        }
        if let Some(order) = &settings.order {
            let names: Vec<String> = order.split_whitespace().map(quote).collect();
            out += &format!("order = [{}]\n", names.join(", "));
        }
        if let Some(exchange) = settings.initial_exchange {
            out += &format!("initial_exchange = {exchange}\n");
        }
    }
    let multi_rate = annotation.and_then(|a| a.multi_rate.as_ref());
    if let Some(slow_outputs) = multi_rate.and_then(|m| m.slow_outputs.as_ref()) {
        out += &format!("slow_outputs = {}\n", quote(slow_outputs));
    }
    if let Some(implicit) = annotation.and_then(|a| a.implicit.as_ref()) {
        out += "\n[implicit]\n";
        let texts = [
            ("inner", &implicit.inner),
            ("on_max_iterations", &implicit.on_max_iterations),
            ("acceleration", &implicit.acceleration),
            ("waveform", &implicit.waveform),
        ];
        for (key, value) in texts {
            if let Some(value) = value {
                out += &format!("{key} = {}\n", quote(value));
            }
        }
        let floats = [
            ("tolerance", implicit.tolerance),
            ("relaxation", implicit.relaxation),
            ("filter", implicit.filter),
        ];
        for (key, value) in floats {
            if let Some(value) = value {
                out += &format!("{key} = {}\n", float(value));
            }
        }
        let integers = [
            ("max_iterations", implicit.max_iterations),
            ("reuse", implicit.reuse),
        ];
        for (key, value) in integers {
            if let Some(value) = value {
                out += &format!("{key} = {value}\n");
            }
        }
    }
    for component in ssd.system.elements.iter().flat_map(|e| &e.components) {
        let source =
            crate::import::archive::safe_relative_path(&component.source).ok_or_else(|| {
                format!(
                    "component {}: source \"{}\" is not a path inside the package",
                    component.name, component.source
                )
            })?;
        out += &format!(
            "\n[[instance]]\nname = {}\nfmu = {}\n",
            quote(&component.name),
            quote(&dir.join(source).to_string_lossy())
        );
        let own_step = multi_rate
            .iter()
            .flat_map(|m| &m.instances)
            .find(|i| i.name == component.name);
        if let Some(own) = own_step {
            out += &format!("step = {}\n", float(own.step));
        }
        let mut parameters = Vec::new();
        for set in component
            .bindings
            .iter()
            .flat_map(|b| &b.bindings)
            .flat_map(|b| b.values.iter().flat_map(|v| &v.sets))
        {
            for p in set.parameters.iter().flat_map(|p| &p.parameters) {
                let value = if let Some(v) = &p.real {
                    v.value
                        .parse::<f64>()
                        .map(float)
                        .map_err(|_| format!("parameter {}: {} is not a number", p.name, v.value))?
                } else if let Some(v) = &p.integer {
                    v.value
                        .trim()
                        .parse::<i64>()
                        .map(|i| i.to_string())
                        .map_err(|_| {
                            format!(
                                "component {}: parameter {}: {} is not an integer",
                                component.name, p.name, v.value
                            )
                        })?
                } else if let Some(v) = &p.boolean {
                    match v.value.trim() {
                        "true" | "1" => "true".to_owned(),
                        "false" | "0" => "false".to_owned(),
                        other => {
                            return Err(format!(
                                "component {}: parameter {}: {other} is not a boolean",
                                component.name, p.name
                            ));
                        }
                    }
                } else if let Some(v) = &p.string {
                    quote(&v.value)
                } else {
                    return Err(format!(
                        "parameter {} of {} has no value",
                        p.name, component.name
                    ));
                };
                // A later binding of the same parameter replaces the earlier one (SSP 1.0
                // applies bindings in order).
                let key = quote(&p.name);
                parameters.retain(|(name, _): &(String, String)| *name != key);
                parameters.push((key, value));
            }
        }
        if !parameters.is_empty() {
            let pairs: Vec<String> = parameters
                .iter()
                .map(|(name, value)| format!("{name} = {value}"))
                .collect();
            out += &format!("parameters = {{ {} }}\n", pairs.join(", "));
        }
    }
    for c in ssd.system.connections.iter().flat_map(|c| &c.connections) {
        out += &format!(
            "\n[[connection]]\nfrom = {}\nto = {}\n",
            quote(&format!("{}.{}", c.start_element, c.start_connector)),
            quote(&format!("{}.{}", c.end_element, c.end_connector))
        );
        if let Some(t) = &c.transformation {
            out += &format!(
                "gain = {}\noffset = {}\n",
                float(t.factor.unwrap_or(1.0)),
                float(t.offset.unwrap_or(0.0))
            );
        }
    }
    Ok(out)
}
