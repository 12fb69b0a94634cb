//! The Oscillator FMU: `m x'' + c x' + k x = force`, a 1-DOF mass-spring-damper.
//!
//! It is the beam rig's structure and the master's analytic test partner. Each
//! communication step is integrated exactly for the force held constant over the step
//! ([`dynamics::propagate`]), so any error seen in a coupled run is coupling error.
//! Outputs `x`, `v`, `a` also provide their first and second time derivatives through
//! `fmi2GetRealOutputDerivatives` (for the force held constant).

#![forbid(unsafe_code)]

pub mod dynamics;

use fmi2::{
    DefaultExperimentInfo, InstantiateContext, Logger, ModelInfo, Slave, SlaveError, StepOutcome,
    Variable,
};
use serde::{Deserialize, Serialize};

use dynamics::{OscillatorParameters, OscillatorState, Propagator};

/// The Oscillator slave: parameters, the held input force and the state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Oscillator {
    /// Mass m (kg).
    pub mass: f64,
    /// Spring stiffness k (N/m).
    pub stiffness: f64,
    /// Viscous damping c (N s/m).
    pub damping: f64,
    /// Initial position x0 (m).
    pub x0: f64,
    /// Initial velocity v0 (m/s).
    pub v0: f64,
    /// External force at the step's start (N).
    pub force: f64,
    /// Its slope over the coming step (N/s), from `fmi2SetRealInputDerivatives`; 0 after
    /// every step, so a master that sets none holds the force.
    pub force_slope: f64,
    /// Position x (m).
    pub position: f64,
    /// Velocity v (m/s).
    pub velocity: f64,
    /// Step coefficients for the current parameters and step size, reused while they hold
    /// (not saved with FMU states: rebuilt on demand, with identical results).
    #[serde(skip)]
    propagator: Option<Propagator>,
}

impl Oscillator {
    /// A fresh instance: [`OscillatorParameters::DEFAULT`], at rest at x0 = 0 m with no
    /// force. The variable table's start values are read from it, so the state a host sees
    /// before setting anything and the declared starts are one fact.
    pub const DEFAULT: Self = {
        let parameters = OscillatorParameters::DEFAULT;
        let rest = OscillatorState {
            position: 0.0,
            velocity: 0.0,
        };
        Oscillator {
            mass: parameters.mass,
            stiffness: parameters.stiffness,
            damping: parameters.damping,
            x0: rest.position,
            v0: rest.velocity,
            force: 0.0,
            force_slope: 0.0,
            position: rest.position,
            velocity: rest.velocity,
            propagator: None,
        }
    };

    fn parameters(&self) -> OscillatorParameters {
        OscillatorParameters {
            mass: self.mass,
            stiffness: self.stiffness,
            damping: self.damping,
        }
    }

    fn state(&self) -> OscillatorState {
        OscillatorState {
            position: self.position,
            velocity: self.velocity,
        }
    }

    /// Acceleration a = (force - c v - k x) / m (m/s^2).
    pub fn acceleration(&self) -> f64 {
        self.parameters().acceleration(self.state(), self.force)
    }

    /// Jerk da/dt = (-c a - k v) / m for the held force (m/s^3).
    fn jerk(&self) -> f64 {
        -(self.damping * self.acceleration() + self.stiffness * self.velocity) / self.mass
    }

    /// d^2a/dt^2 = (-c da/dt - k a) / m for the held force (m/s^4).
    fn snap(&self) -> f64 {
        -(self.damping * self.jerk() + self.stiffness * self.acceleration()) / self.mass
    }
}

/// Value references, named once here and used by the table and the derivative lookup.
mod vr {
    pub const M: u32 = 0;
    pub const K: u32 = 1;
    pub const C: u32 = 2;
    pub const X0: u32 = 3;
    pub const V0: u32 = 4;
    pub const FORCE: u32 = 5;
    pub const X: u32 = 6;
    pub const V: u32 = 7;
    pub const A: u32 = 8;
}

type V = Variable<Oscillator>;
type P = OscillatorParameters;

/// Where the start values come from.
const START: Oscillator = Oscillator::DEFAULT;

