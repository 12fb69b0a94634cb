//! Fuzz and property tests of the readers that take outside input, on stable Rust: each
//! target ([`targets`]) generates inputs from seeds (the workspace's own model
//! descriptions, scenarios, CSV files, exported SSPs, zips built here) with
//! structure-aware and byte-level mutations ([`xml`], [`mutate`], [`values`]), and checks
//! properties on each: no panic, no hang, nothing written outside a temporary directory,
//! nothing left in it, and an error message for every refusal.
//!
//! The [`harness`] runs the cases of one target for a time budget ([`settings`]) in a child
//! process with a private temporary directory ([`isolate`]); a failing input is saved for
//! `tests/fuzz/regressions/<target>/`, whose files `tests/regressions.rs` replays.

pub mod fmus;
pub mod harness;
pub mod isolate;
pub mod mutate;
pub mod rng;
pub mod settings;
pub mod targets;
pub mod values;
pub mod xml;
