//! Tyre model for the pitch-plane braking simulation.
//!
//! One tyre (front or rear axle, lumped) of a small two-seater sports car
//! braking in a straight line from 40.31 m/s. The model provides:
//!
//! * a pure longitudinal-slip Magic Formula ([`MagicFormula`]),
//! * a slip-ratio definition that stays finite down to standstill ([`slip_ratio`]),
//! * vertical tyre compliance with lift-off, rolling resistance and the
//!   loaded rolling radius ([`Tyre`]).
//!
//! Units are SI throughout: m, s, N, rad. Sign conventions (ISO 8855 style,
//! x forward): the slip ratio is negative when braking, and the longitudinal
//! tyre force then is negative (it acts backwards on the vehicle).

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// Coefficients of the pure longitudinal-slip Magic Formula (Pacejka),
/// `mu(kappa) = D sin(C atan(B kappa - E (B kappa - atan(B kappa))))`.
///
/// `mu` is the tyre's own longitudinal force coefficient `Fx / Fz`
/// (dimensionless) on the nominal road, before any road friction scaling, and
/// `kappa` is the longitudinal slip ratio (dimensionless, -1 = locked wheel).
/// No horizontal or vertical shifts are modelled, so the curve is odd in
/// `kappa` and passes through the origin; this is what a straight-line braking
/// study of a symmetric tyre needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MagicFormula {
    /// Stiffness factor B (dimensionless, per unit slip ratio). Together with
    /// C and D it sets the slope at zero slip, `B C D`. Expected > 0.
    pub b: f64,
    /// Shape factor C (dimensionless). For `C > 1` the curve has a peak and
    /// falls towards `D sin(C pi / 2)` at large slip; for `C <= 1` it has no
    /// interior peak.
    pub c: f64,
    /// Peak factor D (dimensionless): the tyre's own peak friction coefficient
    /// on the nominal road, so `Fx_peak = D Fz` before road scaling. A typical
    /// passenger tyre on dry asphalt has D above 1.0.
    pub d: f64,
    /// Curvature factor E (dimensionless). Shapes the curve around and after
    /// the peak; values up to 1 keep the composite slip monotonic.
    pub e: f64,
}

impl MagicFormula {
    /// MathWorks' "typical" Magic Formula coefficients for dry tarmac, kept
    /// verbatim for traceability: B = 10, C = 1.9, D = 1, E = 0.97.
    ///
    /// Source: MathWorks, Simscape Driveline reference page
    /// "Tire-Road Interaction (Magic Formula)",
    /// <https://www.mathworks.com/help/sdl/ref/tireroadinteractionmagicformula.html>,
    /// table of Magic Formula coefficients for typical road conditions
    /// (dry tarmac 10 / 1.9 / 1 / 0.97; wet tarmac 12 / 2.3 / 0.82 / 1;
    /// snow 5 / 2 / 0.3 / 1; ice 4 / 2 / 0.1 / 1).
    ///
    /// With D = 1 these describe a road/tyre pair of peak friction 1.0, which
    /// is too little for this study once the road scaling 0.71 is applied; see
    /// [`MagicFormula::NOMINAL_DRY`] for the set the study uses.
    pub const SIMSCAPE_DRY_TARMAC: Self = Self {
        b: 10.0,
        c: 1.9,
        d: 1.0,
        e: 0.97,
    };

