//! Helpers for the master's tests: the packaged FMUs, system files in temporary
//! directories, running the `cosim` binary, and doctored copies of FMUs.
#![allow(dead_code)]

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub use e2e::artifacts::{fault_injector_fmu, oscillator_fmu};

/// Writes `text` as `system.toml` into `dir`, with `{oscillator}` and `{injector}`
/// replaced by the packaged FMUs' paths.
pub fn write_system(dir: &Path, text: &str) -> PathBuf {
    let text = text
        .replace("{oscillator}", &oscillator_fmu().display().to_string())
        .replace("{injector}", &fault_injector_fmu().display().to_string());
    let path = dir.join("system.toml");
    std::fs::write(&path, text).expect("system file written");
    path
}

/// Runs `cosim` with `args`.
pub fn cosim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(args)
        .output()
        .expect("cosim runs")
}

/// stderr of a run, as text.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// stdout of a run, as text.
pub fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Copies the FMU at `source` to `target`, passing each entry through `edit` (return `None`
/// to drop it) and appending `extra` entries.
pub fn repack(
    source: &Path,
    target: &Path,
    edit: impl Fn(&str, Vec<u8>) -> Option<(String, Vec<u8>)>,
    extra: &[(&str, &[u8])],
) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(source).unwrap()).unwrap();
    let mut writer = zip::ZipWriter::new(std::fs::File::create(target).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    for index in 0..archive.len() {
        let mut entry = archive.by_index(index).unwrap();
        if entry.is_dir() {
            continue;
        }
        let name = entry.name().unwrap().into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if let Some((name, bytes)) = edit(&name, bytes) {
            writer.start_file(name.as_str(), options).unwrap();
            writer.write_all(&bytes).unwrap();
        }
    }
    for (name, bytes) in extra {
        writer.start_file(*name, options).unwrap();
        writer.write_all(bytes).unwrap();
    }
    writer.finish().unwrap();
}

/// The last line of a CSV file, split into fields.
pub fn last_row(csv: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(csv).expect("results exist");
    text.lines()
        .last()
        .expect("a row")
        .split(',')
        .map(str::to_owned)
        .collect()
}

/// The named columns of a results CSV, row by row.
pub fn rows(csv: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(csv).unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let index: Vec<usize> = names
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("{}: no column {n}", csv.display()))
        })
        .collect();
    lines
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            index
                .iter()
                .map(|&i| cells[i].parse().expect("a number"))
                .collect()
        })
        .collect()
}

/// The named columns of a results CSV, each as numbers down the rows.
pub fn columns(csv: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let rows = rows(csv, names);
    (0..names.len())
        .map(|c| rows.iter().map(|row| row[c]).collect())
        .collect()
}

/// Two masses on springs joined by a spring, the undivided system the Oscillator pair
/// tests split: masses (kg), own springs (N/m), coupling spring (N/m), dampers (N s/m).
#[derive(Clone, Copy, Debug)]
pub struct TwoMasses {
    /// m1, m2 (kg).
    pub masses: (f64, f64),
    /// k1, k2 (N/m), without the coupling spring.
    pub springs: (f64, f64),
    /// kc (N/m).
    pub coupling: f64,
    /// c1, c2 (N s/m).
    pub dampers: (f64, f64),
}

impl TwoMasses {
    /// x1, x2 (m) at `t` (s) from x1 = 1 m at rest, by matrix exponential.
    pub fn exact(&self, t: f64) -> (f64, f64) {
        let (m1, m2) = self.masses;
        let (k1, k2) = self.springs;
        let (c1, c2) = self.dampers;
        let kc = self.coupling;
        #[rustfmt::skip]
        let a = nalgebra::Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -(k1 + kc) / m1, kc / m1, -c1 / m1, 0.0,
            kc / m2, -(k2 + kc) / m2, 0.0, -c2 / m2,
        );
        // exp(a t) as (exp(a t / 2^12))^(2^12): keeps the argument small for the Pade step.
        let mut phi = (a * (t / 4096.0)).exp();
        for _ in 0..12 {
            phi = phi * phi;
        }
        let y = phi * nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0);
        (y[0], y[1])
    }
}

/// A copy of the FMU at `source` at `target` whose model description denies
/// `canGetAndSetFMUstate`, for the checks of what needs rolling back.
pub fn without_state_saving(source: &Path, target: &Path) {
    repack(
        source,
        target,
        |name, bytes| {
            if name != "modelDescription.xml" {
                return Some((name.to_owned(), bytes));
            }
            let xml = String::from_utf8(bytes).unwrap().replace(
                "canGetAndSetFMUstate=\"true\"",
                "canGetAndSetFMUstate=\"false\"",
            );
            Some((name.to_owned(), xml.into_bytes()))
        },
        &[],
    );
}

/// Runs the system `text` (see [`write_system`]) with `args` in a temporary directory, and
/// returns the `columns` of its results and its run.json; a failed run panics with its
/// stderr.
pub fn run_table(
    text: &str,
    columns: &[&str],
    args: &[&str],
) -> (Vec<Vec<f64>>, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let file = write_system(dir.path(), text);
    let out = dir.path().join("out");
    let mut command = vec![
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    command.extend_from_slice(args);
    let run = cosim(&command);
    assert!(run.status.success(), "{}", stderr(&run));
    let record = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    (
        rows(&out.join("results.csv"), columns),
        serde_json::from_str(&record).expect("run.json is JSON"),
    )
}

/// Exports the system `text` (see [`write_system`]) as an SSP package and runs the package
/// in a temporary directory; returns the `columns` of its results and its run.json. A failed
/// export or run panics with its stderr.
pub fn run_through_ssp(text: &str, columns: &[&str]) -> (Vec<Vec<f64>>, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let file = write_system(dir.path(), text);
    let package = dir.path().join("system.ssp");
    let export = cosim(&[
        "export-ssp",
        file.to_str().unwrap(),
        package.to_str().unwrap(),
    ]);
    assert!(export.status.success(), "{}", stderr(&export));
    let out = dir.path().join("from-ssp");
    let run = cosim(&[
        "run",
        package.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", stderr(&run));
    let record = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    (
        rows(&out.join("results.csv"), columns),
        serde_json::from_str(&record).expect("run.json is JSON"),
    )
}
