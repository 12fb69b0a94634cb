//! Unpacking a `.fmu` into a temporary directory and binding its C functions.

use std::path::{Path, PathBuf};

use fmi2::import::{Api, Library};
use fmi2::model_description::ModelDescription;

/// An FMU unpacked into its own temporary directory with its library loaded.
///
/// Each `LoadedFmu` loads its own copy of the `.so` (a different path), so tests in one
/// process do not share library state.
pub struct LoadedFmu {
    /// Every C function.
    pub api: Api,
    /// The parsed modelDescription.xml.
    pub description: ModelDescription,
    /// The unpacked archive.
    pub dir: PathBuf,
    // Dropped after `api` (declaration order), so no function pointer outlives the library.
    _library: Library,
    _temp: tempfile::TempDir,
}

impl LoadedFmu {
    /// Unpacks and loads `fmu`; panics with the reason if anything is wrong.
    pub fn load(fmu: &Path) -> Self {
        let temp = tempfile::tempdir().expect("a temporary directory");
        let file = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        let mut archive =
            zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        archive
            .extract(temp.path())
            .unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
        let xml = std::fs::read_to_string(temp.path().join("modelDescription.xml"))
            .expect("the FMU has a modelDescription.xml");
        let description =
            fmi2::model_description::from_str(&xml).expect("the modelDescription parses");
        let identifier = &description
            .co_simulation
            .as_ref()
            .expect("a CoSimulation element")
            .model_identifier;
        let so = temp
            .path()
            .join(format!("binaries/linux64/{identifier}.so"));
        // SAFETY: our own FMU.
        let library = unsafe { Library::load(&so) }.unwrap_or_else(|e| panic!("{e}"));
        let api = *library.api();
        Self {
            api,
            description,
            dir: temp.path().to_path_buf(),
            _library: library,
            _temp: temp,
        }
    }

    /// The `resources/` directory as a `file:///` URI.
    pub fn resource_uri(&self) -> String {
        format!("file://{}/resources", self.dir.display())
    }

    /// The GUID from the model description.
    pub fn guid(&self) -> &str {
        &self.description.guid
    }

    /// The value of the item `item` of the enumeration type `type_name`; panics if the model
    /// description declares no such type or item.
    pub fn enumeration_item(&self, type_name: &str, item: &str) -> i32 {
        self.description
            .type_definitions
            .iter()
            .flat_map(|types| &types.simple_types)
            .find(|t| t.name == type_name)
            .and_then(|t| t.enumeration.as_ref())
            .unwrap_or_else(|| panic!("no enumeration type \"{type_name}\""))
            .items
            .iter()
            .find(|i| i.name == item)
            .unwrap_or_else(|| panic!("enumeration {type_name} has no item \"{item}\""))
            .value
    }

    /// The value reference of a variable by name; panics if there is none.
    pub fn vr(&self, name: &str) -> u32 {
        self.description
            .variable(name)
            .unwrap_or_else(|| panic!("no variable \"{name}\""))
            .value_reference
    }
}
