//! Every parameter of the vehicle model with its default and where the default comes from.
//!
//! Values marked "study" are from Broniszewski & Piechna (2019), Table 4 (see
//! `../shared/PAPER.md`). Values the study does not give are chosen for a small two-seater of
//! the class of its reference car, the Honda CRX del Sol (public data: wheelbase 2370 mm, curb
//! weight 1041-1180 kg, about 59:41 front/rear unladen, two occupants behind the front axle).

use serde::{Deserialize, Serialize};

use crate::suspension::DamperSettings;
use crate::tyre::Tyre;

/// Standard gravity (m/s^2).
pub const GRAVITY: f64 = 9.80665;

/// Limits of the parameters (SI units of each parameter): the Vehicle FMU declares them as
/// its variables' min and max, and [`VehicleParameters::validate`] checks them, so the two
/// read one source.
pub mod limits {
    /// Parameters that must be positive (masses, inertias, lengths, rates, speeds, the
    /// Magic Formula's B, C and D) are greater than this.
    pub const POSITIVE_ABOVE: f64 = 0.0;
    /// Parameters that must not be negative (damping, torques, gains, angles, rolling
    /// resistance) are at least this.
    pub const NON_NEGATIVE_MIN: f64 = 0.0;
    /// The longest internal substep (s) that still resolves the 16 Hz wheel hop.
    pub const SUBSTEP_MAX: f64 = 0.01;
}

/// How the brakes are driven once the braking decision is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BrakeMode {
    /// The study's simplified ABS: the torque ramps to full and drives the tyres past their
    /// force peak into lock.
    Lock = 1,
    /// A slip-target controller that holds each axle at its Magic Formula peak.
    Abs = 2,
}

/// What the rear wing does at the braking decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WingMode {
    /// Scenario A: the wing stays at 0.
    Stationary = 1,
    /// Scenario B: the wing swings to its air-brake angle at a constant rate.
    Moving = 2,
}

/// What the car does once it has stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum AtStandstill {
    /// The run ends at the stop: `fmi2DoStep` returns fmi2Discard with fmi2Terminated, and
    /// every later step repeats it.
    Terminate = 1,
    /// The car stays at rest where it stopped (position, heave and pitch frozen, every speed
    /// and rate zero, no acceleration), and every step returns fmi2OK: for hosts that treat
    /// fmi2Discard as an error and run to their own stop time.
    Hold = 2,
}

/// The vehicle's parameters (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleParameters {
    /// Sprung mass with two occupants (kg). Study: 1300 kg.
    pub sprung_mass: f64,
    /// Pitch moment of inertia of the sprung mass about its CG (kg m^2). Study: 1200 kg m^2.
    pub pitch_inertia: f64,
    /// Wheelbase (m). CRX del Sol: 2.370 m.
    pub wheelbase: f64,
    /// Distance from the front axle back to the sprung CG (m). 0.44 L puts 56 % of the sprung
    /// weight on the front axle: the unladen 59:41 split with two occupants behind the front
    /// axle.
    pub cg_to_front_axle: f64,
    /// Height of the sprung CG above the road at the design position (m). 0.48 m, typical
    /// of a low two-seater (height 1.255 m).
    pub cg_height: f64,
    /// Unsprung mass of the front axle, both corners (kg): 2 x 35 kg (wheel, tyre, brake,
    /// upright, half the links) for 14-inch wheels.
    pub unsprung_mass_front: f64,
    /// Unsprung mass of the rear axle, both corners (kg): 2 x 30 kg.
    pub unsprung_mass_rear: f64,
    /// Spin inertia of one wheel with tyre and brake disc (kg m^2): 0.9 kg m^2, typical of a
    /// 165/65 R14 wheel.
    pub wheel_inertia: f64,
    /// Suspension wheel rate per front corner (N/m). Study: 61 N/mm.
    pub spring_rate_front: f64,
    /// Suspension wheel rate per rear corner (N/m). Study: 44 N/mm.
    pub spring_rate_rear: f64,
    /// Front damper, per corner (force at the wheel against compression speed).
    pub damper_front: DamperSettings,
    /// Rear damper, per corner.
    pub damper_rear: DamperSettings,
    /// The tyre (all four alike).
    pub tyre: Tyre,
    /// Suspension travel (m, either way from design) before the bump stops engage: 0.07 m.
    pub bump_stop_clearance: f64,
    /// Bump-stop rate per corner once engaged (N/m): 500 N/mm, a stiff elastomer.
    pub bump_stop_rate: f64,
    /// Maximum brake torque of the front axle (N m): 3000 N m, enough to lock both front
    /// wheels even under full load transfer (peak tyre force x radius is about 2100 N m).
    pub brake_torque_front: f64,
    /// Maximum brake torque of the rear axle (N m): 1500 N m (rear about 1/3 of the total).
    pub brake_torque_rear: f64,
    /// Time of the braking decision (s).
    pub brake_start: f64,
    /// Time for the brake torque to rise from zero to full (s). Study: 0.5 s.
    pub brake_ramp_time: f64,
    /// Brake mode.
    pub brake_mode: BrakeMode,
    /// Proportional gain of the ABS slip controller (N m per unit slip): corrects the
    /// feed-forward torque towards the target slip.
    pub abs_gain: f64,
    /// Wing mode.
    pub wing_mode: WingMode,
    /// Air-brake wing angle (rad). Study: 50 degrees.
    pub wing_max_angle: f64,
    /// Wing rotation rate (rad/s). Study: 5.82 rad/s (50 degrees in 0.15 s).
    pub wing_rate: f64,
    /// Time from the braking decision to the start of the wing's swing in
    /// [`WingMode::Moving`] (s): the actuator's dead time, for sweeping how much of the air
    /// brake's gain a late deployment loses. 0 s: the study's wing swings at the decision.
    pub wing_delay: f64,
    /// Initial (cruising) speed (m/s). Study: 40.31 m/s (145 km/h).
    pub initial_speed: f64,
    /// Speed below which the car counts as stopped (m/s).
    pub stop_speed: f64,
    /// What the car does once stopped: end the run (the default) or stay at rest.
    pub at_standstill: AtStandstill,
    /// Internal integration substep (s); communication steps are split into substeps of
    /// this length (a step that is not a whole number of substeps uses equal, slightly
    /// shorter ones).
    pub substep: f64,
}

