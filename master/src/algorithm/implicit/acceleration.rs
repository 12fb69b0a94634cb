//! The accelerations of the fixed-point iteration `x = H(x)` on the coupled inputs: from
//! the iterate `x` and the map's answer `H(x)`, the next iterate. Every scheme works in a
//! weighted norm (each input divided by its magnitude), so inputs in different units count
//! alike.

use super::least_squares::FilteredQr;
use crate::system::Acceleration;

/// An acceleration with its memory: of the current step (the last residual), and for
/// Aitken and IQN-ILS of earlier steps.
pub(super) enum Accelerator {
    /// `x + omega r`.
    Constant {
        /// omega.
        relaxation: f64,
    },
    /// Aitken's dynamic relaxation.
    Aitken {
        /// The first omega of the run, and the cap on every step's first.
        initial: f64,
        /// The current omega.
        omega: f64,
        /// The weighted residual of this iteration and of the previous one.
        residual: Vec<f64>,
        last: Vec<f64>,
        /// Whether `last` holds one of this step.
        has_last: bool,
    },
    /// IQN-ILS.
    IqnIls(Box<IqnIls>),
}

impl Accelerator {
    /// A fresh accelerator for `inputs` coupled inputs.
    pub fn new(acceleration: Acceleration, inputs: usize) -> Self {
        match acceleration {
            Acceleration::Constant { relaxation } => Accelerator::Constant { relaxation },
            Acceleration::Aitken { initial_relaxation } => Accelerator::Aitken {
                initial: initial_relaxation,
                omega: initial_relaxation,
                residual: vec![0.0; inputs],
                last: vec![0.0; inputs],
                has_last: false,
            },
            Acceleration::IqnIls {
                initial_relaxation,
                reuse,
                filter,
            } => Accelerator::IqnIls(Box::new(IqnIls::new(
                initial_relaxation,
                reuse,
                filter,
                inputs,
            ))),
        }
    }

    /// A new communication step begins: forget this step's iterates (IQN-ILS keeps the
    /// differences of the steps it reuses).
    pub fn start_step(&mut self) {
        match self {
            Accelerator::Constant { .. } => {}
            Accelerator::Aitken {
                initial,
                omega,
                has_last,
                ..
            } => {
                *has_last = false;
                // As preCICE does: the step's first omega is the last one, capped.
                *omega = omega.signum() * omega.abs().min(*initial);
            }
            Accelerator::IqnIls(iqn) => iqn.start_step(),
        }
    }

    /// Replaces `x` by the next iterate, from `mapped` = H(x) and `weights` (1 / the
    /// magnitude of each input).
    pub fn next(&mut self, x: &mut [f64], mapped: &[f64], weights: &[f64]) {
        match self {
            Accelerator::Constant { relaxation } => relax(x, mapped, *relaxation),
            Accelerator::Aitken {
                omega,
                residual,
                last,
                has_last,
                ..
            } => {
                for (((r, x), h), w) in residual.iter_mut().zip(x.iter()).zip(mapped).zip(weights) {
                    *r = (h - x) * w;
                }
                if *has_last {
                    // omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2
                    let (mut numerator, mut denominator) = (0.0, 0.0);
                    for (now, before) in residual.iter().zip(last.iter()) {
                        let change = now - before;
                        numerator += before * change;
                        denominator += change * change;
                    }
                    if denominator > 0.0 {
                        *omega = -*omega * numerator / denominator;
                    }
                }
                relax(x, mapped, *omega);
                std::mem::swap(residual, last);
                *has_last = true;
            }
            Accelerator::IqnIls(iqn) => iqn.next(x, mapped, weights),
        }
    }

    /// The step converged: IQN-ILS keeps its differences for the steps that reuse them.
    pub fn end_step(&mut self) {
        if let Accelerator::IqnIls(iqn) = self {
            iqn.end_step();
        }
    }
}

/// `x <- x + omega (mapped - x)`.
fn relax(x: &mut [f64], mapped: &[f64], omega: f64) {
    for (x, h) in x.iter_mut().zip(mapped) {
        *x += omega * (h - *x);
    }
}

