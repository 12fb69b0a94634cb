//! Implicit coupling on a stiffly coupled pair of Oscillators, against the matrix-exponential
//! solution of the undivided system: it converges where Jacobi and Gauss-Seidel blow up, its
//! error falls at first order with held inputs and at second order with linear waveforms,
//! and IQN-ILS needs fewer iterations than Aitken, which needs fewer than constant
//! relaxation. Also the settings' checks, non-convergence, an FMU that ends the run inside
//! an iteration, and the settings' round trip through SSP.
//!
//! Needs the packaged Oscillator and Vehicle FMUs (`cargo xtask test`).

mod common;

use common::{
    TwoMasses, cosim, rows, run_table, run_through_ssp, stderr, without_state_saving, write_system,
};

const M1: f64 = 1.0;
const M2: f64 = 2.0;
const K1: f64 = 10.0;
const K2: f64 = 20.0;

/// The pair with the coupling spring `kc` (N/m) inside each FMU's own spring and its pull
/// as the input, run to `stop_time` at `step` with `settings` as the `[implicit]` table.
fn stiff_pair(kc: f64, stop_time: f64, step: f64, settings: &str) -> String {
    format!(
        r#"stop_time = {stop_time}
step = {step}
algorithm = "implicit"
outputs = ["mass1.x", "mass2.x"]

[implicit]
{settings}

[[instance]]
name = "mass1"
fmu = "{{oscillator}}"
parameters = {{ m = {M1:?}, k = {k1:?}, x0 = 1.0 }}

[[instance]]
name = "mass2"
fmu = "{{oscillator}}"
parameters = {{ m = {M2:?}, k = {k2:?} }}

[[connection]]
from = "mass2.x"
to = "mass1.force"
gain = {kc:?}

[[connection]]
from = "mass1.x"
to = "mass2.force"
gain = {kc:?}
"#,
        k1 = K1 + kc,
        k2 = K2 + kc,
    )
}

/// The undivided pair with the coupling spring `kc` (N/m).
fn pair(kc: f64) -> TwoMasses {
    TwoMasses {
        masses: (M1, M2),
        springs: (K1, K2),
        coupling: kc,
        dampers: (0.0, 0.0),
    }
}

/// x1, x2 at `t` of the undivided pair.
fn exact(kc: f64, t: f64) -> (f64, f64) {
    pair(kc).exact(t)
}

/// A run of `text` with `args`: its table (time, x1, x2) and run.json.
fn run(text: &str, args: &[&str]) -> (Vec<Vec<f64>>, serde_json::Value) {
    run_table(text, &["time", "mass1.x", "mass2.x"], args)
}

/// The largest deviation from the exact solution over the table.
fn max_error(kc: f64, table: &[Vec<f64>]) -> f64 {
    table
        .iter()
        .map(|row| {
            let (x1, x2) = exact(kc, row[0]);
            (row[1] - x1).abs().max((row[2] - x2).abs())
        })
        .fold(0.0, f64::max)
}

/// The largest displacement over the table.
fn max_amplitude(table: &[Vec<f64>]) -> f64 {
    table
        .iter()
        .map(|row| row[1].abs().max(row[2].abs()))
        .fold(0.0, f64::max)
}

#[test]
fn implicit_coupling_stays_bounded_where_jacobi_and_gauss_seidel_blow_up() {
    // kc = 1e4 N/m: the fast mode is near 120 rad/s, and a 10 ms step is 1.2 rad of it.
    let kc = 1e4;
    let text = stiff_pair(kc, 2.0, 0.01, "");
    let exact_peak = (0..=2000)
        .map(|i| {
            let (x1, x2) = exact(kc, i as f64 * 1e-3);
            x1.abs().max(x2.abs())
        })
        .fold(0.0, f64::max);
    let (jacobi, _) = run(&text, &["--algorithm", "jacobi"]);
    let (gauss_seidel, _) = run(&text, &["--algorithm", "gauss-seidel"]);
    let (implicit, record) = run(&text, &[]);
    let peaks = [
        max_amplitude(&jacobi),
        max_amplitude(&gauss_seidel),
        max_amplitude(&implicit),
    ];
    println!(
        "kc = 1e4 N/m, h = 0.01 s, 2 s: largest |x| exact {exact_peak:.3} m, Jacobi {:.3e}, Gauss-Seidel {:.3e}, implicit {:.3} m; implicit iterations per step {} mean, {} max",
        peaks[0],
        peaks[1],
        peaks[2],
        record["implicit"]["iterations_per_step_mean"],
        record["implicit"]["iterations_per_step_max"]
    );
    assert!(
        peaks[0] > 3.0 * exact_peak && peaks[1] > 3.0 * exact_peak,
        "{peaks:?}"
    );
    assert!(peaks[2] < 1.1 * exact_peak, "{peaks:?}");
    assert_eq!(record["outcome"]["kind"], "completed");
    let residuals = record["implicit"]["final_residual_max"]
        .as_object()
        .expect("final residuals per input");
    assert_eq!(residuals.len(), 2, "{residuals:?}");
    for (input, residual) in residuals {
        assert!(residual.as_f64().unwrap() <= 1e-6, "{input}: {residual}");
    }
}

