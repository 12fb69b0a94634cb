//! The SSP reader: `master::load::ssp::system_toml` on a generated `SystemStructure.ssd`,
//! then, when it translates, `System::load` on a package of that SSD and the pool FMUs it
//! names. Seeds are SSDs that `master::ssp::export` (what `cosim export-ssp` runs) wrote
//! for loaded systems.
//!
//! Properties: no panic, no hang; a refused SSD gets an error message; the translation is
//! valid TOML whose FMU paths all lie inside the unpacked package; a package that loads
//! keeps the loaded system's invariants, and one that does not gets an error naming it.

use std::path::{Component, Path, PathBuf};

use fmi2::model_description::{BaseType, Causality};
use master::load::Overrides;
use master::system::System;

use crate::fmus::{Pool, read_zip, write_zip};
use crate::harness::{Target, Verdict};
use crate::rng::Rng;
use crate::targets::system_toml::{check_system, refused};
use crate::values;

/// Systems exported for the seeds (FMU paths relative to the pool directory).
const SEED_SYSTEMS: &[&str] = &[
    r#"stop_time = 2.0
step = 0.01
algorithm = "gauss-seidel"
order = ["mass2", "mass1"]

[[instance]]
name = "mass1"
fmu = "Oscillator.fmu"
parameters = { m = 1.0, k = 15.0, c = 0.1, x0 = 1.0 }

[[instance]]
name = "mass2"
fmu = "Oscillator.fmu"
parameters = { m = 2.0, k = 25.0 }

[[connection]]
from = "mass2.x"
to = "mass1.force"
gain = 5.0

[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = 5.0
"#,
    r#"start_time = 0.5
stop_time = 1.0
step = 0.1
initial_exchange = false

[[instance]]
name = "t"
fmu = "Typed.fmu"
parameters = { p_real = 2.0, p_int = 3, p_bool = true, p_enum = 2, p_string = "a & <b>", length = 1.5 }

[[instance]]
name = "beam"
fmu = "Oscillator.fmu"

[[connection]]
from = "beam.x"
to = "t.u_real"
gain = 1.0
offset = -0.25
"#,
];

/// Attribute values for the SSD mutations: sources inside and outside the package, and
/// the annotation's settings.
const SSP_VALUES: &[&str] = &[
    "resources/Oscillator.fmu",
    "resources/Typed.fmu",
    "resources/Vehicle.fmu",
    "resources/NotAZip.fmu",
    "resources/Missing.fmu",
    "resources/../../evil.fmu",
    "../evil.fmu",
    "/etc/passwd",
    "C:evil.fmu",
    "resources\\Oscillator.fmu",
    "file:///etc/passwd",
    "resources/",
    "jacobi",
    "gauss-seidel",
    "mass1 mass2",
    "mass1 mass1",
    "true",
    "false",
    "1",
    "0",
    "yes",
    "org.fmi-cosim.settings",
    "mass1",
    "mass2",
    "x",
    "force",
];

/// Attribute names of the SSD.
const NAMES: &[&str] = &[
    "name",
    "source",
    "type",
    "kind",
    "startElement",
    "startConnector",
    "endElement",
    "endConnector",
    "factor",
    "offset",
    "startTime",
    "stopTime",
    "step",
    "algorithm",
    "order",
    "initial_exchange",
    "value",
    "version",
];

/// Tokens for byte-level mutations.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "&amp;",
    "&#0;",
    "<!DOCTYPE a [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>",
    "&e;",
    "<ssd:Component name=\"c\" source=\"resources/Oscillator.fmu\"/>",
    "<ssv:Parameter name=\"k\"><ssv:Real value=\"nan\"/></ssv:Parameter>",
    "<ssd:Connection startElement=\"a\" startConnector=\"b\" endElement=\"c\" endConnector=\"d\"/>",
    "<ssc:LinearTransformation factor=\"inf\"/>",
    "\n",
];

/// The SSP reader target.
pub struct Ssp {
    pool: Pool,
    seeds: Vec<String>,
    seed_bytes: Vec<Vec<u8>>,
    unpacked: PathBuf,
    package: PathBuf,
}

impl Target for Ssp {
    const NAME: &'static str = "ssp";
    const EXTENSION: &'static str = "ssd";

