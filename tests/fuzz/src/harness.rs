//! The fuzz loop: a [`Target`] generates inputs and checks the code under test on each,
//! on a worker thread, while the calling thread watches for hangs. Each case runs under
//! `catch_unwind`; the input is written to a file before the case starts, so a case that
//! panics, hangs, breaks a property or even kills the process leaves its input behind.
//!
//! The loop runs in a child process whose temporary directory is private and empty (see
//! [`crate::isolate`]), so after every case it can check that nothing was left there.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use crate::rng::Rng;
use crate::settings::Summary;

/// What the code under test did with an input that broke no property.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// It took the input.
    Accepted,
    /// It refused the input with an error message.
    Refused,
}

/// One fuzz target: the code under test, its seeds and generators, and its properties.
pub trait Target: Sized {
    /// The target's name, as in messages, file names and `regressions/<name>/`.
    const NAME: &'static str;
    /// The file extension of its inputs.
    const EXTENSION: &'static str;

    /// Sets the target up in `work`, an empty directory of its own: seed inputs, files the
    /// inputs refer to. Fails when a seed that must be accepted is not.
    fn new(work: &Path) -> Result<Self, String>;

    /// A new input, from the seeds and `rng` alone (the same draws give the same input).
    fn generate(&mut self, rng: &mut Rng) -> Vec<u8>;

    /// Runs the code under test on `input` and checks its properties; `Err` says which
    /// property broke and how.
    fn check(&mut self, input: &[u8]) -> Result<Verdict, String>;
}

/// Which inputs a run takes.
#[derive(Clone, Debug)]
pub enum Plan {
    /// Generated cases for `seconds` (s), from `seed`.
    Fuzz {
        /// Seconds of cases (s).
        seconds: f64,
        /// The seed of every case's generator.
        seed: u64,
    },
    /// Saved inputs, one case each.
    Replay(Vec<PathBuf>),
}

/// Why a run stopped early, with the input that made it stop.
#[derive(Debug)]
pub struct Failure {
    /// `panic`, `property`, `hang`, `leak` or `setup`.
    pub kind: &'static str,
    /// The case number (fuzz) or replayed file.
    pub case: String,
    /// What happened: the panic's message, location and backtrace, or the broken property.
    pub details: String,
}

/// The files of one run: the target's work directory and the file that holds the input
/// of the current case.
#[derive(Clone, Debug)]
pub struct RunFiles {
    /// The target's own directory for the files it writes.
    pub work: PathBuf,
    /// The input of the case that runs now.
    pub current: PathBuf,
    /// The temporary directory, which must be empty after every case.
    pub temp: PathBuf,
}

/// The last panic's message, location and backtrace, recorded by the panic hook.
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

thread_local! {
    /// Whether this thread runs a case (where the loop catches panics and reports them).
    static IN_CASE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Records panics of a case (message, location, backtrace) for the failure report instead
/// of printing them; other panics go to the hook that was there before.
fn install_panic_hook() {
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !IN_CASE.with(|c| c.get()) {
                return previous(info);
            }
            let location = info
                .location()
                .map(|l| format!("{}:{}:{}", l.file(), l.line(), l.column()))
                .unwrap_or_else(|| "an unknown location".into());
            let message = payload_text(info.payload());
            let thread = std::thread::current()
                .name()
                .unwrap_or("unnamed")
                .to_owned();
            let backtrace = std::backtrace::Backtrace::force_capture();
            let text = format!(
                "panicked at {location} (thread {thread}):\n{message}\nbacktrace:\n{backtrace}"
            );
            if let Ok(mut last) = LAST_PANIC.lock() {
                *last = Some(text);
            }
        }));
    });
}

/// Runs `f` as part of a case: its panics are caught, recorded and returned as `Err`.
fn in_case<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    IN_CASE.with(|c| c.set(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    IN_CASE.with(|c| c.set(false));
    result.map_err(|payload| take_last_panic(&*payload))
}

fn payload_text(payload: &dyn Any) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(a panic payload that is not text)".into())
}

fn take_last_panic(payload: &dyn Any) -> String {
    LAST_PANIC
        .lock()
        .ok()
        .and_then(|mut last| last.take())
        .unwrap_or_else(|| payload_text(payload))
}

/// Progress the worker reports to the watching thread.
#[derive(Default)]
struct Progress {
    /// Setup is over and cases run.
    running: AtomicBool,
    /// Cases finished so far.
    finished: AtomicU64,
}

/// Setup may take this long (s) before it counts as a hang: copying and repacking the FMUs
/// and exporting an SSP package in a debug build.
const SETUP_LIMIT: f64 = 300.0;

