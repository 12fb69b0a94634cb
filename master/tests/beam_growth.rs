//! The coupled CFD of the beam rig (`scenarios/beam-rig-coarse.toml`: the Flow FMU's square
//! on the 5 mm grid, the Oscillator FMU's springs) from 1 mm off centre in a developed flow:
//! at the default damping (0.006 N s/m) the oscillation grows within four cycles to several
//! times its start; at Table 2's literal 6 N s/m it dies away. docs/study.md ("The beam rig")
//! has the figures of this run and what drives the growth.

mod common;

use common::{columns, cosim, stderr};
use e2e::artifacts::{flow_fmu, oscillator_fmu, workspace_root};

/// Flow time the flow develops before the start (s).
const WARMUP: f64 = 0.5;
/// Run length (s): four natural periods of the springs (2.50 Hz).
const STOP_TIME: f64 = 1.6;
/// The last natural period, where the amplitude is read (s).
const PERIOD: f64 = 0.4;

/// Peak-to-peak displacement (m) over the last [`PERIOD`] of a run with damping `c`.
fn last_cycle_pp(dir: &std::path::Path, c: f64) -> f64 {
    let out = dir.join(format!("out-{c}"));
    let system = workspace_root().join("scenarios/beam-rig-coarse.toml");
    let cache = dir.join("cache");
    let output = cosim(&[
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--stop-time",
        &STOP_TIME.to_string(),
        "--set",
        &format!("flow.warmup_time={WARMUP}"),
        "--set",
        &format!("flow.cache_dir={}", cache.display()),
        "--set",
        &format!("beam.c={c}"),
        "--quiet",
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let rows = columns(&out.join("results.csv"), &["time", "beam.x"]);
    let (low, high) = rows[0]
        .iter()
        .zip(&rows[1])
        .filter(|(time, _)| **time >= STOP_TIME - PERIOD - 1e-9)
        .fold((f64::MAX, f64::MIN), |(l, h), (_, &v)| (l.min(v), h.max(v)));
    high - low
}

#[test]
fn the_lightly_damped_beam_grows_from_one_millimetre_and_the_literal_reading_does_not() {
    let _ = (flow_fmu(), oscillator_fmu());
    let dir = tempfile::tempdir().unwrap();
    let start_pp = 2.0e-3;
    let light = last_cycle_pp(dir.path(), 0.006);
    let literal = last_cycle_pp(dir.path(), 6.0);
    println!(
        "peak to peak over the fourth cycle: {:.2} mm at 0.006 N s/m, {:.2} mm at 6 N s/m (start: 2 mm)",
        light * 1e3,
        literal * 1e3
    );
    assert!(
        light > 2.5 * start_pp,
        "0.006 N s/m: {light} m peak to peak in the fourth cycle, not 2.5 times the start's {start_pp} m"
    );
    assert!(
        literal < start_pp,
        "6 N s/m: {literal} m peak to peak in the fourth cycle, not below the start's {start_pp} m"
    );
}
