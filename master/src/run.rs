//! Running a system: instantiate and initialize every FMU, exchange the initial outputs,
//! step with the chosen algorithm to the stop time (or until an FMU ends the run), record
//! every communication point, and write `run.json`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use fmi2::model_description::BaseType;
use serde_json::json;

use crate::algorithm::{
    CouplingAlgorithm, Exchange, GaussSeidel, Jacobi, ParallelJacobi, StepOutcome, StepPool,
};
use crate::algorithm::{exchange_all, lock};
use crate::communication::{CommunicationPoints, communication_points};
use crate::import::{FmuError, Instance};
use crate::results::{JSON_FILE, RecordError, Recorder, WriteError, write_json};
use crate::system::{AlgorithmKind, InputSignal, System, Threads, Value};

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Where results.csv and run.json go (created if missing).
    pub out_dir: PathBuf,
    /// Show a progress bar (only ever on a terminal).
    pub progress: bool,
    /// Pass `loggingOn = true` to every FMU.
    pub fmu_logging: bool,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The stop time was reached.
    Completed,
    /// An FMU asked to end the run.
    Terminated {
        /// The instance.
        instance: String,
        /// Its last successful time (s).
        at: f64,
    },
}

/// Time inside `fmi2DoStep` for one instance.
#[derive(Clone, Debug)]
pub struct FmuTiming {
    /// Instance name.
    pub instance: String,
    /// Total time inside `fmi2DoStep`.
    pub do_step: Duration,
    /// Number of `fmi2DoStep` calls.
    pub calls: u64,
}

/// What a finished run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// How it ended.
    pub outcome: Outcome,
    /// Communication steps taken.
    pub steps: u64,
    /// Time of the last recorded row (s).
    pub end_time: f64,
    /// Wall-clock time of the whole run.
    pub wall_time: Duration,
    /// Per instance time inside `fmi2DoStep`.
    pub timings: Vec<FmuTiming>,
    /// The results table.
    pub csv: PathBuf,
    /// The run record.
    pub json: PathBuf,
}

/// Why a run stopped with an error. Results up to the last good step are on disk.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// An FMU call failed.
    #[error("{error} (results up to t = {last_good_time} s are in {})", csv.display())]
    Fmu {
        /// The failure, with the FMU's own message.
        error: FmuError,
        /// Time of the last row written (s).
        last_good_time: f64,
        /// The results table.
        csv: PathBuf,
    },
    /// An FMU failed before the first row was written.
    #[error("{0}")]
    Setup(FmuError),
    /// A results file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Instantiates, parameterizes and initializes every instance of `system`.
pub fn initialize(system: &System, fmu_logging: bool) -> Result<Vec<Mutex<Instance>>, FmuError> {
    let mut instances = Vec::with_capacity(system.instances.len());
    for spec in &system.instances {
        let mut instance = Instance::instantiate(spec.fmu.clone(), &spec.name, fmu_logging)?;
        instance.setup_experiment(system.start_time, Some(system.stop_time))?;
        for start in &spec.start_values {
            let vr = [start.variable.value_reference];
            match &start.value {
                Value::Real(v) => instance.set_real(&vr, &[*v])?,
                Value::Integer(v) => instance.set_integer(&vr, &[*v])?,
                Value::Boolean(v) => instance.set_boolean(&vr, &[*v as i32])?,
                Value::String(v) => instance.set_string(&vr, std::slice::from_ref(v))?,
            }
        }
        instance.enter_initialization_mode()?;
        // CSV signals drive their inputs from initialization on (as FMPy does), so a model
        // that solves its initial equilibrium sees them.
        let index = instances.len();
        for signal in system
            .signals
            .iter()
            .filter(|s| s.variable.instance == index)
        {
            apply_signal(signal, system.start_time, &mut instance)?;
        }
        instance.exit_initialization_mode()?;
        instances.push(Mutex::new(instance));
    }
    Ok(instances)
}

