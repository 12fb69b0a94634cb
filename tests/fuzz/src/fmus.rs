//! The FMUs the loader targets point their inputs at: the packaged product FMUs of
//! [`PRODUCT_FMUS`], repacked without compression so that each case unpacks them fast; FMUs
//! made from their parts (a description with every base type, one that allows a single
//! instance and fixed steps); and broken ones (no binary, not a zip, a zip-slip entry, bad
//! XML, no CoSimulation element, a directory, a missing file).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use fmi2::model_description::{BaseType, Causality};
use zip::write::SimpleFileOptions;

/// The entries of a zip: names and bytes.
pub type Entries = Vec<(String, Vec<u8>)>;

/// A variable a generator may name, from an FMU's model description.
#[derive(Clone, Debug)]
pub struct Variable {
    /// The variable's name.
    pub name: String,
    /// Its base type.
    pub kind: BaseType,
    /// Its causality.
    pub causality: Causality,
}

/// One FMU of the pool.
#[derive(Clone, Debug)]
pub struct PoolFmu {
    /// Its file name in the pool directory.
    pub file: String,
    /// The variables of the model description it carries (none when it has none).
    pub variables: Vec<Variable>,
    /// Whether `Fmu::load` takes it.
    pub loads: bool,
}

/// The pool: a directory of FMUs and what each holds.
#[derive(Clone, Debug)]
pub struct Pool {
    /// Where the FMUs are.
    pub dir: PathBuf,
    /// The FMUs, the loadable ones first.
    pub fmus: Vec<PoolFmu>,
}

/// The product FMUs the pool holds, by model identifier: the small ones (the Flow FMU's
/// description has no type the others and `Typed.fmu` lack, and its size would slow every
/// case that loads it).
pub const PRODUCT_FMUS: &[&str] = &["Oscillator", "Vehicle"];

/// The packaged product FMU `identifier`, checked to be fresh.
fn product_fmu(identifier: &str) -> PathBuf {
    match identifier {
        "Oscillator" => e2e::artifacts::oscillator_fmu(),
        "Vehicle" => e2e::artifacts::vehicle_fmu(),
        other => panic!("no product FMU {other} in the pool"),
    }
}

/// The entries of a zip file: names and bytes.
pub fn read_zip(path: &Path) -> Result<Entries, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut entries = Vec::new();
    for index in 0..archive.len() {
        let mut entry = archive
            .by_index(index)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let mut bytes = Vec::new();
        entry
            .read_to_end(&mut bytes)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let name = entry
            .name()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .into_owned();
        entries.push((name, bytes));
    }
    Ok(entries)
}

/// Writes `entries` as an uncompressed zip at `path` (names ending in `/` are directories).
pub fn write_zip(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let error = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| error(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in entries {
        if name.ends_with('/') {
            zip.add_directory(name.as_str(), options)
                .map_err(|e| error(&e))?;
        } else {
            zip.start_file(name.as_str(), options)
                .map_err(|e| error(&e))?;
            zip.write_all(bytes).map_err(|e| error(&e))?;
        }
    }
    zip.finish().map_err(|e| error(&e))?;
    Ok(())
}

fn variables_of(xml: &str) -> Result<Vec<Variable>, String> {
    let description = fmi2::model_description::from_str(xml).map_err(|e| e.to_string())?;
    Ok(description
        .model_variables
        .variables
        .iter()
        .filter_map(|v| {
            Some(Variable {
                name: v.name.clone(),
                kind: v.kind()?,
                causality: v.causality(),
            })
        })
        .collect())
}

fn entry<'a>(entries: &'a [(String, Vec<u8>)], name: &str, fmu: &str) -> Result<&'a [u8], String> {
    entries
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, bytes)| bytes.as_slice())
        .ok_or_else(|| format!("{fmu} has no {name}"))
}

/// The seed model description with every base type (`seeds/Typed.xml`).
pub fn typed_xml() -> Result<String, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("seeds/Typed.xml");
    std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))
}

