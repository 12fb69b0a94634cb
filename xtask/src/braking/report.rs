//! The braking study's printed tables and `summary.json`.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use super::figures::BrakingFigures;

/// The full-scale test of scenario A, Table 6 of the study (PAPER.md): distance (m), time to
/// stop (s), max deceleration (g).
pub const EXPERIMENT: (f64, f64, f64) = (111.0, 5.34, 1.00);

/// The study's own co-simulation of scenario A, Table 6: distance (m), time to stop (s), max
/// deceleration (g).
pub const STUDY_COSIMULATION: (f64, f64, f64) = (112.0, 5.29, 0.95);

/// `summary.json`: the figures of both scenarios.
#[derive(Debug, Serialize)]
pub struct Summary<'a> {
    /// Scenario A, wing in its zero position.
    pub stationary: &'a BrakingFigures,
    /// Scenario B, wing swinging into its air-brake position.
    pub moving_wing: &'a BrakingFigures,
}

/// Writes `summary.json` into `dir`.
pub fn write_summary(dir: &Path, summary: &Summary) -> Result<()> {
    let path = dir.join("summary.json");
    let text = serde_json::to_string_pretty(summary)?;
    std::fs::write(&path, text + "\n").with_context(|| format!("cannot write {}", path.display()))
}

/// Scenario A next to the experiment and the study's co-simulation.
pub fn against_experiment(a: &BrakingFigures) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "Scenario A (wing stationary) next to the full-scale test (study, Table 6):"
    );
    let _ = writeln!(
        text,
        "  {:<24}{:>12}{:>16}{:>10}{:>14}",
        "", "experiment", "study's cosim", "ours", "ours - exp."
    );
    let rows = [
        (
            "distance (m)",
            EXPERIMENT.0,
            STUDY_COSIMULATION.0,
            a.distance_m,
            1,
        ),
        (
            "time to stop (s)",
            EXPERIMENT.1,
            STUDY_COSIMULATION.1,
            a.time_to_stop_s,
            2,
        ),
        (
            "max deceleration (g)",
            EXPERIMENT.2,
            STUDY_COSIMULATION.2,
            a.max_decel_g,
            3,
        ),
    ];
    for (label, experiment, study, ours, digits) in rows {
        let _ = writeln!(
            text,
            "  {label:<24}{experiment:>12.digits$}{study:>16.digits$}{ours:>10.digits$}{:>13.1}%",
            100.0 * (ours - experiment) / experiment
        );
    }
    let _ = writeln!(
        text,
        "  (peak deceleration {:.2} s after the braking decision; decelerations and loads are {} s moving averages)",
        a.max_decel_time_s,
        super::figures::SMOOTHING_WINDOW
    );
    text
}

/// Scenario A next to scenario B, with B's change in percent.
pub fn a_against_b(a: &BrakingFigures, b: &BrakingFigures) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "Scenario A (wing stationary) next to B (wing moving to 50 degrees):"
    );
    let _ = writeln!(
        text,
        "  {:<30}{:>12}{:>12}{:>12}{:>9}",
        "", "A", "B", "B - A", "%"
    );
    let rows = [
        ("distance (m)", a.distance_m, b.distance_m, 2),
        ("time to stop (s)", a.time_to_stop_s, b.time_to_stop_s, 3),
        ("max deceleration (g)", a.max_decel_g, b.max_decel_g, 3),
        ("max drag, total (N)", a.max_drag_n, b.max_drag_n, 0),
        (
            "max drag, body (N)",
            a.max_drag_n_body,
            b.max_drag_n_body,
            0,
        ),
        (
            "max drag, wing (N)",
            a.max_drag_n_wing,
            b.max_drag_n_wing,
            0,
        ),
        (
            "max downforce, total (N)",
            a.max_downforce_n,
            b.max_downforce_n,
            0,
        ),
        (
            "max downforce, body (N)",
            a.max_downforce_n_body,
            b.max_downforce_n_body,
            0,
        ),
        (
            "max downforce, wing (N)",
            a.max_downforce_n_wing,
            b.max_downforce_n_wing,
            0,
        ),
        (
            "max pitch rate (rad/s)",
            a.max_pitch_rate_rad_s,
            b.max_pitch_rate_rad_s,
            4,
        ),
        ("max pitch (deg)", a.max_pitch_deg, b.max_pitch_deg, 3),
        (
            "front/rear load, peak",
            a.load_ratio_peak,
            b.load_ratio_peak,
            3,
        ),
        (
            "front/rear load, settled",
            a.load_ratio_settled,
            b.load_ratio_settled,
            3,
        ),
    ];
    for (label, a, b, digits) in rows {
        // A change against a base a tenth the size of the new value says nothing useful.
        let percent = if a.abs() > 1e-12 && a.abs() >= 0.1 * b.abs() {
            format!("{:>8.1}%", 100.0 * (b - a) / a.abs())
        } else {
            format!("{:>9}", "-")
        };
        let _ = writeln!(
            text,
            "  {label:<30}{a:>12.digits$}{b:>12.digits$}{:>12.digits$}{percent}",
            b - a
        );
    }
    text
}