    /// Nominal dry-asphalt passenger-car tyre used by the study:
    /// B = 10, C = 1.65, D = 1.241, E = 0.97, calibrated (with the sliding-speed decay
    /// [`Tyre::friction_speed_decay`] 0.13 of [`Tyre::study_default`]) so that the coupled
    /// scenario A reproduces the study's full-scale stop (`cargo xtask braking`).
    ///
    /// B and E are the MathWorks dry-tarmac set's
    /// ([`MagicFormula::SIMSCAPE_DRY_TARMAC`], Simscape Driveline
    /// "Tire-Road Interaction (Magic Formula)",
    /// <https://www.mathworks.com/help/sdl/ref/tireroadinteractionmagicformula.html>).
    /// C is lowered from its 1.9 to the 1.65 Pacejka gives as typical of longitudinal
    /// force: the curve falls less past its peak. On the study's road (scale 0.71) the peak
    /// sits at a slip ratio of 0.28 (later than the 0.1 to 0.2 of real dry-road tyres; the
    /// braking here locks the wheels, so the stop depends on the peak's height and the
    /// sliding force, little on where the peak sits) and a locked wheel keeps 0.977 of the
    /// peak before the sliding-speed decay.
    ///
    /// D is the tyre's own peak friction. The study scales it by the road factor 0.71
    /// (Adams-style), and the measured stop from 40.31 m/s (111 m, 5.34 s, 0.5 s ramp)
    /// implies about 0.8 g sustained; with D = 1.0 the best a perfectly used tyre could
    /// give is 0.71 g. D = 1.241 gives a scaled peak of 0.881; a wheel locked at 40 m/s
    /// then slides at 0.66 (0.977 x 0.881 x the decay factor 0.763), at 5 m/s at 0.83.
    /// D lies within the 0.9 to 1.7 "typical range" of the Pacejka '94 longitudinal
    /// friction coefficient (parameter b2 / 1000, sample value 1.1) in Edy, "Pacejka '94
    /// parameters explained - a comprehensive guide",
    /// <http://www.edy.es/dev/docs/pacejka-94-parameters-explained-a-comprehensive-guide/>.
    pub const NOMINAL_DRY: Self = Self {
        b: 10.0,
        c: 1.65,
        d: 1.241,
        e: 0.97,
    };

    /// Composite slip `x = B k - E (B k - atan(B k))` (dimensionless), the
    /// argument of the outer arctangent. It is odd in `kappa`.
    fn composite_slip(&self, kappa: f64) -> f64 {
        let bk = self.b * kappa;
        bk - self.e * (bk - bk.atan())
    }

    /// Longitudinal force coefficient `mu = Fx / Fz` (dimensionless) of the
    /// tyre on the nominal road at slip ratio `kappa` (dimensionless, negative
    /// when braking). Odd in `kappa` and zero at zero slip, so braking slip
    /// gives a negative (backward) force.
    pub fn force_coefficient(&self, kappa: f64) -> f64 {
        self.d * (self.c * self.composite_slip(kappa).atan()).sin()
    }

    /// Positive slip ratio (dimensionless, in (0, 1]) at which `|mu|` is
    /// largest over the physical range `0 <= kappa <= 1`; ABS-like braking
    /// aims for it.
    ///
    /// For `C > 1`, `|mu|` reaches its largest possible value `|D|` where
    /// `C atan(x) = pi / 2`, i.e. where the composite slip `x(kappa)` first
    /// reaches `tan(pi / (2 C))`. That crossing is bracketed by a scan and
    /// refined by bisection to machine precision. If there is no such
    /// crossing in (0, 1] (always so for `C <= 1`, or for a very small B),
    /// `|mu|` is maximised directly on [0, 1]. When `|mu|` keeps rising all
    /// the way, as it does for `C <= 1` and `E <= 1`, the result is exactly
    /// 1.0, the locked-wheel end of the range.
    pub fn peak_slip(&self) -> f64 {
        const SCAN: usize = 1000;
        if self.c > 1.0 {
            let target = (FRAC_PI_2 / self.c).tan();
            let mut lower = 0.0;
            for i in 1..=SCAN {
                let upper = i as f64 / SCAN as f64;
                if self.composite_slip(upper) >= target {
                    return self.bisect_composite(lower, upper, target);
                }
                lower = upper;
            }
        }
        self.argmax_abs_coefficient(SCAN)
    }

