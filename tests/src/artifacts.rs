//! Paths of the packaged FMUs and the Python venv, with a loud failure when they are missing
//! or stale.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ lives in the workspace root")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

fn newest_modification(path: &Path) -> Option<SystemTime> {
    let meta = std::fs::metadata(path).ok()?;
    if meta.is_file() {
        return meta.modified().ok();
    }
    std::fs::read_dir(path)
        .ok()?
        .filter_map(|e| e.ok())
        .filter_map(|e| newest_modification(&e.path()))
        .max()
}

fn require_fresh(artifact: &Path, sources: &[PathBuf]) -> PathBuf {
    let built = std::fs::metadata(artifact).and_then(|m| m.modified()).unwrap_or_else(|_| {
        panic!(
            "{} does not exist: run `cargo xtask test` (it packages the FMUs, then runs the tests)",
            artifact.display()
        )
    });
    for source in sources {
        if newest_modification(source).is_some_and(|changed| changed > built) {
            panic!(
                "{} is older than {}: run `cargo xtask test` to rebuild it",
                artifact.display(),
                source.display()
            );
        }
    }
    artifact.to_path_buf()
}

/// A product FMU, `target/fmu/<id>.fmu`, checked to be newer than its sources: the
/// directories `sources` (relative to the workspace root), the fmi2 crate and its committed
/// model description.
pub fn product_fmu(model_identifier: &str, sources: &[&str]) -> PathBuf {
    let root = workspace_root();
    let artifact = target_dir()
        .join("fmu")
        .join(format!("{model_identifier}.fmu"));
    let mut watched = vec![
        root.join("fmi2/src"),
        root.join("modelDescriptions")
            .join(format!("{model_identifier}.xml")),
    ];
    watched.extend(sources.iter().map(|dir| root.join(dir)));
    require_fresh(&artifact, &watched)
}

/// The Oscillator FMU.
pub fn oscillator_fmu() -> PathBuf {
    product_fmu("Oscillator", &["fmu-oscillator/src"])
}

/// The Vehicle FMU.
pub fn vehicle_fmu() -> PathBuf {
    product_fmu("Vehicle", &["fmu-vehicle/src"])
}

/// The Flow FMU: its crate, the solver inside it and the resources it packs (the car's
/// outlines, the quasi-steady maps).
pub fn flow_fmu() -> PathBuf {
    product_fmu(
        "Flow",
        &["fmu-flow/src", "fmu-flow/solver/src", "fmu-flow/resources"],
    )
}

/// A foreign FMU built by `cargo xtask foreign-fmus` (pythonfmu) from
/// `scripts/foreign/<name>.py`.
pub fn foreign_fmu(name: &str) -> PathBuf {
    let root = workspace_root();
    let artifact = target_dir().join("fmu-foreign").join(format!("{name}.fmu"));
    require_fresh(
        &artifact,
        &[root.join("scripts/foreign").join(format!("{name}.py"))],
    )
}

/// The test-only FaultInjector FMU, `target/fmu-test/FaultInjector.fmu`.
pub fn fault_injector_fmu() -> PathBuf {
    let root = workspace_root();
    let artifact = target_dir().join("fmu-test").join("FaultInjector.fmu");
    require_fresh(
        &artifact,
        &[
            root.join("fmi2/src"),
            root.join("tests/fmu-fault-injector/src"),
            root.join("tests/fmu-fault-injector/modelDescription.xml"),
        ],
    )
}

/// `cosim` built for `platform` by `cargo xtask test` (cargo-zigbuild, release):
/// `target/<rust target>/release/cosim[.exe]`, checked against the master's and the glue's
/// sources.
pub fn cosim_for(platform: crate::platform::Platform) -> PathBuf {
    let root = workspace_root();
    let artifact = target_dir()
        .join(platform.rust_target)
        .join("release")
        .join(format!("cosim{}", platform.executable_suffix));
    require_fresh(&artifact, &[root.join("master/src"), root.join("fmi2/src")])
}

/// The Wine stand-in for `bcryptprimitives.dll` that `cargo xtask test` builds with zig
/// (`xtask/src/package/wine.rs` says why).
pub fn wine_shim() -> PathBuf {
    let root = workspace_root();
    let artifact = target_dir().join("wine").join("bcryptprimitives.dll");
    require_fresh(&artifact, &[root.join("tests/wine/bcryptprimitives.c")])
}

/// The venv's python, created by `cargo xtask test` from `scripts/requirements.txt`; the
/// venv's stamp must hold exactly the current requirements.
pub fn venv_python() -> PathBuf {
    let root = workspace_root();
    let venv = target_dir().join("venv");
    let wanted = std::fs::read_to_string(root.join("scripts/requirements.txt"))
        .expect("scripts/requirements.txt is readable");
    let installed = std::fs::read_to_string(venv.join("installed-requirements.txt")).ok();
    if installed.as_deref() != Some(wanted.as_str()) {
        panic!(
            "the Python venv {} is missing or does not hold scripts/requirements.txt: run `cargo xtask test`",
            venv.display()
        );
    }
    venv.join("bin/python")
}
