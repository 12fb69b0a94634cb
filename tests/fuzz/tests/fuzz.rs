//! One test per target: generated cases for `FUZZ_SECONDS` seconds each (by default
//! `fuzz::settings::DEFAULT_SECONDS`, the bounded run of CI), from seed `FUZZ_SEED` (by
//! default `fuzz::settings::DEFAULT_SEED`). `cargo xtask fuzz --seconds N` runs them longer,
//! in release.

use std::path::Path;

use fuzz::isolate::fuzz;
use fuzz::targets::{Archive, ModelDescription, Signals, Ssp, SystemToml};

fn target_tmp() -> &'static Path {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
}

#[test]
fn model_description() {
    fuzz::<ModelDescription>("model_description", target_tmp());
}

#[test]
fn system_toml() {
    fuzz::<SystemToml>("system_toml", target_tmp());
}

#[test]
fn signals() {
    fuzz::<Signals>("signals", target_tmp());
}

#[test]
fn ssp() {
    fuzz::<Ssp>("ssp", target_tmp());
}

#[test]
fn archive() {
    fuzz::<Archive>("archive", target_tmp());
}
