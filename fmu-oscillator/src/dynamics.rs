//! Exact step propagation of a single-degree-of-freedom mass-spring-damper
//!
//! ```text
//!     m x'' + c x' + k x = F,        F constant over the step (zero-order hold)
//! ```
//!
//! over one communication step of length `h`. "Exact" means exact up to floating-point
//! rounding: whatever error shows up later in a coupled co-simulation is coupling error, not
//! integration error.
//!
//! # Formulation
//!
//! With `alpha = c/(2m)` (1/s), `w0sq = k/m` (1/s^2) and `g = (F - k x0)/m` (m/s^2), the first
//! order system `y' = A y + b`, `A = [[0, 1], [-w0sq, -2 alpha]]`, `b = [0, F/m]`, is solved in
//! increment form
//!
//! ```text
//!     x1 = x0 + ( M12 v0 + P g )
//!     v1 = v0 + ( M12 g  - K v0 )
//! ```
//!
//! where `M12 = h D1`, `P = h^2 D2`, `K = 1 - M22 = 2 alpha h D1 + w0sq h^2 D2`, and
//! `D1 = exp[mu1, mu2]`, `D2 = exp[0, mu1, mu2]` are divided differences of the exponential at
//! the scaled eigenvalues `mu1,2 = (-alpha +- sqrt(alpha^2 - w0sq)) h` of `A h`. `M12` and
//! `M22` are entries of `exp(A h)`, and `P` is the position response to a unit acceleration.
//!
//! Why this form:
//! * `D1` and `D2` are entire, symmetric functions of the two eigenvalues, so they depend only
//!   on the real numbers `mu1 + mu2 = -2 alpha h` and `mu1 mu2 = w0sq h^2`. There is no
//!   branch that gets ill-conditioned at the critical-damping boundary, at `c = 0` or at
//!   `k = 0`. No formula divides by `r1 - r2` or by the damped frequency except through
//!   `expm1(x)/x` or `sin(x)/x`, which are accurate to about one ulp for every `x`.
//! * The force enters through `g` instead of a shift to the static equilibrium `F/k`, so
//!   nothing cancels for very soft springs (`k -> 0` gives the free-mass solution
//!   continuously), and the free mass (`k = 0`, with or without damping) needs no special
//!   case.
//! * Only the increments carry coefficient errors. Those errors are relative to the
//!   increment, not to the state, and this is what lets energy be conserved over long runs
//!   (see the tests).
//! * Large `alpha h` cannot overflow, because every exponential that is evaluated has an
//!   argument `<= 0`. The only squares formed are `alpha^2` and `w0sq h^2`. They are finite
//!   for any physically meaningful input (`alpha < 1e154` 1/s).

/// Physical parameters of the mass-spring-damper `m x'' + c x' + k x = F`.
///
/// `mass` is `m` in kg, `stiffness` is `k` in N/m and `damping` is `c` in N s/m. Call
/// [`OscillatorParameters::validate`] before use, because [`propagate`] assumes valid values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OscillatorParameters {
    /// Mass `m` in kg. Must be finite and > 0.
    pub mass: f64,
    /// Spring stiffness `k` in N/m. Must be finite and >= 0 (0 gives a free mass).
    pub stiffness: f64,
    /// Viscous damping coefficient `c` in N s/m. Must be finite and >= 0 (0 is undamped).
    pub damping: f64,
}

/// Kinematic state of the oscillator: position in m and velocity in m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OscillatorState {
    /// Position `x` in m, measured from where the spring is unstretched.
    pub position: f64,
    /// Velocity `v = dx/dt` in m/s.
    pub velocity: f64,
}

impl OscillatorParameters {
    /// The FMU's start values: 1 kg on a 1 N/m spring, undamped (1 rad/s).
    pub const DEFAULT: Self = Self {
        mass: 1.0,
        stiffness: 1.0,
        damping: 0.0,
    };
    /// The mass must be greater than this (kg): the FMU declares it as its `m`'s min.
    pub const MASS_ABOVE: f64 = 0.0;
    /// The smallest stiffness (N/m): 0 is a free mass. The FMU's `k` min.
    pub const STIFFNESS_MIN: f64 = 0.0;
    /// The smallest damping (N s/m): 0 is undamped. The FMU's `c` min.
    pub const DAMPING_MIN: f64 = 0.0;

    /// Checks that the parameters describe a physical oscillator: mass (kg) finite and > 0,
    /// stiffness (N/m) finite and >= 0, damping (N s/m) finite and >= 0.
    ///
    /// Returns `Err` with a human-readable message that names the first offending parameter
    /// and its value, e.g. `"mass m = -1 kg must be > 0"`. The FMU can pass this message on
    /// to the importer's logger.
    ///
    /// # Errors
    ///
    /// Returns `Err(message)` if a parameter is NaN, infinite or out of range.
    pub fn validate(&self) -> Result<(), String> {
        let m = self.mass;
        let k = self.stiffness;
        let c = self.damping;
        if !m.is_finite() {
            return Err(format!("mass m = {m} kg must be finite"));
        }
        if m <= Self::MASS_ABOVE {
            return Err(format!("mass m = {m} kg must be > {}", Self::MASS_ABOVE));
        }
        if !k.is_finite() {
            return Err(format!("stiffness k = {k} N/m must be finite"));
        }
        if k < Self::STIFFNESS_MIN {
            return Err(format!(
                "stiffness k = {k} N/m must be >= {}",
                Self::STIFFNESS_MIN
            ));
        }
        if !c.is_finite() {
            return Err(format!("damping c = {c} N s/m must be finite"));
        }
        if c < Self::DAMPING_MIN {
            return Err(format!(
                "damping c = {c} N s/m must be >= {}",
                Self::DAMPING_MIN
            ));
        }
        Ok(())
    }

