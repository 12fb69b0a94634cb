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
        /// The residual of the previous iteration of this step (weighted), if there was one.
        last: Option<Vec<f64>>,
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
                last: None,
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
                last,
            } => {
                *last = None;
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
            Accelerator::Aitken { omega, last, .. } => {
                let residual: Vec<f64> = x
                    .iter()
                    .zip(mapped)
                    .zip(weights)
                    .map(|((x, h), w)| (h - x) * w)
                    .collect();
                if let Some(previous) = last.as_ref() {
                    // omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2
                    let (mut numerator, mut denominator) = (0.0, 0.0);
                    for (now, before) in residual.iter().zip(previous) {
                        let change = now - before;
                        numerator += before * change;
                        denominator += change * change;
                    }
                    if denominator > 0.0 {
                        *omega = -*omega * numerator / denominator;
                    }
                }
                relax(x, mapped, *omega);
                *last = Some(residual);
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
    /// Differences of residuals (unweighted), newest first, with the step they came from.
    residual_changes: Vec<(u64, Vec<f64>)>,
    /// Differences of `H(x)`, matching `residual_changes`.
    mapped_changes: Vec<Vec<f64>>,
    /// The previous iterate of this step: its residual and `H(x)`.
    previous: Option<(Vec<f64>, Vec<f64>)>,
    /// The current step's number.
    step: u64,
    /// The least-squares solver, reused.
    qr: FilteredQr,
}

impl IqnIls {
    fn new(initial_relaxation: f64, reuse: usize, filter: f64, inputs: usize) -> Self {
        Self {
            initial_relaxation,
            reuse,
            filter,
            residual_changes: Vec::new(),
            mapped_changes: Vec::new(),
            previous: None,
            step: 0,
            qr: FilteredQr::new(inputs),
        }
    }

    fn start_step(&mut self) {
        self.previous = None;
    }

    fn end_step(&mut self) {
        self.step += 1;
        // Keep the differences of this step and of the `reuse` before it.
        let oldest = self.step.saturating_sub(self.reuse as u64 + 1);
        let keep: Vec<bool> = self
            .residual_changes
            .iter()
            .map(|(step, _)| *step >= oldest)
            .collect();
        retain_by(&mut self.residual_changes, &keep);
        retain_by(&mut self.mapped_changes, &keep);
    }

    fn next(&mut self, x: &mut [f64], mapped: &[f64], weights: &[f64]) {
        let residual: Vec<f64> = mapped.iter().zip(x.iter()).map(|(h, x)| h - x).collect();
        if let Some((last_residual, last_mapped)) = self.previous.take() {
            let dr = residual.iter().zip(&last_residual).map(|(a, b)| a - b);
            let dh = mapped.iter().zip(&last_mapped).map(|(a, b)| a - b);
            self.residual_changes.insert(0, (self.step, dr.collect()));
            self.mapped_changes.insert(0, dh.collect());
            self.residual_changes.truncate(MAX_COLUMNS);
            self.mapped_changes.truncate(MAX_COLUMNS);
        }
        self.previous = Some((residual.clone(), mapped.to_vec()));
        if self.residual_changes.is_empty() {
            relax(x, mapped, self.initial_relaxation);
            return;
        }
        let columns = self.residual_changes.iter().map(|(_, column)| column);
        let kept = self.qr.factor(columns, weights, self.filter);
        if !kept.iter().all(|k| *k) {
            retain_by(&mut self.residual_changes, &kept);
            retain_by(&mut self.mapped_changes, &kept);
        }
        let weighted: Vec<f64> = residual.iter().zip(weights).map(|(r, w)| -r * w).collect();
        let alpha = self.qr.solve(&weighted);
        x.copy_from_slice(mapped);
        for (a, column) in alpha.iter().zip(&self.mapped_changes) {
            for (x, d) in x.iter_mut().zip(column) {
                *x += a * d;
            }
        }
    }
}

/// Keeps the items whose `keep` flag is set.
fn retain_by<T>(items: &mut Vec<T>, keep: &[bool]) {
    let mut flags = keep.iter();
    items.retain(|_| *flags.next().unwrap_or(&true));
}
