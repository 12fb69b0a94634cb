//! Each target runs in a child process: the test binary runs itself again on the one test,
//! with `TMPDIR` pointing at a private empty directory. The child can then check after each
//! case that the code under test left nothing in its temporary directory, a hang or crash
//! takes down only the child, and the parent reports what the child left: the summary, or
//! the failure with its saved input.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::harness::{self, Plan, RunFiles, Target};
use crate::settings::{SUMMARY_ENV, Settings, Summary};

/// Names the test a child process runs (set by the parent).
const CHILD_ENV: &str = "FUZZ_CHILD";
/// The child's run directory (set by the parent).
const RUN_DIR_ENV: &str = "FUZZ_RUN_DIR";

/// Seconds beyond the budget and the hang limit the parent waits before it kills the child:
/// the child's setup (FMUs repacked, an SSP package exported) in a debug build.
const SETUP_ALLOWANCE: f64 = 120.0;

/// Fuzzes `T` for the configured time, in a child process running the test `test` (its
/// name as the test harness knows it). `target_tmp` is the test's `CARGO_TARGET_TMPDIR`;
/// failing inputs go to `<target_tmp>/fuzz-failures/`.
pub fn fuzz<T: Target>(test: &str, target_tmp: &Path) {
    let settings = settings();
    let plan = Plan::Fuzz {
        seconds: settings.seconds,
        seed: settings.seed,
    };
    isolated::<T>(test, target_tmp, plan, settings);
}

/// Replays every file in `dir` through `T`'s checks (the kept regressions), in a child
/// process like [`fuzz`]. The directory must hold at least one input.
pub fn replay<T: Target>(test: &str, target_tmp: &Path, dir: &Path) {
    let mut inputs: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    inputs.sort();
    assert!(
        !inputs.is_empty(),
        "{} holds no inputs to replay",
        dir.display()
    );
    isolated::<T>(test, target_tmp, Plan::Replay(inputs), settings());
}

fn settings() -> Settings {
    Settings::from_env().unwrap_or_else(|e| panic!("{e}"))
}

/// The directory one test's run uses: `work/` for the target, `tmp/` as `TMPDIR`.
fn run_dir(target_tmp: &Path, test: &str) -> PathBuf {
    target_tmp
        .join("fuzz-runs")
        .join(format!("{test}-{}", std::process::id()))
}