/// At most this many differences are kept (preCICE's `max-used-iterations` default for
/// IQN-ILS, 100); with few coupled inputs the QR filter keeps far fewer.
const MAX_COLUMNS: usize = 100;

/// Interface quasi-Newton, inverse least-squares (Degroote, Bathe and Vierendeels 2009,
/// "Performance of a new partitioned procedure versus a monolithic procedure in
/// fluid-structure interaction", Computers & Structures 87). With the residual
/// `r = H(x) - x`, each iteration adds the differences `dr` (to `V`) and `dH` (to `W`) of
/// the last two iterates, solves `min |V a + r|` and takes `x = H(x) + W a`.
pub(super) struct IqnIls {
    /// The first iteration's relaxation while no difference is known.
    initial_relaxation: f64,
    /// Earlier steps whose differences stay.
    reuse: usize,
    /// QR2 filter limit.
    filter: f64,
    /// The differences, newest first: the columns of `V` and `W`.
    differences: Vec<Difference>,
    /// This iteration's residual (unweighted), then its negative weighted form.
    residual: Vec<f64>,
    weighted: Vec<f64>,
    /// The previous iterate of this step: its residual and `H(x)`, if there was one.
    last_residual: Vec<f64>,
    last_mapped: Vec<f64>,
    has_last: bool,
    /// The current step's number.
    step: u64,
    /// The least-squares solver, reused.
    qr: FilteredQr,
}

/// One column pair of IQN-ILS.
struct Difference {
    /// The step it came from.
    step: u64,
    /// The change of the residual (unweighted): a column of `V`.
    residual: Vec<f64>,
    /// The change of `H(x)`: the matching column of `W`.
    mapped: Vec<f64>,
}

impl IqnIls {
    fn new(initial_relaxation: f64, reuse: usize, filter: f64, inputs: usize) -> Self {
        Self {
            initial_relaxation,
            reuse,
            filter,
            differences: Vec::new(),
            residual: vec![0.0; inputs],
            weighted: vec![0.0; inputs],
            last_residual: vec![0.0; inputs],
            last_mapped: vec![0.0; inputs],
            has_last: false,
            step: 0,
            qr: FilteredQr::new(inputs),
        }
    }

    fn start_step(&mut self) {
        self.has_last = false;
    }

    fn end_step(&mut self) {
        self.step += 1;
        // Keep the differences of this step and of the `reuse` before it.
        let oldest = self.step.saturating_sub(self.reuse as u64 + 1);
        self.differences.retain(|d| d.step >= oldest);
    }

    fn next(&mut self, x: &mut [f64], mapped: &[f64], weights: &[f64]) {
        for ((r, h), x) in self.residual.iter_mut().zip(mapped).zip(x.iter()) {
            *r = h - x;
        }
        if self.has_last {
            let change =
                |now: &[f64], before: &[f64]| now.iter().zip(before).map(|(a, b)| a - b).collect();
            let difference = Difference {
                step: self.step,
                residual: change(&self.residual, &self.last_residual),
                mapped: change(mapped, &self.last_mapped),
            };
            self.differences.insert(0, difference);
            self.differences.truncate(MAX_COLUMNS);
        }
        self.last_residual.copy_from_slice(&self.residual);
        self.last_mapped.copy_from_slice(mapped);
        self.has_last = true;
        if self.differences.is_empty() {
            relax(x, mapped, self.initial_relaxation);
            return;
        }
        let columns = self.differences.iter().map(|d| &d.residual);
        let kept = self.qr.factor(columns, weights, self.filter);
        let mut flags = kept.iter();
        self.differences.retain(|_| *flags.next().unwrap_or(&true));
        for ((w, r), weight) in self.weighted.iter_mut().zip(&self.residual).zip(weights) {
            *w = -r * weight;
        }
        let alpha = self.qr.solve(&self.weighted);
        x.copy_from_slice(mapped);
        for (a, difference) in alpha.iter().zip(&self.differences) {
            for (x, d) in x.iter_mut().zip(&difference.mapped) {
                *x += a * d;
            }
        }
    }
}