/// Runs `plan` on target `T` and returns its summary, or the first failure (whose input is
/// left in `files.current`). A case that runs longer than `hang` is a hang.
pub fn run<T: Target>(plan: Plan, hang: Duration, files: &RunFiles) -> Result<Summary, Failure> {
    install_panic_hook();
    let progress = Arc::new(Progress::default());
    let (done, result) = mpsc::channel();
    let worker_progress = progress.clone();
    let worker_files = files.clone();
    let worker_plan = plan.clone();
    std::thread::Builder::new()
        .name(format!("fuzz-{}", T::NAME))
        .spawn(move || {
            let outcome = cases::<T>(worker_plan, &worker_files, &worker_progress);
            // The watcher may have given up on a hang already.
            let _ = done.send(outcome);
        })
        .map_err(|e| Failure {
            kind: "setup",
            case: "-".into(),
            details: format!("cannot start the worker thread: {e}"),
        })?;
    let mut last_count = 0;
    let mut last_change = Instant::now();
    loop {
        match result.recv_timeout(Duration::from_millis(50)) {
            Ok(outcome) => return outcome,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(Failure {
                    kind: "panic",
                    case: "-".into(),
                    details: "the worker thread ended without a result".into(),
                });
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
        }
        let count = progress.finished.load(Ordering::SeqCst);
        if count != last_count {
            (last_count, last_change) = (count, Instant::now());
        }
        let running = progress.running.load(Ordering::SeqCst);
        let limit = if running {
            hang
        } else {
            Duration::from_secs_f64(SETUP_LIMIT)
        };
        if last_change.elapsed() > limit {
            let case = match (&plan, running) {
                (_, false) => "setup".to_owned(),
                (Plan::Fuzz { .. }, true) => count.to_string(),
                (Plan::Replay(inputs), true) => inputs
                    .get(count as usize)
                    .map_or("?".into(), |p| p.display().to_string()),
            };
            return Err(Failure {
                kind: "hang",
                case,
                details: format!(
                    "one case ran for more than {:.1} s (the hang limit) and was still running",
                    limit.as_secs_f64()
                ),
            });
        }
    }
}

/// The worker: set up, then run the cases of `plan` until the budget is spent or one fails.
fn cases<T: Target>(plan: Plan, files: &RunFiles, progress: &Progress) -> Result<Summary, Failure> {
    let setup_start = Instant::now();
    let mut target = match in_case(|| T::new(&files.work)) {
        Ok(Ok(target)) => target,
        Ok(Err(message)) => return Err(failure("setup", "setup", message)),
        Err(panic) => return Err(failure("setup", "setup", panic)),
    };
    check_temp_is_empty(&files.temp).map_err(|m| failure("leak", "setup", m))?;
    progress.running.store(true, Ordering::SeqCst);
    let start = Instant::now();
    let (mut cases, mut accepted) = (0u64, 0u64);
    let seed = match plan {
        Plan::Fuzz { seed, .. } => seed,
        Plan::Replay(_) => 0,
    };
    loop {
        let (input, case) = match &plan {
            Plan::Fuzz { seconds, seed } => {
                if start.elapsed().as_secs_f64() >= *seconds {
                    break;
                }
                let mut rng = Rng::for_case(*seed, cases);
                let input = in_case(|| target.generate(&mut rng)).map_err(|panic| {
                    failure(
                        "panic",
                        &cases.to_string(),
                        format!("the generator itself: {panic}"),
                    )
                })?;
                (input, cases.to_string())
            }
            Plan::Replay(inputs) => {
                let Some(path) = inputs.get(cases as usize) else {
                    break;
                };
                let input = std::fs::read(path).map_err(|e| {
                    failure(
                        "setup",
                        &path.display().to_string(),
                        format!("cannot read it: {e}"),
                    )
                })?;
                (input, path.display().to_string())
            }
        };
        std::fs::write(&files.current, &input).map_err(|e| {
            failure(
                "setup",
                &case,
                format!("cannot write {}: {e}", files.current.display()),
            )
        })?;
        let verdict = match in_case(|| target.check(&input)) {
            Ok(Ok(verdict)) => verdict,
            Ok(Err(message)) => return Err(failure("property", &case, message)),
            Err(panic) => return Err(failure("panic", &case, panic)),
        };
        check_temp_is_empty(&files.temp).map_err(|m| failure("leak", &case, m))?;
        cases += 1;
        accepted += u64::from(verdict == Verdict::Accepted);
        progress.finished.store(cases, Ordering::SeqCst);
    }
    Ok(Summary {
        target: T::NAME.into(),
        mode: match plan {
            Plan::Fuzz { .. } => "fuzz".into(),
            Plan::Replay(_) => "replay".into(),
        },
        cases,
        accepted,
        seconds: start.elapsed().as_secs_f64(),
        setup_seconds: (start - setup_start).as_secs_f64(),
        seed,
    })
}

fn failure(kind: &'static str, case: &str, details: String) -> Failure {
    Failure {
        kind,
        case: case.to_owned(),
        details,
    }
}

/// Nothing may be left in the temporary directory between cases: every temporary
/// directory the code under test makes must be gone once its owner is dropped. What is
/// found is removed, so the report names only what one case left.
fn check_temp_is_empty(temp: &Path) -> Result<(), String> {
    let entries = std::fs::read_dir(temp).map_err(|e| {
        format!(
            "cannot list the temporary directory {}: {e}",
            temp.display()
        )
    })?;
    let left: Vec<PathBuf> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    if left.is_empty() {
        return Ok(());
    }
    for path in &left {
        let _ = std::fs::remove_dir_all(path).or_else(|_| std::fs::remove_file(path));
    }
    Err(format!(
        "left behind in the temporary directory: {}",
        left.iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}
