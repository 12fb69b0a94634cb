//! Every input a fuzz run found failing, kept under `tests/fuzz/regressions/<target>/` and
//! replayed through the target's checks: each must now pass (no panic, no hang, every
//! property held).

use std::path::{Path, PathBuf};

use fuzz::isolate::replay;
use fuzz::targets::{Archive, Signals, Ssp, SystemToml};

fn target_tmp() -> &'static Path {
    Path::new(env!("CARGO_TARGET_TMPDIR"))
}

fn regressions(target: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("regressions")
        .join(target)
}

/// An archive with a file `./a` and then a directory entry `a/`: the unpacker's error
/// named the path in its temporary directory ("…/cosim-fmu-XXXX/a: File exists"), not the
/// FMU.
#[test]
fn archive() {
    replay::<Archive>("archive", target_tmp(), &regressions("archive"));
}

/// A signal with rows at 0.1 s and 1.8e308 s asked for its value at 1e308 s: the linear
/// interpolation's product overflowed to -inf.
#[test]
fn signals() {
    replay::<Signals>("signals", target_tmp(), &regressions("signals"));
}

/// An SSD binding one parameter twice: the translation wrote a TOML table with a duplicate
/// key, and the error spoke of TOML, which the user never wrote.
#[test]
fn ssp() {
    replay::<Ssp>("ssp", target_tmp(), &regressions("ssp"));
}

/// stop_time = 1e300 s with step = 1e9 s: loading walked every communication point to
/// check for a shorter last step, and never finished.
#[test]
fn system_toml() {
    replay::<SystemToml>("system_toml", target_tmp(), &regressions("system_toml"));
}
