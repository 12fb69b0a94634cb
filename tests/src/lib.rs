//! Support for the end-to-end tests: where the built artifacts are, a minimal FMI 2.0 host
//! that loads a packaged FMU through its C ABI, analytic references, and the platform checks
//! of the FMUs' binaries.
//!
//! The artifacts come from `cargo xtask test` (the README's test command), which packages
//! the FMUs and creates the Python venv before running `cargo test`. A test that finds one
//! missing or older than its sources fails with a message saying what to run.

pub mod analytic;
pub mod artifacts;
pub mod fmu;
pub mod host;
pub mod platform;
pub mod python;