    /// Acceleration `(F - c v - k x) / m` in m/s^2 for the given state and external force
    /// `force` (N). The FMU uses it to expose the derivative output.
    #[must_use]
    pub fn acceleration(&self, state: OscillatorState, force: f64) -> f64 {
        (force - self.damping * state.velocity - self.stiffness * state.position) / self.mass
    }
}

/// Returns the exact state after time `h` (s) when starting from `state` under the constant
/// external force `force` (N), which is held over the whole step.
///
/// The result is exact up to a few ulps of rounding in every regime: under-, critically and
/// over-damped, undamped (`c = 0`), free mass (`k = 0`), and parameters arbitrarily close to
/// critical damping. When one step spans many periods, the phase `w_d h` carries an error of
/// about one ulp, as it would in any double-precision evaluation. `h = 0` returns `state` unchanged. The function allocates nothing and
/// cannot panic. `params` must satisfy [`OscillatorParameters::validate`], and `h` must be
/// finite and >= 0. For other inputs the result is unspecified (it may be NaN).
#[must_use]
pub fn propagate(
    params: &OscillatorParameters,
    state: OscillatorState,
    force: f64,
    h: f64,
) -> OscillatorState {
    if h == 0.0 {
        return state;
    }
    Propagator::new(params, h).step(state, force)
}

/// The coefficients of exact steps of length `h` (s) for one parameter set, computed once:
/// a fixed-step co-simulation reuses them every step instead of re-evaluating the
/// exponentials. [`Propagator::step`] gives bit for bit what [`propagate`] gives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Propagator {
    params: OscillatorParameters,
    h: f64,
    coef: StepCoefficients,
}

impl Propagator {
    /// Coefficients for `params` (valid, see [`OscillatorParameters::validate`]) and a step
    /// `h` > 0 (s).
    #[must_use]
    pub fn new(params: &OscillatorParameters, h: f64) -> Self {
        let m = params.mass;
        let alpha = params.damping / (2.0 * m); // 1/s
        let w0sq = params.stiffness / m; // 1/s^2
        Self {
            params: *params,
            h,
            coef: StepCoefficients::new(alpha, w0sq, h),
        }
    }

    /// Whether these coefficients are the ones for `params` and `h`.
    #[must_use]
    pub fn is_for(&self, params: &OscillatorParameters, h: f64) -> bool {
        self.params == *params && self.h.to_bits() == h.to_bits()
    }

    /// The exact state one step later from `state` under the constant `force` (N).
    #[must_use]
    pub fn step(&self, state: OscillatorState, force: f64) -> OscillatorState {
        let (m, k, coef) = (self.params.mass, self.params.stiffness, &self.coef);
        let x0 = state.position;
        let v0 = state.velocity;
        // Acceleration without the damping term, m/s^2. Keeping -c v out of it avoids cancelling
        // against the 2 alpha h D1 v0 part of K for strongly damped systems.
        let g = (force - k * x0) / m;
        let dx = coef.m12 * v0 + coef.p * g;
        let dv = coef.m12 * g - coef.k * v0;
        OscillatorState {
            position: x0 + dx,
            velocity: v0 + dv,
        }
    }
}

impl Propagator {
    /// The exact state one step later from `state` under the force `force + slope * s` (N,
    /// with `slope` in N/s and `s` the time since the step's start): a first-order hold
    /// of the input. With `slope = 0` it gives bit for bit what [`Propagator::step`] gives.
    #[must_use]
    pub fn step_ramp(&self, state: OscillatorState, force: f64, slope: f64) -> OscillatorState {
        let held = self.step(state, force);
        if slope == 0.0 {
            return held;
        }
        // The ramp's response from rest, by linearity: its velocity is the response to the
        // constant acceleration g1 = slope / m, so it gains P g1, and its position R g1.
        let g1 = slope / self.params.mass;
        OscillatorState {
            position: held.position + self.coef.r * g1,
            velocity: held.velocity + self.coef.p * g1,
        }
    }
}

/// Coefficients of one exact step (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
struct StepCoefficients {
    /// `M12 = h D1`, the (1,2) entry of `exp(A h)`, in s.
    m12: f64,
    /// `P = h^2 D2`, position gained per unit of acceleration `g`, in s^2.
    p: f64,
    /// `K = 1 - M22 = 2 alpha h D1 + w0sq h^2 D2`, dimensionless.
    k: f64,
    /// `R = h^3 D3`, `D3 = exp[0, 0, mu1, mu2]`: position gained per unit of jerk `g1`
    /// (the force's slope over m), in s^3.
    r: f64,
}

/// Above this modulus of the largest scaled eigenvalue, `D2` comes from closed forms.
/// At or below it, `D2` comes from its Taylor series.
/// Near 1 both ways lose at most about two bits, and away from 1 they lose less.
const SERIES_RADIUS: f64 = 1.0;

/// Number of Taylor terms for `D2` when the scaled eigenvalues are at most
/// `SERIES_RADIUS = 1` in modulus. The truncation error is below `(N+1)/(N+2)! ~ 1e-24`,
/// while `D2 >= 0.26` there.
const SERIES_TERMS: usize = 22;

