//! The Vehicle FMU: a pitch-plane braking model of the study's small sports car, the part
//! MSC.Adams/Car played in the study: body, suspension, Magic Formula tyres, brakes with the
//! study's torque ramp (lock or ABS), and the rear wing's actuator, driven by aerodynamic
//! loads from the Flow FMU.
//!
//! When the car stops, the parameter `at_standstill` decides what follows: `terminate` (the
//! default) ends the run, `fmi2DoStep` returning fmi2Discard with fmi2Terminated; `hold`
//! keeps the car at rest where it stopped and returns fmi2OK from every later step, for hosts
//! that treat fmi2Discard as an error (fmu-manipulation-toolbox's container) and run on to
//! their own stop time.
//!
//! Modules: [`params`] (every default, with its source), [`tyre`], [`suspension`],
//! [`brakes`], [`model`] (equations of motion), [`integrator`] (substeps, standstill), and
//! this file: the FMI variables and the `Slave`.

#![forbid(unsafe_code)]

pub mod brakes;
pub mod integrator;
pub mod model;
pub mod params;
pub mod suspension;
pub mod tyre;

use fmi2::{
    DefaultExperimentInfo, EnumerationTypeInfo, InstantiateContext, Logger, ModelInfo, Slave,
    SlaveError, StepOutcome, Variable,
};
use serde::{Deserialize, Serialize};

use integrator::{Advance, Simulation};
use model::AeroLoads;
use params::{AtStandstill, BrakeMode, VehicleParameters, WingMode, limits};

/// The Vehicle slave: parameters, the held aerodynamic inputs and the running simulation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Vehicle {
    /// Parameters as set by the host (applied at initialization).
    pub params: VehicleParameters,
    /// Aerodynamic inputs (ISO 8855, about the actual CG).
    pub aero: AeroLoads,
    /// The car.
    pub sim: Simulation,
}

impl Vehicle {
    fn set_aero(&mut self, change: impl FnOnce(&mut AeroLoads)) {
        change(&mut self.aero);
        self.sim.set_aero(self.aero);
    }

    /// Front/rear axle load ratio (dimensionless).
    pub fn load_ratio(&self) -> f64 {
        let rear = self.sim.eval.fz_rear;
        if rear > 0.0 {
            self.sim.eval.fz_front / rear
        } else {
            f64::MAX
        }
    }
}

