//! The CSV signal reader: `master::load::signals::read`, with column names resolved against
//! a fixed set of inputs of every base type, and the value of each signal it returns
//! (`InputSignal::value_at`).
//!
//! Properties: no panic; a refused file gets an error naming it; a signal read from finite
//! numbers has a finite value at every finite time; a signal that is not a continuous Real
//! takes only values of its rows.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi2::model_description::{BaseType, Variability};
use master::load::signals;
use master::system::VariableRef;

use crate::harness::{Target, Verdict};
use crate::rng::Rng;
use crate::values;

/// The inputs a column may name, with their base types and variabilities.
const INPUTS: &[(&str, BaseType, Variability)] = &[
    ("beam.force", BaseType::Real, Variability::Continuous),
    ("car.aero_Fx", BaseType::Real, Variability::Continuous),
    ("car.aero_Fz", BaseType::Real, Variability::Continuous),
    ("car.aero_My", BaseType::Real, Variability::Continuous),
    ("a.real", BaseType::Real, Variability::Continuous),
    ("a.discrete", BaseType::Real, Variability::Discrete),
    ("a.int", BaseType::Integer, Variability::Discrete),
    ("a.bool", BaseType::Boolean, Variability::Discrete),
    ("a.enum", BaseType::Enumeration, Variability::Discrete),
    ("a.string", BaseType::String, Variability::Discrete),
];

/// Cells and separators for the CSV mutations.
const TOKENS: &[&str] = &[
    ",", "\n", "\r\n", "\r", "\"", "\"\"", "\",\"", ";", "\t", " ", "#", "time", "\u{feff}", "nan",
    "inf", "1e308", "-1e308", "5e-324", "a.real", "a.int", "true", "FALSE",
];

/// The CSV signal reader target.
pub struct Signals {
    seeds: Vec<String>,
    seed_bytes: Vec<Vec<u8>>,
    work: PathBuf,
}

impl Target for Signals {
    const NAME: &'static str = "signals";
    const EXTENSION: &'static str = "csv";

    fn new(work: &Path) -> Result<Self, String> {
        let root = e2e::artifacts::workspace_root();
        let mut seeds = Vec::new();
        for name in ["oscillator-force.csv", "vehicle-aero.csv"] {
            let path = root.join("scenarios").join(name);
            seeds.push(
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?,
            );
        }
        seeds.push(
            "time,a.real,a.discrete,a.int,a.bool,a.enum\n0,0,0,1,false,1\n1,2.5,1,2,True,2\n1,3,2,3,0,3\n2,-1,3,0,1,1\n"
                .into(),
        );
        let mut target = Self {
            seed_bytes: seeds.iter().map(|s| s.clone().into_bytes()).collect(),
            seeds,
            work: work.to_path_buf(),
        };
        for seed in target.seeds.clone() {
            if target.check(seed.as_bytes())? != Verdict::Accepted {
                return Err(format!("a seed is refused:\n{seed}"));
            }
        }
        Ok(target)
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        let mut text = match rng.below(3) {
            0 => generated(rng),
            _ => rng.pick(&self.seeds).clone(),
        };
        if rng.one_in(2) {
            for _ in 0..rng.small_count(6) {
                mutate_cells(rng, &mut text);
            }
        }
        let mut bytes = text.into_bytes();
        if rng.one_in(3) {
            crate::mutate::mutate(rng, &mut bytes, TOKENS, &self.seed_bytes, 4);
        }
        bytes
    }