impl StepCoefficients {
    /// `alpha = c/(2m)` in 1/s, `w0sq = k/m` in 1/s^2, `h` in s, with `alpha, w0sq, h >= 0`.
    fn new(alpha: f64, w0sq: f64, h: f64) -> Self {
        // mu1 + mu2 = -2 alpha h and mu1 mu2 = w0sq h^2.
        let ah = alpha * h;
        let wh = w0sq.sqrt() * h;
        // disc = alpha^2 - w0sq in 1/s^2, rounded once (fused multiply-add). Near critical
        // damping this is as accurate as the rounded inputs allow, and for light damping it
        // keeps the phase s = sqrt(-disc) h accurate when a step spans many periods.
        let disc = alpha.mul_add(alpha, -w0sq);

        let d1; // D1 = exp[mu1, mu2]
        let p; // P = h^2 D2, s^2
        let q; // Q = w0sq h^2 D2 = 1 - M11
        let cubic; // R = h^3 D3, s^3
        if disc >= 0.0 {
            // Real eigenvalues mu1 = -ah + r (slow) and mu2 = -ah - r (fast), both <= 0.
            let r = disc.sqrt() * h;
            // sum = -mu2 = max |mu|. Vieta's mu1 = mu1 mu2 / mu2 avoids the cancellation in
            // -ah + r when ah >> wh (strong over-damping).
            let sum = ah + r;
            let mu1 = if wh == 0.0 { 0.0 } else { -(wh * (wh / sum)) };
            // D1 = (e^mu1 - e^mu2) / (mu1 - mu2) = e^mu1 (1 - e^(-2r)) / (2r).
            d1 = mu1.exp() * exprel(-2.0 * r);
            let (d2, d3) = if sum <= SERIES_RADIUS {
                series(-2.0 * ah, w0sq * h * h)
            } else {
                // D2 = (exp[0, mu1] - exp[mu1, mu2]) / (0 - mu2). Here |mu2| > 1 and
                // |mu2| D2 >= ~0.26 while both terms are <= 1, so little precision is lost.
                let d2 = (exprel(mu1) - d1) / sum;
                // D3 = (exp[0, 0, mu1] - exp[0, mu1, mu2]) / (0 - mu2), likewise.
                (d2, (exprel2(mu1) - d2) / sum)
            };
            p = h * (h * d2);
            q = w0sq * p;
            cubic = h * (h * (h * d3));
        } else {
            // Complex pair mu = -ah +- i s with s = sqrt(w0sq - alpha^2) h > 0, |mu| = w0 h.
            let s = (-disc).sqrt() * h;
            let e = (-ah).exp();
            let sinc_s = sinc(s);
            // D1 = e^(-ah) sin(s) / s.
            d1 = e * sinc_s;
            if wh <= SERIES_RADIUS {
                let (d2, d3) = series(-2.0 * ah, w0sq * h * h);
                p = h * (h * d2);
                q = w0sq * p;
                cubic = h * (h * (h * d3));
            } else {
                // 1 - M11 = 1 - e^(-ah) (cos s + ah sin(s)/s), written with expm1 and
                // 2 sin^2(s/2) so that no term has the form 1 - (something close to 1).
                let half = (0.5 * s).sin();
                q = -(-ah).exp_m1() + e * (2.0 * half * half) - e * ah * sinc_s;
                p = q / w0sq; // w0sq > 0 here because wh > 1
                // From the equation of motion of the ramp's response at the step's end,
                // m R'' + c R' + k R = m h with R' = P and R'' = M12: with wh > 1 the
                // terms cancel by at most a factor 6 / wh^2 < 6.
                cubic = (h - h * d1 - 2.0 * alpha * p) / w0sq;
            }
        }
        StepCoefficients {
            m12: h * d1,
            p,
            k: 2.0 * ah * d1 + q,
            r: cubic,
        }
    }
}

/// `expm1(x)/x`, the first divided difference of `exp` at 0 and `x` (value 1 at `x = 0`).
/// Accurate to about one ulp for all `x`, because `expm1` is.
fn exprel(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.exp_m1() / x }
}

/// `sin(x)/x` (value 1 at `x = 0`). Accurate to about one ulp for all `x`.
fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// `(e^x - 1 - x) / x^2`, the divided difference `exp[0, 0, x]` (value 1/2 at `x = 0`):
/// its Taylor series for `|x| <= 1`, where the closed form would cancel, the closed form
/// beyond (which then loses at most a few bits).
fn exprel2(x: f64) -> f64 {
    if x.abs() <= 1.0 {
        // sum_n x^n / (n+2)!, nested from the 20th term (truncation < 1e-20).
        (0..20)
            .rev()
            .fold(0.0, |acc, n| (1.0 + x * acc) / (n as f64 + 2.0))
    } else {
        (x.exp_m1() - x) / (x * x)
    }
}

/// Taylor series of `D2 = exp[0, mu1, mu2] = sum_n h_n / (n+2)!` and
/// `D3 = exp[0, 0, mu1, mu2] = sum_n h_n / (n+3)!` for the eigenvalue pair with
/// `sigma = mu1 + mu2` and `pi = mu1 mu2`, valid for `|mu1|, |mu2| <= 1`.
///
/// `h_n = sum_{i+j=n} mu1^i mu2^j` are the complete homogeneous symmetric polynomials (the
/// zeros add nothing to them). They follow the real recurrence
/// `h_n = sigma h_{n-1} - pi h_{n-2}`, so complex eigenvalues need no complex arithmetic.
/// Each sum is evaluated backwards in nested form, small terms first.
fn series(sigma: f64, pi: f64) -> (f64, f64) {
    let mut hs = [0.0_f64; SERIES_TERMS];
    hs[0] = 1.0;
    hs[1] = sigma;
    for n in 2..SERIES_TERMS {
        hs[n] = sigma * hs[n - 1] - pi * hs[n - 2];
    }
    // sum_n hs[n] k! / (n+k)! = (1/k)(hs[0] + (1/(k+1))(hs[1] + (1/(k+2))(hs[2] + ...)))
    let nested = |k: f64| {
        hs.iter()
            .enumerate()
            .rev()
            .fold(0.0, |acc, (n, &hn)| (hn + acc) / (n as f64 + k))
    };
    // 2! = 2 and 3! = 2 * 3.
    (nested(2.0), nested(3.0) / 2.0)
}

