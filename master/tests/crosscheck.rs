//! Our FMUs and master against FMPy (scripts/crosscheck.py): `fmpy validate` finds no
//! problem in any product FMU, and a Python master on FMPy's FMU2Slave with the semantics of
//! ours gives the same CSV as `cosim run` (to 1e-12 relative; in practice bit-identical) for
//! every scenario, including one with a foreign FMU built by pythonfmu.

use e2e::artifacts::{flow_fmu, foreign_fmu, oscillator_fmu, vehicle_fmu, workspace_root};

fn crosscheck(args: &[&str]) -> String {
    let (success, text) = e2e::python::run_script("crosscheck.py", args);
    assert!(success && text.contains("cross-check: PASSED"), "{text}");
    text
}

/// Every file in `dir` (relative to the workspace) with this extension, sorted.
fn files(dir: &str, extension: &str) -> Vec<String> {
    let mut found: Vec<String> = std::fs::read_dir(workspace_root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == extension))
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    found.sort();
    found
}

#[test]
fn fmpy_validates_every_product_fmu() {
    // Checked for freshness first: a stale FMU fails loudly.
    let _ = (oscillator_fmu(), vehicle_fmu());
    let fmus = files("target/fmu", "fmu");
    let args: Vec<&str> = std::iter::once("validate")
        .chain(fmus.iter().map(String::as_str))
        .collect();
    let text = crosscheck(&args);
    assert_eq!(
        text.matches("No problems found.").count(),
        fmus.len(),
        "{text}"
    );
    assert!(fmus.len() >= 2, "{fmus:?}");
}

/// The scenarios that take minutes as written (the study's braking runs and the beam rig, both
/// readings of its damping, on its fine grid; the coarse rig's 20 s; the quasi-steady rig's
/// 400 s, long for a Python master), each with the short, coarse settings it is
/// cross-checked with instead.
const LONG: [(&str, &[&str]); 6] = [
    (
        "scenarios/braking-stationary.toml",
        &[
            "flow.resolution=0.085",
            "flow.warmup_time=0.05",
            "flow.cache_dir=off",
        ],
    ),
    (
        "scenarios/braking-moving-wing.toml",
        &[
            "flow.resolution=0.085",
            "flow.warmup_time=0.05",
            "flow.cache_dir=off",
        ],
    ),
    ("scenarios/beam-rig.toml", &["flow.resolution=0.005"]),
    (
        "scenarios/beam-rig-table2-literal.toml",
        &["flow.resolution=0.005"],
    ),
    ("scenarios/beam-rig-coarse.toml", &[]),
    ("scenarios/beam-rig-quasi-steady.toml", &[]),
];

#[test]
fn a_python_master_on_fmpy_gives_the_same_csv_as_cosim_on_every_scenario() {
    foreign_fmu("QuasiSteadyAero");
    let cosim = env!("CARGO_BIN_EXE_cosim");
    let scenarios: Vec<String> = files("scenarios", "toml")
        .into_iter()
        .filter(|f| !LONG.iter().any(|(long, _)| f.ends_with(long)))
        .collect();
    let mut args = vec!["master", "--cosim", cosim];
    args.extend(scenarios.iter().map(String::as_str));
    let text = crosscheck(&args);
    assert_eq!(
        text.matches(" ok\n").count(),
        scenarios.len(),
        "every scenario: {text}"
    );
    assert!(scenarios.len() >= 10, "{scenarios:?}");
}

#[test]
fn the_long_scenarios_run_coarse_and_short_alike_in_cosim_and_an_fmpy_master() {
    let _ = (vehicle_fmu(), flow_fmu(), oscillator_fmu());
    let cosim = env!("CARGO_BIN_EXE_cosim");
    for (scenario, sets) in LONG {
        let system = workspace_root().join(scenario);
        let system = system.to_string_lossy();
        let mut args = vec!["master", "--cosim", cosim, "--stop-time", "0.1"];
        for set in sets {
            args.extend(["--set", set]);
        }
        args.push(&system);
        let text = crosscheck(&args);
        let name = scenario.trim_start_matches("scenarios/");
        assert!(
            text.contains(&format!("{name}: cosim vs FMPy FMU2Slave master, "))
                && text.contains(" ok\n"),
            "{text}"
        );
    }
}

#[test]
fn fmpy_simulate_fmu_agrees_with_cosim_on_single_fmu_systems() {
    let cosim = env!("CARGO_BIN_EXE_cosim");
    let text = crosscheck(&[
        "standalone",
        "--cosim",
        cosim,
        "scenarios/oscillator-forced.toml",
        "scenarios/braking-aero-table.toml",
        "scenarios/braking-no-aero.toml",
    ]);
    assert_eq!(text.matches(" ok\n").count(), 3, "{text}");
}

#[test]
fn an_exported_ssp_passes_the_schema_and_fmpy_simulate_ssp_agrees() {
    let cosim = env!("CARGO_BIN_EXE_cosim");
    let text = crosscheck(&[
        "ssp",
        "--cosim",
        cosim,
        "scenarios/two-masses-ssp-loop.toml",
    ]);
    assert!(
        text.contains("(schema ok)") && text.contains(" ok\n"),
        "{text}"
    );
}

#[test]
fn a_container_fmu_built_by_fmucontainer_agrees_with_cosim() {
    let cosim = env!("CARGO_BIN_EXE_cosim");
    let text = crosscheck(&[
        "container",
        "--cosim",
        cosim,
        "scenarios/two-masses-unit-gain.toml",
    ]);
    assert!(
        text.contains("fmucontainer container FMU") && text.contains(" ok\n"),
        "{text}"
    );
}