impl Slave for Oscillator {
    const MODEL: ModelInfo = ModelInfo {
        model_name: "Oscillator",
        model_identifier: "Oscillator",
        guid: "{5d6c4f1e-2b7a-4c1d-9e3f-0a8b7c6d5e41}",
        description: "1-DOF mass-spring-damper m x'' + c x' + k x = force, integrated exactly over each communication step",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperimentInfo {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.01,
        },
        can_interpolate_inputs: true,
        max_output_derivative_order: 2,
        enumeration_types: &[],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter("m", vr::M, |s| s.mass, |s, v| s.mass = v)
            .describe("Mass (must be > 0)")
            .unit("kg")
            .greater_than(P::MASS_ABOVE)
            .start(START.mass),
        V::real_parameter("k", vr::K, |s| s.stiffness, |s, v| s.stiffness = v)
            .describe("Spring stiffness")
            .unit("N/m")
            .min(P::STIFFNESS_MIN)
            .start(START.stiffness),
        V::real_parameter("c", vr::C, |s| s.damping, |s, v| s.damping = v)
            .describe("Viscous damping coefficient")
            .unit("N.s/m")
            .min(P::DAMPING_MIN)
            .start(START.damping),
        V::real_parameter(
            "x0",
            vr::X0,
            |s| s.x0,
            |s, v| {
                s.x0 = v;
                s.position = v;
            },
        )
        .describe("Initial position")
        .unit("m")
        .start(START.x0),
        V::real_parameter(
            "v0",
            vr::V0,
            |s| s.v0,
            |s, v| {
                s.v0 = v;
                s.velocity = v;
            },
        )
        .describe("Initial velocity")
        .unit("m/s")
        .start(START.v0),
        V::real_input("force", vr::FORCE, |s| s.force, |s, v| s.force = v)
            .describe("External force, held over each communication step, or ramped with the slope set by fmi2SetRealInputDerivatives")
            .unit("N")
            .start(START.force),
        V::real_output("x", vr::X, |s| s.position)
            .describe("Position")
            .unit("m")
            .depends_on(&[]),
        V::real_output("v", vr::V, |s| s.velocity)
            .describe("Velocity")
            .unit("m/s")
            .depends_on(&[]),
        V::real_output("a", vr::A, Oscillator::acceleration)
            .describe("Acceleration (force - c v - k x) / m; depends directly on force")
            .unit("m/s2")
            .depends_on(&["force"]),
    ];

    fn instantiate(_context: &InstantiateContext) -> Result<Self, SlaveError> {
        Ok(Oscillator::DEFAULT)
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), SlaveError> {
        self.parameters().validate().map_err(SlaveError::new)?;
        self.position = self.x0;
        self.velocity = self.v0;
        Ok(())
    }

    fn do_step(&mut self, _time: f64, step: f64, _log: &Logger) -> Result<StepOutcome, SlaveError> {
        let parameters = self.parameters();
        let propagator = match self.propagator {
            Some(cached) if cached.is_for(&parameters, step) => cached,
            _ => *self.propagator.insert(Propagator::new(&parameters, step)),
        };
        let next = propagator.step_ramp(self.state(), self.force, self.force_slope);
        self.position = next.position;
        self.velocity = next.velocity;
        // The ramp's end is the force now; the next step holds it unless given a slope.
        self.force += self.force_slope * step;
        self.force_slope = 0.0;
        Ok(StepOutcome::Complete)
    }

    fn set_real_input_derivative(
        &mut self,
        vr: u32,
        order: i32,
        value: f64,
    ) -> Result<(), SlaveError> {
        // The glue has checked that `vr` is an input, `order` >= 1 and `value` finite.
        match (vr, order) {
            (vr::FORCE, 1) => {
                self.force_slope = value;
                Ok(())
            }
            (vr::FORCE, _) => Err(SlaveError::new(format!(
                "force takes a derivative of order 1 (a ramp over the step), not {order}"
            ))),
            _ => Err(SlaveError::new(format!(
                "value reference {vr} is not an input"
            ))),
        }
    }

    fn real_output_derivative(&self, vr: u32, order: i32) -> Result<f64, SlaveError> {
        // Derivatives along the current trajectory with the force held constant.
        let chain = [
            self.position,
            self.velocity,
            self.acceleration(),
            self.jerk(),
            self.snap(),
        ];
        let base = match vr {
            vr::X => 0,
            vr::V => 1,
            vr::A => 2,
            _ => {
                return Err(SlaveError::new(format!(
                    "value reference {vr} is not an output"
                )));
            }
        };
        Ok(chain[base + order as usize])
    }
}

fmi2::export_fmi2!(Oscillator);
