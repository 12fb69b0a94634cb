//! `cargo xtask coupling-study [SYSTEM...]`: how much the coupling scheme and step change the
//! study's answers. Scenario A and B (CFD on a coarse 85 mm base grid with the car's refined boxes, and their quasi-steady
//! variants) and the beam rig (CFD on its default 2.5 mm grid, 3 s each) run with Jacobi, the
//! implicit scheme and Gauss-Seidel at communication steps of 0.02, 0.01, 0.005 and 0.0025 s. Prints, per system, stopping distance, max deceleration
//! and max downforce (the beam: frequency and peak-to-peak amplitude) with the difference to
//! the finest Gauss-Seidel run; writes every run under `out/coupling-study/` and the tables
//! as `out/coupling-study/summary.json` (and per system in its directory). Naming systems
//! (`stationary-cfd`, `moving_wing-cfd`, `stationary-quasi-steady`,
//! `moving_wing-quasi-steady`, `beam-rig`) runs only those.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use crate::beam::{SETTLE, oscillation};
use crate::braking::figures::{BrakingFigures, Trajectory};

/// Communication steps (s), coarsest first; the last is the reference.
const STEPS: [f64; 4] = [0.02, 0.01, 0.005, 0.0025];

/// The algorithms, the reference last. The implicit scheme takes its defaults (Gauss-Seidel
/// inside in the file's order, IQN-ILS, tolerance 1e-6, linear inputs where an FMU takes
/// them).
const ALGORITHMS: [&str; 3] = ["jacobi", "implicit", "gauss-seidel"];

/// What a system's runs are measured by.
#[derive(Clone, Copy)]
enum Kind {
    Braking,
    Beam,
}

/// One system of the study.
struct Study {
    /// Key in `summary.json` and directory.
    key: &'static str,
    /// The system file.
    system: &'static str,
    /// Parameters set on top of the file.
    sets: &'static [&'static str],
    /// A stop time (s) in place of the file's, if any.
    stop_time: Option<&'static str>,
    kind: Kind,
}

const STUDIES: [Study; 5] = [
    Study {
        key: "stationary-cfd",
        system: "scenarios/braking-stationary.toml",
        sets: &["flow.resolution=0.085"],
        stop_time: None,
        kind: Kind::Braking,
    },
    Study {
        key: "moving_wing-cfd",
        system: "scenarios/braking-moving-wing.toml",
        sets: &["flow.resolution=0.085"],
        stop_time: None,
        kind: Kind::Braking,
    },
    Study {
        key: "stationary-quasi-steady",
        system: "scenarios/braking-stationary-quasi-steady.toml",
        sets: &[],
        stop_time: None,
        kind: Kind::Braking,
    },
    Study {
        key: "moving_wing-quasi-steady",
        system: "scenarios/braking-moving-wing-quasi-steady.toml",
        sets: &[],
        stop_time: None,
        kind: Kind::Braking,
    },
    Study {
        key: "beam-rig",
        system: "scenarios/beam-rig.toml",
        sets: &[],
        // The rig's own 30 s, eight times over, would take three hours; 3 s runs show the
        // aliasing of a coarse step but measure amplitude and frequency only to +-20-60 %.
        stop_time: Some("3"),
        kind: Kind::Beam,
    },
];

/// The figures of one run: name and value.
type Figures = Vec<(&'static str, f64)>;

/// One run's figures in `summary.json`.
#[derive(Serialize)]
struct RunFigures {
    algorithm: &'static str,
    step_s: f64,
    /// Empty when the run failed.
    figures: std::collections::BTreeMap<&'static str, f64>,
    /// Why the run gave no figures.
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
    wall_time_s: f64,
    /// The implicit scheme's mean iterations per step, from `run.json`.
    #[serde(skip_serializing_if = "Option::is_none")]
    iterations_per_step: Option<f64>,
}

/// The mean iterations per step an implicit run recorded in `run.json` in `dir`.
fn iterations_per_step(dir: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join("run.json")).ok()?;
    let record: serde_json::Value = serde_json::from_str(&text).ok()?;
    record["implicit"]["iterations_per_step_mean"].as_f64()
}

fn figures(kind: Kind, csv: &Path) -> Result<Figures> {
    Ok(match kind {
        Kind::Braking => {
            let f = BrakingFigures::of(&Trajectory::from_csv(csv)?)
                .with_context(|| csv.display().to_string())?;
            vec![
                ("distance_m", f.distance_m),
                ("max_decel_g", f.max_decel_g),
                ("max_downforce_n", f.max_downforce_n),
            ]
        }
        Kind::Beam => {
            let columns = crate::results::read_columns(csv, &["time", "beam.x"])?;
            let o = oscillation(&columns[0], &columns[1], SETTLE)
                .with_context(|| csv.display().to_string())?;
            vec![
                ("frequency_hz", o.frequency_hz),
                ("amplitude_pp_m", o.amplitude_pp_m),
            ]
        }
    })
}