impl Pool {
    /// Builds the pool in `dir` (which must exist).
    pub fn install(dir: &Path) -> Result<Self, String> {
        let mut fmus = Vec::new();
        let mut oscillator = None;
        for &identifier in PRODUCT_FMUS {
            // Other platforms' binaries only slow down every load.
            let entries: Entries = read_zip(&product_fmu(identifier))?
                .into_iter()
                .filter(|(name, _)| {
                    !name.starts_with("binaries/") || name.starts_with("binaries/linux64/")
                })
                .collect();
            let xml = String::from_utf8_lossy(entry(&entries, "modelDescription.xml", identifier)?)
                .into_owned();
            let file = format!("{identifier}.fmu");
            write_zip(&dir.join(&file), &entries)?;
            fmus.push(PoolFmu {
                file,
                variables: variables_of(&xml)?,
                loads: true,
            });
            if identifier == "Oscillator" {
                let library =
                    entry(&entries, "binaries/linux64/Oscillator.so", identifier)?.to_vec();
                oscillator = Some((xml, library));
            }
        }
        let (xml, library) = oscillator.ok_or("no Oscillator FMU")?;
        let binary = |identifier: &str| format!("binaries/linux64/{identifier}.so");
        let typed = typed_xml()?;
        let once = xml
            .replace(
                "canBeInstantiatedOnlyOncePerProcess=\"false\"",
                "canBeInstantiatedOnlyOncePerProcess=\"true\"",
            )
            .replace(
                "canHandleVariableCommunicationStepSize=\"true\"",
                "canHandleVariableCommunicationStepSize=\"false\"",
            );
        let made: Vec<(&str, Entries, bool)> = vec![
            (
                "Typed.fmu",
                vec![
                    ("modelDescription.xml".into(), typed.clone().into_bytes()),
                    (binary("Typed"), library.clone()),
                ],
                true,
            ),
            (
                "Once.fmu",
                vec![
                    ("modelDescription.xml".into(), once.into_bytes()),
                    (binary("Oscillator"), library.clone()),
                ],
                true,
            ),
            (
                "NoBinary.fmu",
                vec![("modelDescription.xml".into(), xml.clone().into_bytes())],
                false,
            ),
            (
                "Slip.fmu",
                vec![
                    ("modelDescription.xml".into(), xml.clone().into_bytes()),
                    ("../slip-escape".into(), b"outside".to_vec()),
                ],
                false,
            ),
            (
                "BadXml.fmu",
                vec![
                    (
                        "modelDescription.xml".into(),
                        xml.as_bytes()[..xml.len() / 2].to_vec(),
                    ),
                    (binary("Oscillator"), library.clone()),
                ],
                false,
            ),
            (
                "NotCs.fmu",
                vec![
                    (
                        "modelDescription.xml".into(),
                        xml.replace("<CoSimulation", "<ModelExchange").into_bytes(),
                    ),
                    (binary("Oscillator"), library),
                ],
                false,
            ),
        ];
        for (file, entries, loads) in made {
            write_zip(&dir.join(file), &entries)?;
            let description = String::from_utf8_lossy(&entries[0].1).into_owned();
            fmus.push(PoolFmu {
                file: file.into(),
                variables: variables_of(&description).unwrap_or_default(),
                loads,
            });
        }
        std::fs::write(dir.join("NotAZip.fmu"), "not a zip archive")
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        std::fs::create_dir_all(dir.join("Dir.fmu"))
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        for file in ["NotAZip.fmu", "Dir.fmu", "Missing.fmu"] {
            fmus.push(PoolFmu {
                file: file.into(),
                variables: Vec::new(),
                loads: false,
            });
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            fmus,
        })
    }

    /// The loadable FMUs.
    pub fn loadable(&self) -> impl Iterator<Item = &PoolFmu> {
        self.fmus.iter().filter(|f| f.loads)
    }

    /// The FMU with file name `file`.
    pub fn get(&self, file: &str) -> Option<&PoolFmu> {
        self.fmus.iter().find(|f| f.file == file)
    }
}
