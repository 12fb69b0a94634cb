//! FMI 2.0 in Rust, shared by both sides of the project:
//!
//! - [`ffi`]: the C types and function signatures of the FMI 2.0 headers;
//! - [`model_description`]: the `modelDescription.xml` schema (serde + quick-xml) and its
//!   semantic checks;
//! - [`Slave`], [`Variable`] and [`export_fmi2!`]: the export glue that turns a safe Rust
//!   model into a standards-compliant Co-Simulation FMU, with the FMI state machine,
//!   argument checks, logging, saved states and panic containment handled here;
//! - [`generate`]: the modelDescription of a slave, built from its variable table;
//! - [`conformance`]: the test every FMU crate runs that its variable table's start values
//!   and ranges are the model's own.
//!
//! - `import` (feature `import`): loading an FMU's library and the host logger callback.
//!
//! All `unsafe` of the export side lives in [`export`]; models built on it have none.

pub mod conformance;
pub mod export;
pub mod ffi;
pub mod generate;
#[cfg(feature = "import")]
pub mod import;
pub mod model_description;
pub mod slave;
pub mod units;
pub mod uri;
pub mod variables;

pub use export::{LogCategory, Logger};
pub use slave::{
    DefaultExperimentInfo, EnumerationTypeInfo, InstantiateContext, ModelInfo, Slave, SlaveError,
    StepOutcome,
};
pub use variables::Variable;
