//! `cargo xtask beam-response [--cfd DIR]`: the beam rig's response curve, as galloping papers
//! plot it (A/D against the reduced velocity U/(f_n D), with Den Hartog's onset), and its
//! amplitude against the springs' damping at 4 m/s. A is the amplitude, half the peak to peak.
//!
//! Three models of the lateral force:
//! - **Parkinson & Smith**: quasi-steady with their measured Cy polynomial
//!   ([`galloping::PARKINSON_SMITH_SQUARE`]): the limit cycle by harmonic balance, and the
//!   equation integrated from 1 mm ([`galloping::simulate`], settled by [`galloping::settle`]).
//! - **Our CFD's Cy map** (`fmu-flow/resources/maps/beam-quasi-steady.json`): the Flow FMU's
//!   `model = quasi-steady` on the Oscillator FMU, a `cosim sweep` of
//!   `scenarios/sweeps/beam-speed-quasi-steady.toml` (0.5 to 8 m/s, 400 s each) into
//!   `out/beam/response-quasi-steady/`; each case's oscillation over its last
//!   [`QUASI_STEADY_WINDOW`] s. Against damping, the same map integrated by
//!   [`galloping::simulate`].
//! - **The coupled CFD**, with `--cfd DIR`: the cases of a finished `cosim sweep run` of
//!   `scenarios/sweeps/beam-speed-cfd.toml`, each over its last [`CFD_WINDOW`] s.
//!
//! Writes `out/beam/response.png`, `out/beam/damping.png`, `out/beam/cy.png` (our map's Cy
//! next to Parkinson & Smith's) and `out/beam/response.json`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use flow_solver::geometry::beam::{EDGE, LENGTH};
use flow_solver::geometry::car::source_resources;
use flow_solver::quasi_steady::map_path;
use flow_solver::quasi_steady::section::SectionMap;
use flow_solver::simulation::settings::SEA_LEVEL_DENSITY;
use flow_solver::validation::galloping::{self, MountedSection, PARKINSON_SMITH_SQUARE};
use master::chart::{self, Line, Panel};
use master::load::Overrides;
use master::sweep::layout::{CaseStatus, Layout};
use master::system::{System, Value};
use serde::Serialize;

use crate::beam::oscillation;
use crate::results::read_columns;
use crate::sweep_study::cosim_sweep;

/// The rig whose springs the curves are of, relative to the workspace root.
const RIG: &str = "scenarios/beam-rig.toml";
/// The quasi-steady speed sweep, relative to the workspace root.
const QUASI_STEADY_SWEEP: &str = "scenarios/sweeps/beam-speed-quasi-steady.toml";
/// Where the quasi-steady sweep runs, relative to the workspace root.
const QUASI_STEADY_OUT: &str = "out/beam/response-quasi-steady";
/// The last part of each quasi-steady case the oscillation is read over (s).
pub const QUASI_STEADY_WINDOW: f64 = 20.0;
/// The last part of each coupled CFD case the oscillation is read over (s).
pub const CFD_WINDOW: f64 = 5.0;
/// The tunnel speed of the damping curve (m/s).
const DAMPING_SPEED: f64 = 4.0;
/// The damping curve's values (N s/m): 10^-3 to 10 in quarter decades.
fn damping_values() -> Vec<f64> {
    (0..=16)
        .map(|i| 10f64.powf(-3.0 + 0.25 * i as f64))
        .collect()
}
/// The readings of Table 2's damping that docs/study.md's audit compares (N s/m).
const DAMPING_READINGS: [f64; 4] = [0.006, 0.06, 0.6, 6.0];
/// Longest integration of the quasi-steady equation (s).
const LONGEST: f64 = 1200.0;

/// The rig's springs from [`RIG`]'s `beam` instance, as `cosim` loads it (the FMUs must be
/// built), with the Flow FMU's square in sea-level air.
fn rig(root: &Path) -> Result<MountedSection> {
    let file = root.join(RIG);
    let system = System::load(&file, &Overrides::default())?;
    let value = |name: &str| {
        let path = format!("beam.{name}");
        system
            .instances
            .iter()
            .flat_map(|i| &i.start_values)
            .find(|v| v.variable.path == path)
            .and_then(|v| match v.value {
                Value::Real(real) => Some(real),
                _ => None,
            })
            .with_context(|| format!("{}: {path} is not set to a number", file.display()))
    };
    Ok(MountedSection {
        mass: value("m")?,
        stiffness: value("k")?,
        damping: value("c")?,
        depth: EDGE,
        span: LENGTH,
        density: SEA_LEVEL_DENSITY,
    })
}