/// The table of one system: every run's figures and their difference to the reference.
fn table(study: &Study, runs: &[RunFigures]) -> String {
    let mut text = String::new();
    let reference = runs.last().map(|r| &r.figures);
    let names: Vec<&str> = reference
        .map(|f| f.keys().copied().collect())
        .unwrap_or_default();
    let _ = writeln!(text, "{} ({}):", study.key, study.system);
    let _ = write!(text, "  {:<13}{:>9}", "algorithm", "step (s)");
    for name in &names {
        let _ = write!(text, "{name:>18}{:>9}", "diff");
    }
    let _ = writeln!(text, "{:>10}{:>11}", "wall (s)", "iter/step");
    for run in runs {
        let _ = write!(text, "  {:<13}{:>9}", run.algorithm, run.step_s);
        if let Some(error) = &run.error {
            let _ = writeln!(text, "  failed: {error}");
            continue;
        }
        for name in &names {
            let value = run.figures[name];
            let base = reference
                .and_then(|f| f.get(name).copied())
                .unwrap_or(value);
            let diff = if base.abs() > 0.0 {
                format!("{:+.2}%", 100.0 * (value - base) / base.abs())
            } else {
                "-".into()
            };
            let shown = if value != 0.0 && value.abs() < 0.01 {
                format!("{value:.4e}")
            } else {
                format!("{value:.5}")
            };
            let _ = write!(text, "{shown:>18}{diff:>9}");
        }
        let iterations = run
            .iterations_per_step
            .map(|i| format!("{i:.2}"))
            .unwrap_or_default();
        let _ = writeln!(text, "{:>10.1}{iterations:>11}", run.wall_time_s);
    }
    text
}

/// Runs the study; see the module docs.
pub fn coupling_study(root: &Path, args: &[String]) -> Result<()> {
    let keys: Vec<&str> = STUDIES.iter().map(|s| s.key).collect();
    if let Some(unknown) = args.iter().find(|a| !keys.contains(&a.as_str())) {
        anyhow::bail!(
            "cargo xtask coupling-study [SYSTEM...]: unknown system {unknown} (known: {})",
            keys.join(", ")
        );
    }
    let chosen = |study: &Study| args.is_empty() || args.iter().any(|a| a == study.key);
    let cosim = crate::build_fmus_and_cosim(root)?;
    let out = root.join("out/coupling-study");
    let mut summary = std::collections::BTreeMap::new();
    let mut tables = String::new();
    for study in STUDIES.iter().filter(|s| chosen(s)) {
        let mut runs = Vec::new();
        for algorithm in ALGORITHMS {
            for step in STEPS {
                let dir = out.join(study.key).join(format!("{algorithm}-{step}"));
                let dir_text = dir.to_string_lossy();
                let step_text = step.to_string();
                let mut command = vec![
                    "run",
                    study.system,
                    "--out",
                    &dir_text,
                    "--quiet",
                    "--algorithm",
                    algorithm,
                    "--step",
                    &step_text,
                ];
                for set in study.sets {
                    command.extend(["--set", set]);
                }
                if let Some(stop) = study.stop_time {
                    command.extend(["--stop-time", stop]);
                }
                println!("{} with {algorithm} at {step} s", study.key);
                let started = std::time::Instant::now();
                // A failed run is a row of the table, not the end of the study.
                let measured = crate::run(root, &cosim.to_string_lossy(), &command, &[])
                    .and_then(|()| figures(study.kind, &dir.join("results.csv")));
                let (figures, error) = match measured {
                    Ok(f) => (f.into_iter().collect(), None),
                    Err(e) => (Default::default(), Some(format!("{e:#}"))),
                };
                runs.push(RunFigures {
                    algorithm,
                    step_s: step,
                    figures,
                    error,
                    wall_time_s: started.elapsed().as_secs_f64(),
                    iterations_per_step: iterations_per_step(&dir),
                });
            }
        }
        let text = table(study, &runs);
        println!("\n{text}");
        tables += &text;
        tables += "\n";
        let json = out.join(study.key).join("summary.json");
        std::fs::write(&json, serde_json::to_string_pretty(&runs)? + "\n")
            .with_context(|| format!("cannot write {}", json.display()))?;
        summary.insert(study.key, runs);
    }
    // The file with every table only comes from a run of them all.
    let json = out.join(if args.is_empty() {
        "summary.json"
    } else {
        "summary-partial.json"
    });
    std::fs::write(&json, serde_json::to_string_pretty(&summary)? + "\n")
        .with_context(|| format!("cannot write {}", json.display()))?;
    println!(
        "Differences are to the finest Gauss-Seidel run (step {} s).\n",
        STEPS[3]
    );
    print!("{tables}");
    println!("wrote {}", json.display());
    Ok(())
}