#[cfg(test)]
mod tests {
    //! Tests against classical textbook solutions evaluated directly at absolute time `t`.
    //! The reference never uses `propagate` or its divided-difference formulas.
    //!
    //! Error measure ("relative error"): for a trajectory sampled at t = 0, h, 2h, ..., N h,
    //! `scale_x = max_n |x_ref(t_n)|` and `scale_v = max_n |v_ref(t_n)|`. The relative error is
    //! `max_n |x(t_n) - x_ref(t_n)| / scale_x` (and likewise for v). It is checked at EVERY
    //! step against `TOL = 1e-12`.

    use super::*;
    use std::f64::consts::PI;

    const TOL: f64 = 1e-12;
    const FORCED: f64 = 2.5; // N
    /// Step sizes: 0.01 s and 0.005 s as in the study, 0.0137 s (not a binary fraction),
    /// and 0.37 s, which exercises the closed-form (large |mu|) branches.
    const STEPS: [f64; 4] = [0.01, 0.005, 0.0137, 0.37];
    const T_END: f64 = 10.0; // s

    fn params(mass: f64, stiffness: f64, damping: f64) -> OscillatorParameters {
        OscillatorParameters {
            mass,
            stiffness,
            damping,
        }
    }

    fn one_hz() -> (f64, f64) {
        (1.0, 4.0 * PI * PI)
    }

    fn beam() -> (f64, f64, f64) {
        (0.344, 85.0, 6.0)
    }

    /// Which textbook solution to use as the reference.
    #[derive(Clone, Copy, Debug)]
    enum Reference {
        /// x = x_eq + e^{-zeta w0 t}(A cos(wd t) + B sin(wd t)).
        Underdamped,
        /// x = x_eq + A cos(w0 t) + B sin(w0 t).
        Undamped,
        /// x = x_eq + (A + B t) e^{-w0 t}.
        Critical,
        /// x = x_eq + C1 e^{r1 t} + C2 e^{r2 t}, with real roots r1 > r2 (the small root comes
        /// from Vieta's formula, so it does not cancel).
        OverdampedExp,
        /// x = x_eq + e^{-alpha t}(A cosh(q t) + B sinh(q t)). This is the hyperbolic textbook
        /// form, well conditioned when q -> 0 (it has no C1 ~ -C2 cancellation).
        OverdampedHyperbolic,
        /// k = 0: x = x0 + v0 t + F t^2/(2m), or with damping
        /// v = v_inf + (v0 - v_inf) e^{-c t/m}, v_inf = F/c.
        FreeMass,
    }

    /// Textbook analytic solution (position m, velocity m/s) at absolute time t (s).
    fn reference(
        kind: Reference,
        p: &OscillatorParameters,
        x0: f64,
        v0: f64,
        f: f64,
        t: f64,
    ) -> (f64, f64) {
        let (m, k, c) = (p.mass, p.stiffness, p.damping);
        match kind {
            Reference::FreeMass => {
                assert_eq!(k, 0.0);
                if c == 0.0 {
                    (x0 + v0 * t + f * t * t / (2.0 * m), v0 + f * t / m)
                } else {
                    let v_inf = f / c;
                    let tau = m / c;
                    let one_minus_exp = -(-t / tau).exp_m1(); // 1 - e^{-t/tau}
                    (
                        x0 + v_inf * t + (v0 - v_inf) * tau * one_minus_exp,
                        v_inf + (v0 - v_inf) * (-t / tau).exp(),
                    )
                }
            }
            _ => {
                let x_eq = f / k;
                let a0 = x0 - x_eq;
                let w0 = (k / m).sqrt();
                let alpha = c / (2.0 * m); // = zeta w0
                match kind {
                    Reference::Undamped => {
                        assert_eq!(c, 0.0);
                        let b = v0 / w0;
                        let (sn, cs) = (w0 * t).sin_cos();
                        (x_eq + a0 * cs + b * sn, -a0 * w0 * sn + b * w0 * cs)
                    }
                    Reference::Underdamped => {
                        let wd = (k / m - alpha * alpha).sqrt();
                        assert!(wd > 0.0);
                        let b = (v0 + alpha * a0) / wd;
                        let (sn, cs) = (wd * t).sin_cos();
                        let e = (-alpha * t).exp();
                        (
                            x_eq + e * (a0 * cs + b * sn),
                            e * ((b * wd - alpha * a0) * cs - (a0 * wd + alpha * b) * sn),
                        )
                    }
                    Reference::Critical => {
                        let lam = alpha; // = w0 at critical damping
                        let b = v0 + lam * a0;
                        let e = (-lam * t).exp();
                        (x_eq + (a0 + b * t) * e, (b - lam * (a0 + b * t)) * e)
                    }
                    Reference::OverdampedExp => {
                        let q = ((alpha - w0) * (alpha + w0)).sqrt();
                        assert!(q > 0.0);
                        // Numerically stable root pair (Vieta for the small root).
                        let r2 = -(alpha + q);
                        let r1 = (k / m) / r2;
                        let c1 = (v0 - r2 * a0) / (r1 - r2);
                        let c2 = (r1 * a0 - v0) / (r1 - r2);
                        let (e1, e2) = ((r1 * t).exp(), (r2 * t).exp());
                        // Position as x0 + C1 (e^{r1 t} - 1) + C2 (e^{r2 t} - 1), which is the
                        // same function because C1 + C2 = x0 - x_eq. The strongly overdamped
                        // step response stays far below x_eq (x ~ 1e-6 x_eq), and this form
                        // avoids cancelling against x_eq there.
                        (
                            x0 + c1 * (r1 * t).exp_m1() + c2 * (r2 * t).exp_m1(),
                            r1 * c1 * e1 + r2 * c2 * e2,
                        )
                    }
                    Reference::OverdampedHyperbolic => {
                        let q = ((alpha - w0) * (alpha + w0)).sqrt();
                        assert!(q > 0.0);
                        let b = (v0 + alpha * a0) / q;
                        let (ch, sh) = ((q * t).cosh(), (q * t).sinh());
                        let e = (-alpha * t).exp();
                        (
                            x_eq + e * (a0 * ch + b * sh),
                            e * ((b * q - alpha * a0) * ch + (a0 * q - alpha * b) * sh),
                        )
                    }
                    Reference::FreeMass => unreachable!(),
                }
            }
        }
    }

