//! `cargo xtask sweep-study`: how the air brake's gain (scenario B - A) depends on the road,
//! the wing's deployment delay and the speed, with the quasi-steady aerodynamics. Three
//! committed sweep files (`scenarios/sweeps/friction.toml`, `wing-delay.toml`,
//! `initial-speed.toml`) each cross their parameter with `car.wing_mode = ["stationary",
//! "moving"]` on scenario A's quasi-steady system, so A and B of every parameter value are two
//! cases of one sweep. Each runs afresh with `cosim sweep run`, then `cosim sweep collect`, into
//! `out/sweep-study/<name>/`; this command pairs A and B per parameter value from its
//! `sweep.csv`, prints a table per sweep (A, B and B - A of stopping distance, time to stop and
//! peak deceleration), and writes `out/sweep-study/summary.json` and `out/sweep-study/<name>.png`
//! (B - A distance and time against the parameter). A case that failed (or did not run) fails
//! the command with its message.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus};
use std::time::Instant;

use anyhow::{Context, Result, bail};
use master::chart::{self, Line, Panel};
use serde::Serialize;

/// Where the study writes, relative to the workspace root.
const OUT_DIR: &str = "out/sweep-study";

/// The base system of every sweep (scenario A, quasi-steady), relative to the workspace root;
/// the sweep files name it relative to themselves.
const SYSTEM: &str = "scenarios/braking-stationary-quasi-steady.toml";

/// The `sweep.csv` column that tells A from B.
const WING_MODE: &str = "car.wing_mode";
/// Its value in scenario A: the wing stays in its zero position.
const MODE_A: &str = "stationary";
/// Its value in scenario B: the wing swings to 50 degrees.
const MODE_B: &str = "moving";

/// The metric columns of `sweep.csv`, as the sweep files name them: stopping distance (m),
/// time from the braking decision to the stop (s), peak deceleration of the 0.1 s moving
/// average (g).
const METRICS: [&str; 3] = ["distance_m", "time_to_stop_s", "max_decel_g"];

/// One sweep of the study.
struct StudySweep {
    /// Its name: the sweep file's stem, its directory under [`OUT_DIR`] and plot's name.
    name: &'static str,
    /// The sweep file, relative to the workspace root.
    file: &'static str,
    /// The `sweep.csv` column of the swept parameter (the first variable its axis sets).
    column: &'static str,
    /// What the parameter is, for the table's title and the plot's caption.
    title: &'static str,
    /// The parameter with the unit the table and plot show it in.
    label: &'static str,
    /// The table's header of the parameter column.
    header: &'static str,
    /// Factor from the column's unit to the shown one (m/s to km/h: 3.6).
    scale: f64,
    /// Decimals of the shown parameter.
    decimals: usize,
}

/// The study's three sweeps.
const SWEEPS: [StudySweep; 3] = [
    StudySweep {
        name: "friction",
        file: "scenarios/sweeps/friction.toml",
        column: "car.road_friction",
        title: "road friction (the road's scale on the tyre's peak friction; study: 0.71), from 40.31 m/s",
        label: "road friction (scale on the tyre's peak friction)",
        header: "friction",
        scale: 1.0,
        decimals: 2,
    },
    StudySweep {
        name: "wing-delay",
        file: "scenarios/sweeps/wing-delay.toml",
        column: "car.wing_delay",
        title: "wing deployment delay (braking decision to the start of the swing), friction 0.71, from 40.31 m/s",
        label: "wing deployment delay (s)",
        header: "delay (s)",
        scale: 1.0,
        decimals: 2,
    },
    StudySweep {
        name: "initial-speed",
        file: "scenarios/sweeps/initial-speed.toml",
        column: "car.v0",
        title: "initial speed, friction 0.71",
        label: "initial speed (km/h)",
        header: "v0 (km/h)",
        scale: 3.6,
        decimals: 0,
    },
];

/// The metrics of one case.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CaseMetrics {
    /// Stopping distance (m).
    pub distance_m: f64,
    /// Time from the braking decision to the stop (s).
    pub time_to_stop_s: f64,
    /// Peak deceleration of the 0.1 s moving average (g).
    pub max_decel_g: f64,
}

impl CaseMetrics {
    /// `self - other`, metric by metric (m, s, g).
    fn minus(&self, other: &CaseMetrics) -> CaseMetrics {
        CaseMetrics {
            distance_m: self.distance_m - other.distance_m,
            time_to_stop_s: self.time_to_stop_s - other.time_to_stop_s,
            max_decel_g: self.max_decel_g - other.max_decel_g,
        }
    }
}