impl Default for VehicleParameters {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl VehicleParameters {
    /// The defaults, each with its source in the field's documentation: the Vehicle FMU's
    /// start values are read from here, so what a host sees before setting a parameter and
    /// what the model starts from are one fact.
    pub const DEFAULT: Self = Self {
        sprung_mass: 1300.0,
        pitch_inertia: 1200.0,
        wheelbase: 2.370,
        cg_to_front_axle: 0.44 * 2.370,
        cg_height: 0.48,
        unsprung_mass_front: 70.0,
        unsprung_mass_rear: 60.0,
        wheel_inertia: 0.9,
        spring_rate_front: 61.0e3,
        spring_rate_rear: 44.0e3,
        damper_front: DamperSettings::SPORTS_FRONT,
        damper_rear: DamperSettings::SPORTS_REAR,
        tyre: Tyre::study_default(),
        bump_stop_clearance: 0.07,
        bump_stop_rate: 500.0e3,
        brake_torque_front: 3000.0,
        brake_torque_rear: 1500.0,
        brake_start: 0.0,
        brake_ramp_time: 0.5,
        brake_mode: BrakeMode::Lock,
        abs_gain: 20_000.0,
        wing_mode: WingMode::Stationary,
        wing_max_angle: 50.0_f64.to_radians(),
        wing_rate: 5.82,
        wing_delay: 0.0,
        initial_speed: 40.31,
        stop_speed: 0.01,
        at_standstill: AtStandstill::Terminate,
        substep: 2.0e-4,
    };

    /// Distance from the sprung CG back to the rear axle (m).
    pub fn cg_to_rear_axle(&self) -> f64 {
        self.wheelbase - self.cg_to_front_axle
    }

    /// Total mass: sprung plus both unsprung axles (kg).
    pub fn total_mass(&self) -> f64 {
        self.sprung_mass + self.unsprung_mass_front + self.unsprung_mass_rear
    }

    /// Checks that the parameters describe a physical car: each in its range of [`limits`]
    /// (the ranges the Vehicle FMU declares), and the CG between the axles. The message
    /// names the first offending parameter by its FMI variable name.
    pub fn validate(&self) -> Result<(), String> {
        use limits::{NON_NEGATIVE_MIN, POSITIVE_ABOVE, SUBSTEP_MAX};
        // One check and one message for every parameter of a kind.
        each_admitted(
            &self.positive(),
            |v| v > POSITIVE_ABOVE,
            &format!("> {POSITIVE_ABOVE}"),
        )?;
        each_admitted(
            &self.non_negative(),
            |v| v >= NON_NEGATIVE_MIN,
            &format!(">= {NON_NEGATIVE_MIN}"),
        )?;
        for (name, value) in [
            ("brake_start", self.brake_start),
            ("mf_E", self.tyre.magic_formula.e),
        ] {
            if !value.is_finite() {
                return Err(format!("{name} = {value} must be finite"));
            }
        }
        if self.substep > SUBSTEP_MAX {
            return Err(format!(
                "substep = {} s is too long for the 16 Hz wheel hop (at most {SUBSTEP_MAX} s)",
                self.substep
            ));
        }
        if self.cg_to_front_axle >= self.wheelbase {
            return Err(format!(
                "cg_to_front_axle = {} m must lie between the axles (0, {} m)",
                self.cg_to_front_axle, self.wheelbase
            ));
        }
        Ok(())
    }

