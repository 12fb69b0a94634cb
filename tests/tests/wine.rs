//! The win64 build, run: `cosim.exe` under Wine steps the FMUs' win64 DLLs through three
//! systems (the two-mass Oscillators, the Vehicle braking without aero, the Flow beam on its
//! coarse grid for 0.1 s), and each `results.csv` matches the linux64 `cosim` on the linux64
//! libraries to 1e-12 relative.
//!
//! Needs Wine (`wine` on PATH; `.ci/run` installs Debian's `wine64`) and what `cargo xtask
//! test` builds: both `cosim`s, the FMUs with both binaries, and the stand-in for the DLL
//! Wine 8.0 lacks.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use e2e::artifacts::{cosim_for, flow_fmu, oscillator_fmu, vehicle_fmu, wine_shim, workspace_root};
use e2e::platform::{LINUX64, WIN64};

/// How far apart the two platforms' values may be, relative to the larger (or absolute
/// below 1e-300): the libraries are the same Rust code, but each platform's C runtime has
/// its own `sin`, `exp` and the like.
const RELATIVE: f64 = 1e-12;

/// A system to run on both platforms: the scenario file and its extra arguments.
const SYSTEMS: [(&str, &[&str]); 3] = [
    ("scenarios/two-masses.toml", &[]),
    ("scenarios/braking-no-aero.toml", &[]),
    (
        "scenarios/beam-rig-coarse.toml",
        &["--stop-time", "0.1", "--set", "flow.cache_dir=off"],
    ),
];

/// `cosim.exe` with the stand-in DLL beside it in `dir`, from which Wine loads it first.
fn windows_cosim(dir: &Path) -> PathBuf {
    let exe = dir.join("cosim.exe");
    std::fs::copy(cosim_for(WIN64), &exe).expect("cosim.exe copied");
    std::fs::copy(wine_shim(), dir.join("bcryptprimitives.dll")).expect("the stand-in copied");
    exe
}

/// Runs `program` (through `wine` when `wine` is true) on `system` into `out`.
fn run(program: &Path, wine: bool, system: &str, args: &[&str], out: &Path) -> f64 {
    let root = workspace_root();
    let mut command = if wine {
        let mut command = Command::new("wine");
        command.arg(program).env("WINEDEBUG", "-all");
        command
    } else {
        Command::new(program)
    };
    command
        .current_dir(&root)
        .args(["run", system, "--quiet", "--out"])
        .arg(out)
        .args(args);
    let began = Instant::now();
    let output = command.output().unwrap_or_else(|e| {
        panic!(
            "cannot start {}{e}: Wine is needed (apt-get install wine64; .ci/run installs it)",
            if wine { "wine: " } else { "" }
        )
    });
    assert!(
        output.status.success(),
        "{}{} run {system} failed ({}):\n{}{}",
        if wine { "wine " } else { "" },
        program.display(),
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    began.elapsed().as_secs_f64()
}

/// The header and the rows of a results table.
fn table(csv: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(csv).unwrap_or_else(|e| panic!("{}: {e}", csv.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_owned();
    let rows = lines
        .map(|line| {
            line.split(',')
                .map(|cell| cell.parse().expect("a number"))
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn cosim_exe_under_wine_matches_linux64_on_every_system() {
    // Fail here, naming the artifact, rather than inside a run.
    for fmu in [oscillator_fmu(), vehicle_fmu(), flow_fmu()] {
        assert!(fmu.is_file());
    }
    let dir = tempfile::tempdir().unwrap();
    let windows = windows_cosim(dir.path());
    let linux = cosim_for(LINUX64);
    for (system, args) in SYSTEMS {
        let name = Path::new(system).file_stem().unwrap().to_string_lossy();
        let (ours, theirs) = (
            dir.path().join(format!("{name}-linux64")),
            dir.path().join(format!("{name}-win64")),
        );
        let linux_s = run(&linux, false, system, args, &ours);
        let wine_s = run(&windows, true, system, args, &theirs);
        let (header, expected) = table(&ours.join("results.csv"));
        let (wine_header, actual) = table(&theirs.join("results.csv"));
        assert_eq!(wine_header, header, "{system}");
        assert_eq!(actual.len(), expected.len(), "{system}: rows");
        let mut largest = 0.0f64;
        for (row, (a, e)) in actual.iter().zip(&expected).enumerate() {
            for (column, (a, e)) in a.iter().zip(e).enumerate() {
                let scale = a.abs().max(e.abs());
                let difference = (a - e).abs();
                if scale > 1e-300 {
                    largest = largest.max(difference / scale);
                }
                assert!(
                    difference <= RELATIVE * scale || difference <= 1e-300,
                    "{system}: row {row}, column {column} ({}): win64 {a:e}, linux64 {e:e}",
                    header.split(',').nth(column).unwrap_or("?")
                );
            }
        }
        println!(
            "{system}: {} rows x {} columns, largest relative difference {largest:.2e}; linux64 {linux_s:.1} s, win64 under Wine {wine_s:.1} s",
            expected.len(),
            header.split(',').count()
        );
    }
}