/// Scenario A and B at one value of the swept parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair {
    /// The parameter's value, in the unit of its `sweep.csv` column.
    pub value: f64,
    /// Scenario A: wing stationary.
    pub a: CaseMetrics,
    /// Scenario B: wing swinging to 50 degrees.
    pub b: CaseMetrics,
}

impl Pair {
    /// B - A of every metric (m, s, g): negative distance and time are the air brake's gain.
    pub fn b_minus_a(&self) -> CaseMetrics {
        self.b.minus(&self.a)
    }
}

/// Where the columns the pairing reads sit in a `sweep.csv` row.
struct Columns {
    /// The case id.
    case: usize,
    /// `finished`, `failed` or `missing`.
    status: usize,
    /// Why a case failed.
    message: usize,
    /// The swept parameter.
    parameter: usize,
    /// [`WING_MODE`].
    mode: usize,
    /// The [`METRICS`], in order.
    metrics: [usize; 3],
}

impl Columns {
    /// Finds the columns in `header`; the error names `source` and the missing column.
    fn find(header: &csv::StringRecord, source: &Path, parameter: &str) -> Result<Self> {
        let index = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .with_context(|| format!("{} has no column {name}", source.display()))
        };
        Ok(Columns {
            case: index("case")?,
            status: index("status")?,
            message: index("message")?,
            parameter: index(parameter)?,
            mode: index(WING_MODE)?,
            metrics: [index(METRICS[0])?, index(METRICS[1])?, index(METRICS[2])?],
        })
    }
}

/// A parameter value's cases while `sweep.csv` is read: its text there (the key), its value,
/// and A and B once seen.
struct Partial {
    /// The value as `sweep.csv` writes it.
    text: String,
    /// The value.
    value: f64,
    /// Scenario A's metrics.
    a: Option<CaseMetrics>,
    /// Scenario B's metrics.
    b: Option<CaseMetrics>,
}

/// Pairs A and B per value of `parameter` (a column) in the `sweep.csv` text `reader`, in the
/// order the values first appear. Errors name `source`: a case that did not finish (with its
/// message), a metric without a value, a wing mode other than A's or B's, a value with two A
/// or two B cases or without one of them.
pub fn pairs_from_csv(
    reader: impl std::io::Read,
    source: &Path,
    parameter: &str,
) -> Result<Vec<Pair>> {
    let mut csv = csv::Reader::from_reader(reader);
    let header = csv
        .headers()
        .with_context(|| format!("cannot read {}", source.display()))?
        .clone();
    let columns = Columns::find(&header, source, parameter)?;
    let mut partials: Vec<Partial> = Vec::new();
    for (row, record) in csv.records().enumerate() {
        let record = record.with_context(|| format!("{}: row {}", source.display(), row + 2))?;
        let cell = |i: usize| record.get(i).unwrap_or("");
        let (text, mode) = (cell(columns.parameter), cell(columns.mode));
        let case = format!(
            "{}: case {} ({parameter} = {text}, {WING_MODE} = {mode})",
            source.display(),
            cell(columns.case)
        );
        let metrics = case_metrics(&record, &columns, &case)?;
        let value: f64 = text
            .parse()
            .with_context(|| format!("{case}: {parameter} is not a number"))?;
        let index = match partials.iter().position(|p| p.text == text) {
            Some(i) => i,
            None => {
                partials.push(Partial {
                    text: text.to_owned(),
                    value,
                    a: None,
                    b: None,
                });
                partials.len() - 1
            }
        };
        let slot = match mode {
            MODE_A => &mut partials[index].a,
            MODE_B => &mut partials[index].b,
            other => bail!("{case}: {WING_MODE} = \"{other}\" is neither {MODE_A} nor {MODE_B}"),
        };
        if slot.replace(metrics).is_some() {
            bail!("{case}: a second case with {parameter} = {text}, {WING_MODE} = {mode}");
        }
    }
    if partials.is_empty() {
        bail!("{} has no cases", source.display());
    }
    partials
        .into_iter()
        .map(|p| complete(p, source, parameter))
        .collect()
}