/// Value references, named once here and used by the table. Each getter family (Real,
/// Integer for the enumerations, Boolean) numbers its own: parameters from 0, the Real
/// inputs from 100 and the Real outputs from 200.
mod vr {
    // Real.
    pub const SPRUNG_MASS: u32 = 0;
    pub const PITCH_INERTIA: u32 = 1;
    pub const WHEELBASE: u32 = 2;
    pub const CG_TO_FRONT_AXLE: u32 = 3;
    pub const CG_HEIGHT: u32 = 4;
    pub const UNSPRUNG_MASS_FRONT: u32 = 5;
    pub const UNSPRUNG_MASS_REAR: u32 = 6;
    pub const WHEEL_INERTIA: u32 = 7;
    pub const SPRING_RATE_FRONT: u32 = 8;
    pub const SPRING_RATE_REAR: u32 = 9;
    pub const DAMPER_FRONT_KNEE: u32 = 10;
    pub const DAMPER_FRONT_BUMP_LOW: u32 = 11;
    pub const DAMPER_FRONT_BUMP_HIGH: u32 = 12;
    pub const DAMPER_FRONT_REBOUND_LOW: u32 = 13;
    pub const DAMPER_FRONT_REBOUND_HIGH: u32 = 14;
    pub const DAMPER_REAR_KNEE: u32 = 15;
    pub const DAMPER_REAR_BUMP_LOW: u32 = 16;
    pub const DAMPER_REAR_BUMP_HIGH: u32 = 17;
    pub const DAMPER_REAR_REBOUND_LOW: u32 = 18;
    pub const DAMPER_REAR_REBOUND_HIGH: u32 = 19;
    pub const BUMP_STOP_CLEARANCE: u32 = 20;
    pub const BUMP_STOP_RATE: u32 = 21;
    pub const TYRE_FREE_RADIUS: u32 = 22;
    pub const TYRE_VERTICAL_STIFFNESS: u32 = 23;
    pub const TYRE_VERTICAL_DAMPING: u32 = 24;
    pub const ROAD_FRICTION: u32 = 25;
    pub const MF_B: u32 = 26;
    pub const MF_C: u32 = 27;
    pub const MF_D: u32 = 28;
    pub const MF_E: u32 = 29;
    pub const ROLLING_RESISTANCE: u32 = 30;
    pub const TYRE_LOW_SPEED: u32 = 31;
    pub const BRAKE_TORQUE_FRONT: u32 = 32;
    pub const BRAKE_TORQUE_REAR: u32 = 33;
    pub const BRAKE_START: u32 = 34;
    pub const BRAKE_RAMP_TIME: u32 = 35;
    pub const ABS_GAIN: u32 = 36;
    pub const WING_MAX_ANGLE: u32 = 37;
    pub const WING_ROTATION_RATE: u32 = 38;
    pub const V0: u32 = 39;
    pub const STOP_SPEED: u32 = 40;
    pub const SUBSTEP: u32 = 41;
    pub const FRICTION_SPEED_DECAY: u32 = 42;
    pub const WING_DELAY: u32 = 43;
    pub const AERO_FX: u32 = 100;
    pub const AERO_FZ: u32 = 101;
    pub const AERO_MY: u32 = 102;
    pub const X: u32 = 200;
    pub const VX: u32 = 201;
    pub const AX: u32 = 202;
    pub const HEAVE: u32 = 203;
    pub const HEAVE_RATE: u32 = 204;
    pub const PITCH: u32 = 205;
    pub const PITCH_RATE: u32 = 206;
    pub const WING_ANGLE: u32 = 207;
    pub const WING_RATE: u32 = 208;
    pub const OMEGA_FRONT: u32 = 209;
    pub const OMEGA_REAR: u32 = 210;
    pub const SLIP_FRONT: u32 = 211;
    pub const SLIP_REAR: u32 = 212;
    pub const FZ_FRONT: u32 = 213;
    pub const FZ_REAR: u32 = 214;
    pub const LOAD_RATIO: u32 = 215;
    pub const FX_FRONT: u32 = 216;
    pub const FX_REAR: u32 = 217;
    pub const BRAKE_FRONT: u32 = 218;
    pub const BRAKE_REAR: u32 = 219;
    pub const DISTANCE: u32 = 220;
    // Integer.
    pub const BRAKE_MODE: u32 = 0;
    pub const WING_MODE: u32 = 1;
    pub const AT_STANDSTILL: u32 = 2;
    // Boolean.
    pub const STOPPED: u32 = 0;
}

type V = Variable<Vehicle>;

/// Where the parameters' start values come from.
const D: VehicleParameters = VehicleParameters::DEFAULT;
/// Where the aerodynamic inputs' start values come from.
const A: AeroLoads = AeroLoads::NONE;

fn brake_mode_value(mode: BrakeMode) -> i32 {
    mode as i32
}

fn wing_mode_value(mode: WingMode) -> i32 {
    mode as i32
}

fn at_standstill_value(mode: AtStandstill) -> i32 {
    mode as i32
}

