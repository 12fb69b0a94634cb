//! Collecting a sweep: every case's metrics from its `results.csv` into `sweep.csv` (one
//! row per case: id, axis point, replication, status, the values it set, its metrics, and
//! why it failed), their mean, standard deviation and 95 % interval over the replications
//! of each axis point into `summary.json`, and one plot per metric against the first axis.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::layout::{CaseStatus, Layout, set_arguments, toml_to_json};
use super::plan::Case;
use super::stats::{Summary, summarize};
use super::{Sweep, SweepError};
use crate::chart::{self, Line, Panel};
use crate::results::{CSV_FILE, write_json};

/// What became of one case.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseResult {
    /// It finished: one value per metric (`None` where the metric has no value, such as a
    /// condition that never held).
    Finished(Vec<Option<f64>>),
    /// It failed, with this message.
    Failed(String),
    /// It has not run (or ran with other values than the plan's).
    Missing,
}

/// What a collection wrote and found.
#[derive(Clone, Debug)]
pub struct Collection {
    /// `sweep.csv`.
    pub table: PathBuf,
    /// `summary.json`.
    pub summary: PathBuf,
    /// The plots.
    pub plots: Vec<PathBuf>,
    /// The cases that failed, with their messages.
    pub failed: Vec<(String, String)>,
    /// The cases that have not run.
    pub missing: Vec<String>,
}

/// Collects the sweep's cases in `layout` into its table, summary and plots.
pub fn collect(sweep: &Sweep, layout: &Layout) -> Result<Collection, SweepError> {
    let error = |message: String| SweepError {
        file: sweep.file.clone(),
        message,
    };
    let cases = sweep.cases();
    let results: Vec<CaseResult> = cases
        .iter()
        .map(|case| case_result(sweep, layout, case))
        .collect::<Result<_, _>>()
        .map_err(error)?;
    std::fs::create_dir_all(&layout.root)
        .map_err(|e| error(format!("cannot create {}: {e}", layout.root.display())))?;
    let table = layout.table();
    write_table(sweep, &cases, &results, &table).map_err(error)?;
    let summary = layout.summary();
    let points = summarize_points(sweep, &cases, &results);
    let value = serde_json::to_value(SummaryFile {
        sweep: sweep.file.display().to_string(),
        system: sweep.system_file.display().to_string(),
        replications: sweep.replications,
        axes: sweep
            .axes
            .iter()
            .map(|a| AxisSummary {
                set: a.set.clone(),
                values: a.values.iter().map(toml_to_json).collect(),
            })
            .collect(),
        points: &points,
    })
    .map_err(|e| error(e.to_string()))?;
    write_json(&summary, &value).map_err(|e| error(e.to_string()))?;
    let plots = plot_metrics(sweep, layout, &points).map_err(|e| error(e.to_string()))?;
    let mut failed = Vec::new();
    let mut missing = Vec::new();
    for (case, result) in cases.iter().zip(&results) {
        match result {
            CaseResult::Failed(message) => failed.push((case.id.clone(), message.clone())),
            CaseResult::Missing => missing.push(case.id.clone()),
            CaseResult::Finished(_) => {}
        }
    }
    Ok(Collection {
        table,
        summary,
        plots,
        failed,
        missing,
    })
}

/// The result of `case`: its metrics if it finished, read from its results table (an
/// unreadable table of a finished case is an error naming the file).
fn case_result(sweep: &Sweep, layout: &Layout, case: &Case) -> Result<CaseResult, String> {
    let Some(record) = layout.read_record(&case.id) else {
        return Ok(CaseResult::Missing);
    };
    if record.sets != set_arguments(case) {
        return Ok(CaseResult::Missing);
    }
    if record.status == CaseStatus::Failed {
        return Ok(CaseResult::Failed(record.message.unwrap_or_default()));
    }
    let csv = layout.case_dir(&case.id).join(CSV_FILE);
    let mut names: Vec<&str> = vec!["time"];
    names.extend(sweep.metrics.iter().map(|m| m.variable.as_str()));
    let columns = read_columns(&csv, &names)?;
    Ok(CaseResult::Finished(
        sweep
            .metrics
            .iter()
            .zip(&columns[1..])
            .map(|(metric, values)| metric.evaluate(&columns[0], values))
            .collect(),
    ))
}