/// The metrics of the `sweep.csv` row `record` of `case` (its description in errors); fails
/// with the case's message if it did not finish, or naming a metric without a value.
fn case_metrics(record: &csv::StringRecord, columns: &Columns, case: &str) -> Result<CaseMetrics> {
    let cell = |i: usize| record.get(i).unwrap_or("");
    if cell(columns.status) != "finished" {
        bail!("{case} {}: {}", cell(columns.status), cell(columns.message));
    }
    let metric = |k: usize| -> Result<f64> {
        let value = cell(columns.metrics[k]);
        if value.is_empty() {
            bail!(
                "{case}: no {} (a metric without a value: the window is empty or the condition never held, e.g. the car did not stop before the stop time)",
                METRICS[k]
            );
        }
        value
            .parse()
            .with_context(|| format!("{case}: {} is \"{value}\", not a number", METRICS[k]))
    };
    Ok(CaseMetrics {
        distance_m: metric(0)?,
        time_to_stop_s: metric(1)?,
        max_decel_g: metric(2)?,
    })
}

/// The pair of a parameter value once `sweep.csv` is read, or which of A and B it lacks
/// (naming `source` and the `parameter`'s value).
fn complete(partial: Partial, source: &Path, parameter: &str) -> Result<Pair> {
    match (partial.a, partial.b) {
        (Some(a), Some(b)) => Ok(Pair {
            value: partial.value,
            a,
            b,
        }),
        (_, b) => bail!(
            "{}: {parameter} = {} has no case with {WING_MODE} = {}",
            source.display(),
            partial.text,
            if b.is_some() { MODE_A } else { MODE_B }
        ),
    }
}

/// [`pairs_from_csv`] of the file `csv`.
fn read_pairs(csv: &Path, parameter: &str) -> Result<Vec<Pair>> {
    let file =
        std::fs::File::open(csv).with_context(|| format!("cannot read {}", csv.display()))?;
    pairs_from_csv(file, csv, parameter)
}

/// Runs `cosim sweep <action> <file> --out <dir>` with `extra` options from `root`, its
/// output going to the terminal; returns how it ended.
pub(crate) fn cosim_sweep(
    root: &Path,
    cosim: &Path,
    action: &str,
    file: &str,
    dir: &Path,
    extra: &[&str],
) -> Result<ExitStatus> {
    Command::new(cosim)
        .args(["sweep", action, file, "--out"])
        .arg(dir)
        .args(extra)
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot start {} sweep {action} {file}", cosim.display()))
}

/// Runs `sweep` afresh into `dir` (a previous run's cases are removed, so no result of an
/// older build is reused), collects it and pairs its A and B cases. A failed case fails
/// here with its message, as `sweep.csv` records it.
fn run_sweep(root: &Path, cosim: &Path, sweep: &StudySweep, dir: &Path) -> Result<Vec<Pair>> {
    if dir.exists() {
        std::fs::remove_dir_all(dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    println!("\ncosim sweep: {} ({})", sweep.name, sweep.file);
    let started = Instant::now();
    let ran = cosim_sweep(root, cosim, "run", sweep.file, dir, &["--quiet"])?;
    let collected = cosim_sweep(root, cosim, "collect", sweep.file, dir, &[])?;
    let table = dir.join("sweep.csv");
    if !table.is_file() {
        bail!(
            "{}: cosim sweep run ({ran}) and collect ({collected}) wrote no {}",
            sweep.file,
            table.display()
        );
    }
    let pairs = read_pairs(&table, sweep.column)?;
    if !(ran.success() && collected.success()) {
        bail!(
            "{}: cosim sweep run ({ran}) or collect ({collected}) failed",
            sweep.file
        );
    }
    println!("  {:.1} s of wall time", started.elapsed().as_secs_f64());
    Ok(pairs)
}

/// `value` (in its column's unit) as the table and plot show it.
fn shown(sweep: &StudySweep, value: f64) -> f64 {
    sweep.scale * value
}

/// The printed table of one sweep: per parameter value, A, B and B - A of the stopping
/// distance (m), the time to stop (s) and the peak deceleration (g).
fn table(sweep: &StudySweep, pairs: &[Pair]) -> String {
    let mut text = String::new();
    let _ = writeln!(
        text,
        "B - A against {}, quasi-steady aero ({}):",
        sweep.title, sweep.file
    );
    let _ = writeln!(
        text,
        "  {:>10} | {:>8} {:>8} {:>7} | {:>7} {:>7} {:>7} | {:>6} {:>6} {:>6}",
        sweep.header,
        "A (m)",
        "B (m)",
        "B - A",
        "A (s)",
        "B (s)",
        "B - A",
        "A (g)",
        "B (g)",
        "B - A"
    );
    for pair in pairs {
        let d = pair.b_minus_a();
        let _ = writeln!(
            text,
            "  {:>10.*} | {:>8.2} {:>8.2} {:>7.2} | {:>7.3} {:>7.3} {:>7.3} | {:>6.3} {:>6.3} {:>6.3}",
            sweep.decimals,
            shown(sweep, pair.value),
            pair.a.distance_m,
            pair.b.distance_m,
            d.distance_m,
            pair.a.time_to_stop_s,
            pair.b.time_to_stop_s,
            d.time_to_stop_s,
            pair.a.max_decel_g,
            pair.b.max_decel_g,
            d.max_decel_g,
        );
    }
    text
}

/// `summary.json`.
#[derive(Serialize)]
struct Summary<'a> {
    /// `git rev-parse --short HEAD` of the tree the run came from, if git could say.
    commit: Option<String>,
    /// The base system of every sweep.
    system: &'static str,
    /// The sweeps, in the order they ran.
    sweeps: Vec<SweepSummary<'a>>,
}

/// One sweep in `summary.json`.
#[derive(Serialize)]
struct SweepSummary<'a> {
    /// Its name.
    name: &'static str,
    /// Its sweep file.
    sweep_file: &'static str,
    /// The swept variable (`value` is in its unit).
    parameter: &'static str,
    /// The parameter as shown, with its unit (`shown` is in it).
    label: &'static str,
    /// Per parameter value.
    points: Vec<PointSummary<'a>>,
}