    fn check(&mut self, input: &[u8]) -> Result<Verdict, String> {
        let file = Path::new("input.csv");
        let path = self.work.join(file);
        std::fs::write(&path, input).map_err(|e| format!("{}: {e}", path.display()))?;
        let inputs: HashMap<&str, (BaseType, Variability)> = INPUTS
            .iter()
            .map(|&(name, kind, variability)| (name, (kind, variability)))
            .collect();
        let mut resolve = |name: &str| -> Result<VariableRef, String> {
            let (kind, variability) = inputs
                .get(name)
                .ok_or_else(|| format!("column {name}: no such input"))?;
            Ok(VariableRef {
                instance: 0,
                path: name.to_owned(),
                value_reference: 0,
                kind: *kind,
                variability: *variability,
                unit: None,
            })
        };
        let signals = match signals::read(&self.work, file, &mut resolve) {
            Ok(signals) => signals,
            Err(message) => {
                return if message.contains(&path.display().to_string()) {
                    Ok(Verdict::Refused)
                } else {
                    Err(format!("the error does not name the file: {message}"))
                };
            }
        };
        let row_values = candidate_numbers(input);
        let times = probe_times(&row_values);
        for signal in &signals {
            if signal.variable.kind == BaseType::String {
                return Err(format!(
                    "{} is a String input read from a CSV",
                    signal.variable.path
                ));
            }
            for &time in &times {
                let value = signal.value_at(time);
                if time.is_finite() && !value.is_finite() {
                    return Err(format!(
                        "{} at t = {time:e} s is {value}, from rows of finite numbers",
                        signal.variable.path
                    ));
                }
                let held = signal.variable.kind != BaseType::Real
                    || signal.variable.variability != Variability::Continuous;
                if held && !row_values.contains(&value) {
                    return Err(format!(
                        "{} ({:?}) at t = {time:e} s is {value}, which no row holds",
                        signal.variable.path, signal.variable.kind
                    ));
                }
            }
        }
        Ok(Verdict::Accepted)
    }
}

/// Every cell of the text that reads as a number (or a Boolean word, as 1 or 0), as the
/// reader would read it.
fn candidate_numbers(input: &[u8]) -> Vec<f64> {
    String::from_utf8_lossy(input)
        .split([',', '\n', '\r', '"'])
        .filter_map(|cell| {
            let cell = cell.trim();
            cell.parse::<f64>().ok().or_else(|| {
                if cell.eq_ignore_ascii_case("true") {
                    Some(1.0)
                } else if cell.eq_ignore_ascii_case("false") {
                    Some(0.0)
                } else {
                    None
                }
            })
        })
        .collect()
}

/// Times to ask a signal for: each number of the file (the row times among them), halfway
/// between neighbours, just before and after, far outside, and non-finite.
fn probe_times(numbers: &[f64]) -> Vec<f64> {
    let mut times = vec![
        f64::NEG_INFINITY,
        -1e308,
        -1.0,
        0.0,
        1e-300,
        1.0,
        1e308,
        f64::INFINITY,
        f64::NAN,
    ];
    for pair in numbers.windows(2).take(400) {
        let (a, b) = (pair[0], pair[1]);
        times.extend([
            a,
            a - a.abs() * 1e-12,
            a + a.abs() * 1e-12,
            a / 2.0 + b / 2.0,
        ]);
    }
    times
}

/// A CSV built from scratch: `time` (mostly), columns from the inputs (or any name), rows
/// with times that rise, repeat or fall, and cells from the interesting numbers.
fn generated(rng: &mut Rng) -> String {
    let columns = rng.between(0, 4);
    let mut header = vec![if rng.one_in(8) {
        values::string(rng)
    } else {
        "time".into()
    }];
    for _ in 0..columns {
        header.push(if rng.one_in(6) {
            values::string(rng)
        } else {
            rng.pick(INPUTS).0.to_owned()
        });
    }
    let mut text = header.join(",") + "\n";
    let mut time = 0.0;
    for _ in 0..rng.between(0, 30) {
        time += match rng.below(6) {
            0 => 0.0,
            1 => -1.0,
            _ => 0.1,
        };
        let mut row = vec![if rng.one_in(10) {
            values::number(rng)
        } else {
            time.to_string()
        }];
        for _ in 0..columns {
            row.push(if rng.one_in(2) {
                values::number(rng)
            } else {
                rng.between(0, 3).to_string()
            });
        }
        text += &row.join(",");
        text += if rng.one_in(10) { "\r\n" } else { "\n" };
    }
    text
}

/// Replaces one cell (or the whole line) of a CSV text with an interesting value, or adds
/// or drops a column on one line.
fn mutate_cells(rng: &mut Rng, text: &mut String) {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        return;
    }
    let line = rng.below(lines.len());
    let mut cells: Vec<String> = lines[line].split(',').map(str::to_owned).collect();
    match rng.below(5) {
        0 => cells.push(values::number(rng)),
        1 if cells.len() > 1 => {
            cells.pop();
        }
        2 => {
            let copy = lines[line].clone();
            lines.insert(line, copy);
        }
        _ => {
            let cell = rng.below(cells.len());
            cells[cell] = if line == 0 && rng.one_in(2) {
                rng.pick(INPUTS).0.to_owned()
            } else {
                values::number(rng)
            };
        }
    }
    lines[line] = cells.join(",");
    *text = lines.join("\n") + "\n";
}