    /// Steps `propagate` n times with step h, compares with the reference at every step,
    /// and returns the max relative errors (x, v) as defined in the module comment.
    /// Panics if either exceeds `tol`.
    #[allow(clippy::too_many_arguments)]
    fn check_trajectory(
        name: &str,
        kind: Reference,
        p: &OscillatorParameters,
        x0: f64,
        v0: f64,
        f: f64,
        h: f64,
        n: usize,
        tol: f64,
    ) -> (f64, f64) {
        p.validate().unwrap();
        let refs: Vec<(f64, f64)> = (0..=n)
            .map(|i| reference(kind, p, x0, v0, f, i as f64 * h))
            .collect();
        let scale_x = refs.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
        let scale_v = refs.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
        assert!(scale_x > 0.0 && scale_v > 0.0, "{name}: degenerate test");
        let mut s = OscillatorState {
            position: x0,
            velocity: v0,
        };
        let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
        for (i, &(xr, vr)) in refs.iter().enumerate().skip(1) {
            s = propagate(p, s, f, h);
            assert!(s.position.is_finite() && s.velocity.is_finite(), "{name}");
            let rx = (s.position - xr).abs() / scale_x;
            let rv = (s.velocity - vr).abs() / scale_v;
            assert!(
                rx <= tol && rv <= tol,
                "{name}, h = {h}, step {i}: x = {} (ref {xr}), v = {} (ref {vr}), \
                 rel err x {rx:e}, v {rv:e}",
                s.position,
                s.velocity
            );
            ex = ex.max(rx);
            ev = ev.max(rv);
        }
        (ex, ev)
    }

    /// Runs every step size in `STEPS` up to T_END, for a forced start from a nonzero state,
    /// a forced start from rest, and a free decay (F = 0, nonzero x0 and v0). Prints and
    /// returns the max errors.
    fn check_regime(name: &str, kind: Reference, p: OscillatorParameters) -> (f64, f64) {
        let starts = [
            ("forced", 0.05, -0.4, FORCED),
            ("forced from rest", 0.0, 0.0, FORCED),
            ("free decay", 0.1, -0.7, 0.0),
        ];
        let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
        for &(what, x0, v0, f) in &starts {
            for &h in &STEPS {
                let n = (T_END / h).round() as usize;
                let label = format!("{name} ({what})");
                let (rx, rv) = check_trajectory(&label, kind, &p, x0, v0, f, h, n, TOL);
                println!("{label:<52} h = {h:<6} N = {n:<5} max rel err x {rx:.2e}  v {rv:.2e}");
                ex = ex.max(rx);
                ev = ev.max(rv);
            }
        }
        println!("== {name}: max rel err x {ex:.2e}, v {ev:.2e}");
        (ex, ev)
    }

    #[test]
    fn underdamped() {
        let (m, k) = one_hz();
        check_regime(
            "underdamped 1 Hz, zeta 0.04",
            Reference::Underdamped,
            params(m, k, 0.5),
        );
        let (m, k, c) = beam();
        check_regime(
            "underdamped beam rig",
            Reference::Underdamped,
            params(m, k, c),
        );
    }

    #[test]
    fn undamped() {
        let (m, k) = one_hz();
        check_regime("undamped 1 Hz", Reference::Undamped, params(m, k, 0.0));
        let (m, k, _) = beam();
        check_regime("undamped beam rig", Reference::Undamped, params(m, k, 0.0));
    }

    #[test]
    fn critically_damped() {
        // Exactly representable critical damping: disc is exactly 0 in floating point.
        check_regime(
            "critical m=1 k=1 c=2",
            Reference::Critical,
            params(1.0, 1.0, 2.0),
        );
        // c = 2 sqrt(k m) as computed in f64, so disc is zero only up to rounding.
        let (m, k) = one_hz();
        check_regime(
            "critical 1 Hz",
            Reference::Critical,
            params(m, k, 2.0 * (k * m).sqrt()),
        );
        let (m, k, _) = beam();
        check_regime(
            "critical beam rig",
            Reference::Critical,
            params(m, k, 2.0 * (k * m).sqrt()),
        );
    }

    #[test]
    fn nearly_critical_exact_references() {
        // The textbook underdamped form x_eq + e^{-alpha t}(A cos(wd t) + B sin(wd t)) stays
        // well conditioned as wd -> 0, because B sin(wd t) = (v0 + alpha A) sin(wd t)/wd.
        // The hyperbolic overdamped form is well conditioned for the same reason.
        // So the full 1e-12 tolerance applies here.
        for &(m, k) in &[one_hz(), (beam().0, beam().1)] {
            let cc = 2.0 * (k * m).sqrt();
            check_regime(
                &format!("near-critical (1-1e-9), m={m}"),
                Reference::Underdamped,
                params(m, k, cc * (1.0 - 1e-9)),
            );
            check_regime(
                &format!("near-critical (1+1e-9), m={m}"),
                Reference::OverdampedHyperbolic,
                params(m, k, cc * (1.0 + 1e-9)),
            );
        }
    }

