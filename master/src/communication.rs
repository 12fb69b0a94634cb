//! The communication points of a run: the times (s) at which the master exchanges values
//! between the FMUs, `start + n h`, ending exactly at the stop time.
//!
//! Every time is computed from its index, never by adding `h` once more, so rounding does
//! not accumulate over a long run: `0.1` added to itself eight times is
//! `0.7999999999999999`, the eighth point of a 0.1 s grid is `8 × 0.1 = 0.8`.

/// The communication steps from `start` to `stop` (s) with step `step` (s), as
/// `(time, step)` pairs: `time = start + n step`, and the last step ends exactly at `stop`
/// (a shorter last step when the interval is not a whole number of steps).
pub fn communication_points(start: f64, stop: f64, step: f64) -> CommunicationPoints {
    let whole = ((stop - start) / step * (1.0 + 1e-12)).floor() as u64;
    let last_full = start + whole as f64 * step;
    let extra = stop - last_full > 1e-9 * step;
    CommunicationPoints {
        start,
        stop,
        step,
        whole,
        extra,
        next: 0,
    }
}

/// The iterator of [`communication_points`]: `(time, step)` in s, in order.
#[derive(Clone, Debug)]
pub struct CommunicationPoints {
    /// Start time (s).
    start: f64,
    /// Stop time (s).
    stop: f64,
    /// Nominal step (s).
    step: f64,
    /// Number of whole steps that fit.
    whole: u64,
    /// Whether a shorter step follows the whole ones.
    extra: bool,
    /// Index of the next step.
    next: u64,
}

impl Iterator for CommunicationPoints {
    type Item = (f64, f64);

    fn next(&mut self) -> Option<(f64, f64)> {
        let n = self.next;
        let at = |n: u64| self.start + n as f64 * self.step;
        let point = if n < self.whole {
            let end = if n + 1 == self.whole && !self.extra {
                self.stop
            } else {
                at(n + 1)
            };
            (at(n), end - at(n))
        } else if n == self.whole && self.extra {
            (at(n), self.stop - at(n))
        } else {
            return None;
        };
        self.next += 1;
        Some(point)
    }
}

#[cfg(test)]
mod tests {
    use super::communication_points;

    #[test]
    fn communication_points_end_exactly_at_the_stop_time() {
        let points: Vec<_> = communication_points(0.0, 1.0, 0.1).collect();
        assert_eq!(points.len(), 10);
        let (t, h) = points[9];
        assert_eq!(t + h, 1.0);
        let points: Vec<_> = communication_points(0.0, 1.05, 0.1).collect();
        assert_eq!(points.len(), 11);
        let (t, h) = points[10];
        assert!((h - 0.05).abs() < 1e-12 && t + h == 1.05, "{t} {h}");
    }

    #[test]
    fn times_are_start_plus_n_steps_not_a_running_sum() {
        let points: Vec<_> = communication_points(0.0, 1.0, 0.1).collect();
        // Where a running sum drifts from `n h`, the points keep `n h`.
        let summed = |n: usize| (0..n).fold(0.0, |t, _| t + 0.1);
        assert_eq!(summed(8), 0.7999999999999999);
        assert_eq!(points[8].0, 0.8);
        assert_eq!(summed(9), 0.8999999999999999);
        assert_eq!(points[9].0, 0.9);
        // Every step ends on the next point, so the recorded times `t + h` are the grid too.
        for pair in points.windows(2) {
            assert_eq!(pair[0].0 + pair[0].1, pair[1].0);
        }
    }
}