/// One parameter value in `summary.json`.
#[derive(Serialize)]
struct PointSummary<'a> {
    /// The value, in the swept variable's unit.
    value: f64,
    /// The value in the label's unit.
    shown: f64,
    /// Scenario A.
    a: &'a CaseMetrics,
    /// Scenario B.
    b: &'a CaseMetrics,
    /// B - A.
    b_minus_a: CaseMetrics,
}

/// Writes `summary.json` at `path`.
fn write_summary(
    path: &Path,
    commit: Option<String>,
    runs: &[(&StudySweep, Vec<Pair>)],
) -> Result<()> {
    let summary = Summary {
        commit,
        system: SYSTEM,
        sweeps: runs
            .iter()
            .map(|(sweep, pairs)| SweepSummary {
                name: sweep.name,
                sweep_file: sweep.file,
                parameter: sweep.column,
                label: sweep.label,
                points: pairs
                    .iter()
                    .map(|p| PointSummary {
                        value: p.value,
                        shown: shown(sweep, p.value),
                        a: &p.a,
                        b: &p.b,
                        b_minus_a: p.b_minus_a(),
                    })
                    .collect(),
            })
            .collect(),
    };
    let text = serde_json::to_string_pretty(&summary)?;
    std::fs::write(path, text + "\n").with_context(|| format!("cannot write {}", path.display()))
}

/// A panel of one B - A difference against the parameter.
fn difference_panel(
    sweep: &StudySweep,
    pairs: &[Pair],
    title: &str,
    y_label: &str,
    of: impl Fn(&CaseMetrics) -> f64,
) -> Panel {
    Panel {
        title: format!("{title} against {}", sweep.label),
        x_label: sweep.label.into(),
        y_label: y_label.into(),
        lines: vec![Line {
            label: "B (wing to 50 deg) - A (wing stationary)".into(),
            color: chart::palette(0),
            points: pairs
                .iter()
                .map(|p| (shown(sweep, p.value), of(&p.b_minus_a())))
                .collect(),
            error_bars: Vec::new(),
        }],
    }
}

/// Writes `<dir>/<name>.png`: B - A stopping distance and time to stop against the parameter.
fn plot(dir: &Path, sweep: &StudySweep, pairs: &[Pair]) -> Result<PathBuf> {
    let panels = [
        difference_panel(
            sweep,
            pairs,
            "B - A stopping distance",
            "B - A distance (m)",
            |d| d.distance_m,
        ),
        difference_panel(sweep, pairs, "B - A time to stop", "B - A time (s)", |d| {
            d.time_to_stop_s
        }),
    ];
    Ok(chart::draw(
        &dir.join(format!("{}.png", sweep.name)),
        &panels,
    )?)
}

/// `git rev-parse --short HEAD` in `root`, if git is there and says.
pub(crate) fn commit(root: &Path) -> Option<String> {
    let output = Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .current_dir(root)
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    (output.status.success() && !text.trim().is_empty()).then(|| text.trim().to_owned())
}