    #[test]
    fn nearly_critical_vs_critical_reference() {
        // Against the exactly critical solution, the tolerance has to be loosened. The reason
        // is physical, not numerical: changing c by a factor (1 +- eps) changes the true
        // solution at first order in eps. alpha changes by eps*alpha (effect ~ eps*alpha*t*
        // e^{-alpha t} <= eps/e), and disc*t^2 = ~2 eps (w0 t)^2 (effect ~ eps (w0 t)^2
        // e^{-w0 t} <= 0.6 eps, plus a similar v0 term). So the difference is
        // O(eps) = O(1e-9) relative, and we allow 10 eps. The check also shows that nothing
        // blows up next to the boundary (no division by r1 - r2 or wd).
        let eps = 1e-9;
        for &(m, k) in &[one_hz(), (beam().0, beam().1)] {
            let cc = 2.0 * (k * m).sqrt();
            for &sign in &[-1.0, 1.0] {
                let p = params(m, k, cc * (1.0 + sign * eps));
                let pc = params(m, k, cc);
                for &(x0, v0, f) in &[(0.05, -0.4, FORCED), (0.1, -0.7, 0.0)] {
                    let h = 0.01;
                    let n = 1000;
                    let refs: Vec<_> = (0..=n)
                        .map(|i| reference(Reference::Critical, &pc, x0, v0, f, i as f64 * h))
                        .collect();
                    let sx = refs.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
                    let sv = refs.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
                    let mut s = OscillatorState {
                        position: x0,
                        velocity: v0,
                    };
                    let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
                    for r in refs.iter().skip(1) {
                        s = propagate(&p, s, f, h);
                        ex = ex.max((s.position - r.0).abs() / sx);
                        ev = ev.max((s.velocity - r.1).abs() / sv);
                    }
                    println!(
                        "near-critical (1{}1e-9) m={m} F={f} vs critical ref: rel diff x {ex:.2e} v {ev:.2e}",
                        if sign < 0.0 { '-' } else { '+' }
                    );
                    assert!(ex <= 10.0 * eps && ev <= 10.0 * eps);
                }
            }
        }
    }

    #[test]
    fn overdamped() {
        let (m, k) = one_hz();
        check_regime(
            "overdamped 1 Hz, c = 20",
            Reference::OverdampedExp,
            params(m, k, 20.0),
        );
        let (m, k, _) = beam();
        check_regime(
            "overdamped beam rig, c = 30",
            Reference::OverdampedExp,
            params(m, k, 30.0),
        );
    }

    #[test]
    fn strongly_overdamped_large_alpha_h() {
        // alpha = 5000 1/s, h = 1 s: alpha h = 5000, so e^{-alpha h} = 0 and cosh(q h) = inf.
        // The result must still be finite and exact. The slow root is ~ -1e-4 1/s.
        let p = params(1.0, 1.0, 1e4);
        let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
        for &(x0, v0, f) in &[(1.0, 0.0, 0.0), (0.3, 2.0, 1.0), (0.0, 0.0, 1.0)] {
            for &(h, n) in &[(1.0, 100), (0.01, 1000), (1e-5, 1000)] {
                let (rx, rv) = check_trajectory(
                    "strongly overdamped",
                    Reference::OverdampedExp,
                    &p,
                    x0,
                    v0,
                    f,
                    h,
                    n,
                    TOL,
                );
                println!(
                    "strongly overdamped c=1e4 x0={x0} v0={v0} F={f} h={h} N={n}: \
                     max rel err x {rx:.2e} v {rv:.2e}"
                );
                ex = ex.max(rx);
                ev = ev.max(rv);
            }
        }
        println!("== strongly overdamped: max rel err x {ex:.2e}, v {ev:.2e}");
    }

    #[test]
    fn free_mass() {
        check_regime(
            "free mass k=0 c=0",
            Reference::FreeMass,
            params(0.344, 0.0, 0.0),
        );
        check_regime(
            "free mass k=0 c=6",
            Reference::FreeMass,
            params(0.344, 0.0, 6.0),
        );
        check_regime(
            "free mass k=0 c=0.01",
            Reference::FreeMass,
            params(2.0, 0.0, 0.01),
        );
    }

    #[test]
    fn very_soft_spring_matches_free_mass() {
        // k = 1e-20 N/m: x_eq = F/k = 2.5e20 m. A formulation that shifts to x_eq would
        // lose everything here. The true solution differs from the free mass by
        // ~ k t^2/m ~ 1e-18 relative, so the free-mass reference is exact to well under TOL.
        for &c in &[0.0, 6.0] {
            let p = params(0.344, 1e-20, c);
            let pf = params(0.344, 0.0, c);
            for &h in &STEPS {
                let n = (T_END / h).round() as usize;
                let mut s = OscillatorState {
                    position: 0.05,
                    velocity: -0.4,
                };
                let refs: Vec<_> = (0..=n)
                    .map(|i| reference(Reference::FreeMass, &pf, 0.05, -0.4, FORCED, i as f64 * h))
                    .collect();
                let sx = refs.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
                let sv = refs.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
                let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
                for r in refs.iter().skip(1) {
                    s = propagate(&p, s, FORCED, h);
                    ex = ex.max((s.position - r.0).abs() / sx);
                    ev = ev.max((s.velocity - r.1).abs() / sv);
                }
                println!("soft spring k=1e-20 c={c} h={h}: max rel err x {ex:.2e} v {ev:.2e}");
                assert!(ex <= TOL && ev <= TOL);
            }
        }
    }