/// One model's oscillation at one speed or damping.
#[derive(Clone, Debug, Serialize)]
struct Point {
    /// Tunnel speed (m/s).
    speed_m_s: f64,
    /// Springs' damping (N s/m).
    damping_n_s_m: f64,
    /// Oscillation frequency (Hz; NaN when it died out).
    frequency_hz: f64,
    /// Peak-to-peak displacement (m).
    amplitude_pp_m: f64,
    /// Whether the quasi-steady equation's cycles settled (galloping::settle); `None` for a
    /// reading off a run's last window.
    settled: Option<bool>,
    /// From 1 mm to 95 % of the settled amplitude (s), where settled.
    growth_s: Option<f64>,
}

/// The quasi-steady equation of `section` at `speed` under `cy` (of tan alpha), integrated
/// from 1 mm until it settles (up to [`LONGEST`] s).
fn integrated(section: &MountedSection, cy: impl Fn(f64) -> f64 + Copy, speed: f64) -> Point {
    let mut duration = 100.0;
    loop {
        let history = galloping::simulate(section, cy, speed, 1e-3, duration);
        if let Some(settled) = galloping::settle(&history) {
            return Point {
                speed_m_s: speed,
                damping_n_s_m: section.damping,
                frequency_hz: settled.frequency,
                amplitude_pp_m: settled.amplitude_pp,
                settled: Some(true),
                growth_s: Some(settled.growth_time),
            };
        }
        if duration >= LONGEST {
            let from = duration - QUASI_STEADY_WINDOW;
            let (frequency_hz, amplitude_pp_m) =
                match oscillation(&history.time, &history.displacement, from) {
                    Ok(o) => (o.frequency_hz, o.amplitude_pp_m),
                    Err(_) => (f64::NAN, 0.0),
                };
            return Point {
                speed_m_s: speed,
                damping_n_s_m: section.damping,
                frequency_hz,
                amplitude_pp_m,
                settled: Some(false),
                growth_s: None,
            };
        }
        duration *= 2.0;
    }
}

/// The oscillations of a sweep's finished cases in `dir`, each over its last `window` s,
/// with the speed each case set (`flow.speed`), in speed order.
fn sweep_cases(dir: &Path, window: f64, damping: f64) -> Result<Vec<Point>> {
    let layout = Layout::new(dir);
    let cases = dir.join("cases");
    let entries =
        std::fs::read_dir(&cases).with_context(|| format!("cannot read {}", cases.display()))?;
    let mut points = Vec::new();
    for entry in entries {
        let id = entry?.file_name().to_string_lossy().into_owned();
        let record = layout
            .read_record(&id)
            .with_context(|| format!("{}: case {id} has no readable record", dir.display()))?;
        if record.status != CaseStatus::Finished {
            bail!("{}: case {id} is not finished", dir.display());
        }
        let speed = record
            .sets
            .iter()
            .filter_map(|s| s.strip_prefix("flow.speed="))
            .find_map(|v| v.parse::<f64>().ok())
            .with_context(|| format!("{}: case {id} sets no flow.speed", dir.display()))?;
        let csv = layout.case_dir(&id).join("results.csv");
        let columns = read_columns(&csv, &["time", "beam.x"])?;
        let end = columns[0].last().copied().unwrap_or(0.0);
        let found = oscillation(&columns[0], &columns[1], end - window)
            .with_context(|| format!("{}", csv.display()))?;
        points.push(Point {
            speed_m_s: speed,
            damping_n_s_m: damping,
            frequency_hz: found.frequency_hz,
            amplitude_pp_m: found.amplitude_pp_m,
            settled: None,
            growth_s: None,
        });
    }
    points.sort_by(|a, b| a.speed_m_s.total_cmp(&b.speed_m_s));
    Ok(points)
}

