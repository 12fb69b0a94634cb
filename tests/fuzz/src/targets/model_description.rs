//! The modelDescription parser: `fmi2::model_description::from_str`, the checks of
//! `fmi2::model_description::check`, the writer `to_string`, and the master's reading of an
//! unpacked FMU's description (`master::import::description::read`).
//!
//! Properties: no panic; text the parser takes is written back without error, and the
//! written text reads back and writes again to the same text; a refused description gets
//! an error message, which the master prefixes with the FMU's path.

use std::path::{Path, PathBuf};

use fmi2::model_description::{check, from_str, to_string};

use crate::harness::{Target, Verdict};
use crate::rng::Rng;
use crate::values;

/// Attribute and element names of FMI 2.0 model descriptions.
const NAMES: &[&str] = &[
    "fmiVersion",
    "modelName",
    "guid",
    "modelIdentifier",
    "name",
    "valueReference",
    "causality",
    "variability",
    "initial",
    "start",
    "min",
    "max",
    "nominal",
    "unit",
    "declaredType",
    "derivative",
    "reinit",
    "index",
    "dependencies",
    "dependenciesKind",
    "canHandleVariableCommunicationStepSize",
    "canBeInstantiatedOnlyOncePerProcess",
    "maxOutputDerivativeOrder",
    "startTime",
    "stopTime",
    "stepSize",
    "kg",
    "value",
    "xmlns",
];

/// Attribute values that mean something in a model description.
const ENUM_VALUES: &[&str] = &[
    "2.0",
    "1.0",
    "3.0",
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
    "independent",
    "constant",
    "fixed",
    "tunable",
    "discrete",
    "continuous",
    "exact",
    "approx",
    "calculated",
    "dependent",
    "1 2 3",
    "1 99999",
    "0",
    "4294967295 1",
    "a b",
];

/// Tokens for byte-level mutations: markup, entities (XXE and entity expansion attempts
/// included), CDATA, comments and the names above.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "</",
    "\"",
    "=",
    "&amp;",
    "&lt;",
    "&#0;",
    "&#x10FFFF;",
    "&#xD800;",
    "&e;",
    "&unknown;",
    "<![CDATA[x]]>",
    "<!-- c -->",
    "<?pi x?>",
    "<!DOCTYPE a [<!ENTITY e SYSTEM \"file:///etc/passwd\">]>",
    "<!DOCTYPE a [<!ENTITY e \"eeeeeeeeee\"><!ENTITY f \"&e;&e;&e;&e;&e;&e;&e;&e;\">]>",
    "<ScalarVariable name=\"n\" valueReference=\"99\"><Real/></ScalarVariable>",
    "<Unknown index=\"1\"/>",
    "<Real start=\"1\"/>",
    "<Integer/>",
    "<Enumeration declaredType=\"Mode\"/>",
    "<Item name=\"i\" value=\"3\"/>",
    "<ModelExchange modelIdentifier=\"M\"/>",
    "xmlns:x=\"urn:x\" ",
    "\u{feff}",
    "\u{fffd}",
];