    #[test]
    fn single_step_sweep_over_h() {
        // One step of length h from t = 0, with h log-spaced over 1e-7 .. 10 s. This covers
        // both sides of the series/closed-form switch in every regime. The scale is the max
        // of |ref| over 65 samples of [0, h], which is the same definition as above.
        let (m1, k1) = one_hz();
        let (mb, kb, cb) = beam();
        let cases = [
            (Reference::Underdamped, params(m1, k1, 0.5)),
            (Reference::Underdamped, params(mb, kb, cb)),
            (Reference::Undamped, params(m1, k1, 0.0)),
            (Reference::Critical, params(1.0, 1.0, 2.0)),
            (Reference::Critical, params(mb, kb, 2.0 * (kb * mb).sqrt())),
            (
                Reference::Underdamped,
                params(m1, k1, 4.0 * PI * (1.0 - 1e-9)),
            ),
            (
                Reference::OverdampedHyperbolic,
                params(m1, k1, 4.0 * PI * (1.0 + 1e-9)),
            ),
            (Reference::OverdampedExp, params(m1, k1, 20.0)),
            (Reference::OverdampedExp, params(1.0, 1.0, 1e4)),
            (Reference::FreeMass, params(mb, 0.0, 0.0)),
            (Reference::FreeMass, params(mb, 0.0, cb)),
        ];
        let mut worst = 0.0_f64;
        for (kind, p) in cases {
            let mut h = 1e-7;
            while h <= 10.0 {
                for &(x0, v0, f) in &[(0.05, -0.4, FORCED), (0.1, -0.7, 0.0)] {
                    let samples: Vec<_> = (0..=64)
                        .map(|i| reference(kind, &p, x0, v0, f, h * i as f64 / 64.0))
                        .collect();
                    let sx = samples.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
                    let sv = samples.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
                    let (xr, vr) = samples[64];
                    let s = propagate(
                        &p,
                        OscillatorState {
                            position: x0,
                            velocity: v0,
                        },
                        f,
                        h,
                    );
                    let rx = (s.position - xr).abs() / sx;
                    let rv = (s.velocity - vr).abs() / sv;
                    assert!(
                        rx <= TOL && rv <= TOL,
                        "{kind:?} {p:?} h={h}: {rx:e} {rv:e}"
                    );
                    worst = worst.max(rx).max(rv);
                }
                h *= 1.07;
            }
        }
        println!("== single-step sweep h = 1e-7..10 s: max rel err {worst:.2e}");
    }

    #[test]
    fn undamped_energy_conserved() {
        // E = k x^2/2 + m v^2/2 must stay within 1e-12 relative of E0 over 100000 steps.
        for &(m, k, h) in &[(1.0, 4.0 * PI * PI, 0.01), (0.344, 85.0, 0.0137)] {
            let p = params(m, k, 0.0);
            let energy =
                |s: OscillatorState| 0.5 * k * s.position.powi(2) + 0.5 * m * s.velocity.powi(2);
            let mut s = OscillatorState {
                position: 0.3,
                velocity: -1.1,
            };
            let e0 = energy(s);
            let mut worst = 0.0_f64;
            for _ in 0..100_000 {
                s = propagate(&p, s, 0.0, h);
                worst = worst.max((energy(s) - e0).abs() / e0);
            }
            println!("energy, undamped m={m} k={k:.4} h={h}, 1e5 steps: max rel drift {worst:.2e}");
            assert!(worst <= 1e-12);
        }
    }

    /// A force ramp `F0 + F1 t` is a constant force for `z = x - F1 t / k + c F1 / k^2`
    /// (k > 0), so the textbook constant-force solution gives the ramp's.
    fn ramp_reference(
        kind: Reference,
        p: &OscillatorParameters,
        (x0, v0): (f64, f64),
        (f0, f1): (f64, f64),
        t: f64,
    ) -> (f64, f64) {
        let (k, c) = (p.stiffness, p.damping);
        let shift = c * f1 / (k * k);
        let (z, dz) = reference(kind, p, x0 + shift, v0 - f1 / k, f0, t);
        (z + f1 * t / k - shift, dz + f1 / k)
    }

    #[test]
    fn force_ramp_steps_match_the_textbook_solution() {
        // Every branch: the series (|mu| <= 1), the complex closed form (w0 h > 1), the real
        // divided differences (sum > 1, w0 h <= 1 for c = 20, k = 1, h >= 0.05).
        let (m1, k1) = one_hz();
        let (mb, kb, cb) = beam();
        let cases = [
            (Reference::Underdamped, params(m1, k1, 0.5)),
            (Reference::Underdamped, params(mb, kb, cb)),
            (Reference::Undamped, params(m1, k1, 0.0)),
            (Reference::Critical, params(1.0, 1.0, 2.0)),
            (Reference::OverdampedExp, params(m1, k1, 20.0)),
            (Reference::OverdampedExp, params(1.0, 1.0, 20.0)),
            (Reference::OverdampedHyperbolic, params(1.0, 1.0, 3.0)),
        ];
        // The reference subtracts its shift from z, so it is only as accurate as the larger of
        // the two allows: the scale includes the shift's size.
        let tol = 1e-12;
        let mut worst = 0.0_f64;
        for (kind, p) in cases {
            let mut h = 1e-3;
            while h <= 3.0 {
                for &(start, force) in &[((0.05, -0.4), (FORCED, 7.0)), ((0.0, 0.0), (0.0, -3.0))] {
                    let samples: Vec<_> = (0..=64)
                        .map(|i| ramp_reference(kind, &p, start, force, h * i as f64 / 64.0))
                        .collect();
                    let (k, c) = (p.stiffness, p.damping);
                    let shift = (c * force.1 / (k * k)).abs() + (force.1 * h / k).abs();
                    let sx = samples.iter().map(|r| r.0.abs()).fold(shift, f64::max);
                    let sv = samples
                        .iter()
                        .map(|r| r.1.abs())
                        .fold((force.1 / k).abs(), f64::max);
                    let (xr, vr) = samples[64];
                    let state = OscillatorState {
                        position: start.0,
                        velocity: start.1,
                    };
                    let s = Propagator::new(&p, h).step_ramp(state, force.0, force.1);
                    let rx = (s.position - xr).abs() / sx;
                    let rv = (s.velocity - vr).abs() / sv;
                    assert!(
                        rx <= tol && rv <= tol,
                        "{kind:?} {p:?} h={h}: {rx:e} {rv:e}"
                    );
                    worst = worst.max(rx).max(rv);
                }
                h *= 1.31;
            }
        }
        println!("== force ramp, h = 1e-3..3 s: max rel err {worst:.2e}");
    }

