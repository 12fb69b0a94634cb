//! Importing any FMI 2.0 Co-Simulation FMU: safe unpacking ([`archive`]), the model
//! description checked for what matters to a run ([`description`]), the library bound with
//! every function resolved ([`Fmu`]), and instances behind a safe API ([`instance`]).
//!
//! All of the master's `unsafe` lives in this module.

pub mod archive;
pub mod description;
pub mod instance;
mod messages;
pub mod preload;

use std::path::{Path, PathBuf};

use fmi2::import::Library;
use fmi2::model_description::ModelDescription;

pub use instance::{FmuError, Instance, StepResult};
pub use messages::Messages;

/// The FMI platform folder this build loads binaries from.
pub const PLATFORM: &str = if cfg!(windows) { "win64" } else { "linux64" };

/// The file extension of this platform's shared libraries (FMI 2.0, 2.3).
pub const LIBRARY_EXTENSION: &str = if cfg!(windows) { "dll" } else { "so" };

/// Why an FMU cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// The file cannot be read, or the unpack directory written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The file is not a zip archive.
    #[error("{} is not an FMU (not a zip archive: {message})", path.display())]
    NotAZip {
        /// The file.
        path: PathBuf,
        /// What the zip reader said.
        message: String,
    },
    /// The archive is damaged or unsafe.
    #[error("{}: {message}", path.display())]
    BadArchive {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The model description is missing, not XML, or breaks a rule that affects a run.
    #[error("{}: modelDescription.xml: {message}", path.display())]
    ModelDescription {
        /// The FMU.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The FMU has no binary for this platform.
    #[error("{}: no binary for {PLATFORM}: {message}", path.display())]
    Platform {
        /// The FMU.
        path: PathBuf,
        /// What is there instead.
        message: String,
    },
    /// The library cannot be loaded or lacks a function.
    #[error("{}: {error}", path.display())]
    Library {
        /// The FMU.
        path: PathBuf,
        /// The loader's error (names a missing function, or says why dlopen failed); part
        /// of this message, so not a separate cause that would print it twice.
        error: fmi2::import::ImportError,
    },
}

/// An unpacked FMU with its model description read and its library loaded. The unpack
/// directory is removed when this is dropped (after the library is unloaded).
pub struct Fmu {
    /// The checked model description.
    pub description: ModelDescription,
    /// Defects that do not affect a run (for example an incomplete ModelStructure).
    pub warnings: Vec<String>,
    /// The `.fmu` file.
    pub path: PathBuf,
    library: Library,
    dir: tempfile::TempDir,
}

impl Fmu {
    /// Unpacks, checks and loads `path`.
    pub fn load(path: &Path) -> Result<Self, ImportError> {
        let dir = archive::unpack(path)?;
        let (description, warnings) = description::read(path, dir.path())?;
        let identifier = description::model_identifier(&description);
        let binaries = dir.path().join("binaries");
        let library_path = binaries
            .join(PLATFORM)
            .join(format!("{identifier}.{LIBRARY_EXTENSION}"));
        if !library_path.is_file() {
            let mut platforms: Vec<String> = std::fs::read_dir(&binaries)
                .map(|entries| {
                    entries
                        .filter_map(|e| e.ok())
                        .map(|e| e.file_name().to_string_lossy().into_owned())
                        .collect()
                })
                .unwrap_or_default();
            platforms.sort();
            return Err(ImportError::Platform {
                path: path.to_path_buf(),
                message: format!(
                    "binaries/{PLATFORM}/{identifier}.{LIBRARY_EXTENSION} is missing (binaries for: {})",
                    if platforms.is_empty() {
                        "none".into()
                    } else {
                        platforms.join(", ")
                    }
                ),
            });
        }
        if preload::needs_libpython(&description) {
            let libpython = preload::libpython().map_err(|message| ImportError::Platform {
                path: path.to_path_buf(),
                message: format!("this pythonfmu FMU needs libpython in the process: {message}"),
            })?;
            preload::load_global(&libpython)?;
            log::info!(
                "{}: preloaded {} for this pythonfmu FMU",
                path.display(),
                libpython.display()
            );
        }
        // SAFETY: loading an FMU's binary is what the user asked for by naming the FMU.
        let library =
            unsafe { Library::load(&library_path) }.map_err(|error| ImportError::Library {
                path: path.to_path_buf(),
                error,
            })?;
        Ok(Self {
            description,
            warnings,
            path: path.to_path_buf(),
            library,
            dir,
        })
    }

    /// The loaded library.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// The `resources/` directory as a file URI, percent-encoded.
    pub fn resource_uri(&self) -> String {
        fmi2::uri::path_to_file_uri(&self.dir.path().join("resources"))
    }

    /// The CoSimulation `modelIdentifier`.
    pub fn model_identifier(&self) -> &str {
        description::model_identifier(&self.description)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn file_uris_are_percent_encoded_and_round_trip() {
        let path = std::path::Path::new("/tmp/a dir/ré#sources");
        let uri = fmi2::uri::path_to_file_uri(path);
        assert_eq!(uri, "file:///tmp/a%20dir/r%C3%A9%23sources");
        assert_eq!(fmi2::uri::file_uri_to_path(&uri).unwrap(), path);
    }
}
