//! The Vehicle FMU: a pitch-plane braking model of the study's small sports car, the part
//! MSC.Adams/Car played in the study: body, suspension, Magic Formula tyres, brakes with the
//! study's torque ramp (lock or ABS), and the rear wing's actuator, driven by aerodynamic
//! loads from the Flow FMU.
//!
//! Modules: [`params`] (every default, with its source), [`tyre`], [`suspension`],
//! [`brakes`], [`model`] (equations of motion), [`integrator`] (substeps, standstill), and
//! this file: the FMI variables and the `Slave`.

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
use params::{BrakeMode, VehicleParameters, WingMode};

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

type V = Variable<Vehicle>;

fn brake_mode_value(mode: BrakeMode) -> i32 {
    mode as i32
}

fn wing_mode_value(mode: WingMode) -> i32 {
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
                        1,
                        "The study's simplified ABS: torque ramps past the tyre peak into lock",
                    ),
                    (
                        "abs",
                        2,
                        "Slip-target controller holding each axle at its Magic Formula peak",
                    ),
                ],
            },
            EnumerationTypeInfo {
                name: "WingMode",
                description: "What the rear wing does at the braking decision",
                items: &[
                    ("stationary", 1, "Scenario A: the wing stays at 0"),
                    (
                        "moving",
                        2,
                        "Scenario B: the wing swings to its air-brake angle",
                    ),
                ],
            },
        ],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter("sprung_mass", 0, |s| s.params.sprung_mass, |s, v| s.params.sprung_mass = v)
            .describe("Sprung mass with two occupants (study: 1300 kg)")
            .unit("kg")
            .start(1300.0),
        V::real_parameter("pitch_inertia", 1, |s| s.params.pitch_inertia, |s, v| s.params.pitch_inertia = v)
            .describe("Pitch moment of inertia of the sprung mass (study: 1200 kg m2)")
            .unit("kg.m2")
            .start(1200.0),
        V::real_parameter("wheelbase", 2, |s| s.params.wheelbase, |s, v| s.params.wheelbase = v)
            .describe("Wheelbase (CRX del Sol: 2.37 m)")
            .unit("m")
            .start(2.37),
        V::real_parameter("cg_to_front_axle", 3, |s| s.params.cg_to_front_axle, |s, v| s.params.cg_to_front_axle = v)
            .describe("Distance from the front axle back to the sprung CG (0.44 L: 56 % front)")
            .unit("m")
            .start(0.44 * 2.37),
        V::real_parameter("cg_height", 4, |s| s.params.cg_height, |s, v| s.params.cg_height = v)
            .describe("Height of the sprung CG above the road at design position")
            .unit("m")
            .start(0.48),
        V::real_parameter("unsprung_mass_front", 5, |s| s.params.unsprung_mass_front, |s, v| s.params.unsprung_mass_front = v)
            .describe("Unsprung mass of the front axle, both corners")
            .unit("kg")
            .start(70.0),
        V::real_parameter("unsprung_mass_rear", 6, |s| s.params.unsprung_mass_rear, |s, v| s.params.unsprung_mass_rear = v)
            .describe("Unsprung mass of the rear axle, both corners")
            .unit("kg")
            .start(60.0),
        V::real_parameter("wheel_inertia", 7, |s| s.params.wheel_inertia, |s, v| s.params.wheel_inertia = v)
            .describe("Spin inertia of one wheel with tyre and brake disc")
            .unit("kg.m2")
            .start(0.9),
        V::real_parameter("spring_rate_front", 8, |s| s.params.spring_rate_front, |s, v| s.params.spring_rate_front = v)
            .describe("Suspension wheel rate per front corner (study: 61 N/mm)")
            .unit("N/m")
            .start(61.0e3),
        V::real_parameter("spring_rate_rear", 9, |s| s.params.spring_rate_rear, |s, v| s.params.spring_rate_rear = v)
            .describe("Suspension wheel rate per rear corner (study: 44 N/mm)")
            .unit("N/m")
            .start(44.0e3),
        V::real_parameter("damper_front_knee", 10, |s| s.params.damper_front.knee, |s, v| s.params.damper_front.knee = v)
            .describe("Front damper: speed where low-speed damping ends")
            .unit("m/s")
            .start(0.1),
        V::real_parameter("damper_front_bump_low", 11, |s| s.params.damper_front.bump_low, |s, v| s.params.damper_front.bump_low = v)
            .describe("Front damper per corner: low-speed bump damping")
            .unit("N.s/m")
            .start(2500.0),
        V::real_parameter("damper_front_bump_high", 12, |s| s.params.damper_front.bump_high, |s, v| s.params.damper_front.bump_high = v)
            .describe("Front damper per corner: high-speed bump damping")
            .unit("N.s/m")
            .start(1000.0),
        V::real_parameter("damper_front_rebound_low", 13, |s| s.params.damper_front.rebound_low, |s, v| s.params.damper_front.rebound_low = v)
            .describe("Front damper per corner: low-speed rebound damping")
            .unit("N.s/m")
            .start(5000.0),
        V::real_parameter("damper_front_rebound_high", 14, |s| s.params.damper_front.rebound_high, |s, v| s.params.damper_front.rebound_high = v)
            .describe("Front damper per corner: high-speed rebound damping")
            .unit("N.s/m")
            .start(2000.0),
        V::real_parameter("damper_rear_knee", 15, |s| s.params.damper_rear.knee, |s, v| s.params.damper_rear.knee = v)
            .describe("Rear damper: speed where low-speed damping ends")
            .unit("m/s")
            .start(0.1),
        V::real_parameter("damper_rear_bump_low", 16, |s| s.params.damper_rear.bump_low, |s, v| s.params.damper_rear.bump_low = v)
            .describe("Rear damper per corner: low-speed bump damping")
            .unit("N.s/m")
            .start(1900.0),
        V::real_parameter("damper_rear_bump_high", 17, |s| s.params.damper_rear.bump_high, |s, v| s.params.damper_rear.bump_high = v)
            .describe("Rear damper per corner: high-speed bump damping")
            .unit("N.s/m")
            .start(760.0),
        V::real_parameter("damper_rear_rebound_low", 18, |s| s.params.damper_rear.rebound_low, |s, v| s.params.damper_rear.rebound_low = v)
            .describe("Rear damper per corner: low-speed rebound damping")
            .unit("N.s/m")
            .start(3800.0),
        V::real_parameter("damper_rear_rebound_high", 19, |s| s.params.damper_rear.rebound_high, |s, v| s.params.damper_rear.rebound_high = v)
            .describe("Rear damper per corner: high-speed rebound damping")
            .unit("N.s/m")
            .start(1520.0),
        V::real_parameter("bump_stop_clearance", 20, |s| s.params.bump_stop_clearance, |s, v| s.params.bump_stop_clearance = v)
            .describe("Suspension travel from design before the bump stops engage")
            .unit("m")
            .start(0.07),
        V::real_parameter("bump_stop_rate", 21, |s| s.params.bump_stop_rate, |s, v| s.params.bump_stop_rate = v)
            .describe("Bump-stop rate per corner once engaged")
            .unit("N/m")
            .start(500.0e3),
        V::real_parameter("tyre_free_radius", 22, |s| s.params.tyre.free_radius, |s, v| s.params.tyre.free_radius = v)
            .describe("Tyre free radius (study: 261 mm)")
            .unit("m")
            .start(0.261),
        V::real_parameter("tyre_vertical_stiffness", 23, |s| s.params.tyre.vertical_stiffness, |s, v| s.params.tyre.vertical_stiffness = v)
            .describe("Tyre vertical stiffness per tyre (study: 310 N/mm)")
            .unit("N/m")
            .start(310.0e3),
        V::real_parameter("tyre_vertical_damping", 24, |s| s.params.tyre.vertical_damping, |s, v| s.params.tyre.vertical_damping = v)
            .describe("Tyre vertical damping per tyre (study: 3.1 N s/mm)")
            .unit("N.s/m")
            .start(3100.0),
        V::real_parameter("road_friction", 25, |s| s.params.tyre.road_friction_scale, |s, v| s.params.tyre.road_friction_scale = v)
            .describe("Road friction: scales the tyre's own peak friction as in Adams road files (study: 0.71)")
            .start(0.71),
        V::real_parameter("mf_B", 26, |s| s.params.tyre.magic_formula.b, |s, v| s.params.tyre.magic_formula.b = v)
            .describe("Magic Formula stiffness factor B of the tyre on a nominal road")
            .start(10.0),
        V::real_parameter("mf_C", 27, |s| s.params.tyre.magic_formula.c, |s, v| s.params.tyre.magic_formula.c = v)
            .describe("Magic Formula shape factor C")
            .start(1.65),
        V::real_parameter("mf_D", 28, |s| s.params.tyre.magic_formula.d, |s, v| s.params.tyre.magic_formula.d = v)
            .describe("Magic Formula peak factor D: the tyre's own peak friction on a nominal road")
            .start(1.225),
        V::real_parameter("mf_E", 29, |s| s.params.tyre.magic_formula.e, |s, v| s.params.tyre.magic_formula.e = v)
            .describe("Magic Formula curvature factor E")
            .start(0.97),
        V::real_parameter("rolling_resistance", 30, |s| s.params.tyre.rolling_resistance, |s, v| s.params.tyre.rolling_resistance = v)
            .describe("Rolling resistance coefficient")
            .start(0.012),
        V::real_parameter("tyre_low_speed", 31, |s| s.params.tyre.low_speed, |s, v| s.params.tyre.low_speed = v)
            .describe("Speed below which the slip definition uses this speed as its denominator")
            .unit("m/s")
            .start(1.0),
        V::real_parameter("brake_torque_front", 32, |s| s.params.brake_torque_front, |s, v| s.params.brake_torque_front = v)
            .describe("Full brake torque of the front axle")
            .unit("N.m")
            .start(3000.0),
        V::real_parameter("brake_torque_rear", 33, |s| s.params.brake_torque_rear, |s, v| s.params.brake_torque_rear = v)
            .describe("Full brake torque of the rear axle")
            .unit("N.m")
            .start(1500.0),
        V::real_parameter("brake_start", 34, |s| s.params.brake_start, |s, v| s.params.brake_start = v)
            .describe("Time of the braking decision")
            .unit("s")
            .start(0.0),
        V::real_parameter("brake_ramp_time", 35, |s| s.params.brake_ramp_time, |s, v| s.params.brake_ramp_time = v)
            .describe("Time for the brake torque to rise from zero to full (study: 0.5 s)")
            .unit("s")
            .start(0.5),
        V::real_parameter("abs_gain", 36, |s| s.params.abs_gain, |s, v| s.params.abs_gain = v)
            .describe("ABS: brake torque correction per unit slip error")
            .unit("N.m")
            .start(20_000.0),
        V::real_parameter("wing_max_angle", 37, |s| s.params.wing_max_angle, |s, v| s.params.wing_max_angle = v)
            .describe("Air-brake wing angle (study: 50 degrees)")
            .unit("rad")
            .start(0.8726646259971648),
        V::real_parameter("wing_rotation_rate", 38, |s| s.params.wing_rate, |s, v| s.params.wing_rate = v)
            .describe("Wing rotation rate when moving (study: 5.82 rad/s)")
            .unit("rad/s")
            .start(5.82),
        V::real_parameter("v0", 39, |s| s.params.initial_speed, |s, v| s.params.initial_speed = v)
            .describe("Initial cruising speed (study: 40.31 m/s)")
            .unit("m/s")
            .start(40.31),
        V::real_parameter("friction_speed_decay", 42, |s| s.params.tyre.friction_speed_decay, |s, v| s.params.tyre.friction_speed_decay = v)
            .describe("Friction decay with sliding speed (MF-Tyre LMUV): mu / (1 + decay Vs / 16.7 m/s)")
            .start(0.13),
        V::real_parameter("stop_speed", 40, |s| s.params.stop_speed, |s, v| s.params.stop_speed = v)
            .describe("Speed below which the car counts as stopped and the run ends")
            .unit("m/s")
            .start(0.01),
        V::real_parameter("substep", 41, |s| s.params.substep, |s, v| s.params.substep = v)
            .describe("Internal integration substep")
            .unit("s")
            .start(2.0e-4),
        V::enumeration_parameter("brake_mode", 0, "BrakeMode", |s| brake_mode_value(s.params.brake_mode), |s, v| {
            s.params.brake_mode = if v == 2 { BrakeMode::Abs } else { BrakeMode::Lock }
        })
        .describe("How the brakes are applied")
        .start_integer(1),
        V::enumeration_parameter("wing_mode", 1, "WingMode", |s| wing_mode_value(s.params.wing_mode), |s, v| {
            s.params.wing_mode = if v == 2 { WingMode::Moving } else { WingMode::Stationary }
        })
        .describe("What the rear wing does at the braking decision")
        .start_integer(1),
        V::real_input("aero_Fx", 100, |s| s.aero.fx, |s, v| s.set_aero(|a| a.fx = v))
            .describe("Aerodynamic longitudinal force on the body (ISO 8855; drag is negative)")
            .unit("N")
            .start(0.0),
        V::real_input("aero_Fz", 101, |s| s.aero.fz, |s, v| s.set_aero(|a| a.fz = v))
            .describe("Aerodynamic vertical force on the body (ISO 8855; downforce is negative)")
            .unit("N")
            .start(0.0),
        V::real_input("aero_My", 102, |s| s.aero.my, |s, v| s.set_aero(|a| a.my = v))
            .describe("Aerodynamic pitching moment about the actual CG (nose-down positive)")
            .unit("N.m")
            .start(0.0),
        V::real_output("x", 200, |s| s.sim.state.x).describe("CG position along the road").unit("m").depends_on(&[]),
        V::real_output("vx", 201, |s| s.sim.state.vx).describe("Forward speed").unit("m/s").depends_on(&[]),
        V::real_output("ax", 202, |s| s.sim.eval.ax)
            .describe("Longitudinal acceleration (braking is negative)")
            .unit("m/s2"),
        V::real_output("heave", 203, |s| s.sim.state.heave)
            .describe("CG vertical displacement from the design position (up)")
            .unit("m")
            .depends_on(&[]),
        V::real_output("heave_rate", 204, |s| s.sim.state.heave_rate).describe("Heave rate").unit("m/s").depends_on(&[]),
        V::real_output("pitch", 205, |s| s.sim.state.pitch)
            .describe("Pitch angle from design (nose-down positive)")
            .unit("rad")
            .depends_on(&[]),
        V::real_output("pitch_rate", 206, |s| s.sim.state.pitch_rate).describe("Pitch rate").unit("rad/s").depends_on(&[]),
        V::real_output("wing_angle", 207, |s| s.sim.wing().0)
            .describe("Wing angle relative to the body (0 = zero position)")
            .unit("rad")
            .depends_on(&[]),
        V::real_output("wing_rate", 208, |s| s.sim.wing().1).describe("Wing angular rate").unit("rad/s").depends_on(&[]),
        V::real_output("omega_front", 209, |s| s.sim.state.omega_front).describe("Front wheel speed").unit("rad/s").depends_on(&[]),
        V::real_output("omega_rear", 210, |s| s.sim.state.omega_rear).describe("Rear wheel speed").unit("rad/s").depends_on(&[]),
        V::real_output("slip_front", 211, |s| s.sim.eval.slip_front).describe("Front longitudinal slip ratio (braking negative)"),
        V::real_output("slip_rear", 212, |s| s.sim.eval.slip_rear).describe("Rear longitudinal slip ratio"),
        V::real_output("Fz_front", 213, |s| s.sim.eval.fz_front).describe("Front axle normal load from the road").unit("N"),
        V::real_output("Fz_rear", 214, |s| s.sim.eval.fz_rear).describe("Rear axle normal load from the road").unit("N"),
        V::real_output("load_ratio", 215, Vehicle::load_ratio).describe("Front/rear axle normal load ratio"),
        V::real_output("Fx_front", 216, |s| s.sim.eval.fx_front).describe("Front axle longitudinal tyre force").unit("N"),
        V::real_output("Fx_rear", 217, |s| s.sim.eval.fx_rear).describe("Rear axle longitudinal tyre force").unit("N"),
        V::real_output("brake_front", 218, |s| s.sim.eval.brake_front).describe("Front axle brake torque applied").unit("N.m"),
        V::real_output("brake_rear", 219, |s| s.sim.eval.brake_rear).describe("Rear axle brake torque applied").unit("N.m"),
        V::real_output("distance", 220, |s| s.sim.state.x - s.sim.start_x)
            .describe("Distance travelled since the start")
            .unit("m")
            .depends_on(&[]),
        V::boolean_output("stopped", 0, |s| s.sim.stopped).describe("The car has stopped").depends_on(&[]),
    ];

    fn instantiate(_context: &InstantiateContext) -> Result<Self, SlaveError> {
        let params = VehicleParameters::default();
        let aero = AeroLoads::default();
        let sim = Simulation::start(params.clone(), aero, 0.0).map_err(SlaveError::new)?;
        Ok(Vehicle { params, aero, sim })
    }

    fn initialize(&mut self, start_time: f64, _log: &Logger) -> Result<(), SlaveError> {
        self.params
            .damper_front
            .validate("front")
            .map_err(SlaveError::new)?;
        self.params
            .damper_rear
            .validate("rear")
            .map_err(SlaveError::new)?;
        self.sim = Simulation::start(self.params.clone(), self.aero, start_time)
            .map_err(SlaveError::new)?;
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<StepOutcome, SlaveError> {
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
                Ok(StepOutcome::Terminate {
                    time: at,
                    reason: "the car has stopped".into(),
                })
            }
        }
    }
}

fmi2::export_fmi2!(Vehicle);