    /// The parameters that must be > [`limits::POSITIVE_ABOVE`], by FMI variable name.
    fn positive(&self) -> [(&'static str, f64); 22] {
        let tyre = &self.tyre;
        [
            ("sprung_mass", self.sprung_mass),
            ("pitch_inertia", self.pitch_inertia),
            ("wheelbase", self.wheelbase),
            ("cg_to_front_axle", self.cg_to_front_axle),
            ("cg_height", self.cg_height),
            ("unsprung_mass_front", self.unsprung_mass_front),
            ("unsprung_mass_rear", self.unsprung_mass_rear),
            ("wheel_inertia", self.wheel_inertia),
            ("spring_rate_front", self.spring_rate_front),
            ("spring_rate_rear", self.spring_rate_rear),
            ("damper_front_knee", self.damper_front.knee),
            ("damper_rear_knee", self.damper_rear.knee),
            ("bump_stop_clearance", self.bump_stop_clearance),
            ("tyre_free_radius", tyre.free_radius),
            ("tyre_vertical_stiffness", tyre.vertical_stiffness),
            ("road_friction", tyre.road_friction_scale),
            ("mf_B", tyre.magic_formula.b),
            ("mf_C", tyre.magic_formula.c),
            ("mf_D", tyre.magic_formula.d),
            ("tyre_low_speed", tyre.low_speed),
            ("stop_speed", self.stop_speed),
            ("substep", self.substep),
        ]
    }

    /// The parameters that must be >= [`limits::NON_NEGATIVE_MIN`], by FMI variable name.
    fn non_negative(&self) -> [(&'static str, f64); 20] {
        let (front, rear, tyre) = (&self.damper_front, &self.damper_rear, &self.tyre);
        [
            ("damper_front_bump_low", front.bump_low),
            ("damper_front_bump_high", front.bump_high),
            ("damper_front_rebound_low", front.rebound_low),
            ("damper_front_rebound_high", front.rebound_high),
            ("damper_rear_bump_low", rear.bump_low),
            ("damper_rear_bump_high", rear.bump_high),
            ("damper_rear_rebound_low", rear.rebound_low),
            ("damper_rear_rebound_high", rear.rebound_high),
            ("bump_stop_rate", self.bump_stop_rate),
            ("tyre_vertical_damping", tyre.vertical_damping),
            ("rolling_resistance", tyre.rolling_resistance),
            ("brake_torque_front", self.brake_torque_front),
            ("brake_torque_rear", self.brake_torque_rear),
            ("brake_ramp_time", self.brake_ramp_time),
            ("abs_gain", self.abs_gain),
            ("wing_max_angle", self.wing_max_angle),
            ("wing_rotation_rate", self.wing_rate),
            ("wing_delay", self.wing_delay),
            ("v0", self.initial_speed),
            ("friction_speed_decay", tyre.friction_speed_decay),
        ]
    }
}

/// Checks that every `(name, value)` is finite and `admits` it; the message names the first
/// that is not and says `rule` (e.g. "> 0").
fn each_admitted(
    parameters: &[(&str, f64)],
    admits: impl Fn(f64) -> bool,
    rule: &str,
) -> Result<(), String> {
    match parameters
        .iter()
        .find(|(_, value)| !(value.is_finite() && admits(*value)))
    {
        Some((name, value)) => Err(format!("{name} = {value} must be finite and {rule}")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_each_parameter_as_the_fmu_does() {
        let check = |params: VehicleParameters| params.validate().unwrap_err();
        let d = VehicleParameters::DEFAULT;
        assert_eq!(d.validate(), Ok(()));
        let slow = VehicleParameters {
            initial_speed: -1.0,
            ..d.clone()
        };
        assert_eq!(check(slow), "v0 = -1 must be finite and >= 0");
        let damper_rear = DamperSettings {
            knee: 0.0,
            ..DamperSettings::SPORTS_REAR
        };
        let kneeless = VehicleParameters {
            damper_rear,
            ..d.clone()
        };
        assert_eq!(
            check(kneeless),
            "damper_rear_knee = 0 must be finite and > 0"
        );
        let coarse = VehicleParameters {
            substep: 0.02,
            ..d.clone()
        };
        assert!(check(coarse).starts_with("substep = 0.02 s is too long"));
        let nose_heavy = VehicleParameters {
            cg_to_front_axle: 3.0,
            ..d
        };
        assert!(check(nose_heavy).starts_with("cg_to_front_axle = 3 m must lie between"));
    }
}