/// The observed orders of the error over four halvings of the step from 4 ms, to 1 s,
/// with `settings`.
fn observed_orders(settings: &str) -> (Vec<f64>, Vec<f64>) {
    let kc = 1e3;
    let errors: Vec<f64> = (0..5)
        .map(|halvings| {
            let step = 0.004 / f64::from(1 << halvings);
            let (table, _) = run(&stiff_pair(kc, 1.0, step, settings), &[]);
            max_error(kc, &table)
        })
        .collect();
    let orders = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    (errors, orders)
}

#[test]
fn held_inputs_converge_at_first_order_and_linear_waveforms_at_second() {
    let tight = "tolerance = 1e-12\nmax_iterations = 200\n";
    let (held, held_orders) = observed_orders(&format!("{tight}waveform = \"hold\""));
    let (linear, linear_orders) = observed_orders(&format!("{tight}waveform = \"linear\""));
    println!("kc = 1e3 N/m, 1 s, h = 4 ms / 2^n, n = 0..4");
    let show = |errors: &[f64]| {
        errors
            .iter()
            .map(|e| format!("{e:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("  hold:   errors {}, orders {held_orders:.2?}", show(&held));
    println!(
        "  linear: errors {}, orders {linear_orders:.2?}",
        show(&linear)
    );
    for order in &held_orders {
        assert!((0.8..1.3).contains(order), "hold: {held_orders:?}");
    }
    for order in &linear_orders {
        assert!((1.8..2.2).contains(order), "linear: {linear_orders:?}");
    }
    assert!(linear[4] < held[4] / 100.0, "{linear:?} against {held:?}");
}

/// Iterations per step, mean and max, with `acceleration` and `inner`.
fn iterations(acceleration: &str, inner: &str) -> (f64, u64) {
    let settings = format!(
        "acceleration = \"{acceleration}\"\ninner = \"{inner}\"\ntolerance = 1e-10\nmax_iterations = 500"
    );
    let (_, record) = run(&stiff_pair(1e3, 1.0, 0.002, &settings), &[]);
    let implicit = &record["implicit"];
    (
        implicit["iterations_per_step_mean"].as_f64().unwrap(),
        implicit["iterations_per_step_max"].as_u64().unwrap(),
    )
}

#[test]
fn iqn_ils_needs_fewer_iterations_than_aitken_and_aitken_than_constant_relaxation() {
    for inner in ["jacobi", "gauss-seidel"] {
        let constant = iterations("constant", inner);
        let aitken = iterations("aitken", inner);
        let iqn = iterations("iqn-ils", inner);
        println!(
            "kc = 1e3 N/m, h = 2 ms, tolerance 1e-10, {inner} inside: iterations per step (mean, max): constant 0.5 {constant:?}, Aitken {aitken:?}, IQN-ILS {iqn:?}"
        );
        assert!(iqn.0 < aitken.0 && aitken.0 < constant.0, "{inner}");
    }
}

#[test]
fn a_step_that_does_not_converge_is_an_error_or_with_warn_a_counted_warning() {
    let settings = "acceleration = \"constant\"\nrelaxation = 0.01\nmax_iterations = 3";
    let dir = tempfile::tempdir().unwrap();
    let file = write_system(dir.path(), &stiff_pair(1e3, 0.1, 0.01, settings));
    let out = dir.path().join("out");
    let failed = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let message = stderr(&failed);
    assert!(!failed.status.success());
    assert!(
        message.contains("did not converge in the step from t = 0 s by 0.01 s")
            && message.contains("after 3 iterations")
            && message.contains("input \"mass"),
        "{message}"
    );
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["outcome"]["kind"], "error", "{record}");
    assert_eq!(record["implicit"]["iterations"], 3, "{record}");

    let warned = format!("{settings}\non_max_iterations = \"warn\"");
    let (table, record) = run(&stiff_pair(1e3, 0.1, 0.01, &warned), &[]);
    assert_eq!(table.len(), 11);
    assert_eq!(record["outcome"]["kind"], "completed");
    assert_eq!(record["implicit"]["unconverged_steps"], 10, "{record}");
}

#[test]
fn bad_implicit_settings_are_refused_at_setup_by_name() {
    let dir = tempfile::tempdir().unwrap();
    for (settings, expected) in [
        ("tolerance = 0.0", "[implicit] tolerance = 0 must be > 0"),
        (
            "tolerance = -1e-6",
            "[implicit] tolerance = -0.000001 must be > 0",
        ),
        (
            "max_iterations = 0",
            "[implicit] max_iterations = 0 must be >= 1",
        ),
        (
            "acceleration = \"broyden\"",
            "unknown acceleration \"broyden\"",
        ),
        ("relaxation = 0.0", "relaxation = 0 must be in (0, 2]"),
        (
            "acceleration = \"aitken\"\nreuse = 3",
            "reuse applies to acceleration = \"iqn-ils\", not \"aitken\"",
        ),
        ("filter = 1.5", "filter = 1.5 must be in [0, 1)"),
        ("inner = \"random\"", "unknown inner scheme \"random\""),
        ("waveform = \"cubic\"", "unknown waveform \"cubic\""),
        (
            "on_max_iterations = \"ignore\"",
            "unknown on_max_iterations \"ignore\"",
        ),
        ("tolerence = 1e-6", "unknown field `tolerence`"),
    ] {
        let file = write_system(dir.path(), &stiff_pair(1e3, 1.0, 0.01, settings));
        let check = cosim(&["check", file.to_str().unwrap()]);
        assert!(!check.status.success(), "{settings}");
        assert!(
            stderr(&check).contains(expected),
            "{settings}: {}",
            stderr(&check)
        );
    }
    let explicit = stiff_pair(1e3, 1.0, 0.01, "")
        .replace("algorithm = \"implicit\"", "algorithm = \"gauss-seidel\"");
    let file = write_system(dir.path(), &explicit);
    let check = cosim(&["check", file.to_str().unwrap()]);
    assert!(
        stderr(&check)
            .contains("an [implicit] table needs algorithm = \"implicit\", not \"gauss-seidel\""),
        "{}",
        stderr(&check)
    );
    // The command line's algorithm sets the table aside.
    let out = dir.path().join("out");
    let run = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--algorithm",
        "jacobi",
        "--stop-time",
        "0.02",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
}

#[test]
fn an_fmu_that_cannot_roll_back_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let stubborn = dir.path().join("stubborn.fmu");
    without_state_saving(&common::oscillator_fmu(), &stubborn);
    let text =
        stiff_pair(1e3, 1.0, 0.01, "").replace("{oscillator}", &stubborn.display().to_string());
    let file = write_system(dir.path(), &text);
    let check = cosim(&["check", file.to_str().unwrap()]);
    let message = stderr(&check);
    assert!(!check.status.success());
    assert!(
        message.contains("rolls every FMU back between iterations, and instance \"mass1\"")
            && message.contains("canGetAndSetFMUstate = false"),
        "{message}"
    );
}

#[test]
fn an_fmu_that_ends_the_run_inside_an_iteration_ends_it_at_the_last_converged_point() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!(
        r#"stop_time = 10.0
step = 0.01
algorithm = "implicit"
outputs = ["car.vx", "car.distance", "mass.x"]

[[instance]]
name = "car"
fmu = "{}"
parameters = {{ brake_mode = "lock", wing_mode = "stationary" }}

[[instance]]
name = "mass"
fmu = "{{oscillator}}"

[[connection]]
from = "car.ax"
to = "mass.force"
gain = 1.0
"#,
        e2e::artifacts::vehicle_fmu().display()
    );
    let file = write_system(dir.path(), &text);
    let out = dir.path().join("out");
    let run = cosim(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(record["outcome"]["kind"], "terminated", "{record}");
    assert_eq!(record["outcome"]["instance"], "car");
    let table = rows(&out.join("results.csv"), &["time", "car.vx"]);
    let (last, at) = (
        table.last().unwrap(),
        record["outcome"]["at"].as_f64().unwrap(),
    );
    assert_eq!(last[0], at, "the last row is the last converged point");
    assert!(last[1] > 0.0 && last[1] < 0.5, "{last:?}");
    assert!((at / 0.01 - (at / 0.01).round()).abs() < 1e-9, "{at}");
}

#[test]
fn implicit_settings_survive_an_ssp_round_trip() {
    let settings = "inner = \"jacobi\"\ntolerance = 1e-9\nmax_iterations = 40\non_max_iterations = \"warn\"\nacceleration = \"iqn-ils\"\nrelaxation = 0.2\nreuse = 4\nfilter = 0.05\nwaveform = \"hold\"";
    let text = stiff_pair(1e3, 0.5, 0.01, settings);
    let (from_toml, toml_record) = run(&text, &[]);
    let (from_ssp, ssp_record) = run_through_ssp(&text, &["time", "mass1.x", "mass2.x"]);
    assert_eq!(
        ssp_record["system"]["implicit"], toml_record["system"]["implicit"],
        "{ssp_record}"
    );
    assert_eq!(from_ssp, from_toml);
}