    /// Bisection for `composite_slip(k) = target` on `[lo, hi]`, where the
    /// composite slip is below the target at `lo` and at or above it at `hi`.
    fn bisect_composite(&self, mut lo: f64, mut hi: f64, target: f64) -> f64 {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.composite_slip(mid) >= target {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Slip ratio in [0, 1] maximising `|mu|`: a uniform scan, then a
    /// golden-section search around the best sample. Returns exactly 1.0 when
    /// the best sample is the end of the range.
    fn argmax_abs_coefficient(&self, scan: usize) -> f64 {
        let abs_mu = |k: f64| self.force_coefficient(k).abs();
        let mut best = scan;
        let mut best_value = abs_mu(1.0);
        for i in (0..scan).rev() {
            let value = abs_mu(i as f64 / scan as f64);
            if value > best_value {
                best = i;
                best_value = value;
            }
        }
        if best == scan {
            return 1.0;
        }
        let step = 1.0 / scan as f64;
        let mut a = (best as f64 * step - step).max(0.0);
        let mut b = (best as f64 * step + step).min(1.0);
        let inv_phi = 0.5 * (5.0_f64.sqrt() - 1.0);
        for _ in 0..200 {
            if b - a <= f64::EPSILON {
                break;
            }
            let x1 = b - inv_phi * (b - a);
            let x2 = a + inv_phi * (b - a);
            if abs_mu(x1) >= abs_mu(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        0.5 * (a + b)
    }

    /// Largest `|mu|` (dimensionless) over `0 <= kappa <= 1`, i.e. `|mu|` at
    /// [`MagicFormula::peak_slip`]; equals `|D|` when the curve has an interior
    /// peak.
    pub fn peak_coefficient(&self) -> f64 {
        self.force_coefficient(self.peak_slip()).abs()
    }

    /// `|mu|` (dimensionless) at `|kappa| = 1`, a locked wheel sliding at
    /// road speed. The study relies on it being below the peak coefficient.
    pub fn sliding_coefficient(&self) -> f64 {
        self.force_coefficient(1.0).abs()
    }

    /// Longitudinal slip stiffness `d mu / d kappa` at zero slip,
    /// `B C D` (dimensionless, per unit slip ratio). Multiply by `Fz` (and the
    /// road scale, see [`Tyre::longitudinal_force`]) for N per unit slip.
    pub fn slip_stiffness(&self) -> f64 {
        self.b * self.c * self.d
    }
}

/// Longitudinal slip ratio `kappa` (dimensionless, negative when braking):
/// `kappa = (omega R - vx) / max(|vx|, v_min)`, clamped to [-1, 1].
///
/// * `wheel_speed`: wheel spin rate `omega` (rad/s), positive rolling forwards.
/// * `radius`: effective rolling radius `R` (m).
/// * `vx`: forward speed of the wheel centre over the ground (m/s).
/// * `v_min`: low-speed floor of the denominator (m/s), see
///   [`Tyre::low_speed`].
///
/// Why this form: the numerator is the slip velocity of the contact patch, so
/// the sign of `kappa` is always the sign of the force the road must apply;
/// it cannot flip as `vx` passes `v_min` or even 0. At speed
/// (`|vx| >= v_min`) it is the textbook SAE/ISO slip ratio, and a locked
/// wheel (`omega = 0`) gives exactly -1. Below `v_min` the denominator is
/// frozen at `v_min`, so `kappa` goes smoothly to 0 with the slip velocity:
/// no division by zero, and standing still with a stopped wheel gives 0. The
/// tyre force then behaves like a stiff viscous damper on the slip velocity,
/// which lets the car and wheels come to rest instead of chattering. The map
/// is continuous everywhere, since `max` is. The clamp only acts outside
/// normal braking (a wheel spun up faster than the road below `v_min`, or a
/// wheel turning backwards while the car rolls forwards) and keeps `kappa` in
/// the range the Magic Formula was fitted for. A non-positive or NaN `v_min`
/// falls back to the smallest positive `f64`, so the result stays finite.
pub fn slip_ratio(wheel_speed: f64, radius: f64, vx: f64, v_min: f64) -> f64 {
    let slip_velocity = wheel_speed * radius - vx;
    let denominator = vx.abs().max(v_min).max(f64::MIN_POSITIVE);
    (slip_velocity / denominator).clamp(-1.0, 1.0)
}

/// One tyre of the pitch-plane braking model: Magic Formula grip scaled by
/// the road, vertical spring-damper with lift-off, rolling resistance and
/// loaded rolling radius.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tyre {
    /// Pure longitudinal-slip Magic Formula of the tyre on the nominal road.
    pub magic_formula: MagicFormula,
    /// Road friction scale (dimensionless): scales the tyre's own friction the
    /// way Adams' road files and MF-Tyre's `LMUX` do, so 0.71 means this road
    /// gives 71 % of the tyre's nominal peak grip. As in the Magic Formula,
    /// friction scales the peak factor D while the slip stiffness B C D (a
    /// carcass property) stays; so B grows by 1 / scale and the peak moves to
    /// a smaller slip ([`Tyre::road_magic_formula`]).
    pub road_friction_scale: f64,
    /// Unloaded (free) tyre radius (m).
    pub free_radius: f64,
    /// Radial (vertical) tyre stiffness (N/m).
    pub vertical_stiffness: f64,
    /// Radial (vertical) tyre damping (N s/m).
    pub vertical_damping: f64,
    /// Rolling resistance coefficient (dimensionless): force `= coefficient *
    /// Fz` at speed. 0.012 is typical: "ordinary car tires on concrete, new
    /// asphalt" 0.010 to 0.015, The Engineering ToolBox, "Rolling Resistance",
    /// <https://www.engineeringtoolbox.com/rolling-friction-resistance-d_1303.html>;
    /// the Modelica Standard Library `RollingResistance` default `Cr` is 0.01.
    pub rolling_resistance: f64,
    /// Low-speed threshold (m/s): the `v_min` floor of the slip-ratio
    /// denominator ([`slip_ratio`]) and the speed scale over which rolling
    /// resistance fades in ([`Tyre::rolling_resistance_force`]).
    ///
    /// 1.0 m/s is chosen because below it the longitudinal force acts as a
    /// viscous damper on slip velocity with coefficient
    /// `Fz * scale * B C D / v_min`. That bounds the stiffest wheel-spin
    /// eigenvalue, about `Fz * scale * B C D * R^2 / (J v_min)`, roughly
    /// 4000 1/s for 3.5 kN on a 0.25 m wheel of 0.8 kg m^2; 0.5 m/s would
    /// double it. Meanwhile the last 1 m/s of a 0.8 g stop lasts 0.13 s and
    /// covers 6 cm, so the regularisation barely changes the stopping
    /// distance. (A locked wheel keeps over 90 % of its sliding force down
    /// to about 0.5 m/s, since `kappa = -vx / v_min` there.)
    pub low_speed: f64,
    /// Decay of friction with sliding speed (dimensionless), MF-Tyre's `LMUV`: the force
    /// coefficient is divided by `1 + friction_speed_decay * Vs / V0`, with `Vs` the contact
    /// patch's sliding speed and `V0` = [`FRICTION_REFERENCE_SPEED`]. Rubber grips less the
    /// faster it slides, so a wheel locked at 40 m/s brakes less than the same wheel locked
    /// at 5 m/s, while near the force peak (a few m/s of sliding) the tyre keeps nearly all
    /// its grip. 0 turns it off.
    pub friction_speed_decay: f64,
}

/// The reference speed `V0` of the friction decay with sliding speed (m/s): MF-Tyre's
/// `LONGVL`, 16.7 m/s (60 km/h) in the usual property files.
pub const FRICTION_REFERENCE_SPEED: f64 = 16.7;

impl Tyre {
    /// The study's tyre: [`MagicFormula::NOMINAL_DRY`], road scale 0.71,
    /// free radius 0.261 m, vertical stiffness 310 N/mm, vertical damping
    /// 3.1 N s/mm, rolling resistance 0.012, low-speed threshold 1.0 m/s, friction decay
    /// with sliding speed 0.13.
    ///
    /// The decay is not the study's (it gives none) but calibrated with D on scenario A:
    /// without it no D matches both the measured distance and time (a D that stops in
    /// 5.34 s stops in 108.0 m, not 111 m), because the CFD's drag and downforce add
    /// grip at speed while the test car braked harder as it slowed. 0.13 means 12 % less
    /// grip sliding at 60 km/h than at rest and 24 % less at 145 km/h, the order of the
    /// speed gradient of locked-wheel skid tests on dry asphalt.
    pub const fn study_default() -> Self {
        Self {
            magic_formula: MagicFormula::NOMINAL_DRY,
            road_friction_scale: 0.71,
            free_radius: 0.261,
            vertical_stiffness: 310.0e3,
            vertical_damping: 3100.0,
            rolling_resistance: 0.012,
            low_speed: 1.0,
            friction_speed_decay: 0.13,
        }
    }

    /// Vertical (normal) tyre force `Fz` (N, >= 0) from a linear spring and a
    /// viscous damper.
    ///
    /// * `deflection`: radial compression of the tyre (m), > 0 when
    ///   compressed, i.e. free radius minus wheel-centre height above the road.
    /// * `deflection_rate`: its time derivative (m/s), > 0 while compressing.
    ///
    /// The road can only push: with `deflection <= 0` the tyre is off the
    /// ground and the force is 0, and when the tyre rebounds quickly the
    /// damper cannot pull the wheel down, so the total is clamped at 0 rather
    /// than going negative (no tension).
    pub fn vertical_force(&self, deflection: f64, deflection_rate: f64) -> f64 {
        if deflection.is_nan() || deflection <= 0.0 {
            return 0.0;
        }
        let force = self.vertical_stiffness * deflection + self.vertical_damping * deflection_rate;
        force.max(0.0)
    }

    /// The Magic Formula of this tyre on this road: D scaled by the road
    /// friction, B by its inverse, so the slip stiffness B C D is the tyre's
    /// own (see [`Tyre::road_friction_scale`]).
    pub fn road_magic_formula(&self) -> MagicFormula {
        let scale = self.road_friction_scale;
        MagicFormula {
            b: self.magic_formula.b / scale,
            c: self.magic_formula.c,
            d: self.magic_formula.d * scale,
            e: self.magic_formula.e,
        }
    }

    /// Longitudinal tyre force `Fx` (N) at normal load `fz` (N) and slip
    /// ratio `kappa` (dimensionless): `Fx = fz * mu_road(kappa)` with the
    /// road's Magic Formula ([`Tyre::road_magic_formula`]). Negative when
    /// braking (`kappa < 0`), acting backwards on the vehicle at the contact
    /// patch. Zero when the tyre carries no load (`fz <= 0`, or NaN).
    pub fn longitudinal_force(&self, fz: f64, kappa: f64) -> f64 {
        if fz.is_nan() || fz <= 0.0 {
            return 0.0;
        }
        fz * self.road_magic_formula().force_coefficient(kappa)
    }

    /// Factor (dimensionless, in (0, 1]) on the longitudinal force of a contact patch sliding
    /// at `slip_speed` (m/s, either sign): `1 / (1 + friction_speed_decay |Vs| / V0)` (see
    /// [`Tyre::friction_speed_decay`]).
    pub fn sliding_speed_factor(&self, slip_speed: f64) -> f64 {
        1.0 / (1.0 + self.friction_speed_decay * slip_speed.abs() / FRICTION_REFERENCE_SPEED)
    }

    /// Rolling resistance force (N) along x at normal load `fz` (N) and
    /// forward speed `vx` (m/s): `-rolling_resistance * fz * tanh(vx /
    /// low_speed)`.
    ///
    /// It always opposes `vx`, reaches `rolling_resistance * fz` within a few
    /// `low_speed` (within 0.5 % above 3 m/s), and falls smoothly to exactly 0
    /// at standstill. A bare `-sign(vx)` law would flip its full value every
    /// time a step crosses `vx = 0` and chatter at rest; the `tanh` is smooth,
    /// odd and has a bounded slope. This is the regularisation MathWorks' Simscape
    /// "Rolling Resistance" block uses, with a different speed scale. Apply it
    /// at the wheel centre (or as the moment `force * R` on the wheel). Zero
    /// when `fz <= 0`.
    pub fn rolling_resistance_force(&self, fz: f64, vx: f64) -> f64 {
        if fz.is_nan() || fz <= 0.0 {
            return 0.0;
        }
        let scale = self.low_speed.max(f64::MIN_POSITIVE);
        -self.rolling_resistance * fz * (vx / scale).tanh()
    }

    /// Rolling radius (m) used for the wheel kinematics at normal load `fz`
    /// (N): free radius minus the static deflection `fz / vertical_stiffness`,
    /// kept within `[0.9 * free_radius, free_radius]` so an extreme load
    /// cannot make it small or negative.
    pub fn effective_radius(&self, fz: f64) -> f64 {
        let deflection = fz.max(0.0) / self.vertical_stiffness;
        (self.free_radius - deflection)
            .max(0.9 * self.free_radius)
            .min(self.free_radius)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOMINAL: MagicFormula = MagicFormula::NOMINAL_DRY;

    fn derivative(mf: &MagicFormula, kappa: f64, h: f64) -> f64 {
        (mf.force_coefficient(kappa + h) - mf.force_coefficient(kappa - h)) / (2.0 * h)
    }

    fn other_sets() -> [MagicFormula; 4] {
        [
            MagicFormula::SIMSCAPE_DRY_TARMAC,
            // Wet, snow and a gentle C <= 1 curve: shapes well away from dry.
            MagicFormula {
                b: 12.0,
                c: 2.3,
                d: 0.82,
                e: 1.0,
            },
            MagicFormula {
                b: 5.0,
                c: 2.0,
                d: 0.3,
                e: 1.0,
            },
            MagicFormula {
                b: 8.0,
                c: 1.5,
                d: 1.1,
                e: -0.5,
            },
        ]
    }

    #[test]
    fn force_coefficient_is_odd_zero_at_zero_with_slope_bcd() {
        for mf in std::iter::once(NOMINAL).chain(other_sets()) {
            assert_eq!(mf.force_coefficient(0.0), 0.0);
            for i in 1..=100 {
                let k = i as f64 / 100.0;
                let sum = mf.force_coefficient(k) + mf.force_coefficient(-k);
                assert!(sum.abs() <= 1e-15, "not odd at {k}: {sum}");
                assert!(mf.force_coefficient(-k) < 0.0, "braking must give mu < 0");
            }
            let slope = derivative(&mf, 0.0, 1e-7);
            let rel = (slope - mf.slip_stiffness()).abs() / mf.slip_stiffness();
            assert!(rel < 1e-6, "slope {slope} vs BCD {}", mf.slip_stiffness());
        }
        assert_eq!(NOMINAL.slip_stiffness(), 10.0 * 1.65 * NOMINAL.d);
    }

    #[test]
    fn peak_slip_is_a_maximum() {
        for mf in std::iter::once(NOMINAL).chain(other_sets()) {
            let k = mf.peak_slip();
            assert!(k > 0.0 && k < 1.0, "{mf:?}: peak slip {k}");
            let slope = derivative(&mf, k, 1e-6);
            assert!(slope.abs() < 1e-6, "{mf:?}: mu'(peak) = {slope}");
            let at_peak = mf.force_coefficient(k).abs();
            assert!(at_peak >= mf.force_coefficient(0.9 * k).abs());
            assert!(at_peak >= mf.force_coefficient(1.1 * k).abs());
            assert!((mf.peak_coefficient() - mf.d).abs() < 1e-12);
            // No sampled slip in [0, 1] does better.
            for i in 0..=1000 {
                let s = i as f64 / 1000.0;
                assert!(mf.force_coefficient(s).abs() <= at_peak + 1e-15);
            }
        }
    }

    #[test]
    fn peak_slip_without_interior_peak_is_one() {
        for mf in [
            MagicFormula {
                b: 10.0,
                c: 1.0,
                d: 1.0,
                e: 0.97,
            },
            MagicFormula {
                b: 4.0,
                c: 0.8,
                d: 1.0,
                e: 0.0,
            },
            // C > 1 but too soft to reach the peak before a locked wheel.
            MagicFormula {
                b: 0.5,
                c: 1.9,
                d: 1.0,
                e: 0.0,
            },
        ] {
            assert_eq!(mf.peak_slip(), 1.0, "{mf:?}");
            assert_eq!(mf.peak_coefficient(), mf.sliding_coefficient());
        }
    }

    #[test]
    fn peak_slip_of_non_monotonic_curve_is_interior() {
        // E > 1 with C <= 1: the composite slip turns back, so |mu| peaks
        // inside (0, 1) without reaching D.
        let mf = MagicFormula {
            b: 10.0,
            c: 1.0,
            d: 1.0,
            e: 1.2,
        };
        let k = mf.peak_slip();
        assert!(k > 0.0 && k < 1.0, "peak slip {k}");
        assert!(derivative(&mf, k, 1e-6).abs() < 1e-5);
        assert!(mf.peak_coefficient() > mf.sliding_coefficient());
    }

    #[test]
    fn nominal_dry_numbers_are_plausible() {
        let tyre = Tyre::study_default();
        let road = tyre.road_magic_formula();
        let (peak_slip, peak, sliding) = (
            road.peak_slip(),
            road.peak_coefficient(),
            road.sliding_coefficient(),
        );
        println!(
            "tyre {:?} on a road of friction scale {}:",
            tyre.magic_formula, tyre.road_friction_scale
        );
        println!("  road Magic Formula        = {road:?}");
        println!("  peak slip ratio           = {peak_slip:.5}");
        println!("  peak mu                   = {peak:.5}");
        println!("  sliding mu (locked)       = {sliding:.5}");
        println!("  sliding / peak            = {:.5}", sliding / peak);
        println!("  slip stiffness B C D      = {:.4}", road.slip_stiffness());
        // Dry-road tyres peak at slip 0.1 to 0.2. C 1.65 with E near 1 puts this tyre's own
        // peak at 0.40; the road scaling (B / 0.71) brings it to 0.28 on the study's road.
        assert!((0.05..=0.3).contains(&peak_slip), "peak slip {peak_slip}");
        assert!(peak > sliding, "locked tyre must brake less than at peak");
        assert!(sliding / peak > 0.7 && sliding / peak < 0.98);
        assert!((peak - 0.71 * MagicFormula::NOMINAL_DRY.d).abs() < 1e-9);
    }

    #[test]
    fn slip_ratio_free_rolling_and_locked() {
        let (r, v_min) = (0.25, 1.0);
        for vx in [0.0, 0.3, 1.0, 5.0, 40.31] {
            let kappa = slip_ratio(vx / r, r, vx, v_min);
            assert!(kappa.abs() < 1e-15, "free rolling at {vx}: {kappa}");
        }
        for vx in [1.0, 2.0, 10.0, 40.31] {
            assert_eq!(slip_ratio(0.0, r, vx, v_min), -1.0, "locked at {vx}");
        }
        // Rolling backwards (e.g. settling after the stop): a locked wheel
        // must push forwards, against the motion, at full slip.
        assert_eq!(slip_ratio(0.0, r, -5.0, v_min), 1.0);
        assert!((slip_ratio(0.0, r, -0.5, v_min) - 0.5).abs() < 1e-15);
        assert!((slip_ratio(-2.0 / r, r, -5.0, v_min) - 0.6).abs() < 1e-15);
        assert_eq!(slip_ratio(0.0, r, 0.0, v_min), 0.0);
        assert_eq!(slip_ratio(0.0, r, 0.0, 0.0), 0.0);
        assert!(slip_ratio(10.0, r, 0.0, 0.0).is_finite());
    }

    #[test]
    fn slip_ratio_braking_keeps_sign_down_to_standstill() {
        let (r, v_min) = (0.25, 1.0);
        // Wheel turning at half the road speed, all the way to rest.
        for i in 1..=4000 {
            let vx = i as f64 * 0.001;
            let kappa = slip_ratio(0.5 * vx / r, r, vx, v_min);
            assert!((-1.0..0.0).contains(&kappa), "vx {vx}: {kappa}");
        }
        // Locked wheel below v_min: force fades linearly, never flips.
        assert!((slip_ratio(0.0, r, 0.5, v_min) + 0.5).abs() < 1e-15);
    }

    #[test]
    fn slip_ratio_sweep_is_finite_and_bounded() {
        let r = 0.25;
        for v_min in [0.0, 0.5, 1.0] {
            for i in 0..=500 {
                let vx = i as f64 * 0.1;
                for j in 0..=400 {
                    let omega = j as f64 * 0.5;
                    let kappa = slip_ratio(omega, r, vx, v_min);
                    assert!(kappa.is_finite(), "vx {vx}, omega {omega}");
                    assert!((-1.0..=1.0).contains(&kappa), "vx {vx}, omega {omega}");
                }
            }
        }
    }

    #[test]
    fn slip_ratio_is_continuous_at_v_min() {
        let (r, v_min) = (0.25, 1.0);
        for omega in [0.0, 1.0, 3.0, 3.9, 4.1] {
            let below = slip_ratio(omega, r, v_min * (1.0 - 1e-9), v_min);
            let above = slip_ratio(omega, r, v_min * (1.0 + 1e-9), v_min);
            assert!(
                (below - above).abs() < 1e-8,
                "omega {omega}: {below} {above}"
            );
        }
        // No jump anywhere on a fine sweep through v_min.
        let omega = 2.0;
        let mut previous = slip_ratio(omega, r, 0.5, v_min);
        for i in 1..=10000 {
            let vx = 0.5 + i as f64 * 1e-4;
            let kappa = slip_ratio(omega, r, vx, v_min);
            assert!((kappa - previous).abs() < 1e-3, "jump at {vx}");
            previous = kappa;
        }
    }

    #[test]
    fn vertical_force_spring_damper_with_lift_off() {
        let tyre = Tyre::study_default();
        let f1 = tyre.vertical_force(0.01, 0.0);
        assert!((f1 - 3100.0).abs() < 1e-9);
        assert!((tyre.vertical_force(0.02, 0.0) - 2.0 * f1).abs() < 1e-9);
        let damped = tyre.vertical_force(0.01, 0.1);
        assert!((damped - (3100.0 + 310.0)).abs() < 1e-9);
        assert_eq!(tyre.vertical_force(-0.001, 0.0), 0.0);
        assert_eq!(tyre.vertical_force(-0.001, 5.0), 0.0);
        assert_eq!(tyre.vertical_force(0.0, 5.0), 0.0);
        for rate in [-0.5, -5.0, -100.0] {
            for i in 0..=100 {
                let f = tyre.vertical_force(i as f64 * 1e-4, rate);
                assert!(f >= 0.0, "negative force {f} at rate {rate}");
            }
        }
        assert_eq!(tyre.vertical_force(0.005, -100.0), 0.0);
    }

    #[test]
    fn longitudinal_force_scales_and_needs_load() {
        let tyre = Tyre::study_default();
        let road = tyre.road_magic_formula();
        let kappa = -road.peak_slip();
        let fx = tyre.longitudinal_force(3000.0, kappa);
        assert!(
            (fx + 3000.0 * 0.71 * tyre.magic_formula.d).abs() < 1e-9,
            "{fx}"
        );
        // Friction scales the peak, not the slip stiffness.
        assert!((road.slip_stiffness() - tyre.magic_formula.slip_stiffness()).abs() < 1e-12);
        assert!(road.peak_slip() < tyre.magic_formula.peak_slip());
        assert_eq!(tyre.longitudinal_force(0.0, kappa), 0.0);
        assert_eq!(tyre.longitudinal_force(-100.0, kappa), 0.0);
        assert_eq!(tyre.longitudinal_force(3000.0, 0.0), 0.0);
    }

    #[test]
    fn rolling_resistance_opposes_motion_without_chatter() {
        let tyre = Tyre::study_default();
        let fz = 3000.0;
        let full = tyre.rolling_resistance * fz;
        assert_eq!(tyre.rolling_resistance_force(fz, 0.0), 0.0);
        for vx in [5.0, 20.0, 40.31] {
            let f = tyre.rolling_resistance_force(fz, vx);
            assert!((f + full).abs() < 1e-3 * full, "at {vx}: {f}");
            assert!((tyre.rolling_resistance_force(fz, -vx) - full).abs() < 1e-3 * full);
        }
        assert_eq!(tyre.rolling_resistance_force(0.0, 10.0), 0.0);
        // Through standstill: opposes vx, monotonic, slope-bounded.
        let slope_bound = full / tyre.low_speed;
        let mut previous = f64::INFINITY;
        for i in -2000..=2000 {
            let vx = i as f64 * 1e-3;
            let f = tyre.rolling_resistance_force(fz, vx);
            assert!(f * vx <= 0.0, "not opposing at {vx}");
            assert!(f.abs() <= slope_bound * vx.abs() + 1e-12, "jump at {vx}");
            assert!(f <= previous, "not monotonic at {vx}");
            previous = f;
        }
    }

    #[test]
    fn effective_radius_bounds() {
        let tyre = Tyre::study_default();
        assert_eq!(tyre.effective_radius(0.0), 0.261);
        assert_eq!(tyre.effective_radius(-500.0), 0.261);
        let r = tyre.effective_radius(3100.0);
        assert!((r - 0.251).abs() < 1e-12, "{r}");
        assert!((tyre.effective_radius(1e7) - 0.9 * 0.261).abs() < 1e-15);
        for i in 0..=200 {
            let r = tyre.effective_radius(i as f64 * 100.0);
            assert!((0.9 * 0.261..=0.261).contains(&r));
        }
    }
}
