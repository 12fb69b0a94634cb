//! An input driven by a CSV signal: the signal's rows and its value at any time, with
//! FMPy's `simulate_fmu` input semantics so the two can be compared. Before every
//! communication step from `t` (and at the start), the input gets the value at `t`: linear
//! between rows for continuous Reals, the last row at or before `t` for discrete Reals,
//! Integers and Booleans (as FMPy and fmusim hold them); before
//! the first row the first value, after the last the last; where a time repeats (a step),
//! the later row (the value after the step).

use std::path::PathBuf;

use fmi2::model_description::{BaseType, Variability};
use serde::Serialize;

use super::VariableRef;

/// One input's signal.
#[derive(Clone, Debug, Serialize)]
pub struct InputSignal {
    /// The CSV file.
    pub file: PathBuf,
    /// The input it drives.
    pub variable: VariableRef,
    /// Row times (s), not decreasing.
    #[serde(skip)]
    times: Vec<f64>,
    /// The value at each row time, in the input's unit (Integers and Booleans as numbers).
    #[serde(skip)]
    values: Vec<f64>,
}

impl InputSignal {
    /// The signal of `file` for `variable`, from at least one row: `times` (s, not
    /// decreasing) and one value per time.
    pub fn new(file: PathBuf, variable: VariableRef, times: Vec<f64>, values: Vec<f64>) -> Self {
        debug_assert!(!times.is_empty() && times.len() == values.len());
        Self {
            file,
            variable,
            times,
            values,
        }
    }

    /// Whether the value between rows is interpolated: a Real of continuous variability.
    fn interpolated(&self) -> bool {
        self.variable.kind == BaseType::Real && self.variable.variability == Variability::Continuous
    }

    /// The signal's value at `time` (s).
    pub fn value_at(&self, time: f64) -> f64 {
        let (times, values) = (&self.times, &self.values);
        // The first row after `time`: rows at `time` itself count as before it, so the
        // latest of repeated times wins.
        let after = times.partition_point(|&t| t <= time);
        if after == 0 {
            return values[0];
        }
        if after == times.len() || !self.interpolated() {
            return values[after - 1];
        }
        let (t0, t1, v0, v1) = (
            times[after - 1],
            times[after],
            values[after - 1],
            values[after],
        );
        if t1 == t0 {
            v1
        } else {
            v0 + (v1 - v0) * (time - t0) / (t1 - t0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(kind: BaseType, times: &[f64], values: &[f64]) -> InputSignal {
        signal_of(kind, Variability::Continuous, times, values)
    }

    fn signal_of(
        kind: BaseType,
        variability: Variability,
        times: &[f64],
        values: &[f64],
    ) -> InputSignal {
        let variable = VariableRef {
            instance: 0,
            path: "a.u".into(),
            value_reference: 0,
            kind,
            variability,
            unit: None,
        };
        InputSignal::new(PathBuf::new(), variable, times.to_vec(), values.to_vec())
    }

    #[test]
    fn reals_interpolate_hold_at_the_ends_and_take_the_value_after_a_step() {
        let s = signal(BaseType::Real, &[0.0, 1.0, 1.0, 2.0], &[0.0, 2.0, 5.0, 7.0]);
        assert_eq!(s.value_at(-1.0), 0.0);
        assert_eq!(s.value_at(0.5), 1.0);
        assert_eq!(s.value_at(1.0), 5.0);
        assert_eq!(s.value_at(1.5), 6.0);
        assert_eq!(s.value_at(3.0), 7.0);
    }

    #[test]
    fn integers_hold_the_last_row() {
        let s = signal(BaseType::Integer, &[0.0, 1.0], &[1.0, 2.0]);
        assert_eq!(s.value_at(0.99), 1.0);
        assert_eq!(s.value_at(1.0), 2.0);
    }

    #[test]
    fn discrete_reals_hold_the_last_row_as_fmpy_does() {
        let s = signal_of(
            BaseType::Real,
            Variability::Discrete,
            &[0.0, 1.0, 2.0],
            &[0.0, 2.0, 4.0],
        );
        assert_eq!(s.value_at(0.5), 0.0);
        assert_eq!(s.value_at(1.0), 2.0);
        assert_eq!(s.value_at(1.99), 2.0);
        assert_eq!(s.value_at(5.0), 4.0);
    }
}