/// Runs the study; see the module docs.
pub fn sweep_study(root: &Path, args: &[String]) -> Result<()> {
    if !args.is_empty() {
        bail!(
            "cargo xtask sweep-study takes no options (got {})",
            args.join(" ")
        );
    }
    let cosim = crate::build_fmus_and_cosim(root)?;
    let out = root.join(OUT_DIR);
    let mut runs = Vec::new();
    for sweep in &SWEEPS {
        let pairs = run_sweep(root, &cosim, sweep, &out.join(sweep.name))?;
        runs.push((sweep, pairs));
    }
    let commit = commit(root);
    println!(
        "\nScenario B (wing swinging to 50 degrees at the braking decision) - A (wing stationary), commit {}:",
        commit.as_deref().unwrap_or("unknown")
    );
    println!("distance (m), time to stop (s), peak deceleration of the 0.1 s mean (g)");
    for (sweep, pairs) in &runs {
        println!();
        print!("{}", table(sweep, pairs));
    }
    let summary = out.join("summary.json");
    write_summary(&summary, commit, &runs)?;
    println!("\nwrote {}", summary.display());
    // Last, so a machine without the labels' font still gets the tables and summary first.
    for (sweep, pairs) in &runs {
        println!("wrote {}", plot(&out, sweep, pairs)?.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `sweep.csv` as `cosim sweep collect` writes it, for `car.road_friction` x wing mode
    /// (B before A at 0.5, to show the order within a value does not matter).
    const TABLE: &str = "\
case,point,replication,status,car.road_friction,car.wing_mode,distance_m,time_to_stop_s,max_decel_g,message
0000,0,0,finished,0.4,stationary,194.5,9.46,0.55,
0001,1,0,finished,0.4,moving,184.5,9.13,0.62,
0002,2,0,finished,0.5,moving,148.8,7.31,0.75,
0003,3,0,finished,0.5,stationary,156.3,7.56,0.68,
";

    fn pairs(text: &str) -> Result<Vec<Pair>> {
        pairs_from_csv(text.as_bytes(), Path::new("sweep.csv"), "car.road_friction")
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn a_and_b_pair_by_parameter_value_in_first_appearance_order() {
        let pairs = pairs(TABLE).unwrap();
        assert_eq!(pairs.len(), 2);
        assert_eq!((pairs[0].value, pairs[1].value), (0.4, 0.5));
        assert_eq!(pairs[1].a.distance_m, 156.3);
        assert_eq!(pairs[1].b.distance_m, 148.8);
        let d = pairs[0].b_minus_a();
        assert!(close(d.distance_m, -10.0), "{d:?}");
        assert!(close(d.time_to_stop_s, -0.33), "{d:?}");
        assert!(close(d.max_decel_g, 0.07), "{d:?}");
        let d = pairs[1].b_minus_a();
        assert!(close(d.distance_m, -7.5), "{d:?}");
        assert!(close(d.time_to_stop_s, -0.25), "{d:?}");
    }

    #[test]
    fn a_failed_case_fails_with_its_message() {
        let failed = TABLE.replace(
            "0002,2,0,finished,0.5,moving,148.8,7.31,0.75,",
            "0002,2,0,failed,0.5,moving,,,,flow: step at t = 1.2 s: diverged",
        );
        let error = format!("{:#}", pairs(&failed).unwrap_err());
        assert!(
            error.contains(
                "sweep.csv: case 0002 (car.road_friction = 0.5, car.wing_mode = moving) failed: flow: step at t = 1.2 s: diverged"
            ),
            "{error}"
        );
    }

    #[test]
    fn a_missing_partner_or_metric_is_named() {
        let alone: String = TABLE.lines().take(4).map(|l| format!("{l}\n")).collect();
        let error = format!("{:#}", pairs(&alone).unwrap_err());
        assert!(
            error.contains("car.road_friction = 0.5 has no case with car.wing_mode = stationary"),
            "{error}"
        );
        let no_stop = TABLE.replace("0.4,moving,184.5,9.13,", "0.4,moving,184.5,,");
        let error = format!("{:#}", pairs(&no_stop).unwrap_err());
        assert!(
            error.contains("case 0001") && error.contains("no time_to_stop_s"),
            "{error}"
        );
        let twice = TABLE.replace("0.5,moving", "0.5,stationary");
        let error = format!("{:#}", pairs(&twice).unwrap_err());
        assert!(error.contains("a second case"), "{error}");
    }

    #[test]
    fn the_table_shows_the_speed_in_km_per_h() {
        let pair = Pair {
            value: 50.0,
            a: CaseMetrics {
                distance_m: 170.0,
                time_to_stop_s: 6.5,
                max_decel_g: 0.95,
            },
            b: CaseMetrics {
                distance_m: 160.0,
                time_to_stop_s: 6.2,
                max_decel_g: 1.0,
            },
        };
        let text = table(&SWEEPS[2], &[pair]);
        assert!(
            text.contains("       180 |   170.00   160.00  -10.00"),
            "{text}"
        );
        assert!(text.contains("-0.300"), "{text}");
    }
}
