//! What the profiling examples (`car_profile`, `uniform_profile`, `refined_profile`) share:
//! their positional arguments.

use anyhow::{Context, Result};

/// Positional argument `index` of `args` as a positive whole number, or `default` when it is
/// not given; the error names `what` and the text.
pub fn count(args: &[String], index: usize, default: usize, what: &str) -> Result<usize> {
    match args.get(index) {
        None => Ok(default),
        Some(text) => text
            .parse::<usize>()
            .ok()
            .filter(|&n| n > 0)
            .with_context(|| format!("{what} must be a positive whole number, not {text}")),
    }
}