/// `response.json`.
#[derive(Serialize)]
struct Response {
    commit: Option<String>,
    /// The rig's natural frequency (Hz), depth (m) and damping (N s/m).
    natural_frequency_hz: f64,
    depth_m: f64,
    damping_n_s_m: f64,
    /// Den Hartog's onset speed with Parkinson & Smith's slope, and with our map's (m/s).
    onset_parkinson_smith_m_s: Option<f64>,
    onset_map_m_s: Option<f64>,
    /// Our map's dCy/dalpha at 0 and its standard error (per rad).
    map_slope: Option<(f64, f64)>,
    /// A/D of Parkinson & Smith's stable limit cycle by harmonic balance, per speed.
    parkinson_smith_balance: Vec<(f64, f64)>,
    parkinson_smith: Vec<Point>,
    map_quasi_steady: Vec<Point>,
    /// The map's quasi-steady equation integrated by the validation code, per speed.
    map_integrated: Vec<Point>,
    cfd: Vec<Point>,
    damping_parkinson_smith_balance: Vec<(f64, f64)>,
    damping_map: Vec<Point>,
}

/// A/D of the largest stable harmonic-balance cycle of Parkinson & Smith's polynomial (0 when
/// there is none: the section does not gallop).
fn balance_amplitude(section: &MountedSection, speed: f64) -> f64 {
    galloping::limit_cycles(section, &PARKINSON_SMITH_SQUARE, speed)
        .iter()
        .filter(|c| c.stable)
        .map(|c| c.amplitude / section.depth)
        .fold(0.0, f64::max)
}