/// The columns `names` of a results table, as numbers (`true`/`false` as 1/0).
pub fn read_columns(csv: &Path, names: &[&str]) -> Result<Vec<Vec<f64>>, String> {
    let mut reader =
        csv::Reader::from_path(csv).map_err(|e| format!("cannot read {}: {e}", csv.display()))?;
    let header = reader
        .headers()
        .map_err(|e| format!("{}: {e}", csv.display()))?
        .clone();
    let index = names
        .iter()
        .map(|name| {
            header
                .iter()
                .position(|h| h == *name)
                .ok_or_else(|| format!("{} has no column {name}", csv.display()))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut columns = vec![Vec::new(); names.len()];
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("{}: row {}: {e}", csv.display(), row + 2))?;
        for ((column, &i), name) in columns.iter_mut().zip(&index).zip(names) {
            let cell = record.get(i).unwrap_or("");
            let value = match cell {
                "true" => 1.0,
                "false" => 0.0,
                _ => cell.parse().map_err(|_| {
                    format!(
                        "{}: row {}, {name}: \"{cell}\" is not a number",
                        csv.display(),
                        row + 2
                    )
                })?,
            };
            column.push(value);
        }
    }
    Ok(columns)
}

/// Writes `sweep.csv`.
fn write_table(
    sweep: &Sweep,
    cases: &[Case],
    results: &[CaseResult],
    path: &Path,
) -> Result<(), String> {
    let failed = |e: csv::Error| format!("cannot write {}: {e}", path.display());
    let mut writer = csv::Writer::from_path(path).map_err(failed)?;
    let set_names: Vec<&str> = cases
        .first()
        .map(|c| c.sets.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    let [case, point, replication, status, message] = super::TABLE_COLUMNS;
    let mut header = vec![case, point, replication, status];
    header.extend(&set_names);
    header.extend(sweep.metrics.iter().map(|m| m.name.as_str()));
    header.push(message);
    writer.write_record(&header).map_err(failed)?;
    for (case, result) in cases.iter().zip(results) {
        let mut row = vec![
            case.id.clone(),
            case.point.to_string(),
            case.replication.to_string(),
        ];
        row.push(
            match result {
                CaseResult::Finished(_) => "finished",
                CaseResult::Failed(_) => "failed",
                CaseResult::Missing => "missing",
            }
            .into(),
        );
        row.extend(case.sets.iter().map(|(_, v)| match v {
            toml::Value::String(s) => s.clone(),
            other => other.to_string(),
        }));
        match result {
            CaseResult::Finished(values) => {
                row.extend(
                    values
                        .iter()
                        .map(|v| v.map_or(String::new(), crate::results::real_text)),
                );
                row.push(String::new());
            }
            CaseResult::Failed(message) => {
                row.extend(sweep.metrics.iter().map(|_| String::new()));
                row.push(message.clone());
            }
            CaseResult::Missing => {
                row.extend(sweep.metrics.iter().map(|_| String::new()));
                row.push("not run".into());
            }
        }
        writer.write_record(&row).map_err(failed)?;
    }
    writer
        .flush()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// `summary.json`.
#[derive(Serialize)]
struct SummaryFile<'a> {
    /// The sweep file.
    sweep: String,
    /// The base system file.
    system: String,
    /// Runs per axis point.
    replications: usize,
    /// The axes.
    axes: Vec<AxisSummary>,
    /// Per axis point, the metrics over its replications.
    points: &'a [PointSummary],
}

/// An axis in `summary.json`.
#[derive(Serialize)]
struct AxisSummary {
    /// The variables it sets.
    set: Vec<String>,
    /// Its values.
    values: Vec<serde_json::Value>,
}

/// One axis point in `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct PointSummary {
    /// Its index.
    pub point: usize,
    /// The index of its value on each axis.
    #[serde(skip)]
    pub indices: Vec<usize>,
    /// The axis values it sets (the replications' own values left out).
    pub sets: serde_json::Map<String, serde_json::Value>,
    /// Its cases that finished.
    pub finished: usize,
    /// Its cases that failed or have not run.
    pub not_finished: usize,
    /// Per metric by name, over the finished replications with a value (`None`: no value).
    pub metrics: BTreeMap<String, Option<MetricSummary>>,
}

/// The statistics of one metric at one point, as written to `summary.json`.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct MetricSummary {
    /// Values summarized.
    pub count: usize,
    /// Their mean.
    pub mean: f64,
    /// Their sample standard deviation (`null` for one value).
    pub sd: Option<f64>,
    /// The 95 % interval of the mean, Student's t (`null` for one value).
    pub ci95: Option<[f64; 2]>,
}

impl From<Summary> for MetricSummary {
    fn from(s: Summary) -> Self {
        let finite = |v: f64| v.is_finite().then_some(v);
        MetricSummary {
            count: s.count,
            mean: s.mean,
            sd: finite(s.sd),
            ci95: finite(s.ci95_low)
                .zip(finite(s.ci95_high))
                .map(|(l, h)| [l, h]),
        }
    }
}

