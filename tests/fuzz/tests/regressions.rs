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

/// `file-then-directory-of-one-name.zip`: a file `./a`, then a directory entry `a/`, whose
/// error named the path in the temporary directory ("…/cosim-fmu-XXXX/a: File exists"),
/// not the FMU. `name-component-too-long.zip`: a 300-byte path component, whose "File name
/// too long" error names the temporary path too.
#[test]
fn archive() {
    replay::<Archive>("archive", target_tmp(), &regressions("archive"));
}

/// `interpolation-overflows.csv`: a signal with rows at 0.1 s and 1.8e308 s asked for its
/// value at 1e308 s, where the linear interpolation's product overflowed to -inf.
/// `subnormal-row-spacing.csv`: rows 5e-324 s apart, which an interpolation that halves
/// the times to avoid that overflow turns into 0/0.
#[test]
fn signals() {
    replay::<Signals>("signals", target_tmp(), &regressions("signals"));
}

/// `parameter-bound-twice.ssd` binds one parameter twice, and `nan-parameter.ssd` gives a
/// parameter the value NaN: both translated to text that is not TOML (a duplicate key, the
/// float `NaN`), and the error spoke of TOML, which the user never wrote.
#[test]
fn ssp() {
    replay::<Ssp>("ssp", target_tmp(), &regressions("ssp"));
}

/// `run-of-2e291-exact-steps.toml` (stop_time = 1e300 s, step = 1e9 s): loading walked
/// every communication point to check for a shorter last step, and never finished.
/// `8e8-exact-steps-under-the-step-limit.toml` (4e8 s in steps of 0.5 s): within the step
/// limit, the same walk takes 30 s in a debug build.
#[test]
fn system_toml() {
    replay::<SystemToml>("system_toml", target_tmp(), &regressions("system_toml"));
}