    #[test]
    fn force_ramp_from_rest_matches_a_40_digit_matrix_exponential() {
        // x, v after h from rest under F = -3 N/s t: exp(A h) of the state (x, v, F, dF/dt)
        // with mpmath's expm at 40 digits (`mp.expm`, mp.dps = 40), one case per branch:
        // the series, the complex closed form, the real divided differences.
        let (m1, k1) = one_hz();
        let cases = [
            (
                params(m1, k1, 0.5),
                0.001,
                -4.999365194544425e-10,
                -1.4997450974380044e-06,
            ),
            (
                params(m1, k1, 0.5),
                0.37,
                -0.01852254844020131,
                -0.12130680208645418,
            ),
            (
                params(1.0, 1.0, 20.0),
                0.5,
                -0.015288415215674615,
                -0.06688471684246916,
            ),
        ];
        let rest = OscillatorState {
            position: 0.0,
            velocity: 0.0,
        };
        for (p, h, x, v) in cases {
            let s = Propagator::new(&p, h).step_ramp(rest, 0.0, -3.0);
            let (rx, rv) = (
                (s.position - x).abs() / x.abs(),
                (s.velocity - v).abs() / v.abs(),
            );
            println!("ramp from rest {p:?} h = {h}: rel err x {rx:.1e} v {rv:.1e}");
            assert!(rx <= 1e-13 && rv <= 1e-13, "{p:?} h={h}: {s:?}");
        }
    }

    #[test]
    fn force_ramp_on_a_free_mass_is_the_cubic() {
        let p = params(2.0, 0.0, 0.0);
        let (x0, v0, f0, f1) = (0.3, -1.0, 4.0, 6.0);
        for &h in &[1e-3, 0.1, 2.0] {
            let state = OscillatorState {
                position: x0,
                velocity: v0,
            };
            let s = Propagator::new(&p, h).step_ramp(state, f0, f1);
            let x = x0 + v0 * h + f0 * h * h / (2.0 * p.mass) + f1 * h.powi(3) / (6.0 * p.mass);
            let v = v0 + f0 * h / p.mass + f1 * h * h / (2.0 * p.mass);
            assert!(
                (s.position - x).abs() <= 1e-14 * x.abs().max(1.0),
                "{h}: {s:?} {x}"
            );
            assert!(
                (s.velocity - v).abs() <= 1e-14 * v.abs().max(1.0),
                "{h}: {s:?} {v}"
            );
        }
    }

    #[test]
    fn a_flat_ramp_is_the_held_step_to_the_bit() {
        let p = params(0.344, 85.0, 6.0);
        let state = OscillatorState {
            position: 0.01,
            velocity: 0.2,
        };
        let propagator = Propagator::new(&p, 0.01);
        assert_eq!(
            propagator.step_ramp(state, 1.5, 0.0),
            propagator.step(state, 1.5)
        );
    }

    #[test]
    fn zero_step_returns_state_unchanged() {
        let s = OscillatorState {
            position: 0.123,
            velocity: -4.5,
        };
        for p in [
            params(0.344, 85.0, 6.0),
            params(1.0, 0.0, 0.0),
            params(1.0, 1.0, 1e4),
        ] {
            assert_eq!(propagate(&p, s, 3.0, 0.0), s);
        }
    }

    #[test]
    fn acceleration_matches_equation_of_motion() {
        let p = params(0.344, 85.0, 6.0);
        let s = OscillatorState {
            position: 0.02,
            velocity: -0.5,
        };
        let a = p.acceleration(s, 1.5);
        let expected = (1.5 - 6.0 * -0.5 - 85.0 * 0.02) / 0.344;
        assert!((a - expected).abs() <= 1e-15 * expected.abs());
    }

    #[test]
    fn validate_accepts_valid_and_rejects_invalid() {
        assert!(params(0.344, 85.0, 6.0).validate().is_ok());
        assert!(params(1.0, 0.0, 0.0).validate().is_ok());
        assert_eq!(
            params(-1.0, 1.0, 1.0).validate().unwrap_err(),
            "mass m = -1 kg must be > 0"
        );
        let bad = [
            (params(0.0, 1.0, 1.0), "mass"),
            (params(-1.0, 1.0, 1.0), "mass"),
            (params(f64::NAN, 1.0, 1.0), "mass"),
            (params(f64::INFINITY, 1.0, 1.0), "mass"),
            (params(1.0, -1.0, 1.0), "stiffness"),
            (params(1.0, f64::NAN, 1.0), "stiffness"),
            (params(1.0, f64::INFINITY, 1.0), "stiffness"),
            (params(1.0, 1.0, -0.5), "damping"),
            (params(1.0, 1.0, f64::NAN), "damping"),
            (params(1.0, 1.0, f64::NEG_INFINITY), "damping"),
        ];
        for (p, name) in bad {
            let msg = p.validate().unwrap_err();
            assert!(msg.starts_with(name), "{p:?}: {msg}");
        }
    }
}
