//! `cosim` against careless use: a closed stdout, signals mid-run, two runs into one output
//! directory, and values whose plain decimal form is hundreds of characters long.
//!
//! Needs the packaged Oscillator and FaultInjector FMUs and the venv (`cargo xtask test`).

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use common::{cosim, oscillator_fmu, repack, stderr, stdout, write_system};
use e2e::artifacts::venv_python;

const COSIM: &str = env!("CARGO_BIN_EXE_cosim");

/// A run that goes on for hours unless stopped: the FaultInjector busy for 1 ms per 10 ms step.
const SLOW_SYSTEM: &str = r#"
stop_time = 10000.0
step = 0.01

[[instance]]
name = "slow"
fmu = "{injector}"
parameters = { step_cost = 0.001 }
"#;

/// The longest any of these runs may take to react (s).
const PATIENCE: Duration = Duration::from_secs(30);

/// `cosim run system --out out` with `extra` arguments, to its end.
fn run_into(system: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    cosim(&args)
}

/// Starts `cosim run system --out out` with its own temp dir `tmp`, output to `log`.
fn start_run(system: &Path, out: &Path, tmp: &Path) -> Child {
    std::fs::create_dir_all(tmp).unwrap();
    let log = std::fs::File::create(out.with_extension("log")).unwrap();
    Command::new(COSIM)
        .args([
            "run",
            system.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .env("TMPDIR", tmp)
        .stdout(log.try_clone().unwrap())
        .stderr(log)
        .spawn()
        .expect("cosim starts")
}

/// Waits until `path` exists.
fn wait_for(path: &Path) {
    let began = Instant::now();
    while !path.exists() {
        assert!(
            began.elapsed() < PATIENCE,
            "{} never appeared",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Waits for `child` to end.
fn wait_end(child: &mut Child) -> ExitStatus {
    let began = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        if began.elapsed() > PATIENCE {
            let _ = child.kill();
            panic!("cosim did not end within {PATIENCE:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Sends `signal` (a `kill` name: INT, TERM, HUP) to `child`.
fn signal(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .arg(format!("-{signal}"))
        .arg(child.id().to_string())
        .status()
        .expect("kill runs");
    assert!(status.success());
}

/// The `cosim-fmu-*` unpack directories in `tmp`.
fn unpack_dirs(tmp: &Path) -> Vec<PathBuf> {
    std::fs::read_dir(tmp)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with("cosim-fmu-")
        })
        .collect()
}

#[test]
fn a_closed_stdout_ends_the_printing_quietly_and_the_run_still_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        r#"
stop_time = 0.5
step = 0.01

[[instance]]
name = "mass"
fmu = "{oscillator}"
"#,
    );
    let out = dir.path().join("out");
    for args in [
        vec![
            "run",
            system.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["check", system.to_str().unwrap()],
    ] {
        let _ = std::fs::remove_dir_all(&out);
        let mut child = Command::new(COSIM)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let mut errors = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut errors)
            .unwrap();
        let status = child.wait().unwrap();
        assert!(status.success(), "cosim {}: {status}\n{errors}", args[0]);
        assert!(!errors.contains("panicked"), "{errors}");
        if args[0] == "run" {
            let rows = std::fs::read_to_string(out.join("results.csv")).unwrap();
            assert_eq!(rows.lines().count(), 52, "header and 51 rows");
            assert!(out.join("run.json").is_file());
        }
    }
}

#[test]
fn a_signal_stops_the_run_at_a_communication_point_with_its_files_complete() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(dir.path(), SLOW_SYSTEM);
    for (name, code) in [("INT", 130), ("TERM", 143), ("HUP", 129)] {
        let out = dir.path().join(format!("out-{name}"));
        let tmp = dir.path().join(format!("tmp-{name}"));
        let mut child = start_run(&system, &out, &tmp);
        wait_for(&out.join("results.csv"));
        std::thread::sleep(Duration::from_millis(300));
        signal(&child, name);
        let status = wait_end(&mut child);
        let log = std::fs::read_to_string(out.with_extension("log")).unwrap();
        assert_eq!(status.code(), Some(code), "SIG{name}: {status}\n{log}");
        assert!(log.contains("interrupted at t = "), "{log}");
        let record: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
        assert_eq!(record["outcome"]["kind"], "interrupted", "{record}");
        let at = record["outcome"]["at"].as_f64().unwrap();
        assert_eq!(record["end_time"].as_f64(), Some(at));
        let table = std::fs::read_to_string(out.join("results.csv")).unwrap();
        assert!(table.ends_with('\n'), "a torn last row");
        let mut lines = table.lines();
        let columns = lines.next().unwrap().split(',').count();
        let rows: Vec<&str> = lines.collect();
        assert!(rows.iter().all(|r| r.split(',').count() == columns));
        let last: f64 = rows
            .last()
            .unwrap()
            .split(',')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        // serde_json reads a float to within an ulp (its exact reading is a feature we do not
        // build), so the two can differ in the last bit.
        assert!(
            (last - at).abs() <= f64::EPSILON * at.abs(),
            "the last row, at {last} s, is the point the run stopped at, {at} s"
        );
        assert!(
            unpack_dirs(&tmp).is_empty(),
            "SIG{name} left {:?}",
            unpack_dirs(&tmp)
        );
    }
}

#[test]
fn a_second_signal_ends_the_process_at_once() {
    let dir = tempfile::tempdir().unwrap();
    // Ten instances busy 1 s each per step, one after the other: a communication step takes
    // 10 s, so two signals 0.2 s apart both land inside one, and only the second can end the
    // run before the step does.
    let mut text = String::from("stop_time = 100.0\nstep = 1.0\nalgorithm = \"gauss-seidel\"\n");
    for i in 0..10 {
        text.push_str(&format!(
            "[[instance]]\nname = \"slow{i}\"\nfmu = \"{{injector}}\"\nparameters = {{ step_cost = 1.0 }}\n"
        ));
    }
    let system = write_system(dir.path(), &text);
    let out = dir.path().join("out");
    let mut child = start_run(&system, &out, &dir.path().join("tmp"));
    wait_for(&out.join("results.csv"));
    std::thread::sleep(Duration::from_millis(300));
    let first = Instant::now();
    signal(&child, "INT");
    // Apart, since a signal sent while the same one is still pending merges with it.
    std::thread::sleep(Duration::from_millis(200));
    signal(&child, "INT");
    let status = wait_end(&mut child);
    assert_eq!(status.code(), Some(130), "{status}");
    assert!(
        first.elapsed() < Duration::from_secs(5),
        "took {:?}",
        first.elapsed()
    );
    assert!(
        !out.join("run.json").exists(),
        "the run ended cleanly instead of at once"
    );
}

#[test]
fn a_second_run_into_a_directory_in_use_fails_and_leaves_the_first_one_alone() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(dir.path(), SLOW_SYSTEM);
    let out = dir.path().join("out");
    let mut first = start_run(&system, &out, &dir.path().join("tmp"));
    wait_for(&out.join("run.json").with_file_name(".cosim.lock"));
    wait_for(&out.join("results.csv"));
    std::thread::sleep(Duration::from_millis(300));
    let second = run_into(&system, &out, &[]);
    let message = stderr(&second);
    assert!(!second.status.success());
    assert!(
        message.contains(&format!(
            "output directory {} is in use by another cosim run (pid {})",
            out.display(),
            first.id()
        )),
        "{message}"
    );
    signal(&first, "INT");
    assert_eq!(wait_end(&mut first).code(), Some(130));
    let record = std::fs::read_to_string(out.join("run.json")).unwrap();
    assert!(record.contains("interrupted"), "{record}");
    let table = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(table.matches("time,").count(), 1, "one header only");
    // Once the first run has ended, the directory is free again.
    let third = run_into(&system, &out, &["--stop-time", "0.05"]);
    assert!(third.status.success(), "{}", stderr(&third));
}

#[test]
fn tiny_and_huge_values_are_written_short_and_read_back_to_the_same_bits() {
    let dir = tempfile::tempdir().unwrap();
    // x0 near the smallest normal number, a huge mass: x, v and a span the range of f64.
    let system = write_system(
        dir.path(),
        r#"
stop_time = 0.1
step = 0.01

[[instance]]
name = "mass"
fmu = "{oscillator}"
parameters = { x0 = 2.2e-308, m = 1e300, k = 3.0e-7, c = 1e-300 }
"#,
    );
    let out = dir.path().join("out");
    let run = run_into(&system, &out, &[]);
    assert!(run.status.success(), "{}", stderr(&run));
    let csv = out.join("results.csv");
    let table = std::fs::read_to_string(&csv).unwrap();
    let longest = table.lines().map(str::len).max().unwrap();
    assert!(longest < 120, "a row of {longest} characters:\n{table}");
    assert!(table.contains("e-308"), "{table}");
    // Every cell as Rust reads it, as bits.
    let ours: Vec<u64> = table
        .lines()
        .skip(1)
        .flat_map(|l| l.split(','))
        .map(|cell| cell.parse::<f64>().unwrap().to_bits())
        .collect();
    // The same cells as Python's float, NumPy (genfromtxt), FMPy (read_csv) and pandas read
    // them.
    let script = r#"
import csv, struct, sys
import numpy as np
from fmpy.util import read_csv
path = sys.argv[1]
def bits(values):
    return [struct.unpack('<Q', struct.pack('<d', float(v)))[0] for v in values]
with open(path) as f:
    rows = list(csv.reader(f))[1:]
print(' '.join(map(str, bits(c for r in rows for c in r))))
table = np.genfromtxt(path, delimiter=',', skip_header=1)
print(' '.join(map(str, bits(table.ravel()))))
traj = read_csv(path)
print(' '.join(map(str, bits(v for row in traj for v in row))))
import pandas
frame = pandas.read_csv(path, float_precision='round_trip')
print(' '.join(map(str, bits(frame.to_numpy().ravel()))))
"#;
    let python = Command::new(venv_python())
        .args(["-c", script, csv.to_str().unwrap()])
        .output()
        .expect("the venv's python runs");
    assert!(python.status.success(), "{}", stderr(&python));
    let printed = String::from_utf8(python.stdout).unwrap();
    let readers: Vec<&str> = printed.lines().collect();
    assert_eq!(readers.len(), 4);
    for (reader, line) in ["float", "numpy", "fmpy", "pandas"].iter().zip(readers) {
        let theirs: Vec<u64> = line.split(' ').map(|b| b.parse().unwrap()).collect();
        assert_eq!(theirs, ours, "{reader} reads other bits");
    }
}

#[test]
fn info_lists_a_variable_whose_name_and_unit_are_longer_than_any_format_width() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = dir.path().join("long.fmu");
    let name = "f".repeat(70_000);
    let unit = "N".repeat(70_000);
    repack(
        &oscillator_fmu(),
        &fmu,
        |entry, bytes| {
            if entry != "modelDescription.xml" {
                return Some((entry.to_owned(), bytes));
            }
            let xml = String::from_utf8(bytes).unwrap();
            let xml = xml
                .replacen("name=\"force\"", &format!("name=\"{name}\""), 1)
                .replace("\"N\"", &format!("\"{unit}\""));
            Some((entry.to_owned(), xml.into_bytes()))
        },
        &[],
    );
    let output = cosim(&["info", fmu.to_str().unwrap()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = stdout(&output);
    let row = text
        .lines()
        .find(|l| l.contains(&name))
        .expect("a row for the long name");
    assert!(row.contains(&unit), "the unit is listed");
}

#[test]
fn an_archive_bomb_is_streamed_to_disk_within_a_memory_limit_and_refused_beyond_the_size_limit() {
    let dir = tempfile::tempdir().unwrap();
    // 120 MB of zeros, deflated to about 120 kB, next to the Oscillator's own entries.
    let bomb = dir.path().join("bomb.fmu");
    let zeros = vec![0u8; 120 << 20];
    repack(
        &oscillator_fmu(),
        &bomb,
        |n, b| Some((n.to_owned(), b)),
        &[("resources/zeros", &zeros)],
    );
    drop(zeros);
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    // Under an 80 MB address-space limit (`info` needs less than 50 MB): reading the entry
    // whole would abort.
    let info = |extra: &str| {
        Command::new("sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v 80000 && exec \"$0\" info \"$1\" {extra}"
            ))
            .arg(COSIM)
            .arg(&bomb)
            .env("TMPDIR", &tmp)
            .output()
            .unwrap()
    };
    let output = info("");
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stdout(&output).contains("model name        Oscillator"));
    let output = info("--max-unpacked-bytes 100000000");
    let message = stderr(&output);
    assert!(!output.status.success());
    assert!(message.contains("bomb.fmu"), "{message}");
    assert!(message.contains("limit of 100000000 bytes"), "{message}");
    assert!(unpack_dirs(&tmp).is_empty(), "left {:?}", unpack_dirs(&tmp));
    // A signal while the bomb unpacks: info ends with the signal's code, its directory gone.
    let mut child = Command::new(COSIM)
        .args(["info", bomb.to_str().unwrap()])
        .env("TMPDIR", &tmp)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let began = Instant::now();
    while unpack_dirs(&tmp).is_empty() && child.try_wait().unwrap().is_none() {
        assert!(began.elapsed() < PATIENCE, "info never unpacked");
        std::thread::sleep(Duration::from_millis(5));
    }
    signal(&child, "TERM");
    let status = wait_end(&mut child);
    assert_eq!(status.code(), Some(143), "{status}");
    assert!(unpack_dirs(&tmp).is_empty(), "left {:?}", unpack_dirs(&tmp));
}

#[test]
fn stop_time_and_step_come_from_the_fmus_default_experiment_when_the_file_has_none() {
    let dir = tempfile::tempdir().unwrap();
    let system = write_system(
        dir.path(),
        "[[instance]]\nname = \"mass\"\nfmu = \"{oscillator}\"\n",
    );
    let out = dir.path().join("out");
    let output = run_into(&system, &out, &[]);
    assert!(output.status.success(), "{}", stderr(&output));
    // The Oscillator's DefaultExperiment: 10 s in steps of 0.01 s.
    assert!(
        stdout(&output).contains("1000 steps of 0.01 s"),
        "{}",
        stdout(&output)
    );
    let without = dir.path().join("no-experiment.fmu");
    repack(
        &oscillator_fmu(),
        &without,
        |entry, bytes| {
            if entry != "modelDescription.xml" {
                return Some((entry.to_owned(), bytes));
            }
            let xml = String::from_utf8(bytes).unwrap();
            let start = xml.find("<DefaultExperiment").unwrap();
            let end = start + xml[start..].find("/>").unwrap() + 2;
            Some((
                entry.to_owned(),
                format!("{}{}", &xml[..start], &xml[end..]).into_bytes(),
            ))
        },
        &[],
    );
    std::fs::write(
        &system,
        format!(
            "[[instance]]\nname = \"mass\"\nfmu = \"{}\"\n",
            without.display()
        ),
    )
    .unwrap();
    let output = cosim(&["check", system.to_str().unwrap()]);
    assert!(!output.status.success());
    assert!(
        stderr(&output).contains(
            "stop_time is missing (give it in the file or with --stop-time; it is not in instance \"mass\"'s DefaultExperiment either)"
        ),
        "{}",
        stderr(&output)
    );
}

#[test]
fn an_algebraic_loop_through_direct_feedthrough_is_named_at_setup() {
    let dir = tempfile::tempdir().unwrap();
    // The Oscillator's acceleration depends directly on its force input; its position does not.
    let pair = |output: &str| {
        format!(
            "stop_time = 0.1\nstep = 0.01\n[[instance]]\nname = \"m1\"\nfmu = \"{{oscillator}}\"\n[[instance]]\nname = \"m2\"\nfmu = \"{{oscillator}}\"\n[[connection]]\nfrom = \"m1.{output}\"\nto = \"m2.force\"\ngain = 0.5\n[[connection]]\nfrom = \"m2.{output}\"\nto = \"m1.force\"\ngain = 0.5\n"
        )
    };
    let check = |text: &str| {
        let system = write_system(dir.path(), text);
        let output = cosim(&["check", system.to_str().unwrap()]);
        assert!(output.status.success(), "{}", stderr(&output));
        stderr(&output)
    };
    let warning = check(&pair("a"));
    assert!(
        warning.contains("algebraic loop through direct feedthrough: m1.a -> m2.force -> m2.a -> m1.force -> m1.a"),
        "{warning}"
    );
    let quiet = check(&pair("x"));
    assert!(!quiet.contains("algebraic loop"), "{quiet}");
}

#[test]
fn a_library_that_cannot_be_loaded_gets_the_loaders_reason_once() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = dir.path().join("garbage.fmu");
    repack(
        &oscillator_fmu(),
        &fmu,
        |entry, bytes| {
            if entry.ends_with(".so") {
                return Some((entry.to_owned(), b"not a library".to_vec()));
            }
            Some((entry.to_owned(), bytes))
        },
        &[],
    );
    let output = cosim(&["info", fmu.to_str().unwrap()]);
    let message = stderr(&output);
    assert!(!output.status.success());
    assert_eq!(message.matches("cannot load").count(), 1, "{message}");
    // glibc's reason for a file that is no ELF object.
    assert!(
        message.contains("file too short") || message.contains("invalid ELF header"),
        "{message}"
    );
}
