//! The local executor: runs a sweep's cases, each as its own `cosim run` process in its own
//! directory, `jobs` at a time. A case with a finished record matching the plan is skipped,
//! so a run resumes; a failing case is recorded with its message and the others go on; a
//! stop request (Ctrl-C) kills the running cases, which are then run again next time, and
//! keeps the finished ones.

use std::collections::VecDeque;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::{Duration, Instant};

use super::layout::{CASE_FILE, CaseRecord, CaseStatus, LOG_FILE, Layout, set_arguments};
use super::plan::Case;
use super::{Sweep, SweepError};

/// The environment variables that set a case's thread count (rayon's and OpenMP's pools),
/// given `threads_per_case` unless already set.
const THREAD_VARIABLES: [&str; 2] = ["RAYON_NUM_THREADS", "OMP_NUM_THREADS"];

/// Longest pause between two looks at a running case (and at the stop request) while it is
/// young: short cases (a quasi-steady stop takes 0.1 s) end with little delay.
const POLL_AT_MOST: Duration = Duration::from_millis(2);

/// The pause a long case grows to, at most: a fiftieth of its age, so the delay stays a few
/// per cent of its run and a long run costs no CPU in waiting.
const POLL_LONG_AT_MOST: Duration = Duration::from_millis(50);

/// How long a case that a hang-up, interrupt or termination signal ended waits for the
/// sweep's own stop request before it counts as failed.
const SIGNAL_GRACE: Duration = Duration::from_millis(200);

/// How to execute.
#[derive(Clone, Debug)]
pub struct ExecuteOptions {
    /// The `cosim` binary each case runs.
    pub cosim: PathBuf,
    /// Cases run at the same time.
    pub jobs: usize,
    /// Run only these case ids (all when empty).
    pub only: Vec<String>,
    /// Show a progress bar (only ever on a terminal).
    pub progress: bool,
}

/// Gives `command`'s thread pools (rayon's and OpenMP's) `threads` threads, unless the
/// environment already sets them: for runs side by side that share the cores.
pub fn limit_threads(command: &mut Command, threads: usize) {
    for variable in THREAD_VARIABLES {
        if std::env::var_os(variable).is_none() {
            command.env(variable, threads.to_string());
        }
    }
}

/// Gives `command` this process's FMU unpack limits, which a `cosim sweep` command line may
/// have raised.
fn pass_unpack_limits(command: &mut Command) {
    let limits = crate::import::archive::limits();
    command
        .env(
            crate::import::archive::UNPACKED_BYTES_ENV,
            limits.max_bytes.to_string(),
        )
        .env(
            crate::import::archive::FMU_ENTRIES_ENV,
            limits.max_entries.to_string(),
        );
}

/// The default of `--jobs`: the cores divided by the threads one case uses, at least one.
pub fn default_jobs(threads_per_case: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (cores / threads_per_case.max(1)).max(1)
}

/// What an execution did.
#[derive(Clone, Debug, Default)]
pub struct ExecuteSummary {
    /// Cases selected.
    pub selected: usize,
    /// Of those, already finished and skipped.
    pub skipped: usize,
    /// Run now and finished.
    pub finished: usize,
    /// Run now and failed: id and message.
    pub failed: Vec<(String, String)>,
    /// Whether a stop request ended the execution early.
    pub interrupted: bool,
    /// Wall-clock time (s).
    pub wall_time_s: f64,
}

/// How one case ended.
enum Ending {
    Record(CaseRecord),
    Interrupted,
}