/// The model descriptions this workspace ships: the product FMUs', the fault injector's
/// and the seed with every base type.
pub fn seed_files() -> Vec<PathBuf> {
    let root = e2e::artifacts::workspace_root();
    vec![
        root.join("modelDescriptions/Oscillator.xml"),
        root.join("modelDescriptions/Vehicle.xml"),
        root.join("modelDescriptions/Flow.xml"),
        root.join("tests/fmu-fault-injector/modelDescription.xml"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds/Typed.xml"),
    ]
}

/// The modelDescription target.
pub struct ModelDescription {
    seeds: Vec<String>,
    seed_bytes: Vec<Vec<u8>>,
    /// Where the master's reader looks: `<unpacked>/modelDescription.xml`.
    unpacked: PathBuf,
    /// The FMU path the master's errors name.
    fmu: PathBuf,
}

impl Target for ModelDescription {
    const NAME: &'static str = "model_description";
    const EXTENSION: &'static str = "xml";

    fn new(work: &Path) -> Result<Self, String> {
        let mut seeds = Vec::new();
        for path in seed_files() {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            from_str(&text).map_err(|e| format!("seed {} is refused: {e}", path.display()))?;
            seeds.push(text);
        }
        let unpacked = work.join("unpacked");
        std::fs::create_dir_all(&unpacked).map_err(|e| format!("{}: {e}", unpacked.display()))?;
        Ok(Self {
            seed_bytes: seeds.iter().map(|s| s.clone().into_bytes()).collect(),
            seeds,
            unpacked,
            fmu: work.join("Fuzzed.fmu"),
        })
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        let text = match rng.below(4) {
            0 => generated(rng),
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
        self.check_master_reader(input)?;
        let text = String::from_utf8_lossy(input);
        let description = match from_str(&text) {
            Err(e) => {
                return if e.to_string().trim().is_empty() {
                    Err("the parser refused the text with an empty message".into())
                } else {
                    Ok(Verdict::Refused)
                };
            }
            Ok(description) => description,
        };
        let _ = check(&description);
        let _ = fmi2::model_description::check::required_outputs(&description);
        let _ = fmi2::model_description::check::required_initial_unknowns(&description);
        let written = to_string(&description)
            .map_err(|e| format!("a parsed description cannot be written: {e}"))?;
        let reread = from_str(&written).map_err(|e| {
            format!("the written description does not parse: {e}\nwritten:\n{written}")
        })?;
        let rewritten = to_string(&reread)
            .map_err(|e| format!("the re-read description cannot be written: {e}"))?;
        if rewritten != written {
            return Err(format!(
                "writing, reading and writing again changes the text:\nfirst:\n{written}\nsecond:\n{rewritten}"
            ));
        }
        Ok(Verdict::Accepted)
    }
}

impl ModelDescription {
    /// The master's reader on the raw bytes (UTF-8 errors included): an error names the FMU.
    fn check_master_reader(&self, input: &[u8]) -> Result<(), String> {
        let file = self.unpacked.join("modelDescription.xml");
        std::fs::write(&file, input).map_err(|e| format!("{}: {e}", file.display()))?;
        match master::import::description::read(&self.fmu, &self.unpacked) {
            Ok(_) => Ok(()),
            Err(e) => {
                let message = e.to_string();
                if message.contains(&self.fmu.display().to_string()) {
                    Ok(())
                } else {
                    Err(format!(
                        "the master's error does not name the FMU: {message}"
                    ))
                }
            }
        }
    }
}

/// An attribute value: an enumeration value, a number or a string.
fn attribute_value(rng: &mut Rng) -> String {
    let value = match rng.below(3) {
        0 => rng.pick(ENUM_VALUES).to_string(),
        1 => values::number(rng),
        _ => values::string(rng),
    };
    // Most values keep the markup intact; some break it on purpose.
    if rng.one_in(4) { value } else { escape(&value) }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// A model description built from scratch: random variables of every type, causality,
/// variability and initial, type definitions, units, and a model structure whose indices
/// may be out of range.
fn generated(rng: &mut Rng) -> String {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    xml += &format!(
        "<fmiModelDescription fmiVersion=\"{}\" modelName=\"m\" guid=\"{{g}}\">\n",
        if rng.one_in(6) { "1.0" } else { "2.0" }
    );
    if !rng.one_in(6) {
        xml += &format!(
            "<CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"{}\" maxOutputDerivativeOrder=\"{}\"/>\n",
            escape(&pick_name(rng)),
            rng.one_in(2),
            values::number(rng)
        );
    }
    let units = ["m", "N", "s", "kg"];
    if rng.one_in(2) {
        xml += "<UnitDefinitions>";
        for unit in &units[..rng.between(0, units.len())] {
            xml += &format!(
                "<Unit name=\"{unit}\"><BaseUnit m=\"{}\"/></Unit>",
                rng.between(0, 3)
            );
        }
        xml += "</UnitDefinitions>\n";
    }
    if rng.one_in(2) {
        xml += "<TypeDefinitions><SimpleType name=\"E\"><Enumeration>";
        for item in 0..rng.between(0, 3) {
            xml += &format!("<Item name=\"i{item}\" value=\"{}\"/>", values::number(rng));
        }
        xml += "</Enumeration></SimpleType></TypeDefinitions>\n";
    }
    if rng.one_in(2) {
        xml += &format!(
            "<DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>\n",
            values::number(rng),
            values::number(rng),
            values::number(rng)
        );
    }
    let count = rng.between(0, 12);
    xml += "<ModelVariables>\n";
    for _ in 0..count {
        let kind = *rng.pick(&["Real", "Integer", "Boolean", "String", "Enumeration"]);
        let mut attributes = String::new();
        for name in ["start", "min", "max", "nominal"] {
            if rng.one_in(3) {
                attributes += &format!(" {name}=\"{}\"", escape(&values::number(rng)));
            }
        }
        if kind == "Enumeration" || rng.one_in(6) {
            attributes += " declaredType=\"E\"";
        }
        if kind == "Real" && rng.one_in(3) {
            attributes += &format!(" unit=\"{}\"", rng.pick(&units));
        }
        if kind == "Real" && rng.one_in(6) {
            attributes += &format!(" derivative=\"{}\"", rng.between(0, count + 1));
        }
        let mut optional = String::new();
        for (name, choices) in [
            ("causality", &ENUM_VALUES[3..9]),
            ("variability", &ENUM_VALUES[9..14]),
            ("initial", &ENUM_VALUES[14..17]),
        ] {
            if !rng.one_in(3) {
                optional += &format!(" {name}=\"{}\"", rng.pick(choices));
            }
        }
        xml += &format!(
            "<ScalarVariable name=\"{}\" valueReference=\"{}\"{optional}><{kind}{attributes}/></ScalarVariable>\n",
            escape(&pick_name(rng)),
            if rng.one_in(4) {
                values::number(rng)
            } else {
                rng.between(0, 5).to_string()
            },
        );
    }
    xml += "</ModelVariables>\n<ModelStructure>";
    for list in ["Outputs", "Derivatives", "InitialUnknowns"] {
        if rng.one_in(2) {
            xml += &format!("<{list}>");
            for _ in 0..rng.between(0, 4) {
                let dependencies = if rng.one_in(2) {
                    format!(
                        " dependencies=\"{} {}\"",
                        rng.between(0, count + 1),
                        rng.between(0, count + 1)
                    )
                } else {
                    String::new()
                };
                xml += &format!(
                    "<Unknown index=\"{}\"{dependencies}/>",
                    rng.between(0, count + 1)
                );
            }
            xml += &format!("</{list}>");
        }
    }
    xml += "</ModelStructure>\n</fmiModelDescription>\n";
    xml
}

fn pick_name(rng: &mut Rng) -> String {
    if rng.one_in(2) {
        rng.pick(&["x", "v", "u", "y", "der(x)", "a.b", "a[1]"])
            .to_string()
    } else {
        values::string(rng)
    }
}
