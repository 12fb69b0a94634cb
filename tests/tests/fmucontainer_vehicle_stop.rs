//! A strict third-party host through the Vehicle's stop: fmu-manipulation-toolbox's
//! `fmucontainer` packs the packaged Oscillator and Vehicle into one container FMU, and FMPy
//! simulates the container past the moment the car stops. The container treats an embedded
//! FMU's fmi2Discard as an error, so with the Vehicle's default `at_standstill = terminate`
//! (fmi2Discard with fmi2Terminated, conformant) the run fails at the stop; with
//! `at_standstill = hold`, set as the container's start value, it runs to its stop time with
//! the car at rest. Needs the venv that `cargo xtask test` creates.

use std::path::{Path, PathBuf};

use e2e::artifacts::{oscillator_fmu, vehicle_fmu};
use e2e::fmu::LoadedFmu;
use e2e::python::run_tool;

/// The container's communication step (s), the Vehicle's default experiment step.
const STEP: f64 = 0.005;
/// The simulated time (s): the car, braking from 40.31 m/s at t = 0, stops near 5.6 s.
const STOP_TIME: f64 = 8.0;
/// The container's outputs, in the order FMPy writes them after `time`.
const OUTPUTS: [&str; 4] = ["vx", "x_car", "stopped", "x_seat"];

/// Writes the container's description `name.csv` into `dir` (which holds the two FMUs), with
/// `at_standstill` as the Vehicle's start value if given, and builds `name.fmu` with
/// `fmucontainer`. The Oscillator is a 1 kg seat on a 1 N/m spring, driven by the car's
/// acceleration as a force of 1 kg x `ax`.
fn container(dir: &Path, name: &str, at_standstill: Option<i32>) -> PathBuf {
    let mut rules = vec![
        "rule;from_fmu;from_port;to_fmu;to_port".to_owned(),
        "FMU;Vehicle.fmu;;;".into(),
        "FMU;Oscillator.fmu;;;".into(),
        "LINK;Vehicle.fmu;ax;Oscillator.fmu;force".into(),
        "OUTPUT;Vehicle.fmu;vx;;vx".into(),
        "OUTPUT;Vehicle.fmu;x;;x_car".into(),
        "OUTPUT;Vehicle.fmu;stopped;;stopped".into(),
        "OUTPUT;Oscillator.fmu;x;;x_seat".into(),
    ];
    if let Some(value) = at_standstill {
        rules.push(format!("START;Vehicle.fmu;at_standstill;{value};"));
    }
    let description = dir.join(format!("{name}.csv"));
    std::fs::write(&description, rules.join("\n") + "\n")
        .unwrap_or_else(|e| panic!("{}: {e}", description.display()));
    let (built, text) = run_tool(
        "fmucontainer",
        &[
            "-container",
            &format!("{name}.csv:{STEP}"),
            "-fmu-directory",
            ".",
            "-no-auto-output",
        ],
        dir,
    );
    let fmu = dir.join(format!("{name}.fmu"));
    assert!(built && fmu.is_file(), "fmucontainer {name}.csv:\n{text}");
    fmu
}

/// How FMPy's run of a container ended.
struct Run {
    /// Whether `fmpy simulate` succeeded.
    success: bool,
    /// Everything it printed.
    log: String,
    /// The rows of its results: time, then [`OUTPUTS`] (`stopped` as 0 or 1).
    rows: Vec<[f64; 5]>,
}

/// Simulates `fmu` with `fmpy simulate` from 0 to [`STOP_TIME`], a row every [`STEP`].
fn simulate(fmu: &Path) -> Run {
    let dir = fmu
        .parent()
        .expect("the container lies in the work directory");
    let results = fmu.with_extension("results.csv");
    let mut args: Vec<String> = [
        "simulate",
        &fmu.to_string_lossy(),
        "--stop-time",
        &STOP_TIME.to_string(),
        "--output-interval",
        &STEP.to_string(),
        "--output-file",
        &results.to_string_lossy(),
        "--output-variables",
    ]
    .map(str::to_owned)
    .to_vec();
    args.extend(OUTPUTS.map(str::to_owned));
    let (success, log) = run_tool("fmpy", &args, dir);
    let rows = if success {
        let text = std::fs::read_to_string(&results)
            .unwrap_or_else(|e| panic!("{}: {e}", results.display()));
        parse_results(&text, &results)
    } else {
        Vec::new()
    };
    Run { success, log, rows }
}

