//! Multi-rate steps: an Oscillator pair with steps 1:4 against the single-rate runs and the
//! exact solution of the undivided system, slow outputs held and extrapolated, the slow
//! instance's rows held inside its step, the settings' checks and their SSP round trip.
//!
//! Needs the packaged Oscillator FMU (`cargo xtask test`).

mod common;

use common::{TwoMasses, cosim, run_table, run_through_ssp, stderr, write_system};

/// The soft pair of `scenarios/two-masses.toml`.
const PAIR: TwoMasses = TwoMasses {
    masses: (1.0, 2.0),
    springs: (10.0, 20.0),
    coupling: 5.0,
    dampers: (0.1, 0.2),
};

/// The base step (s) and mass2's own step (s).
const BASE: f64 = 0.001;
const SLOW: f64 = 0.004;

/// The pair at `step` with `algorithm`, mass2 on `mass2_step` (none: the system's), and
/// `extra` top-level settings.
fn system(step: f64, algorithm: &str, mass2_step: Option<f64>, extra: &str) -> String {
    format!(
        r#"stop_time = 10.0
step = {step}
algorithm = "{algorithm}"
order = ["mass2", "mass1"]
outputs = ["mass1.x", "mass2.x"]
{extra}

[[instance]]
name = "mass1"
fmu = "{{oscillator}}"
parameters = {{ m = 1.0, k = 15.0, c = 0.1, x0 = 1.0 }}

[[instance]]
name = "mass2"
fmu = "{{oscillator}}"
parameters = {{ m = 2.0, k = 25.0, c = 0.2 }}
{}

[[connection]]
from = "mass2.x"
to = "mass1.force"
gain = 5.0

[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = 5.0
"#,
        mass2_step
            .map(|s| format!("step = {s}"))
            .unwrap_or_default()
    )
}

/// The table (time, x1, x2) of a run of `text`.
fn run(text: &str) -> Vec<Vec<f64>> {
    run_table(text, &["time", "mass1.x", "mass2.x"], &[]).0
}

/// The rows at the slow instance's points, every `SLOW / step`-th.
fn slow_points(table: &[Vec<f64>], step: f64) -> Vec<Vec<f64>> {
    let stride = (SLOW / step).round() as usize;
    table.iter().step_by(stride).cloned().collect()
}

/// The largest deviation of `table` from the exact solution.
fn error(table: &[Vec<f64>]) -> f64 {
    table
        .iter()
        .map(|row| {
            let (x1, x2) = PAIR.exact(row[0]);
            (row[1] - x1).abs().max((row[2] - x2).abs())
        })
        .fold(0.0, f64::max)
}

/// The largest difference between two tables at the same times.
fn deviation(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(a, b)| {
            assert!((a[0] - b[0]).abs() < 1e-9, "{a:?} {b:?}");
            (a[1] - b[1]).abs().max((a[2] - b[2]).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_pair_on_steps_1_to_4_stays_within_the_single_rate_runs() {
    let coarse_jacobi = error(&run(&system(SLOW, "jacobi", None, "")));
    for algorithm in ["jacobi", "gauss-seidel"] {
        let fine = slow_points(&run(&system(BASE, algorithm, None, "")), BASE);
        let coarse = run(&system(SLOW, algorithm, None, ""));
        let held = run(&system(BASE, algorithm, Some(SLOW), ""));
        let extrapolated = run(&system(
            BASE,
            algorithm,
            Some(SLOW),
            "slow_outputs = \"extrapolate\"",
        ));
        assert_eq!(held.len(), 10_001, "rows at the base step");
        let (held, extrapolated) = (slow_points(&held, BASE), slow_points(&extrapolated, BASE));
        let errors = [
            error(&fine),
            error(&coarse),
            error(&held),
            error(&extrapolated),
        ];
        let off_fine = [deviation(&held, &fine), deviation(&extrapolated, &fine)];
        println!(
            "{algorithm}, 10 s, at mass2's points: error against the exact solution: single-rate 1 ms {:.3e}, 4 ms {:.3e}; 1:4 held {:.3e}, extrapolated {:.3e} m; largest difference from the 1 ms run: held {:.3e}, extrapolated {:.3e} m",
            errors[0], errors[1], errors[2], errors[3], off_fine[0], off_fine[1]
        );
        // The stated bound: 1:4 multi-rate is within 3 % of the 1 m amplitude of the
        // single-rate run at the base step, and no worse than single-rate Jacobi with every
        // instance at the slow step (the slow instance's inputs are held over its step
        // either way); extrapolating does better than holding.
        assert!(off_fine[0] <= 0.03 && off_fine[1] <= 0.03, "{off_fine:?}");
        assert!(
            errors[2] <= 1.01 * coarse_jacobi,
            "{errors:?} {coarse_jacobi}"
        );
        assert!(errors[3] < errors[2], "{errors:?}");
    }
}

#[test]
fn the_slow_instance_holds_its_values_inside_its_step() {
    let table = run(&system(BASE, "jacobi", Some(SLOW), ""));
    for window in table[..400].chunks(4) {
        for row in &window[1..] {
            assert_eq!(row[2], window[0][2], "{window:?}");
        }
    }
    assert_ne!(table[4][2], table[0][2]);
}

#[test]
fn bad_multi_rate_settings_are_refused_at_setup() {
    let dir = tempfile::tempdir().unwrap();
    for (text, expected) in [
        (
            system(BASE, "jacobi", Some(0.0025), ""),
            "instance \"mass2\": step = 0.0025 s must be a whole multiple of the system's step = 0.001 s (it is 2.5 steps)",
        ),
        (
            system(BASE, "jacobi", Some(0.0005), ""),
            "step = 0.0005 s must be a whole multiple",
        ),
        (
            system(BASE, "jacobi", Some(0.003), ""),
            "instance \"mass2\": the run from 0 s to 10 s is not a whole number of its 0.003 s steps",
        ),
        (
            system(BASE, "jacobi", Some(SLOW), "slow_outputs = \"spline\""),
            "unknown slow_outputs \"spline\"",
        ),
        (
            system(BASE, "jacobi", None, "slow_outputs = \"hold\""),
            "slow_outputs applies when an [[instance]] has a step longer than the system's",
        ),
        (
            system(BASE, "implicit", Some(SLOW), ""),
            "run with jacobi or gauss-seidel, not implicit",
        ),
        (
            system(BASE, "jacobi", Some(SLOW), "min_step = 0.0005"),
            "min_step (retrying discarded steps) and instances on their own steps (multi-rate) do not combine",
        ),
    ] {
        let file = write_system(dir.path(), &text);
        let check = cosim(&["check", file.to_str().unwrap()]);
        assert!(!check.status.success(), "{expected}");
        assert!(stderr(&check).contains(expected), "{}", stderr(&check));
    }
}

#[test]
fn multi_rate_settings_survive_an_ssp_round_trip() {
    let text = system(
        BASE,
        "gauss-seidel",
        Some(SLOW),
        "slow_outputs = \"extrapolate\"",
    );
    let (from_ssp, _) = run_through_ssp(&text, &["time", "mass1.x", "mass2.x"]);
    assert_eq!(from_ssp, run(&text));
}