/// Runs the curves; see the module docs.
pub fn beam_response(root: &Path, args: &[String]) -> Result<()> {
    let cfd_dir = match args {
        [] => None,
        [flag, dir] if flag == "--cfd" => Some(PathBuf::from(dir)),
        _ => bail!(
            "usage: cargo xtask beam-response [--cfd DIR] (got {})",
            args.join(" ")
        ),
    };
    let cosim = crate::build_fmus_and_cosim(root)?;
    let section = rig(root)?;
    let map_file = map_path(&source_resources(), "beam");
    let map = SectionMap::load(&map_file)?;
    let map_cy = |t: f64| map.coefficients(t.atan()).0;
    let ps_cy = |t: f64| PARKINSON_SMITH_SQUARE.lateral_force_coefficient(t);
    let map_slope = map.slope_at_zero();

    let out = root.join(QUASI_STEADY_OUT);
    if out.exists() {
        std::fs::remove_dir_all(&out).with_context(|| format!("cannot clear {}", out.display()))?;
    }
    println!("\ncosim sweep: {QUASI_STEADY_SWEEP}");
    for (action, extra) in [("run", &["--quiet"][..]), ("collect", &[])] {
        let status = cosim_sweep(root, &cosim, action, QUASI_STEADY_SWEEP, &out, extra)?;
        if !status.success() {
            bail!("cosim sweep {action} {QUASI_STEADY_SWEEP} failed ({status})");
        }
    }
    let map_quasi_steady = sweep_cases(&out, QUASI_STEADY_WINDOW, section.damping)?;
    let cfd = match &cfd_dir {
        Some(dir) => sweep_cases(dir, CFD_WINDOW, section.damping)?,
        None => Vec::new(),
    };
    let speeds: Vec<f64> = map_quasi_steady.iter().map(|p| p.speed_m_s).collect();
    let parkinson_smith: Vec<Point> = speeds
        .iter()
        .map(|&u| integrated(&section, ps_cy, u))
        .collect();
    let map_integrated: Vec<Point> = speeds
        .iter()
        .map(|&u| integrated(&section, map_cy, u))
        .collect();
    let fine: Vec<f64> = (1..=160).map(|i| 0.05 * i as f64).collect();
    let parkinson_smith_balance: Vec<(f64, f64)> = fine
        .iter()
        .map(|&u| (u, balance_amplitude(&section, u)))
        .collect();
    let with_damping = |c: f64| MountedSection {
        damping: c,
        ..section
    };
    let damping_parkinson_smith_balance: Vec<(f64, f64)> = (0..=64)
        .map(|i| 10f64.powf(-3.0 + 4.0 * i as f64 / 64.0))
        .map(|c| (c, balance_amplitude(&with_damping(c), DAMPING_SPEED)))
        .collect();
    let damping_map: Vec<Point> = damping_values()
        .into_iter()
        .map(|c| integrated(&with_damping(c), map_cy, DAMPING_SPEED))
        .collect();

    let f_n = section.natural_frequency();
    let d = section.depth;
    println!(
        "\nthe rig: f_n {f_n:.4} Hz, D {d} m, c {} N s/m; map {} ({} m grid, slope at 0 {})",
        section.damping,
        map_file.display(),
        map.resolution,
        map_slope.map_or("none".into(), |(s, e)| format!("{s:.2} +- {e:.2} per rad"))
    );
    println!(
        "{:>7} {:>7} | {:>9} {:>9} {:>8} | {:>9} {:>9} {:>9} {:>8} | {:>9} {:>9}",
        "U (m/s)",
        "U/fD",
        "P&S HB",
        "P&S int",
        "growth",
        "map FMU",
        "f (Hz)",
        "map int",
        "growth",
        "CFD",
        "f (Hz)"
    );
    for (i, p) in map_quasi_steady.iter().enumerate() {
        let u = p.speed_m_s;
        let ps = &parkinson_smith[i];
        let ours = &map_integrated[i];
        let growth = |p: &Point| match (p.settled, p.growth_s) {
            (_, Some(g)) => format!("{g:.1} s"),
            (Some(false), _) => "unsettled".into(),
            _ => "-".into(),
        };
        let cfd_point = cfd.iter().find(|c| (c.speed_m_s - u).abs() < 1e-9);
        println!(
            "{u:>7.2} {:>7.2} | {:>9.3} {:>9.3} {:>8} | {:>9.3} {:>9.3} {:>9.3} {:>8} | {:>9} {:>9}",
            u / (f_n * d),
            balance_amplitude(&section, u),
            0.5 * ps.amplitude_pp_m / d,
            growth(ps),
            0.5 * p.amplitude_pp_m / d,
            p.frequency_hz,
            0.5 * ours.amplitude_pp_m / d,
            growth(ours),
            cfd_point.map_or("".into(), |c| format!("{:.3}", 0.5 * c.amplitude_pp_m / d)),
            cfd_point.map_or("".into(), |c| format!("{:.3}", c.frequency_hz)),
        );
    }
    println!(
        "(A/D, A half the peak to peak; HB harmonic balance; FMU the Flow FMU's quasi-steady beam over the last {QUASI_STEADY_WINDOW} s of 400; int integrated from 1 mm by the validation code, growth to 95 % of the settled amplitude)"
    );

    let response = Response {
        commit: crate::sweep_study::commit(root),
        natural_frequency_hz: f_n,
        depth_m: d,
        damping_n_s_m: section.damping,
        onset_parkinson_smith_m_s: section.onset_speed(PARKINSON_SMITH_SQUARE.slope_at_zero()),
        onset_map_m_s: map_slope.and_then(|(s, _)| section.onset_speed(s)),
        map_slope,
        parkinson_smith_balance,
        parkinson_smith,
        map_quasi_steady,
        map_integrated,
        cfd,
        damping_parkinson_smith_balance,
        damping_map,
    };
    let summary = root.join("out/beam/response.json");
    std::fs::write(&summary, serde_json::to_string_pretty(&response)? + "\n")
        .with_context(|| format!("cannot write {}", summary.display()))?;
    println!("wrote {}", summary.display());
    plot(root, &response)?;
    plot_map(root, &map)
}

/// Our map's Cy with its 95 % intervals next to Parkinson & Smith's polynomial, to the end
/// of its fit (16 degrees).
fn plot_map(root: &Path, map: &SectionMap) -> Result<()> {
    let ours = Line {
        label: format!(
            "our CFD ({} m grid, {} turbulence), 95 % intervals",
            map.resolution, map.turbulence_intensity
        ),
        color: chart::palette(1),
        points: map
            .angle
            .iter()
            .zip(&map.points)
            .map(|(a, p)| (a.to_degrees(), p.lateral))
            .collect(),
        error_bars: map
            .angle
            .iter()
            .zip(&map.points)
            .map(|(a, p)| {
                let half = 1.96 * p.lateral_error;
                (a.to_degrees(), p.lateral - half, p.lateral + half)
            })
            .collect(),
    };
    let reference = Line {
        label: "Parkinson & Smith (1964), smooth flow".into(),
        color: chart::palette(0),
        points: (0..=64)
            .map(|i| 0.25 * i as f64)
            .map(|d: f64| {
                let t = d.to_radians().tan();
                (d, PARKINSON_SMITH_SQUARE.lateral_force_coefficient(t))
            })
            .collect(),
        error_bars: Vec::new(),
    };
    let file = chart::draw(
        &root.join("out/beam/cy.png"),
        &[Panel {
            title: "square section: lateral-force coefficient against the angle of attack".into(),
            x_label: "angle of attack (degrees)".into(),
            y_label: "Cy".into(),
            lines: vec![reference, ours],
        }],
    )?;
    println!("wrote {}", file.display());
    Ok(())
}