/// FMPy's results CSV: a quoted header `"time","vx",...` (in the container's variable order),
/// then one row per output time; each row returned as time, then [`OUTPUTS`].
fn parse_results(text: &str, path: &Path) -> Vec<[f64; 5]> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .unwrap_or_default()
        .split(',')
        .map(|h| h.trim_matches('"'))
        .collect();
    let columns: Vec<usize> = std::iter::once("time")
        .chain(OUTPUTS)
        .map(|name| {
            header
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("{}: no column \"{name}\" in {header:?}", path.display()))
        })
        .collect();
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let value = |column: usize| match cells.get(column) {
                Some(&"True") => 1.0,
                Some(&"False") => 0.0,
                Some(number) => number
                    .parse()
                    .unwrap_or_else(|e| panic!("{}: \"{number}\": {e}", path.display())),
                None => panic!("{}: short row \"{line}\"", path.display()),
            };
            std::array::from_fn(|k| value(columns[k]))
        })
        .collect()
}

/// The time (s) at which the container says it could not step, from its log line
/// "Container cannot Do Step (time=...)".
fn failed_step_time(log: &str) -> f64 {
    let tail = log
        .split("Container cannot Do Step (time=")
        .nth(1)
        .unwrap_or_else(|| panic!("the container names no failed step:\n{log}"));
    let number = tail.split(')').next().unwrap_or_default();
    number
        .parse()
        .unwrap_or_else(|e| panic!("failed step time \"{number}\": {e}\n{log}"))
}

/// The container fails at the stop when the Vehicle ends the run there (the default), and
/// runs through it with `at_standstill = hold`.
#[test]
fn fmucontainer_runs_through_the_stop_with_hold_and_fails_with_terminate() {
    let (oscillator, vehicle) = (oscillator_fmu(), vehicle_fmu());
    let items = LoadedFmu::load(&vehicle);
    let work = tempfile::tempdir().expect("a temporary directory");
    for (fmu, name) in [(&oscillator, "Oscillator.fmu"), (&vehicle, "Vehicle.fmu")] {
        std::fs::copy(fmu, work.path().join(name))
            .unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    }

    // The defect as a new user meets it (no start value), and with `terminate` set.
    let mut failures = Vec::new();
    for (name, value) in [
        ("default", None),
        (
            "terminate",
            Some(items.enumeration_item("AtStandstill", "terminate")),
        ),
    ] {
        let run = simulate(&container(work.path(), name, value));
        assert!(!run.success, "{name}: the container ran on:\n{}", run.log);
        for report in [
            "Container: FMU 'Vehicle.fmu' failed doStep.",
            "fmi2DoStep failed with status 3 (error)",
        ] {
            assert!(
                run.log.contains(report),
                "{name}: no \"{report}\":\n{}",
                run.log
            );
        }
        let at = failed_step_time(&run.log);
        println!("{name}: FMPy reports the container's failed fmi2DoStep at t = {at} s");
        failures.push(at);
    }

    let hold = simulate(&container(
        work.path(),
        "hold",
        Some(items.enumeration_item("AtStandstill", "hold")),
    ));
    assert!(hold.success, "hold:\n{}", hold.log);
    let rows = &hold.rows;
    assert_eq!(rows.len(), (STOP_TIME / STEP).round() as usize + 1);
    let last = rows.last().expect("rows");
    assert!(
        (last[0] - STOP_TIME).abs() < 1e-9,
        "the run ends at {} s",
        last[0]
    );
    let stop = rows
        .iter()
        .position(|row| row[3] == 1.0)
        .expect("the car stops within the run");
    let stopped_at = rows[stop][0];
    println!(
        "hold: the car stops at t = {stopped_at} s at x = {:.3} m and stays there to {} s",
        rows[stop][2], last[0]
    );
    // The car stops where the terminating container failed: one step apart at most.
    for at in &failures {
        assert!(
            (stopped_at - at).abs() <= STEP + 1e-9,
            "stopped at {stopped_at} s, failed at {at} s"
        );
    }
    // Before the stop it moves; from the stop on it stays put at zero speed, while the
    // seat on its spring goes on oscillating: the container steps both FMUs to the end.
    assert!(rows[..stop].iter().all(|row| row[1] > 0.0 && row[3] == 0.0));
    for row in &rows[stop..] {
        assert_eq!(
            [row[1], row[2], row[3]],
            [0.0, rows[stop][2], 1.0],
            "t = {} s",
            row[0]
        );
    }
    let seat = rows[stop..].iter().map(|row| row[4]);
    let swing = seat.clone().fold(f64::MIN, f64::max) - seat.fold(f64::MAX, f64::min);
    println!("hold: the seat swings over {swing:.3} m after the stop");
    assert!(swing > 0.1, "the seat's swing after the stop: {swing} m");
}
