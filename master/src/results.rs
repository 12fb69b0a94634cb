//! The results files of a run, in its output directory: their names ([`CSV_FILE`], the
//! table the CSV observer writes, and [`JSON_FILE`], the record the run-record observer
//! writes), and how writing them fails.

use std::path::{Path, PathBuf};

/// Name of the results table in the output directory.
pub const CSV_FILE: &str = "results.csv";
/// Name of the run record in the output directory.
pub const JSON_FILE: &str = "run.json";

/// A results file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {message}", path.display())]
pub struct WriteError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

/// The [`WriteError`] for an I/O error on `path`.
pub(crate) fn write_error(path: &Path) -> impl Fn(std::io::Error) -> WriteError + '_ {
    move |e| WriteError {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes `value` as pretty JSON to `path`.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<(), WriteError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| WriteError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    std::fs::write(path, text + "\n").map_err(write_error(path))
}