impl Slave for Vehicle {
    const MODEL: ModelInfo = ModelInfo {
        model_name: "Vehicle",
        model_identifier: "Vehicle",
        guid: "{a3f1c9e2-7d4b-4e8a-9c61-2b5d8f0e7a13}",
        description: "Pitch-plane braking model of a small sports car: body, suspension, Magic Formula tyres, brake ramp with lock or ABS, rear-wing actuator",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperimentInfo {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.005,
        },
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        enumeration_types: &[
            EnumerationTypeInfo {
                name: "BrakeMode",
                description: "How the brakes are applied after the braking decision",
                items: &[
                    (
                        "lock",
                        BrakeMode::Lock as i32,
                        "The study's simplified ABS: torque ramps past the tyre peak into lock",
                    ),
                    (
                        "abs",
                        BrakeMode::Abs as i32,
                        "Slip-target controller holding each axle at its Magic Formula peak",
                    ),
                ],
            },
            EnumerationTypeInfo {
                name: "WingMode",
                description: "What the rear wing does at the braking decision",
                items: &[
                    (
                        "stationary",
                        WingMode::Stationary as i32,
                        "Scenario A: the wing stays at 0",
                    ),
                    (
                        "moving",
                        WingMode::Moving as i32,
                        "Scenario B: the wing swings to its air-brake angle",
                    ),
                ],
            },
            EnumerationTypeInfo {
                name: "AtStandstill",
                description: "What the car does once it has stopped",
                items: &[
                    (
                        "terminate",
                        AtStandstill::Terminate as i32,
                        "The run ends: fmi2DoStep returns fmi2Discard with fmi2Terminated",
                    ),
                    (
                        "hold",
                        AtStandstill::Hold as i32,
                        "The car stays at rest where it stopped and every step returns fmi2OK",
                    ),
                ],
            },
        ],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter("sprung_mass", vr::SPRUNG_MASS, |s| s.params.sprung_mass, |s, v| s.params.sprung_mass = v)
            .describe("Sprung mass with two occupants (study: 1300 kg)")
            .unit("kg")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.sprung_mass),
        V::real_parameter("pitch_inertia", vr::PITCH_INERTIA, |s| s.params.pitch_inertia, |s, v| s.params.pitch_inertia = v)
            .describe("Pitch moment of inertia of the sprung mass (study: 1200 kg m2)")
            .unit("kg.m2")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.pitch_inertia),
        V::real_parameter("wheelbase", vr::WHEELBASE, |s| s.params.wheelbase, |s, v| s.params.wheelbase = v)
            .describe("Wheelbase (CRX del Sol: 2.37 m)")
            .unit("m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.wheelbase),
        V::real_parameter("cg_to_front_axle", vr::CG_TO_FRONT_AXLE, |s| s.params.cg_to_front_axle, |s, v| s.params.cg_to_front_axle = v)
            .describe("Distance from the front axle back to the sprung CG (0.44 L: 56 % front)")
            .unit("m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.cg_to_front_axle),
        V::real_parameter("cg_height", vr::CG_HEIGHT, |s| s.params.cg_height, |s, v| s.params.cg_height = v)
            .describe("Height of the sprung CG above the road at design position")
            .unit("m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.cg_height),
        V::real_parameter("unsprung_mass_front", vr::UNSPRUNG_MASS_FRONT, |s| s.params.unsprung_mass_front, |s, v| s.params.unsprung_mass_front = v)
            .describe("Unsprung mass of the front axle, both corners")
            .unit("kg")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.unsprung_mass_front),
        V::real_parameter("unsprung_mass_rear", vr::UNSPRUNG_MASS_REAR, |s| s.params.unsprung_mass_rear, |s, v| s.params.unsprung_mass_rear = v)
            .describe("Unsprung mass of the rear axle, both corners")
            .unit("kg")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.unsprung_mass_rear),
        V::real_parameter("wheel_inertia", vr::WHEEL_INERTIA, |s| s.params.wheel_inertia, |s, v| s.params.wheel_inertia = v)
            .describe("Spin inertia of one wheel with tyre and brake disc")
            .unit("kg.m2")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.wheel_inertia),
        V::real_parameter("spring_rate_front", vr::SPRING_RATE_FRONT, |s| s.params.spring_rate_front, |s, v| s.params.spring_rate_front = v)
            .describe("Suspension wheel rate per front corner (study: 61 N/mm)")
            .unit("N/m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.spring_rate_front),
        V::real_parameter("spring_rate_rear", vr::SPRING_RATE_REAR, |s| s.params.spring_rate_rear, |s, v| s.params.spring_rate_rear = v)
            .describe("Suspension wheel rate per rear corner (study: 44 N/mm)")
            .unit("N/m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.spring_rate_rear),
        V::real_parameter("damper_front_knee", vr::DAMPER_FRONT_KNEE, |s| s.params.damper_front.knee, |s, v| s.params.damper_front.knee = v)
            .describe("Front damper: speed where low-speed damping ends")
            .unit("m/s")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.damper_front.knee),
        V::real_parameter("damper_front_bump_low", vr::DAMPER_FRONT_BUMP_LOW, |s| s.params.damper_front.bump_low, |s, v| s.params.damper_front.bump_low = v)
            .describe("Front damper per corner: low-speed bump damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_front.bump_low),
        V::real_parameter("damper_front_bump_high", vr::DAMPER_FRONT_BUMP_HIGH, |s| s.params.damper_front.bump_high, |s, v| s.params.damper_front.bump_high = v)
            .describe("Front damper per corner: high-speed bump damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_front.bump_high),
        V::real_parameter("damper_front_rebound_low", vr::DAMPER_FRONT_REBOUND_LOW, |s| s.params.damper_front.rebound_low, |s, v| s.params.damper_front.rebound_low = v)
            .describe("Front damper per corner: low-speed rebound damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_front.rebound_low),
        V::real_parameter("damper_front_rebound_high", vr::DAMPER_FRONT_REBOUND_HIGH, |s| s.params.damper_front.rebound_high, |s, v| s.params.damper_front.rebound_high = v)
            .describe("Front damper per corner: high-speed rebound damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_front.rebound_high),
        V::real_parameter("damper_rear_knee", vr::DAMPER_REAR_KNEE, |s| s.params.damper_rear.knee, |s, v| s.params.damper_rear.knee = v)
            .describe("Rear damper: speed where low-speed damping ends")
            .unit("m/s")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.damper_rear.knee),
        V::real_parameter("damper_rear_bump_low", vr::DAMPER_REAR_BUMP_LOW, |s| s.params.damper_rear.bump_low, |s, v| s.params.damper_rear.bump_low = v)
            .describe("Rear damper per corner: low-speed bump damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_rear.bump_low),
        V::real_parameter("damper_rear_bump_high", vr::DAMPER_REAR_BUMP_HIGH, |s| s.params.damper_rear.bump_high, |s, v| s.params.damper_rear.bump_high = v)
            .describe("Rear damper per corner: high-speed bump damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_rear.bump_high),
        V::real_parameter("damper_rear_rebound_low", vr::DAMPER_REAR_REBOUND_LOW, |s| s.params.damper_rear.rebound_low, |s, v| s.params.damper_rear.rebound_low = v)
            .describe("Rear damper per corner: low-speed rebound damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_rear.rebound_low),
        V::real_parameter("damper_rear_rebound_high", vr::DAMPER_REAR_REBOUND_HIGH, |s| s.params.damper_rear.rebound_high, |s, v| s.params.damper_rear.rebound_high = v)
            .describe("Rear damper per corner: high-speed rebound damping")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.damper_rear.rebound_high),
        V::real_parameter("bump_stop_clearance", vr::BUMP_STOP_CLEARANCE, |s| s.params.bump_stop_clearance, |s, v| s.params.bump_stop_clearance = v)
            .describe("Suspension travel from design before the bump stops engage")
            .unit("m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.bump_stop_clearance),
        V::real_parameter("bump_stop_rate", vr::BUMP_STOP_RATE, |s| s.params.bump_stop_rate, |s, v| s.params.bump_stop_rate = v)
            .describe("Bump-stop rate per corner once engaged")
            .unit("N/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.bump_stop_rate),
        V::real_parameter("tyre_free_radius", vr::TYRE_FREE_RADIUS, |s| s.params.tyre.free_radius, |s, v| s.params.tyre.free_radius = v)
            .describe("Tyre free radius (study: 261 mm)")
            .unit("m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.free_radius),
        V::real_parameter("tyre_vertical_stiffness", vr::TYRE_VERTICAL_STIFFNESS, |s| s.params.tyre.vertical_stiffness, |s, v| s.params.tyre.vertical_stiffness = v)
            .describe("Tyre vertical stiffness per tyre (study: 310 N/mm)")
            .unit("N/m")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.vertical_stiffness),
        V::real_parameter("tyre_vertical_damping", vr::TYRE_VERTICAL_DAMPING, |s| s.params.tyre.vertical_damping, |s, v| s.params.tyre.vertical_damping = v)
            .describe("Tyre vertical damping per tyre (study: 3.1 N s/mm)")
            .unit("N.s/m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.tyre.vertical_damping),
        V::real_parameter("road_friction", vr::ROAD_FRICTION, |s| s.params.tyre.road_friction_scale, |s, v| s.params.tyre.road_friction_scale = v)
            .describe("Road friction: scales the tyre's own peak friction as in Adams road files (study: 0.71)")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.road_friction_scale),
        V::real_parameter("mf_B", vr::MF_B, |s| s.params.tyre.magic_formula.b, |s, v| s.params.tyre.magic_formula.b = v)
            .describe("Magic Formula stiffness factor B of the tyre on a nominal road")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.magic_formula.b),
        V::real_parameter("mf_C", vr::MF_C, |s| s.params.tyre.magic_formula.c, |s, v| s.params.tyre.magic_formula.c = v)
            .describe("Magic Formula shape factor C")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.magic_formula.c),
        V::real_parameter("mf_D", vr::MF_D, |s| s.params.tyre.magic_formula.d, |s, v| s.params.tyre.magic_formula.d = v)
            .describe("Magic Formula peak factor D: the tyre's own peak friction on a nominal road")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.magic_formula.d),
        V::real_parameter("mf_E", vr::MF_E, |s| s.params.tyre.magic_formula.e, |s, v| s.params.tyre.magic_formula.e = v)
            .describe("Magic Formula curvature factor E")
            .start(D.tyre.magic_formula.e),
        V::real_parameter("rolling_resistance", vr::ROLLING_RESISTANCE, |s| s.params.tyre.rolling_resistance, |s, v| s.params.tyre.rolling_resistance = v)
            .describe("Rolling resistance coefficient")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.tyre.rolling_resistance),
        V::real_parameter("tyre_low_speed", vr::TYRE_LOW_SPEED, |s| s.params.tyre.low_speed, |s, v| s.params.tyre.low_speed = v)
            .describe("Speed below which the slip definition uses this speed as its denominator")
            .unit("m/s")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.tyre.low_speed),
        V::real_parameter("brake_torque_front", vr::BRAKE_TORQUE_FRONT, |s| s.params.brake_torque_front, |s, v| s.params.brake_torque_front = v)
            .describe("Full brake torque of the front axle")
            .unit("N.m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.brake_torque_front),
        V::real_parameter("brake_torque_rear", vr::BRAKE_TORQUE_REAR, |s| s.params.brake_torque_rear, |s, v| s.params.brake_torque_rear = v)
            .describe("Full brake torque of the rear axle")
            .unit("N.m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.brake_torque_rear),
        V::real_parameter("brake_start", vr::BRAKE_START, |s| s.params.brake_start, |s, v| s.params.brake_start = v)
            .describe("Time of the braking decision")
            .unit("s")
            .start(D.brake_start),
        V::real_parameter("brake_ramp_time", vr::BRAKE_RAMP_TIME, |s| s.params.brake_ramp_time, |s, v| s.params.brake_ramp_time = v)
            .describe("Time for the brake torque to rise from zero to full (study: 0.5 s)")
            .unit("s")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.brake_ramp_time),
        V::real_parameter("abs_gain", vr::ABS_GAIN, |s| s.params.abs_gain, |s, v| s.params.abs_gain = v)
            .describe("ABS: brake torque correction per unit slip error")
            .unit("N.m")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.abs_gain),
        V::real_parameter("wing_max_angle", vr::WING_MAX_ANGLE, |s| s.params.wing_max_angle, |s, v| s.params.wing_max_angle = v)
            .describe("Air-brake wing angle (study: 50 degrees)")
            .unit("rad")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.wing_max_angle),
        V::real_parameter("wing_rotation_rate", vr::WING_ROTATION_RATE, |s| s.params.wing_rate, |s, v| s.params.wing_rate = v)
            .describe("Wing rotation rate when moving (study: 5.82 rad/s)")
            .unit("rad/s")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.wing_rate),
        V::real_parameter("wing_delay", vr::WING_DELAY, |s| s.params.wing_delay, |s, v| s.params.wing_delay = v)
            .describe("Time from the braking decision to the start of the wing's swing (moving wing)")
            .unit("s")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.wing_delay),
        V::real_parameter("v0", vr::V0, |s| s.params.initial_speed, |s, v| s.params.initial_speed = v)
            .describe("Initial cruising speed (study: 40.31 m/s)")
            .unit("m/s")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.initial_speed),
        V::real_parameter("friction_speed_decay", vr::FRICTION_SPEED_DECAY, |s| s.params.tyre.friction_speed_decay, |s, v| s.params.tyre.friction_speed_decay = v)
            .describe("Friction decay with sliding speed (MF-Tyre LMUV): mu / (1 + decay Vs / 16.7 m/s)")
            .min(limits::NON_NEGATIVE_MIN)
            .start(D.tyre.friction_speed_decay),
        V::real_parameter("stop_speed", vr::STOP_SPEED, |s| s.params.stop_speed, |s, v| s.params.stop_speed = v)
            .describe("Speed below which the car counts as stopped (at_standstill says what follows)")
            .unit("m/s")
            .greater_than(limits::POSITIVE_ABOVE)
            .start(D.stop_speed),
        V::real_parameter("substep", vr::SUBSTEP, |s| s.params.substep, |s, v| s.params.substep = v)
            .describe("Internal integration substep")
            .unit("s")
            .greater_than(limits::POSITIVE_ABOVE)
            .max(limits::SUBSTEP_MAX)
            .start(D.substep),
        V::enumeration_parameter("brake_mode", vr::BRAKE_MODE, "BrakeMode", |s| brake_mode_value(s.params.brake_mode), |s, v| {
            s.params.brake_mode = if v == BrakeMode::Abs as i32 { BrakeMode::Abs } else { BrakeMode::Lock }
        })
        .describe("How the brakes are applied")
        .start_integer(D.brake_mode as i32),
        V::enumeration_parameter("wing_mode", vr::WING_MODE, "WingMode", |s| wing_mode_value(s.params.wing_mode), |s, v| {
            s.params.wing_mode = if v == WingMode::Moving as i32 { WingMode::Moving } else { WingMode::Stationary }
        })
        .describe("What the rear wing does at the braking decision")
        .start_integer(D.wing_mode as i32),
        V::enumeration_parameter("at_standstill", vr::AT_STANDSTILL, "AtStandstill", |s| at_standstill_value(s.params.at_standstill), |s, v| {
            s.params.at_standstill = if v == AtStandstill::Hold as i32 { AtStandstill::Hold } else { AtStandstill::Terminate }
        })
        .describe("What the car does once stopped: end the run, or stay at rest with every step fmi2OK")
        .start_integer(D.at_standstill as i32),
        V::real_input("aero_Fx", vr::AERO_FX, |s| s.aero.fx, |s, v| s.set_aero(|a| a.fx = v))
            .describe("Aerodynamic longitudinal force on the body (ISO 8855; drag is negative)")
            .unit("N")
            .start(A.fx),
        V::real_input("aero_Fz", vr::AERO_FZ, |s| s.aero.fz, |s, v| s.set_aero(|a| a.fz = v))
            .describe("Aerodynamic vertical force on the body (ISO 8855; downforce is negative)")
            .unit("N")
            .start(A.fz),
        V::real_input("aero_My", vr::AERO_MY, |s| s.aero.my, |s, v| s.set_aero(|a| a.my = v))
            .describe("Aerodynamic pitching moment about the actual CG (nose-down positive)")
            .unit("N.m")
            .start(A.my),
        V::real_output("x", vr::X, |s| s.sim.state.x).describe("CG position along the road").unit("m").depends_on(&[]),
        V::real_output("vx", vr::VX, |s| s.sim.state.vx).describe("Forward speed").unit("m/s").depends_on(&[]),
        V::real_output("ax", vr::AX, |s| s.sim.eval.ax)
            .describe("Longitudinal acceleration (braking is negative)")
            .unit("m/s2"),
        V::real_output("heave", vr::HEAVE, |s| s.sim.state.heave)
            .describe("CG vertical displacement from the design position (up)")
            .unit("m")
            .depends_on(&[]),
        V::real_output("heave_rate", vr::HEAVE_RATE, |s| s.sim.state.heave_rate).describe("Heave rate").unit("m/s").depends_on(&[]),
        V::real_output("pitch", vr::PITCH, |s| s.sim.state.pitch)
            .describe("Pitch angle from design (nose-down positive)")
            .unit("rad")
            .depends_on(&[]),
        V::real_output("pitch_rate", vr::PITCH_RATE, |s| s.sim.state.pitch_rate).describe("Pitch rate").unit("rad/s").depends_on(&[]),
        V::real_output("wing_angle", vr::WING_ANGLE, |s| s.sim.wing().0)
            .describe("Wing angle relative to the body (0 = zero position)")
            .unit("rad")
            .depends_on(&[]),
        V::real_output("wing_rate", vr::WING_RATE, |s| s.sim.wing().1).describe("Wing angular rate").unit("rad/s").depends_on(&[]),
        V::real_output("omega_front", vr::OMEGA_FRONT, |s| s.sim.state.omega_front).describe("Front wheel speed").unit("rad/s").depends_on(&[]),
        V::real_output("omega_rear", vr::OMEGA_REAR, |s| s.sim.state.omega_rear).describe("Rear wheel speed").unit("rad/s").depends_on(&[]),
        V::real_output("slip_front", vr::SLIP_FRONT, |s| s.sim.eval.slip_front).describe("Front longitudinal slip ratio (braking negative)"),
        V::real_output("slip_rear", vr::SLIP_REAR, |s| s.sim.eval.slip_rear).describe("Rear longitudinal slip ratio"),
        V::real_output("Fz_front", vr::FZ_FRONT, |s| s.sim.eval.fz_front).describe("Front axle normal load from the road").unit("N"),
        V::real_output("Fz_rear", vr::FZ_REAR, |s| s.sim.eval.fz_rear).describe("Rear axle normal load from the road").unit("N"),
        V::real_output("load_ratio", vr::LOAD_RATIO, Vehicle::load_ratio).describe("Front/rear axle normal load ratio"),
        V::real_output("Fx_front", vr::FX_FRONT, |s| s.sim.eval.fx_front).describe("Front axle longitudinal tyre force").unit("N"),
        V::real_output("Fx_rear", vr::FX_REAR, |s| s.sim.eval.fx_rear).describe("Rear axle longitudinal tyre force").unit("N"),
        V::real_output("brake_front", vr::BRAKE_FRONT, |s| s.sim.eval.brake_front).describe("Front axle brake torque applied").unit("N.m"),
        V::real_output("brake_rear", vr::BRAKE_REAR, |s| s.sim.eval.brake_rear).describe("Rear axle brake torque applied").unit("N.m"),
        V::real_output("distance", vr::DISTANCE, |s| s.sim.state.x - s.sim.start_x)
            .describe("Distance travelled since the start")
            .unit("m")
            .depends_on(&[]),
        V::boolean_output("stopped", vr::STOPPED, |s| s.sim.stopped).describe("The car has stopped").depends_on(&[]),
    ];

    fn instantiate(_context: &InstantiateContext) -> Result<Self, SlaveError> {
        let params = VehicleParameters::DEFAULT;
        let aero = AeroLoads::NONE;
        let sim = Simulation::start(params.clone(), aero, 0.0).map_err(SlaveError::new)?;
        Ok(Vehicle { params, aero, sim })
    }

    fn initialize(&mut self, start_time: f64, _log: &Logger) -> Result<(), SlaveError> {
        self.sim = Simulation::start(self.params.clone(), self.aero, start_time)
            .map_err(SlaveError::new)?;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<StepOutcome, SlaveError> {
        if self.sim.held() {
            self.sim.hold_until(time + step);
            return Ok(StepOutcome::Complete);
        }
        if self.sim.stopped {
            return Ok(StepOutcome::Terminate {
                time: self.sim.time,
                reason: "the car has stopped".into(),
            });
        }
        match self.sim.advance(time, step) {
            Advance::Complete => Ok(StepOutcome::Complete),
            Advance::Stopped(at) => {
                log.event(&format!(
                    "the car stopped at t = {at} s after {} m",
                    self.sim.state.x - self.sim.start_x
                ));
                if self.sim.held() {
                    self.sim.hold_until(time + step);
                    return Ok(StepOutcome::Complete);
                }
                Ok(StepOutcome::Terminate {
                    time: at,
                    reason: "the car has stopped".into(),
                })
            }
        }
    }
}

fmi2::export_fmi2!(Vehicle);
