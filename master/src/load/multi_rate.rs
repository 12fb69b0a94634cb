//! Resolving multi-rate steps: each `[[instance]]` `step` a whole multiple of the system's,
//! the run a whole number of every such step, and the combinations multi-rate does not
//! support refused.

use super::toml_file::SystemFile;
use crate::communication::communication_points;
use crate::system::{AlgorithmKind, InstanceSpec, SlowOutputs};

/// How close to a whole number a step ratio must be (relative).
const WHOLE: f64 = 1e-9;

/// Sets each instance's step ratio from its `step` in `parsed` against the system's `step`
/// (s) over the run from `start` to `stop` (s), and returns `slow_outputs` (defaulted to
/// hold) when some instance is slower, `None` otherwise. `(algorithm, retries)` are the
/// run's algorithm and whether it retries discarded steps, both of which it checks against.
pub(super) fn resolve_multi_rate(
    instances: &mut [InstanceSpec],
    parsed: &SystemFile,
    start: f64,
    stop: f64,
    step: f64,
    (algorithm, retries): (AlgorithmKind, bool),
) -> Result<Option<SlowOutputs>, String> {
    for (instance, file) in instances.iter_mut().zip(&parsed.instances) {
        let Some(own) = file.step else { continue };
        let ratio = own / step;
        let whole = ratio.round();
        if !(own.is_finite() && own > 0.0 && whole >= 1.0 && (ratio - whole).abs() <= WHOLE * ratio)
        {
            return Err(format!(
                "instance \"{}\": step = {own} s must be a whole multiple of the system's step = {step} s (it is {ratio} steps)",
                instance.name
            ));
        }
        if !communication_points(start, stop, own).whole_steps(WHOLE) {
            return Err(format!(
                "instance \"{}\": the run from {start} s to {stop} s is not a whole number of its {own} s steps",
                instance.name
            ));
        }
        instance.step_ratio = whole as u64;
    }
    let multi_rate = instances.iter().any(|i| i.step_ratio > 1);
    let slow_outputs = match (&parsed.slow_outputs, multi_rate) {
        (Some(_), false) => {
            return Err(
                "slow_outputs applies when an [[instance]] has a step longer than the system's"
                    .into(),
            );
        }
        (_, false) => return Ok(None),
        (Some(text), true) => text.parse::<SlowOutputs>()?,
        (None, true) => SlowOutputs::Hold,
    };
    if algorithm == AlgorithmKind::Implicit {
        return Err(
            "instances on their own steps (multi-rate) run with jacobi or gauss-seidel, not implicit"
                .into(),
        );
    }
    if retries {
        return Err(
            "min_step (retrying discarded steps) and instances on their own steps (multi-rate) do not combine"
                .into(),
        );
    }
    if !communication_points(start, stop, step).whole_steps(WHOLE) {
        return Err(format!(
            "with instances on their own steps, the run from {start} s to {stop} s must be a whole number of the system's {step} s steps"
        ));
    }
    Ok(Some(slow_outputs))
}