/// Runs `system` and writes its results into `options.out_dir`.
pub fn run(system: &System, options: &RunOptions) -> Result<RunSummary, RunError> {
    let started = Instant::now();
    std::fs::create_dir_all(&options.out_dir).map_err(|e| WriteError {
        path: options.out_dir.clone(),
        message: e.to_string(),
    })?;
    let mut recorder = Recorder::create(&options.out_dir, system)?;
    let json_path = options.out_dir.join(JSON_FILE);
    // A failure before the first row still leaves a run.json that says so (and no stale one
    // from an earlier run next to the fresh, empty results.csv).
    let setup_failed = |error: FmuError| {
        let record = json!({
            "system": system,
            "outcome": { "kind": "error", "message": error.to_string() },
            "steps": 0,
            "wall_time_s": started.elapsed().as_secs_f64(),
        });
        match write_json(&json_path, &record) {
            Ok(()) => RunError::Setup(error),
            Err(write) => RunError::Write(write),
        }
    };
    let instances = initialize(system, options.fmu_logging).map_err(setup_failed)?;
    let mut exchange = Exchange::new(system);
    if system.initial_exchange {
        exchange_all(&instances, &mut exchange).map_err(setup_failed)?;
    } else {
        // Inputs keep their start values for the first step; the outputs are read so a
        // Gauss-Seidel sweep has values for partners it has not stepped yet.
        for (index, instance) in instances.iter().enumerate() {
            exchange
                .read_outputs(index, &lock(instance))
                .map_err(setup_failed)?;
        }
    }
    let mut state = Progress {
        steps: 0,
        last_good_time: system.start_time,
        threads: false,
    };
    let result = record(&mut recorder, system.start_time, &instances).and_then(|()| {
        let mut stepping = Stepping {
            system,
            instances: &instances,
            exchange: &mut exchange,
            recorder: &mut recorder,
            state: &mut state,
            bar: progress_bar(system, options),
            points: communication_points(system.start_time, system.stop_time, system.step),
        };
        let outcome = stepping.run(system);
        if let Some(bar) = &stepping.bar {
            bar.finish_and_clear();
        }
        outcome
    });
    recorder.flush()?;
    let timings: Vec<FmuTiming> = instances
        .iter()
        .map(|i| {
            let instance = lock(i);
            let (do_step, calls) = instance.do_step_statistics();
            FmuTiming {
                instance: instance.name().to_owned(),
                do_step,
                calls,
            }
        })
        .collect();
    let outcome_json = match &result {
        Ok(Outcome::Completed) => json!({ "kind": "completed" }),
        Ok(Outcome::Terminated { instance, at }) => {
            json!({ "kind": "terminated", "instance": instance, "at": at })
        }
        Err(StopError::Fmu(e)) => json!({ "kind": "error", "message": e.to_string() }),
        Err(StopError::Write(e)) => json!({ "kind": "error", "message": e.to_string() }),
    };
    let record = json!({
        "system": system,
        "algorithm": system.algorithm,
        "threads": if state.threads { "one per FMU" } else { "one" },
        "outcome": outcome_json,
        "steps": state.steps,
        "end_time": state.last_good_time,
        "wall_time_s": started.elapsed().as_secs_f64(),
        "fmus": timings.iter().map(|t| json!({
            "instance": t.instance,
            "do_step_calls": t.calls,
            "do_step_time_s": t.do_step.as_secs_f64(),
        })).collect::<Vec<_>>(),
    });
    write_json(&json_path, &record)?;
    match result {
        Ok(outcome) => {
            // End cleanly: fmi2Terminate every instance (an FMU that asked to end is in
            // stepFailed, where fmi2Terminate is legal too).
            for instance in &instances {
                if let Err(e) = lock(instance).terminate() {
                    log::warn!("{e}");
                }
            }
            Ok(RunSummary {
                outcome,
                steps: state.steps,
                end_time: state.last_good_time,
                wall_time: started.elapsed(),
                timings,
                csv: recorder.path().to_path_buf(),
                json: json_path,
            })
        }
        Err(StopError::Fmu(error)) => {
            // The healthy instances still get fmi2Terminate (some write their own results
            // then); the failed one is left alone.
            for instance in &instances {
                let mut instance = lock(instance);
                if instance.name() != error.instance {
                    if let Err(e) = instance.terminate() {
                        log::warn!("{e}");
                    }
                }
            }
            Err(RunError::Fmu {
                error,
                last_good_time: state.last_good_time,
                csv: recorder.path().to_path_buf(),
            })
        }
        Err(StopError::Write(error)) => Err(RunError::Write(error)),
    }
}

struct Progress {
    steps: u64,
    last_good_time: f64,
    /// Whether Jacobi stepped on one thread per FMU.
    threads: bool,
}

enum StopError {
    Fmu(FmuError),
    Write(WriteError),
}

impl From<FmuError> for StopError {
    fn from(e: FmuError) -> Self {
        StopError::Fmu(e)
    }
}

fn record(
    recorder: &mut Recorder,
    time: f64,
    instances: &[Mutex<Instance>],
) -> Result<(), StopError> {
    recorder.record(time, instances).map_err(|e| match e {
        RecordError::Fmu(e) => StopError::Fmu(e),
        RecordError::Write(e) => StopError::Write(e),
    })
}

fn progress_bar(system: &System, options: &RunOptions) -> Option<indicatif::ProgressBar> {
    if !options.progress || !std::io::stderr().is_terminal() {
        return None;
    }
    let total = ((system.stop_time - system.start_time) / system.step).ceil() as u64;
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} steps  t = {msg} s  ({eta} left)",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// Mean time inside `fmi2DoStep` (s) at or above which `parallel = "auto"` steps Jacobi FMUs
/// on their own threads: a step then costs at least 20 times the two thread hand-offs
/// (about 1 us on a 2-core machine, see `cargo xtask bench master`).
pub const THREADS_PAY_OFF: Duration = Duration::from_micros(20);

/// Steps `parallel = "auto"` takes on one thread to time the FMUs.
const PROBE_STEPS: u64 = 20;

/// What the stepping loop works on.
struct Stepping<'a> {
    system: &'a System,
    instances: &'a [Mutex<Instance>],
    exchange: &'a mut Exchange,
    recorder: &'a mut Recorder,
    state: &'a mut Progress,
    bar: Option<indicatif::ProgressBar>,
    points: CommunicationPoints,
}

