//! The run's settings, from the environment: seconds per target, seed, hang limit, and where
//! to append each target's summary (which `cargo xtask fuzz` reads back).

use std::fmt;
use std::time::Duration;

use serde::{Deserialize, Serialize};

/// Seconds each target runs for (wall clock, after its setup).
pub const SECONDS_ENV: &str = "FUZZ_SECONDS";
/// The run's seed: decimal or `0x` hexadecimal.
pub const SEED_ENV: &str = "FUZZ_SEED";
/// Seconds one case may take before it counts as a hang.
pub const HANG_ENV: &str = "FUZZ_HANG_SECONDS";
/// A file each target appends its [`Summary`] to, as one JSON line.
pub const SUMMARY_ENV: &str = "FUZZ_SUMMARY";

/// Seconds per target of a plain `cargo test` (CI): short, so the whole crate's tests stay
/// under 30 s in a debug build on two cores.
pub const DEFAULT_SECONDS: f64 = 3.0;
/// The seed of a run that names none, so CI runs the same cases every time.
pub const DEFAULT_SEED: u64 = 27;
/// One case taking longer than this (s) is a hang: a case of this suite takes milliseconds,
/// the slowest (a package of several FMUs loaded in a debug build) well under a second.
pub const DEFAULT_HANG_SECONDS: f64 = 10.0;

/// Settings of one run.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Seconds per target (s).
    pub seconds: f64,
    /// The seed every case's generator derives from.
    pub seed: u64,
    /// How long one case may take (s).
    pub hang: f64,
}

impl Settings {
    /// The settings of the environment, with the defaults above for what it does not set.
    pub fn from_env() -> Result<Self, String> {
        let seconds = positive(SECONDS_ENV, DEFAULT_SECONDS)?;
        let hang = positive(HANG_ENV, DEFAULT_HANG_SECONDS)?;
        let seed = match std::env::var(SEED_ENV) {
            Err(_) => DEFAULT_SEED,
            Ok(text) => parse_seed(&text)
                .ok_or_else(|| format!("{SEED_ENV}={text} is not a decimal or 0x number"))?,
        };
        Ok(Self {
            seconds,
            seed,
            hang,
        })
    }

    /// The hang limit as a duration.
    pub fn hang_limit(&self) -> Duration {
        Duration::from_secs_f64(self.hang)
    }
}

fn positive(name: &str, default: f64) -> Result<f64, String> {
    match std::env::var(name) {
        Err(_) => Ok(default),
        Ok(text) => text
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|s| s.is_finite() && *s > 0.0 && *s < 1e6)
            .ok_or_else(|| format!("{name}={text} is not a positive number of seconds")),
    }
}

/// A seed in decimal or `0x` hexadecimal.
pub fn parse_seed(text: &str) -> Option<u64> {
    let text = text.trim();
    match text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        Some(hex) => u64::from_str_radix(hex, 16).ok(),
        None => text.parse().ok(),
    }
}

/// What one target's run did.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// The target's name.
    pub target: String,
    /// `fuzz` (generated cases) or `replay` (saved inputs).
    pub mode: String,
    /// Cases run.
    pub cases: u64,
    /// Cases the code under test accepted (the rest it refused with an error).
    pub accepted: u64,
    /// Wall-clock time of the cases, setup excluded (s).
    pub seconds: f64,
    /// Wall-clock time of the target's setup (s).
    pub setup_seconds: f64,
    /// The seed (fuzz mode).
    pub seed: u64,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {}: {} cases ({} accepted, {} refused) in {:.1} s, {:.0} cases/s (setup {:.1} s)",
            self.mode,
            self.target,
            self.cases,
            self.accepted,
            self.cases - self.accepted,
            self.seconds,
            self.cases as f64 / self.seconds.max(1e-9),
            self.setup_seconds
        )?;
        if self.mode == "fuzz" {
            write!(f, ", seed {} ({SEED_ENV}={})", self.seed, self.seed)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::parse_seed;

    #[test]
    fn seeds_read_in_decimal_and_hex() {
        assert_eq!(parse_seed("27"), Some(27));
        assert_eq!(parse_seed("0x1b"), Some(27));
        assert_eq!(parse_seed("x"), None);
    }
}