/// Runs the cases of `sweep` selected by `options` into `layout`, until done or `stop` is
/// set; a run of every case writes the plan first. Errors are those found before any case runs (an unknown case id, a missing `cosim`)
/// and a plan that cannot be written.
pub fn execute(
    sweep: &Sweep,
    layout: &Layout,
    options: &ExecuteOptions,
    stop: &AtomicBool,
) -> Result<ExecuteSummary, SweepError> {
    let began = Instant::now();
    let error = |message: String| SweepError {
        file: sweep.file.clone(),
        message,
    };
    let cases = sweep.cases();
    if let Some(unknown) = options
        .only
        .iter()
        .find(|id| !cases.iter().any(|c| &c.id == *id))
    {
        return Err(error(format!(
            "--case {unknown}: no such case (the plan has {} to {})",
            cases.first().map_or("none", |c| c.id.as_str()),
            cases.last().map_or("none", |c| c.id.as_str())
        )));
    }
    if !options.cosim.is_file() {
        return Err(error(format!(
            "cannot run cases: {} is not a file",
            options.cosim.display()
        )));
    }
    if options.only.is_empty() {
        layout
            .write_plan(&sweep.file, &cases)
            .map_err(|e| error(e.to_string()))?;
    }
    let selected: Vec<&Case> = cases
        .iter()
        .filter(|c| options.only.is_empty() || options.only.contains(&c.id))
        .collect();
    let pending: VecDeque<&Case> = selected
        .iter()
        .copied()
        .filter(|case| !is_finished(layout, case))
        .collect();
    let mut summary = ExecuteSummary {
        selected: selected.len(),
        skipped: selected.len() - pending.len(),
        ..ExecuteSummary::default()
    };
    let bar = progress_bar(options.progress, pending.len());
    let jobs = options.jobs.max(1).min(pending.len().max(1));
    let queue = Mutex::new(pending);
    let (sender, receiver) = mpsc::channel::<(String, Ending)>();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            let sender = sender.clone();
            let queue = &queue;
            scope.spawn(move || {
                while !stop.load(Ordering::SeqCst) {
                    let next = queue.lock().map(|mut q| q.pop_front()).unwrap_or(None);
                    let Some(case) = next else { break };
                    let ending = run_case(sweep, layout, options, case, stop);
                    if sender.send((case.id.clone(), ending)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(sender);
        for (id, ending) in receiver {
            match ending {
                Ending::Record(record) if record.status == CaseStatus::Finished => {
                    summary.finished += 1;
                }
                Ending::Record(record) => {
                    let message = record.message.unwrap_or_default();
                    if let Some(bar) = &bar {
                        bar.println(format!("case {id} failed: {message}"));
                    }
                    summary.failed.push((id, message));
                }
                Ending::Interrupted => summary.interrupted = true,
            }
            if let Some(bar) = &bar {
                bar.inc(1);
                bar.set_message(format!("{} failed", summary.failed.len()));
            }
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    summary.interrupted |= stop.load(Ordering::SeqCst);
    summary.failed.sort();
    summary.wall_time_s = began.elapsed().as_secs_f64();
    Ok(summary)
}

/// Whether `case` has a finished record that set what the plan sets now.
fn is_finished(layout: &Layout, case: &Case) -> bool {
    layout.read_record(&case.id).is_some_and(|record| {
        record.status == CaseStatus::Finished && record.sets == set_arguments(case)
    })
}

/// The progress bar over `total` cases, on a terminal when `wanted`.
fn progress_bar(wanted: bool, total: usize) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if !(wanted && std::io::stderr().is_terminal()) {
        return None;
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} cases  {msg}  ({elapsed} so far, {eta} left)",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message("0 failed");
    Some(bar)
}

/// Runs one case to its end, or until `stop` is set.
fn run_case(
    sweep: &Sweep,
    layout: &Layout,
    options: &ExecuteOptions,
    case: &Case,
    stop: &AtomicBool,
) -> Ending {
    let began = Instant::now();
    let dir = layout.case_dir(&case.id);
    let sets = set_arguments(case);
    let record = |status: CaseStatus, message: Option<String>| CaseRecord {
        id: case.id.clone(),
        sets: sets.clone(),
        status,
        message,
        wall_time_s: began.elapsed().as_secs_f64(),
    };
    let failed = |message: String| Ending::Record(record(CaseStatus::Failed, Some(message)));
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return failed(format!("cannot create {}: {e}", dir.display()));
    }
    let _ = std::fs::remove_file(dir.join(CASE_FILE));
    let log_path = dir.join(LOG_FILE);
    let log = match File::create(&log_path).and_then(|f| Ok((f.try_clone()?, f))) {
        Ok(pair) => pair,
        Err(e) => return failed(format!("cannot write {}: {e}", log_path.display())),
    };
    let mut command = Command::new(&options.cosim);
    command
        .arg("run")
        .arg(&sweep.system_file)
        .arg("--out")
        .arg(&dir)
        .arg("--quiet")
        .stdin(Stdio::null())
        .stdout(log.0)
        .stderr(log.1);
    for set in &sets {
        command.arg("--set").arg(set);
    }
    limit_threads(&mut command, sweep.threads_per_case);
    pass_unpack_limits(&mut command);
    let status = match wait(command, stop) {
        Ok(Some(status)) => status,
        Ok(None) => return Ending::Interrupted,
        Err(e) => return failed(format!("cannot run {}: {e}", options.cosim.display())),
    };
    let ending = if status.success() {
        record(CaseStatus::Finished, None)
    } else if stopped_by_signal(status, stop) {
        return Ending::Interrupted;
    } else {
        record(CaseStatus::Failed, Some(failure_message(&log_path, status)))
    };
    match ending.write(&dir) {
        Ok(()) => Ending::Record(ending),
        Err(e) => failed(e.to_string()),
    }
}

/// Spawns `command` and waits for it; `None` when `stop` was set first (the process is then
/// killed).
fn wait(mut command: Command, stop: &AtomicBool) -> std::io::Result<Option<ExitStatus>> {
    let mut child = command.spawn()?;
    let began = Instant::now();
    let mut pause = Duration::from_micros(500);
    loop {
        if let Some(status) = child.try_wait()? {
            return Ok(Some(status));
        }
        if stop.load(Ordering::SeqCst) {
            let _ = child.kill();
            let _ = child.wait();
            return Ok(None);
        }
        std::thread::sleep(pause);
        let cap = (began.elapsed() / 50).clamp(POLL_AT_MOST, POLL_LONG_AT_MOST);
        pause = (pause * 2).min(cap);
    }
}

/// Whether a case that ended with `status` was stopped by the same interrupt that stops the
/// sweep: a Ctrl-C on a terminal reaches every process of the foreground group at once, so
/// the case may end before the sweep's handler has set `stop`, which is given a moment.
fn stopped_by_signal(status: ExitStatus, stop: &AtomicBool) -> bool {
    #[cfg(unix)]
    let signalled = {
        use std::os::unix::process::ExitStatusExt;
        matches!(status.signal(), Some(1 | 2 | 15))
            || matches!(status.code(), Some(129 | 130 | 143))
    };
    // A signalled Windows process ends with an ordinary code.
    #[cfg(not(unix))]
    let signalled = matches!(status.code(), Some(129 | 130 | 143));
    let deadline = Instant::now() + SIGNAL_GRACE;
    while signalled && !stop.load(Ordering::SeqCst) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    stop.load(Ordering::SeqCst)
}

/// Why a case failed: the last `error:` line of its log, or how the process ended.
fn failure_message(log: &Path, status: ExitStatus) -> String {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    if let Some(line) = text.lines().rev().find(|l| l.starts_with("error: ")) {
        return line.trim_start_matches("error: ").to_owned();
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return format!(
                "cosim run was killed by signal {signal} (see {})",
                log.display()
            );
        }
    }
    format!("cosim run ended with {status} (see {})", log.display())
}
