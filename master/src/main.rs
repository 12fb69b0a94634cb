//! The `cosim` command line: `info`, `check` and `run`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use master::import::Fmu;
use master::load::{Overrides, ParameterOverride};
use master::run::{Outcome, RunOptions, default_out_dir, run};
use master::system::{AlgorithmKind, System};

/// A headless FMI 2.0 Co-Simulation master.
#[derive(Parser)]
#[command(name = "cosim", version, about)]
struct Cli {
    /// Show the FMUs' debug messages (repeat for more).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show an FMU's model facts, capabilities and variables.
    Info {
        /// The .fmu file.
        fmu: PathBuf,
    },
    /// Write a system (TOML or SSP) as an SSP 1.0 package with its FMUs.
    ExportSsp {
        /// The system file.
        system: PathBuf,
        /// The .ssp file to write.
        out: PathBuf,
    },
    /// Parse and resolve a system file without running it, and print the resolved system.
    Check {
        /// The system file (TOML).
        system: PathBuf,
    },
    /// Run a system (TOML or SSP) and write results.csv and run.json.
    Run {
        /// The system file (TOML).
        system: PathBuf,
        /// Output directory (default: <system>-results next to the system file).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Stop time (s), overriding the file.
        #[arg(long)]
        stop_time: Option<f64>,
        /// Communication step (s), overriding the file.
        #[arg(long)]
        step: Option<f64>,
        /// Coupling algorithm, overriding the file.
        #[arg(long, value_parser = ["jacobi", "gauss-seidel"])]
        algorithm: Option<String>,
        /// Jacobi: step the FMUs one after the other on one thread.
        #[arg(long, conflicts_with = "parallel")]
        sequential: bool,
        /// Jacobi: step every FMU on its own thread, however short its steps.
        #[arg(long)]
        parallel: bool,
        /// Set a parameter or start value, replacing the file's (repeatable):
        /// `--set flow.resolution=0.025`, `--set car.brake_mode=abs`.
        #[arg(long = "set", value_name = "INSTANCE.VARIABLE=VALUE")]
        set: Vec<ParameterOverride>,
        /// Print nothing but the summary.
        #[arg(long)]
        quiet: bool,
        /// Load this shared library with global symbols before the FMUs (repeatable), for
        /// FMUs that expect it in the host process. libpython is found automatically for
        /// pythonfmu's FMUs.
        #[arg(long, value_name = "LIB")]
        preload: Vec<PathBuf>,
    },
}

/// Prints log records to stderr: warnings and errors always, FMU debug output with -v.
struct StderrLogger {
    level: log::LevelFilter,
}

impl log::Log for StderrLogger {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        metadata.level() <= self.level
    }
    fn log(&self, record: &log::Record) {
        if self.enabled(record.metadata()) {
            let level = match record.level() {
                log::Level::Error => "error",
                log::Level::Warn => "warning",
                log::Level::Info => "info",
                log::Level::Debug | log::Level::Trace => "debug",
            };
            eprintln!("{level}: {}", record.args());
        }
    }
    fn flush(&self) {}
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => log::LevelFilter::Warn,
        1 => log::LevelFilter::Info,
        _ => log::LevelFilter::Debug,
    };
    let logger = Box::leak(Box::new(StderrLogger { level }));
    if log::set_logger(logger).is_ok() {
        log::set_max_level(level);
    }
    match execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn execute(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info { fmu } => {
            let fmu = Fmu::load(&fmu)?;
            print!("{}", master::info::describe_fmu(&fmu));
        }
        Command::ExportSsp { system, out } => {
            let resolved = System::load(&system, &Overrides::default())?;
            master::ssp::export(&resolved, &out)?;
            println!("wrote {}", out.display());
        }
        Command::Check { system } => {
            let system = System::load(&system, &Overrides::default())?;
            print!("{}", master::info::describe_system(&system));
            println!("\nok: the system resolves");
        }
        Command::Run {
            system,
            out,
            stop_time,
            step,
            algorithm,
            sequential,
            parallel,
            set,
            quiet,
            preload,
        } => {
            for library in &preload {
                master::import::preload::load_global(library)?;
            }
            let overrides = Overrides {
                stop_time,
                step,
                algorithm: algorithm
                    .map(|a| a.parse::<AlgorithmKind>())
                    .transpose()
                    .map_err(anyhow::Error::msg)?,
                threads: match (sequential, parallel) {
                    (true, _) => Some(master::system::Threads::Never),
                    (_, true) => Some(master::system::Threads::Always),
                    _ => None,
                },
                parameters: set,
            };
            let resolved = System::load(&system, &overrides)?;
            let options = RunOptions {
                out_dir: out.unwrap_or_else(|| default_out_dir(&system)),
                progress: !quiet && std::io::stderr().is_terminal(),
                fmu_logging: cli.verbose > 1,
            };
            let summary = run(&resolved, &options)
                .with_context(|| format!("running {}", system.display()))?;
            let ending = match &summary.outcome {
                Outcome::Completed => format!("completed at t = {} s", summary.end_time),
                Outcome::Terminated { instance, at } => {
                    format!("ended by \"{instance}\" at t = {at} s")
                }
            };
            println!(
                "{}: {} steps of {} s with {:?}, {ending}, wall time {:.3} s",
                system.display(),
                summary.steps,
                resolved.step,
                resolved.algorithm,
                summary.wall_time.as_secs_f64()
            );
            for timing in &summary.timings {
                println!(
                    "  {:<16} {:>9} doStep calls, {:.3} s inside doStep",
                    timing.instance,
                    timing.calls,
                    timing.do_step.as_secs_f64()
                );
            }
            println!(
                "  results: {}\n  record:  {}",
                summary.csv.display(),
                summary.json.display()
            );
        }
    }
    Ok(())
}