/// Removes the run directories earlier runs of `test` left (a failed run keeps its own for
/// inspection: the child's output and failure report).
fn remove_earlier_runs(target_tmp: &Path, test: &str) {
    let prefix = format!("{test}-");
    let Ok(entries) = std::fs::read_dir(target_tmp.join("fuzz-runs")) else {
        return;
    };
    for entry in entries.filter_map(|e| e.ok()) {
        let name = entry.file_name().to_string_lossy().into_owned();
        let pid = name.strip_prefix(&prefix).unwrap_or("");
        if !pid.is_empty() && pid.chars().all(|c| c.is_ascii_digit()) {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

fn run_files(run: &Path, extension: &str) -> RunFiles {
    RunFiles {
        work: run.join("work"),
        current: run.join(format!("current.{extension}")),
        temp: run.join("tmp"),
    }
}

fn isolated<T: Target>(test: &str, target_tmp: &Path, plan: Plan, settings: Settings) {
    if std::env::var(CHILD_ENV).as_deref() == Ok(test) {
        let run = PathBuf::from(
            std::env::var_os(RUN_DIR_ENV).expect("the parent sets the run directory"),
        );
        child::<T>(&run, target_tmp, plan, settings);
    } else {
        parent::<T>(test, target_tmp, &plan, settings);
    }
}

/// The child's side: run the loop and leave `summary.json`, or `failure.txt` and a panic.
fn child<T: Target>(run: &Path, target_tmp: &Path, plan: Plan, settings: Settings) {
    let files = run_files(run, T::EXTENSION);
    assert_eq!(
        std::env::temp_dir(),
        files.temp,
        "the child's TMPDIR is its private directory"
    );
    let seed = match &plan {
        Plan::Fuzz { seed, .. } => Some(*seed),
        Plan::Replay(_) => None,
    };
    match harness::run::<T>(plan, settings.hang_limit(), &files) {
        Ok(summary) => {
            let json = serde_json::to_string(&summary).expect("a summary is JSON");
            std::fs::write(run.join("summary.json"), json).expect("the run directory is writable");
        }
        Err(failure) => {
            let saved = save_failing_input::<T>(&files.current, target_tmp, seed, &failure.case);
            let report = format!(
                "{} target {}: {} in case {}{}\ninput: {}\n{}",
                match seed {
                    Some(_) => "fuzz",
                    None => "replay",
                },
                T::NAME,
                failure.kind,
                failure.case,
                seed.map(|s| format!(" (seed {s})")).unwrap_or_default(),
                saved,
                failure.details
            );
            std::fs::write(run.join("failure.txt"), &report)
                .expect("the run directory is writable");
            // Leave at once: a hung case still runs on the worker thread.
            let _ = std::io::stderr().write_all(report.as_bytes());
            std::process::exit(1);
        }
    }
}

/// Copies the failing input out of the run directory (which the parent removes), and says
/// where it is and how to keep it as a regression test.
fn save_failing_input<T: Target>(
    current: &Path,
    target_tmp: &Path,
    seed: Option<u64>,
    case: &str,
) -> String {
    if !current.exists() {
        return "(none: the failure came before the first case)".into();
    }
    if seed.is_none() {
        return format!("{case} (a kept input)");
    }
    let dir = target_tmp.join("fuzz-failures");
    let name = match seed {
        Some(seed) => format!("{}-seed{seed}-case{case}.{}", T::NAME, T::EXTENSION),
        None => format!("{}-replay-{}.{}", T::NAME, std::process::id(), T::EXTENSION),
    };
    let saved = dir.join(name);
    match std::fs::create_dir_all(&dir).and_then(|_| std::fs::copy(current, &saved)) {
        Ok(_) => format!(
            "{} (copy it to tests/fuzz/regressions/{}/ to keep it as a regression test)",
            saved.display(),
            T::NAME
        ),
        Err(e) => format!(
            "{} (could not copy it to {}: {e})",
            current.display(),
            saved.display()
        ),
    }
}

/// The parent's side: start the child, wait for it (killing it past the deadline), and
/// report.
fn parent<T: Target>(test: &str, target_tmp: &Path, plan: &Plan, settings: Settings) {
    let run = run_dir(target_tmp, test);
    remove_earlier_runs(target_tmp, test);
    let files = run_files(&run, T::EXTENSION);
    for dir in [&files.work, &files.temp] {
        std::fs::create_dir_all(dir)
            .unwrap_or_else(|e| panic!("cannot create {}: {e}", dir.display()));
    }
    let log_path = run.join("output.txt");
    let log = std::fs::File::create(&log_path).expect("the run directory is writable");
    let exe = std::env::current_exe().expect("the test binary knows its path");
    let mut child = Command::new(exe)
        .args(["--exact", test, "--nocapture", "--test-threads=1"])
        .env(CHILD_ENV, test)
        .env(RUN_DIR_ENV, &run)
        .env("TMPDIR", &files.temp)
        .stdout(log.try_clone().expect("a log file handle clones"))
        .stderr(log)
        .spawn()
        .expect("the test binary starts again");
    let budget = match plan {
        Plan::Fuzz { seconds, .. } => *seconds,
        Plan::Replay(inputs) => inputs.len() as f64 * settings.hang,
    };
    let deadline =
        Instant::now() + Duration::from_secs_f64(budget + settings.hang + SETUP_ALLOWANCE);
    let status = loop {
        if let Some(status) = child.try_wait().expect("the child can be waited for") {
            break Some(status);
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let output = std::fs::read_to_string(&log_path).unwrap_or_default();
    println!("{output}");
    let summary = std::fs::read_to_string(run.join("summary.json"))
        .ok()
        .and_then(|json| serde_json::from_str::<Summary>(&json).ok());
    match (status, summary) {
        (Some(status), Some(summary)) if status.success() => {
            report(&summary);
            let left = std::fs::read_dir(&files.temp)
                .map(|d| d.count())
                .unwrap_or(0);
            assert_eq!(left, 0, "the child left files in {}", files.temp.display());
            let _ = std::fs::remove_dir_all(&run);
        }
        (status, _) => {
            let failure = std::fs::read_to_string(run.join("failure.txt")).unwrap_or_else(|_| {
                let saved = match plan {
                    Plan::Fuzz { seed, .. } => {
                        save_failing_input::<T>(&files.current, target_tmp, Some(*seed), "crashed")
                    }
                    Plan::Replay(inputs) => {
                        let current = std::fs::read(&files.current).ok();
                        inputs
                            .iter()
                            .find(|p| std::fs::read(p).ok() == current)
                            .map_or("(unknown)".into(), |p| format!("{} (a kept input)", p.display()))
                    }
                };
                format!(
                    "target {}: the child process {} without a report (a crash: abort, stack overflow, out of memory?)\nthe input of its last case: {saved}",
                    T::NAME,
                    match status {
                        Some(status) => format!("ended with {status}"),
                        None => "passed its deadline and was killed".into(),
                    }
                )
            });
            panic!("{failure}");
        }
    }
}

/// Prints the summary where a plain `cargo test` shows it (standard error, not the captured
/// output), and appends it to the [`SUMMARY_ENV`] file when one is named.
fn report(summary: &Summary) {
    // On a line of its own, also after the harness's "test name ... " of a serial run.
    let _ = writeln!(std::io::stderr(), "\n{summary}");
    if let Some(path) = std::env::var_os(SUMMARY_ENV) {
        let line = serde_json::to_string(summary).expect("a summary is JSON");
        let appended = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .and_then(|mut file| writeln!(file, "{line}"));
        if let Err(e) = appended {
            panic!("cannot append to {}: {e}", PathBuf::from(path).display());
        }
    }
}