impl Stepping<'_> {
    /// Runs the system's algorithm to the end.
    fn run(&mut self, system: &System) -> Result<Outcome, StopError> {
        let many = self.instances.len() > 1;
        let outcome = match system.algorithm {
            AlgorithmKind::GaussSeidel => {
                self.steps(&mut GaussSeidel::new(system.order.clone()), u64::MAX)?
            }
            AlgorithmKind::Jacobi => {
                let threads = match system.parallel {
                    Threads::Never => false,
                    Threads::Always => many,
                    Threads::Auto if !many => false,
                    Threads::Auto => {
                        // Sequential and threaded Jacobi give the same bits, so the first
                        // steps can time the FMUs on one thread.
                        if let Some(outcome) = self.steps(&mut Jacobi, PROBE_STEPS)? {
                            return Ok(outcome);
                        }
                        let slowest = slowest_mean_step(self.instances);
                        // More busy threads than cores would only take turns.
                        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                        let threads = slowest >= THREADS_PAY_OFF && self.instances.len() <= cores;
                        log::info!(
                            "slowest mean fmi2DoStep {:.1} us: Jacobi continues on {}",
                            slowest.as_secs_f64() * 1e6,
                            if threads {
                                "one thread per FMU"
                            } else {
                                "one thread"
                            }
                        );
                        threads
                    }
                };
                self.state.threads = threads;
                if threads {
                    let instances = self.instances;
                    std::thread::scope(|scope| match StepPool::start(scope, instances) {
                        Ok(pool) => self.steps(&mut ParallelJacobi::new(&pool), u64::MAX),
                        Err(e) => {
                            log::warn!("cannot start worker threads ({e}); stepping on one thread");
                            self.state.threads = false;
                            self.steps(&mut Jacobi, u64::MAX)
                        }
                    })?
                } else {
                    self.steps(&mut Jacobi, u64::MAX)?
                }
            }
        };
        Ok(outcome.unwrap_or(Outcome::Completed))
    }

    /// Takes up to `limit` steps; `Some` when the run ended (stop time or an FMU's request).
    fn steps(
        &mut self,
        algorithm: &mut dyn CouplingAlgorithm,
        limit: u64,
    ) -> Result<Option<Outcome>, StopError> {
        let (instances, state) = (self.instances, &mut *self.state);
        for _ in 0..limit {
            let Some((time, step)) = self.points.next() else {
                return Ok(Some(Outcome::Completed));
            };
            let outcome = algorithm.step(instances, self.exchange, time, step)?;
            state.steps += 1;
            match outcome {
                StepOutcome::Complete => {
                    apply_signals(self.system, time + step, instances)?;
                    record(self.recorder, time + step, instances)?;
                    state.last_good_time = time + step;
                }
                StepOutcome::Terminated { instance, at } => {
                    // The last row: the ending FMU at `at`, the others at `time + step`
                    // (no row when the FMU could not advance at all).
                    if at > state.last_good_time {
                        record(self.recorder, at, instances)?;
                        state.last_good_time = at;
                    }
                    return Ok(Some(Outcome::Terminated {
                        instance: lock(&instances[instance]).name().to_owned(),
                        at,
                    }));
                }
            }
            if let Some(bar) = &self.bar {
                if state.steps % 256 == 0 {
                    bar.set_position(state.steps);
                    bar.set_message(format!("{:.3}", time + step));
                }
            }
        }
        Ok(None)
    }
}

/// Sets every CSV-driven input to its value at `time` (s).
fn apply_signals(
    system: &System,
    time: f64,
    instances: &[Mutex<Instance>],
) -> Result<(), FmuError> {
    for signal in &system.signals {
        apply_signal(
            signal,
            time,
            &mut lock(&instances[signal.variable.instance]),
        )?;
    }
    Ok(())
}

/// Sets `signal`'s input on `instance` (its own instance) to the value at `time` (s).
fn apply_signal(signal: &InputSignal, time: f64, instance: &mut Instance) -> Result<(), FmuError> {
    let value = signal.value_at(time);
    let vr = [signal.variable.value_reference];
    match signal.variable.kind {
        BaseType::Real => instance.set_real(&vr, &[value]),
        BaseType::Integer | BaseType::Enumeration => {
            instance.set_integer(&vr, &[value.round() as i32])
        }
        BaseType::Boolean => instance.set_boolean(&vr, &[(value != 0.0) as i32]),
        BaseType::String => unreachable!("String inputs are refused when the system is read"),
    }
}

/// The largest mean time inside `fmi2DoStep` over the instances.
fn slowest_mean_step(instances: &[Mutex<Instance>]) -> Duration {
    instances
        .iter()
        .map(|i| {
            let (total, calls) = lock(i).do_step_statistics();
            total / calls.max(1) as u32
        })
        .max()
        .unwrap_or_default()
}

/// The default output directory for a system file: `<file stem>-results` next to it.
pub fn default_out_dir(system_file: &Path) -> PathBuf {
    let stem = system_file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "system".into());
    system_file.with_file_name(format!("{stem}-results"))
}
