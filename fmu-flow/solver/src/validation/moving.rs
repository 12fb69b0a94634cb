//! Moving bodies against frame changes that must not matter and against Stokes' oscillating
//! cylinder: a cylinder towed through still fluid against the fixed one in a stream, and the
//! in-line force on a cylinder oscillating in still fluid.

use crate::body::{Body, Shape};
use crate::collision::Relaxation;
use crate::lattice::Lattice;

const RELAXATION: Relaxation = Relaxation {
    tau: 0.56,
    smagorinsky: 0.0,
};

/// A periodic `nx` x `ny` box of fluid moving uniformly at `velocity` (lattice units).
pub fn uniform_box(nx: usize, ny: usize, velocity: (f64, f64)) -> Lattice {
    Lattice::filled(nx, ny, RELAXATION, |_, _| (1.0, velocity.0, velocity.1))
}

/// A circle of `radius` at `position` moving at `velocity` (lattice units).
pub fn circle(radius: f64, position: (f64, f64), velocity: (f64, f64)) -> Body {
    Body {
        velocity,
        ..Body::at(Shape::Circle { radius }, position)
    }
}

/// Steps `lattice` `steps` times, moving body 0 at its velocity, and returns its force
/// (x, y) after every step.
pub fn run_with_moving_body(lattice: &mut Lattice, steps: usize) -> Vec<(f64, f64)> {
    (0..steps)
        .map(|_| {
            lattice.step();
            let body = lattice.bodies[0].clone();
            let position = (
                body.position.0 + body.velocity.0,
                body.position.1 + body.velocity.1,
            );
            lattice.move_body(
                0,
                position,
                body.angle,
                body.velocity,
                body.angular_velocity,
            );
            (lattice.body_loads[0].0, lattice.body_loads[0].1)
        })
        .collect()
}

/// The Galilean check: mean drag of a cylinder (radius 5) held in a stream of 0.05 and of
/// the same cylinder towed at 0.05 through still fluid (lattice units, over steps 500-1500),
/// and the largest single-step difference between them relative to the mean drag (the kicks
/// of nodes being covered and uncovered).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GalileanResult {
    /// Mean drag on the fixed cylinder.
    pub fixed: f64,
    /// Mean drag on the towed cylinder.
    pub towed: f64,
    /// Largest single-step difference over the mean drag.
    pub worst_step: f64,
}

/// Runs the Galilean check (see [`GalileanResult`]).
pub fn towed_and_fixed() -> GalileanResult {
    let (nx, ny, speed, radius) = (300, 80, 0.05, 5.0);
    let mut fixed = uniform_box(nx, ny, (speed, 0.0));
    fixed.add_body(circle(radius, (150.0, 40.3), (0.0, 0.0)));
    let mut towed = uniform_box(nx, ny, (0.0, 0.0));
    towed.add_body(circle(radius, (220.0, 40.3), (-speed, 0.0)));
    let steps = 1500;
    let fixed_forces: Vec<f64> = (0..steps)
        .map(|_| {
            fixed.step();
            fixed.body_loads[0].0
        })
        .collect();
    let towed_forces: Vec<f64> = run_with_moving_body(&mut towed, steps)
        .into_iter()
        .map(|f| f.0)
        .collect();
    let mean = |forces: &[f64]| forces[500..].iter().sum::<f64>() / (steps - 500) as f64;
    let (fixed_mean, towed_mean) = (mean(&fixed_forces), mean(&towed_forces));
    let worst_step = fixed_forces[500..]
        .iter()
        .zip(&towed_forces[500..])
        .map(|(f, t)| (t - f).abs() / fixed_mean)
        .fold(0.0, f64::max);
    GalileanResult {
        fixed: fixed_mean,
        towed: towed_mean,
        worst_step,
    }
}

