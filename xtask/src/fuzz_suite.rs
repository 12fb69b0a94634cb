//! `cargo xtask fuzz [--seconds N] [--seed S]`: the fuzz suite (`tests/fuzz`) in release,
//! N seconds per target (60 by default), then its kept regressions; prints each target's
//! cases and time. The loader targets load the product FMUs of
//! `fuzz::fmus::PRODUCT_FMUS`, so those are packaged first.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use fuzz::settings::{SECONDS_ENV, SEED_ENV, SUMMARY_ENV, Summary, parse_seed};

use crate::{FmuCrate, PRODUCT_FMUS, cargo, package, run};

/// Seconds per target when `--seconds` is not given.
const DEFAULT_SECONDS: f64 = 60.0;

const USAGE: &str = "usage: cargo xtask fuzz [--seconds N] [--seed S]";

/// Runs the fuzz suite for `args`' seconds per target and prints what each target did.
pub fn fuzz(root: &Path, args: &[String]) -> Result<()> {
    let mut seconds = DEFAULT_SECONDS;
    let mut seed = None;
    let mut rest = args.iter();
    while let Some(flag) = rest.next() {
        let value = rest
            .next()
            .with_context(|| format!("{flag} needs a value\n{USAGE}"))?;
        match flag.as_str() {
            "--seconds" => {
                seconds = value
                    .parse::<f64>()
                    .ok()
                    .filter(|s| s.is_finite() && *s > 0.0)
                    .with_context(|| {
                        format!("--seconds {value}: not a positive number\n{USAGE}")
                    })?;
            }
            "--seed" => {
                seed = Some(parse_seed(value).with_context(|| {
                    format!("--seed {value}: not a decimal or 0x number\n{USAGE}")
                })?);
            }
            other => bail!("unknown option {other}\n{USAGE}"),
        }
    }
    let start = Instant::now();
    let pool: Vec<FmuCrate> = PRODUCT_FMUS
        .iter()
        .filter(|f| fuzz::fmus::PRODUCT_FMUS.contains(&f.model_identifier))
        .map(|f| FmuCrate { ..*f })
        .collect();
    package::build_and_package(root, &pool, "fmu")?;
    let target_dir = package::target_dir(root);
    std::fs::create_dir_all(&target_dir)?;
    let summary_file = target_dir.join("fuzz-summary.jsonl");
    let _ = std::fs::remove_file(&summary_file);
    let seconds_text = seconds.to_string();
    let seed_text = seed.map(|s| s.to_string());
    let summary_text = summary_file.to_string_lossy().into_owned();
    let mut envs = vec![
        (SECONDS_ENV, seconds_text.as_str()),
        (SUMMARY_ENV, summary_text.as_str()),
    ];
    if let Some(seed) = &seed_text {
        envs.push((SEED_ENV, seed.as_str()));
    }
    // One target at a time, so each has the machine's cores to itself.
    let outcome = run(
        root,
        &cargo(),
        &[
            "test",
            "--release",
            "--no-fail-fast",
            "-p",
            "fuzz",
            "--test",
            "fuzz",
            "--test",
            "regressions",
            "--",
            "--test-threads=1",
        ],
        &envs,
    );
    let summaries: Vec<Summary> = std::fs::read_to_string(&summary_file)
        .unwrap_or_default()
        .lines()
        .filter_map(|line| serde_json::from_str(line).ok())
        .collect();
    println!("\nfuzz suite, {seconds} s per target (release):");
    println!(
        "  {:<8} {:<18} {:>9} {:>9} {:>9} {:>9}",
        "mode", "target", "cases", "accepted", "seconds", "cases/s"
    );
    for s in &summaries {
        println!(
            "  {:<8} {:<18} {:>9} {:>9} {:>9.1} {:>9.0}",
            s.mode,
            s.target,
            s.cases,
            s.accepted,
            s.seconds,
            s.cases as f64 / s.seconds.max(1e-9)
        );
    }
    let fuzzed: Vec<&Summary> = summaries.iter().filter(|s| s.mode == "fuzz").collect();
    println!(
        "  {} generated cases in {:.1} s of fuzzing (seed {}); {:.0} s wall clock with builds and setup",
        fuzzed.iter().map(|s| s.cases).sum::<u64>(),
        fuzzed.iter().map(|s| s.seconds).sum::<f64>(),
        fuzzed.first().map_or("-".into(), |s| s.seed.to_string()),
        start.elapsed().as_secs_f64()
    );
    if outcome.is_err() {
        println!(
            "  a target that found a failure has no line here: its report and saved input are above"
        );
    }
    outcome
}