/// The two pictures.
fn plot(root: &Path, r: &Response) -> Result<()> {
    let reduced = |u: f64| u / (r.natural_frequency_hz * r.depth_m);
    let a_d = |pp: f64| 0.5 * pp / r.depth_m;
    let curve = |points: &[Point], x: &dyn Fn(&Point) -> f64| -> Vec<(f64, f64)> {
        points
            .iter()
            .map(|p| (x(p), a_d(p.amplitude_pp_m)))
            .collect()
    };
    let top = r
        .parkinson_smith_balance
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let marker = |label: String, x: f64, color| Line {
        label,
        color,
        points: vec![(x, 0.0), (x, top)],
        error_bars: Vec::new(),
    };
    let mut lines = vec![
        Line {
            label: "Parkinson & Smith, harmonic balance".into(),
            color: chart::palette(0),
            points: r
                .parkinson_smith_balance
                .iter()
                .map(|&(u, a)| (reduced(u), a))
                .collect(),
            error_bars: Vec::new(),
        },
        Line {
            label: "our CFD's Cy map, quasi-steady FMU".into(),
            color: chart::palette(1),
            points: curve(&r.map_quasi_steady, &|p| reduced(p.speed_m_s)),
            error_bars: Vec::new(),
        },
    ];
    if !r.cfd.is_empty() {
        lines.push(Line {
            label: "coupled CFD (5 mm grid)".into(),
            color: chart::palette(2),
            points: curve(&r.cfd, &|p| reduced(p.speed_m_s)),
            error_bars: Vec::new(),
        });
    }
    if let Some(onset) = r.onset_parkinson_smith_m_s {
        lines.push(marker(
            format!("onset, Parkinson & Smith's slope ({onset:.3} m/s)"),
            reduced(onset),
            chart::palette(3),
        ));
    }
    if let Some(onset) = r.onset_map_m_s {
        lines.push(marker(
            format!("onset, our map's slope ({onset:.3} m/s)"),
            reduced(onset),
            chart::palette(4),
        ));
    }
    let response = chart::draw(
        &root.join("out/beam/response.png"),
        &[Panel {
            title: format!(
                "beam rig response, c = {} N s/m (A: half the peak to peak)",
                r.damping_n_s_m
            ),
            x_label: "reduced velocity U / (f_n D)".into(),
            y_label: "A / D".into(),
            lines,
        }],
    )?;
    println!("wrote {}", response.display());
    let log_c = |c: f64| c.log10();
    let mut lines = vec![
        Line {
            label: "Parkinson & Smith, harmonic balance".into(),
            color: chart::palette(0),
            points: r
                .damping_parkinson_smith_balance
                .iter()
                .map(|&(c, a)| (log_c(c), a))
                .collect(),
            error_bars: Vec::new(),
        },
        Line {
            label: "our CFD's Cy map, quasi-steady, integrated".into(),
            color: chart::palette(1),
            points: curve(&r.damping_map, &|p| log_c(p.damping_n_s_m)),
            error_bars: Vec::new(),
        },
    ];
    for (i, c) in DAMPING_READINGS.iter().enumerate() {
        lines.push(marker(
            format!("reading {c} N s/m"),
            log_c(*c),
            chart::palette(2 + i),
        ));
    }
    let damping = chart::draw(
        &root.join("out/beam/damping.png"),
        &[Panel {
            title: format!("beam rig at {DAMPING_SPEED} m/s against the springs' damping"),
            x_label: "log10 of the damping c (N s/m)".into(),
            y_label: "A / D".into(),
            lines,
        }],
    )?;
    println!("wrote {}", damping.display());
    Ok(())
}
