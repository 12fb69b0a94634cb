//! The TOML system file as written, before any name is resolved:
//!
//! ```toml
//! stop_time = 10.0          # s (required here or with --stop-time)
//! step = 0.01               # s, communication step (required here or with --step)
//! start_time = 0.0          # s (default 0)
//! algorithm = "jacobi"      # "gauss-seidel" or "implicit" (default jacobi)
//! parallel = "auto"         # Jacobi: one thread per FMU: true, false, or "auto" (default:
//!                           # threads when an FMU step takes long enough to pay for them)
//! order = ["mass1", "mass2"]  # Gauss-Seidel order (default: the order below)
//! outputs = ["mass1.x"]     # recorded variables (default: every connected variable and
//!                           # every output)
//!
//! [implicit]              # with algorithm = "implicit"; every key optional
//! inner = "gauss-seidel"    # or "jacobi": how FMUs step inside an iteration
//! tolerance = 1e-6          # relative change of every coupled input at convergence
//! max_iterations = 50       # per step
//! on_max_iterations = "error"  # or "warn": accept the last iterate
//! acceleration = "iqn-ils"  # "constant", "aitken" or "iqn-ils"
//! relaxation = 0.1          # constant: the factor; aitken, iqn-ils: the first one
//! reuse = 10                # iqn-ils: earlier steps whose differences are kept
//! filter = 1e-2             # iqn-ils: QR2 filter limit
//! waveform = "linear"       # or "hold": inputs over the step
//!
//! slow_outputs = "hold"     # multi-rate: what faster instances read of a slower one's
//!                           # outputs inside its step, "hold" or "extrapolate"
//!
//! [[instance]]
//! name = "mass1"
//! fmu = "../target/fmu/Oscillator.fmu"   # relative to this file
//! parameters = { m = 1.0, k = 15.0, x0 = 1.0 }
//! step = 0.04               # its own step (s), a whole multiple of `step` (multi-rate)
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
    /// Multi-rate: `hold` or `extrapolate`.
    pub slow_outputs: Option<String>,
    /// Gauss-Seidel order, by instance name.
    pub order: Option<Vec<String>>,
    /// Recorded variables, `instance.variable`.
    pub outputs: Option<Vec<String>>,
    /// The `[implicit]` table.
    pub implicit: Option<ImplicitFile>,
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
    /// Its own communication step (s), a whole multiple of the system's.
    pub step: Option<f64>,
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

/// The `[implicit]` table: the settings of `algorithm = "implicit"`, each defaulted from
/// [`crate::system::ImplicitSettings::DEFAULT`] when absent.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ImplicitFile {
    /// `jacobi` or `gauss-seidel`.
    pub inner: Option<String>,
    /// Relative residual at convergence.
    pub tolerance: Option<f64>,
    /// Iterations per step at most.
    pub max_iterations: Option<i64>,
    /// `error` or `warn`.
    pub on_max_iterations: Option<String>,
    /// `constant`, `aitken` or `iqn-ils`.
    pub acceleration: Option<String>,
    /// The (first) relaxation factor.
    pub relaxation: Option<f64>,
    /// IQN-ILS: reused steps.
    pub reuse: Option<i64>,
    /// IQN-ILS: QR2 filter limit.
    pub filter: Option<f64>,
    /// `hold` or `linear`.
    pub waveform: Option<String>,
}
