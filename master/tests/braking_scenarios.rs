//! The study's braking scenario files, run short on a coarse grid: the Vehicle FMU brakes,
//! the Flow FMU's car follows it and loads it, and only scenario B swings the wing.

mod common;

use common::{cosim, rows, stderr};
use e2e::artifacts::{flow_fmu, vehicle_fmu, workspace_root};

/// Runs `scenario` for 0.2 s on a 70 mm grid with a short warm-up; returns time, speed,
/// acceleration, wing angle, the flow's wing angle, Fx, Fz and the vehicle's aero_Fx.
fn run_short(scenario: &str) -> Vec<Vec<f64>> {
    let _ = (vehicle_fmu(), flow_fmu());
    let dir = tempfile::tempdir().unwrap();
    let system = workspace_root().join("scenarios").join(scenario);
    let out = dir.path().join("out");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stop-time",
        "0.2",
        "--set",
        "flow.resolution=0.085",
        "--set",
        "flow.warmup_time=0.1",
        "--set",
        "flow.cache_dir=off",
    ]);
    assert!(output.status.success(), "{scenario}: {}", stderr(&output));
    rows(
        &out.join("results.csv"),
        &[
            "time",
            "car.vx",
            "car.ax",
            "car.wing_angle",
            "flow.wing_angle",
            "flow.Fx",
            "flow.Fz",
            "car.aero_Fx",
        ],
    )
}

#[test]
fn scenario_a_brakes_under_the_flows_drag_with_the_wing_at_rest() {
    let rows = run_short("braking-stationary.toml");
    assert_eq!(rows.len(), 41);
    let last = &rows[40];
    assert!((last[0] - 0.2).abs() < 1e-9);
    assert!(last[1] < 40.31 - 0.3 && last[2] < -3.0, "braking: {last:?}");
    for row in &rows {
        assert_eq!((row[3], row[4]), (0.0, 0.0), "the wing stays: {row:?}");
        assert!(row[5].is_finite() && row[6].is_finite(), "{row:?}");
    }
    // Gauss-Seidel, flow first: the car's input at each row is the flow's output there.
    for row in &rows[1..] {
        assert_eq!(row[7], row[5], "{row:?}");
    }
    let mean_fx = rows[1..].iter().map(|r| r[5]).sum::<f64>() / 40.0;
    assert!(
        (-3000.0..-100.0).contains(&mean_fx),
        "drag of the car: Fx {mean_fx} N"
    );
}

#[test]
fn scenario_b_swings_the_wing_at_the_studys_rate() {
    let rows = run_short("braking-moving-wing.toml");
    let at = |t: f64| {
        rows.iter()
            .find(|r| (r[0] - t).abs() < 1e-9)
            .expect("a row")
    };
    assert!((at(0.1)[3] - 0.582).abs() < 1e-9, "{:?}", at(0.1));
    let full = 50f64.to_radians();
    assert!((at(0.2)[3] - full).abs() < 1e-9, "{:?}", at(0.2));
    // The flow is given the car's wing angle.
    for row in &rows {
        assert_eq!(row[4], row[3], "{row:?}");
    }
}