    fn new(work: &Path) -> Result<Self, String> {
        let pool = Pool::install(work)?;
        let mut seeds = Vec::new();
        for (index, text) in SEED_SYSTEMS.iter().enumerate() {
            let file = work.join(format!("seed-{index}.toml"));
            std::fs::write(&file, text).map_err(|e| format!("{}: {e}", file.display()))?;
            let system = System::load(&file, &Overrides::default()).map_err(|e| e.to_string())?;
            let package = work.join(format!("seed-{index}.ssp"));
            master::ssp::export(&system, &package).map_err(|e| e.to_string())?;
            let entries = read_zip(&package)?;
            let ssd = entries
                .iter()
                .find(|(name, _)| name == "SystemStructure.ssd")
                .ok_or_else(|| format!("{} has no SystemStructure.ssd", package.display()))?;
            seeds.push(String::from_utf8_lossy(&ssd.1).into_owned());
        }
        let unpacked = work.join("unpacked");
        std::fs::create_dir_all(&unpacked).map_err(|e| format!("{}: {e}", unpacked.display()))?;
        let mut target = Self {
            pool,
            seed_bytes: seeds.iter().map(|s| s.clone().into_bytes()).collect(),
            seeds,
            unpacked,
            package: work.join("case.ssp"),
        };
        for seed in target.seeds.clone() {
            if target.check(seed.as_bytes())? != Verdict::Accepted {
                return Err(format!("an exported SSD is refused:\n{seed}"));
            }
        }
        Ok(target)
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        let text = match rng.below(4) {
            0 => generated(rng, &self.pool),
            _ => rng.pick(&self.seeds).clone(),
        };
        crate::xml::mutated_document(
            rng,
            text,
            &mut attribute_value,
            NAMES,
            TOKENS,
            &self.seed_bytes,
        )
    }

    fn check(&mut self, input: &[u8]) -> Result<Verdict, String> {
        let ssd = self.unpacked.join("SystemStructure.ssd");
        std::fs::write(&ssd, input).map_err(|e| format!("{}: {e}", ssd.display()))?;
        let toml_text = match master::load::ssp::system_toml(&self.unpacked, &self.package) {
            Err(message) if message.trim().is_empty() => {
                return Err("the SSD was refused with an empty message".into());
            }
            Err(_) => return Ok(Verdict::Refused),
            Ok(text) => text,
        };
        let table: toml::Table = toml_text.parse().map_err(|e| {
            format!("the SSD translates to text that is not TOML: {e}\n{toml_text}")
        })?;
        let sources = fmu_paths(&table);
        for source in &sources {
            if !inside(&self.unpacked, source) {
                return Err(format!(
                    "a component's FMU path {} lies outside the package directory {}",
                    source.display(),
                    self.unpacked.display()
                ));
            }
        }
        self.write_package(input, &sources)?;
        match System::load(&self.package, &Overrides::default()) {
            Err(e) => refused(&e.to_string(), &self.package),
            Ok(system) => {
                check_system(&system)?;
                Ok(Verdict::Accepted)
            }
        }
    }
}

impl Ssp {
    /// Writes `case.ssp`: the SSD and, for each FMU path of the translation, the pool FMU
    /// whose file name ends its name (none for names no pool FMU ends).
    fn write_package(&self, ssd: &[u8], sources: &[PathBuf]) -> Result<(), String> {
        let mut entries = vec![("SystemStructure.ssd".to_owned(), ssd.to_vec())];
        for source in sources {
            let Ok(relative) = source.strip_prefix(&self.unpacked) else {
                continue;
            };
            let name = relative.to_string_lossy().into_owned();
            if entries.iter().any(|(n, _)| *n == name) {
                continue;
            }
            let file_name = relative
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            let Some(fmu) = self.pool.fmus.iter().find(|f| file_name.ends_with(&f.file)) else {
                continue;
            };
            let path = self.pool.dir.join(&fmu.file);
            if let Ok(bytes) = std::fs::read(&path) {
                entries.push((name, bytes));
            }
        }
        write_zip(&self.package, &entries)
    }
}

/// The `fmu` of every `[[instance]]` of a translated system file.
fn fmu_paths(table: &toml::Table) -> Vec<PathBuf> {
    table
        .get("instance")
        .and_then(|i| i.as_array())
        .into_iter()
        .flatten()
        .filter_map(|i| i.get("fmu")?.as_str().map(PathBuf::from))
        .collect()
}

/// Whether `path` lies inside `dir`, by its components (no `..`, same prefix).
fn inside(dir: &Path, path: &Path) -> bool {
    path.starts_with(dir)
        && path
            .strip_prefix(dir)
            .is_ok_and(|rest| rest.components().all(|c| matches!(c, Component::Normal(_))))
}

/// An attribute value: from the SSP values, a number or a string.
fn attribute_value(rng: &mut Rng) -> String {
    let value = match rng.below(3) {
        0 => rng.pick(SSP_VALUES).to_string(),
        1 => values::number(rng),
        _ => values::string(rng),
    };
    if rng.one_in(4) {
        value
    } else {
        value
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('"', "&quot;")
    }
}

