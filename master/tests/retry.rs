//! Retry on Discard: with `min_step`, a step an FMU discards is rolled back (every FMU's
//! saved state) and taken again in halves, down to `min_step`; the run then carries on at
//! the system's step and records its points only.
//!
//! Needs the packaged Oscillator and FaultInjector FMUs (`cargo xtask test`).

mod common;

use common::{cosim, oscillator_fmu, rows, stderr, without_state_saving, write_system};

/// An Oscillator driving the FaultInjector, which discards steps longer than 0.06 s, at a
/// step of `step` with `extra` top-level settings.
fn system(step: f64, extra: &str) -> String {
    format!(
        r#"stop_time = 1.0
step = {step}
{extra}
[[instance]]
name = "mass"
fmu = "{{oscillator}}"
parameters = {{ x0 = 1.0 }}

[[instance]]
name = "picky"
fmu = "{{injector}}"
parameters = {{ max_step = 0.06 }}

[[connection]]
from = "mass.x"
to = "picky.u"
gain = 1.0
"#
    )
}

#[test]
fn discarded_steps_are_taken_in_halves_and_match_a_run_at_the_half_step() {
    let dir = tempfile::tempdir().unwrap();
    let retried = dir.path().join("retried");
    let file = write_system(dir.path(), &system(0.1, "min_step = 0.01"));
    let run = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        retried.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(retried.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["outcome"]["kind"], "completed", "{record}");
    let retries = record["retried_steps"].as_array().expect("retried_steps");
    assert_eq!(retries.len(), 10, "each 0.1 s step once: {record}");
    assert_eq!(retries[3]["instance"], "picky");
    let step = retries[3]["step"].as_f64().unwrap();
    assert!((step - 0.1).abs() < 1e-12, "{step}");

    // An SSP export keeps min_step, and runs to the same table.
    let package = dir.path().join("retried.ssp");
    let export = cosim(&[
        "export-ssp",
        file.to_str().unwrap(),
        package.to_str().unwrap(),
    ]);
    assert!(export.status.success(), "{}", stderr(&export));
    let from_ssp = dir.path().join("from-ssp");
    let run = cosim(&[
        "run",
        package.to_str().unwrap(),
        "--out",
        from_ssp.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(
        std::fs::read_to_string(from_ssp.join("results.csv")).unwrap(),
        std::fs::read_to_string(retried.join("results.csv")).unwrap()
    );

    let halves = dir.path().join("halves");
    let file = write_system(dir.path(), &system(0.05, ""));
    let run = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        halves.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let columns = ["time", "mass.x", "picky.y"];
    let ours = rows(&retried.join("results.csv"), &columns);
    let reference = rows(&halves.join("results.csv"), &columns);
    assert_eq!(ours.len(), 11, "the points of the 0.1 s step only");
    for (row, expected) in ours.iter().zip(reference.iter().step_by(2)) {
        for (a, e) in row.iter().zip(expected) {
            assert!(
                (a - e).abs() <= 1e-12 * e.abs().max(1.0),
                "{row:?} against {expected:?}"
            );
        }
    }
}

#[test]
fn a_discard_below_min_step_ends_the_run_with_the_reason_and_keeps_the_rows() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let file = write_system(dir.path(), &system(0.1, "min_step = 0.08"));
    let run = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let message = stderr(&run);
    assert!(!run.status.success());
    assert!(
        message.contains("halving the 0.1 s step would go below min_step = 0.08 s"),
        "{message}"
    );
    assert!(message.contains("instance \"picky\""), "{message}");
    assert!(out.join("results.csv").is_file());
}

#[test]
fn retries_need_a_valid_min_step_and_fmus_that_can_roll_back() {
    let dir = tempfile::tempdir().unwrap();
    for (min_step, expected) in [
        (
            "0.0",
            "min_step = 0 s must be > 0 and no longer than step = 0.1 s",
        ),
        ("0.5", "min_step = 0.5 s must be > 0"),
    ] {
        let file = write_system(dir.path(), &system(0.1, &format!("min_step = {min_step}")));
        let check = cosim(&["check", file.to_str().unwrap()]);
        assert!(!check.status.success());
        assert!(stderr(&check).contains(expected), "{}", stderr(&check));
    }
    let stubborn = dir.path().join("stubborn.fmu");
    without_state_saving(&oscillator_fmu(), &stubborn);
    let text =
        system(0.1, "min_step = 0.01").replace("{oscillator}", &stubborn.display().to_string());
    let file = write_system(dir.path(), &text);
    let check = cosim(&["check", file.to_str().unwrap()]);
    let message = stderr(&check);
    assert!(!check.status.success());
    assert!(
        message.contains("instance \"mass\"") && message.contains("canGetAndSetFMUstate = false"),
        "{message}"
    );
}