/// Per axis point, the statistics of every metric over its finished replications.
fn summarize_points(sweep: &Sweep, cases: &[Case], results: &[CaseResult]) -> Vec<PointSummary> {
    let points = super::plan::points(&sweep.axes, sweep.combine);
    points
        .into_iter()
        .enumerate()
        .map(|(point, indices)| {
            let mut sets = serde_json::Map::new();
            for (axis, &i) in sweep.axes.iter().zip(&indices) {
                for name in &axis.set {
                    sets.insert(name.clone(), toml_to_json(&axis.values[i]));
                }
            }
            let here: Vec<&CaseResult> = cases
                .iter()
                .zip(results)
                .filter(|(c, _)| c.point == point)
                .map(|(_, r)| r)
                .collect();
            let finished: Vec<&Vec<Option<f64>>> = here
                .iter()
                .filter_map(|r| match r {
                    CaseResult::Finished(values) => Some(values),
                    _ => None,
                })
                .collect();
            let metrics = sweep
                .metrics
                .iter()
                .enumerate()
                .map(|(m, metric)| {
                    let values: Vec<f64> = finished.iter().filter_map(|v| v[m]).collect();
                    (
                        metric.name.clone(),
                        summarize(&values).map(MetricSummary::from),
                    )
                })
                .collect();
            PointSummary {
                point,
                indices,
                sets,
                finished: finished.len(),
                not_finished: here.len() - finished.len(),
                metrics,
            }
        })
        .collect()
}

/// One plot per metric against the first axis: a line per combination of the other axes'
/// values (one line for a zip), the mean with its 95 % interval as error bars. A first axis
/// whose values are not numbers is plotted against their positions.
fn plot_metrics(
    sweep: &Sweep,
    layout: &Layout,
    points: &[PointSummary],
) -> Result<Vec<PathBuf>, chart::ChartError> {
    let Some(first) = sweep.axes.first() else {
        return Ok(Vec::new());
    };
    let numeric: Option<Vec<f64>> = first
        .values
        .iter()
        .map(|v| match v {
            toml::Value::Float(f) => Some(*f),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        })
        .collect();
    let x_of = |index: usize| numeric.as_ref().map_or(index as f64, |xs| xs[index]);
    let x_label = if numeric.is_some() {
        first.set.join(", ")
    } else {
        let names: Vec<String> = first.values.iter().map(|v| v.to_string()).collect();
        format!("{} (position: {})", first.set.join(", "), names.join(", "))
    };
    // Lines: the points grouped by their other axes' values (all one group for a zip).
    let mut groups: Vec<(Vec<usize>, Vec<&PointSummary>)> = Vec::new();
    for point in points {
        let key = match sweep.combine {
            super::file::Combine::Zip => Vec::new(),
            super::file::Combine::Product => point.indices[1..].to_vec(),
        };
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push(point),
            None => groups.push((key, vec![point])),
        }
    }
    let mut plots = Vec::new();
    for metric in &sweep.metrics {
        let lines: Vec<Line> = groups
            .iter()
            .enumerate()
            .map(|(g, (key, members))| {
                let label = if key.is_empty() {
                    metric.name.clone()
                } else {
                    sweep.axes[1..]
                        .iter()
                        .zip(key)
                        .map(|(axis, &i)| format!("{} = {}", axis.set.join(", "), axis.values[i]))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let mut points = Vec::new();
                let mut errors = Vec::new();
                for member in members {
                    let x = x_of(member.indices[0]);
                    if let Some(stats) = member.metrics.get(&metric.name).copied().flatten() {
                        points.push((x, stats.mean));
                        if let Some([low, high]) = stats.ci95 {
                            errors.push((x, low, high));
                        }
                    }
                }
                Line {
                    label,
                    color: chart::palette(g),
                    points,
                    error_bars: errors,
                }
            })
            .collect();
        if lines.iter().all(|l| l.points.is_empty()) {
            continue;
        }
        let title = if sweep.replications > 1 {
            format!(
                "{}: mean of {} replications, 95 % interval",
                metric.name, sweep.replications
            )
        } else {
            metric.name.clone()
        };
        let panel = Panel {
            title,
            x_label: x_label.clone(),
            y_label: format!("{} ({})", metric.name, metric.variable),
            lines,
        };
        plots.push(chart::draw(&layout.plot(&metric.name), &[panel])?);
    }
    Ok(plots)
}