/// An SSD from scratch: components of pool FMUs with parameters of their variables,
/// connections between their outputs and inputs, the default experiment and settings.
fn generated(rng: &mut Rng, pool: &Pool) -> String {
    let mut xml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssd:SystemStructureDescription xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" version=\"1.0\" name=\"s\">\n<ssd:System name=\"s\"><ssd:Elements>\n",
    );
    let count = rng.between(0, 3);
    let mut components = Vec::new();
    for index in 0..count {
        let fmu = rng.pick(&pool.fmus);
        let name = if rng.one_in(6) {
            values::string(rng)
        } else {
            format!("c{index}")
        };
        let source = if rng.one_in(6) {
            rng.pick(SSP_VALUES).to_string()
        } else {
            format!("resources/{}", fmu.file)
        };
        xml += &format!(
            "<ssd:Component name=\"{}\" source=\"{}\">",
            escape(&name),
            escape(&source)
        );
        if !fmu.variables.is_empty() && rng.one_in(2) {
            xml += "<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" name=\"p\"><ssv:Parameters>";
            for _ in 0..rng.between(1, 4) {
                let variable = rng.pick(&fmu.variables);
                let kind = if rng.one_in(6) {
                    *rng.pick(&[
                        BaseType::Real,
                        BaseType::Integer,
                        BaseType::Boolean,
                        BaseType::String,
                    ])
                } else {
                    variable.kind
                };
                let (element, value) = match kind {
                    BaseType::Real => ("Real", values::number(rng)),
                    BaseType::Integer | BaseType::Enumeration => ("Integer", values::number(rng)),
                    BaseType::Boolean => (
                        "Boolean",
                        rng.pick(&["true", "false", "1", "0", "yes"]).to_string(),
                    ),
                    BaseType::String => ("String", values::string(rng)),
                };
                xml += &format!(
                    "<ssv:Parameter name=\"{}\"><ssv:{element} value=\"{}\"/></ssv:Parameter>",
                    escape(&variable.name),
                    escape(&value)
                );
            }
            xml += "</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>";
        }
        xml += "</ssd:Component>\n";
        components.push((name, fmu));
    }
    xml += "</ssd:Elements>";
    if !components.is_empty() {
        xml += "<ssd:Connections>";
        for _ in 0..rng.between(0, 3) {
            let (from, from_fmu) = rng.pick(&components);
            let (to, to_fmu) = rng.pick(&components);
            let connector = |rng: &mut Rng, fmu: &crate::fmus::PoolFmu, causality| {
                let matching: Vec<&str> = fmu
                    .variables
                    .iter()
                    .filter(|v| v.causality == causality)
                    .map(|v| v.name.as_str())
                    .collect();
                if matching.is_empty() || rng.one_in(8) {
                    values::string(rng)
                } else {
                    rng.pick(&matching).to_string()
                }
            };
            let start = connector(rng, from_fmu, Causality::Output);
            let end = connector(rng, to_fmu, Causality::Input);
            xml += &format!(
                "<ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\">",
                escape(from),
                escape(&start),
                escape(to),
                escape(&end)
            );
            if rng.one_in(2) {
                xml += &format!(
                    "<ssc:LinearTransformation factor=\"{}\" offset=\"{}\"/>",
                    values::number(rng),
                    values::number(rng)
                );
            }
            xml += "</ssd:Connection>";
        }
        xml += "</ssd:Connections>";
    }
    xml += "</ssd:System>\n";
    if !rng.one_in(4) {
        let order: Vec<&str> = components.iter().map(|(n, _)| n.as_str()).collect();
        xml += &format!(
            "<ssd:DefaultExperiment startTime=\"{}\" stopTime=\"{}\"><ssd:Annotations><ssc:Annotation type=\"org.fmi-cosim.settings\"><settings step=\"{}\" algorithm=\"{}\" order=\"{}\" initial_exchange=\"{}\"/></ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>\n",
            if rng.one_in(3) {
                values::number(rng)
            } else {
                "0".into()
            },
            if rng.one_in(3) {
                values::number(rng)
            } else {
                "1".into()
            },
            if rng.one_in(3) {
                values::number(rng)
            } else {
                "0.1".into()
            },
            rng.pick(&["jacobi", "gauss-seidel", "x"]),
            escape(&order.join(" ")),
            rng.pick(&["true", "false", "1", "maybe"]),
        );
    }
    xml += "</ssd:SystemStructureDescription>\n";
    xml
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}