/// The added-mass coefficient a cylinder (radius 8) oscillating in still fluid (amplitude
/// 0.5 cells, period 1600 steps, tau 0.53) measures, and Stokes' for the same case.
pub fn oscillating_cylinder() -> (f64, f64) {
    // The Stokes layer sqrt(2 nu / w) is 2.3 cells: thinner layers are under-resolved (1.3
    // cells at tau 0.51 gives k' 5.6 % high).
    let (size, period, tau, radius, amplitude) = (200, 1600, 0.53, 8.0, 0.5);
    let omega = 2.0 * std::f64::consts::PI / period as f64;
    let nu = (tau - 0.5) / 3.0;
    let mut lattice = Lattice::new(
        size,
        size,
        Relaxation {
            tau,
            smagorinsky: 0.0,
        },
    );
    let centre = (size as f64 / 2.0 + 0.3, size as f64 / 2.0 + 0.2);
    lattice.add_body(circle(radius, centre, (0.0, 0.0)));
    // Starts gently over the first period, so no sound is struck.
    let offset = |t: f64| {
        let ramp = if t < period as f64 {
            0.5 * (1.0 - (std::f64::consts::PI * t / period as f64).cos())
        } else {
            1.0
        };
        amplitude * ramp * (omega * t).sin()
    };
    let steps = 4 * period;
    let force: Vec<f64> = (1..=steps)
        .map(|n| {
            lattice.step();
            let t = n as f64;
            let velocity = offset(t + 0.5) - offset(t - 0.5);
            lattice.move_body(
                0,
                (centre.0 + offset(t), centre.1),
                0.0,
                (velocity, 0.0),
                0.0,
            );
            lattice.body_loads[0].0
        })
        .collect();
    // force = -m k' a, a = -A w^2 sin(w t): the sine part is m k' A w^2.
    let added_mass = std::f64::consts::PI * radius * radius;
    let coefficient =
        sine_part(&force, omega, 2 * period) / (added_mass * amplitude * omega * omega);
    (
        coefficient,
        stokes_added_mass_coefficient(radius, omega, nu),
    )
}

/// Stokes' (1851) added-mass coefficient of a circular cylinder oscillating at `omega` in a
/// fluid of viscosity `nu`: the real part of `1 + 4 K1(l) / (l K0(l))`, `l = r sqrt(i w / nu)`.
pub fn stokes_added_mass_coefficient(radius: f64, omega: f64, nu: f64) -> f64 {
    let magnitude = radius * (omega / nu).sqrt();
    let angle = std::f64::consts::FRAC_PI_4;
    let lambda = (magnitude * angle.cos(), magnitude * angle.sin());
    let ratio = bessel_k1_over_k0(lambda);
    let norm = lambda.0 * lambda.0 + lambda.1 * lambda.1;
    let over_lambda = (lambda.0 / norm, -lambda.1 / norm);
    1.0 + 4.0 * (ratio.0 * over_lambda.0 - ratio.1 * over_lambda.1)
}

/// In-phase (with acceleration) part of `force` by projection on `sin(w t)` over whole
/// periods from step `start`.
fn sine_part(force: &[f64], omega: f64, start: usize) -> f64 {
    let sum: f64 = (start..force.len())
        .map(|n| force[n] * (omega * (n + 1) as f64).sin())
        .sum();
    2.0 * sum / (force.len() - start) as f64
}

/// `K1(z) / K0(z)` for complex `z` with `|z|` >= 5 (to about 1e-5), from the ratio of the two large-argument
/// asymptotic series (the common factor `sqrt(pi / 2z) e^-z` cancels). Complex numbers are
/// `(re, im)` pairs.
fn bessel_k1_over_k0(z: (f64, f64)) -> (f64, f64) {
    let divide = |a: (f64, f64), b: (f64, f64)| {
        let norm = b.0 * b.0 + b.1 * b.1;
        (
            (a.0 * b.0 + a.1 * b.1) / norm,
            (a.1 * b.0 - a.0 * b.1) / norm,
        )
    };
    let series = |order: f64| {
        let (mut sum, mut term) = ((1.0, 0.0), (1.0, 0.0));
        // Summed up to its smallest term, where an asymptotic series is most accurate.
        for k in 1..40 {
            let odd = (2 * k - 1) as f64;
            let factor = (4.0 * order * order - odd * odd) / (8.0 * k as f64);
            let next = divide((term.0 * factor, term.1 * factor), z);
            if next.0.hypot(next.1) > term.0.hypot(term.1) {
                break;
            }
            term = next;
            sum = (sum.0 + term.0, sum.1 + term.1);
        }
        sum
    };
    divide(series(1.0), series(0.0))
}
