//! The TOML system file as written, before any name is resolved:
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
//! file = "forces.csv"       # time, then instance.variable columns (see crate::load::signals)
//! ```

use std::path::PathBuf;

use serde::Deserialize;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SystemFile {
    /// Start time (s).
    pub start_time: Option<f64>,
    /// Stop time (s).
    pub stop_time: Option<f64>,
    /// Communication step (s).
    pub step: Option<f64>,
    /// The shortest step a discarded step is halved down to (s); none: no retry.
    pub min_step: Option<f64>,
    /// `jacobi` or `gauss-seidel`.
    pub algorithm: Option<String>,
    /// `true`, `false` or `"auto"`.
    pub parallel: Option<toml::Value>,
    /// Whether inputs get their partners' outputs right after initialization.
    pub initial_exchange: Option<bool>,
    /// Gauss-Seidel order, by instance name.
    pub order: Option<Vec<String>>,
    /// Recorded variables, `instance.variable`.
    pub outputs: Option<Vec<String>>,
    /// `[[instance]]` tables.
    #[serde(default, rename = "instance")]
    pub instances: Vec<InstanceFile>,
    /// `[[connection]]` tables.
    #[serde(default, rename = "connection")]
    pub connections: Vec<ConnectionFile>,
    /// `[[input]]` tables.
    #[serde(default, rename = "input")]
    pub inputs: Vec<InputFile>,
}

/// An `[[input]]` table: a CSV file of input signals.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InputFile {
    /// The CSV file, relative to the system file.
    pub file: PathBuf,
}

/// An `[[instance]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InstanceFile {
    /// The instance's name.
    pub name: String,
    /// The `.fmu` file, relative to the system file.
    pub fmu: PathBuf,
    /// Parameters and start values by variable name.
    #[serde(default)]
    pub parameters: toml::Table,
}

/// A `[[connection]]` table.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ConnectionFile {
    /// The output, `instance.variable`.
    pub from: String,
    /// The input, `instance.variable`.
    pub to: String,
    /// Factor (Real only).
    pub gain: Option<f64>,
    /// Offset (Real only).
    pub offset: Option<f64>,
}
