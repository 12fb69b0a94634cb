//! Time stepping: each communication step is split into fixed internal substeps, so results
//! do not depend on the communication step for inputs held over it; the run ends when the car
//! has stopped, or with [`AtStandstill::Hold`] the car stays at rest from there on.

use serde::{Deserialize, Serialize};

use crate::model::{AeroLoads, Evaluation, Model, VehicleState};
use crate::params::{AtStandstill, VehicleParameters, WingMode};

/// How a communication step ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Advance {
    /// The step reached its end.
    Complete,
    /// The car stopped at this time (s) within the step.
    Stopped(f64),
}

/// The car in motion: model, state and the evaluation at the current state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    /// The model.
    pub model: Model,
    /// The state at `time`.
    pub state: VehicleState,
    /// Aerodynamic loads (held between communication points).
    pub aero: AeroLoads,
    /// Forces and accelerations at `state` and `time`.
    pub eval: Evaluation,
    /// Current time (s).
    pub time: f64,
    /// Position at the start (m), for `distance`.
    pub start_x: f64,
    /// Whether the car has stopped.
    pub stopped: bool,
}

impl Simulation {
    /// The car cruising at the initial speed at `start_time` (s), suspension and tyres in
    /// static equilibrium under gravity and `aero`, wheels rolling without slip.
    pub fn start(
        params: VehicleParameters,
        aero: AeroLoads,
        start_time: f64,
    ) -> Result<Self, String> {
        params.validate()?;
        let model = Model::new(params);
        let vx = model.params.initial_speed;
        // The drive force that holds the speed depends on the loads (rolling resistance);
        // two passes settle it to round-off.
        let mut drive = 0.0;
        let mut state = model.equilibrium(&aero, vx, drive)?;
        for _ in 0..3 {
            drive = cruise_drive(&model, &state, &aero, start_time);
            state = model.equilibrium(&aero, vx, drive)?;
        }
        let mut simulation = Self {
            eval: Evaluation::default(),
            model,
            state,
            aero,
            time: start_time,
            start_x: state.x,
            stopped: false,
        };
        simulation.refresh();
        Ok(simulation)
    }

    /// Whether the engine still holds the speed (before the braking decision).
    fn cruising(&self, time: f64) -> bool {
        time < self.model.params.brake_start
    }

    fn evaluate(&self, state: &VehicleState, time: f64) -> Evaluation {
        let drive = if self.cruising(time) {
            cruise_drive(&self.model, state, &self.aero, time)
        } else {
            0.0
        };
        self.model
            .evaluate(state, &self.aero, time, self.eval.ax, drive)
    }

    /// Whether the car has stopped and stays at rest ([`AtStandstill::Hold`]).
    pub fn held(&self) -> bool {
        self.stopped && self.model.params.at_standstill == AtStandstill::Hold
    }

    /// Re-evaluates forces and accelerations at the current state (after an input change).
    /// A held car does not accelerate whatever the loads: its brakes and the road hold it.
    pub fn refresh(&mut self) {
        let mut eval = self.evaluate(&self.state, self.time);
        if self.held() {
            eval.ax = 0.0;
            eval.heave_acc = 0.0;
            eval.pitch_acc = 0.0;
            eval.z_front_acc = 0.0;
            eval.z_rear_acc = 0.0;
            eval.omega_front_acc = 0.0;
            eval.omega_rear_acc = 0.0;
        }
        self.eval = eval;
    }

    /// Sets the aerodynamic loads and re-evaluates.
    pub fn set_aero(&mut self, aero: AeroLoads) {
        self.aero = aero;
        self.refresh();
    }

    /// Advances from `time` by `step` (s) in equal substeps no longer than the model's.
    pub fn advance(&mut self, time: f64, step: f64) -> Advance {
        let substep = self.model.params.substep;
        let mut count = (step / substep).round().max(1.0);
        if (count * substep - step).abs() > 1e-9 * step {
            count = (step / substep).ceil();
        }
        let count = count as u64;
        let dt = step / count as f64;
        self.time = time;
        for n in 0..count {
            let now = time + n as f64 * dt;
            let eval = self.evaluate(&self.state, now);
            self.eval = eval;
            self.model.substep(&mut self.state, &eval, dt);
            let after = time + (n + 1) as f64 * dt;
            if !self.cruising(after) && self.state.vx <= self.model.params.stop_speed {
                self.state.vx = 0.0;
                self.state.omega_front = 0.0;
                self.state.omega_rear = 0.0;
                self.time = after;
                self.stopped = true;
                if self.held() {
                    self.come_to_rest();
                }
                self.refresh();
                return Advance::Stopped(after);
            }
        }
        self.time = time + step;
        self.refresh();
        Advance::Complete
    }

    /// Freezes the body and the unsprung masses where they are: every remaining rate zero.
    fn come_to_rest(&mut self) {
        let state = &mut self.state;
        state.heave_rate = 0.0;
        state.pitch_rate = 0.0;
        state.vz_front = 0.0;
        state.vz_rear = 0.0;
    }

    /// Moves a held car's clock to `time` (s), the end of a step; the car does not move.
    pub fn hold_until(&mut self, time: f64) {
        self.time = time;
        self.refresh();
    }

    /// Wing angle relative to the body (rad) and its rate (rad/s) at the current time: in
    /// [`WingMode::Moving`] the wing swings at `wing_rate` from `wing_delay` after the
    /// braking decision until it reaches `wing_max_angle`.
    pub fn wing(&self) -> (f64, f64) {
        let p = &self.model.params;
        // Time since the swing began (s); `wing_delay` is validated finite and >= 0, so this
        // is negative before the braking decision too, and with no delay it is exactly
        // `time - brake_start`.
        let swinging = self.time - p.brake_start - p.wing_delay;
        if p.wing_mode == WingMode::Stationary || swinging < 0.0 || p.wing_rate <= 0.0 {
            return (0.0, 0.0);
        }
        let angle = p.wing_rate * swinging;
        if angle >= p.wing_max_angle {
            (p.wing_max_angle, 0.0)
        } else {
            (angle, p.wing_rate)
        }
    }
}

/// The force at the front contact patches (N) that holds the speed against drag and rolling
/// resistance while cruising.
fn cruise_drive(model: &Model, state: &VehicleState, aero: &AeroLoads, time: f64) -> f64 {
    let free = model.evaluate(state, aero, time.min(f64::MAX), 0.0, 0.0);
    -free.ax * model.params.total_mass()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The wing of a car that brakes at 0.5 s, swinging after `wing_delay`, at `time` (s).
    fn wing_at(wing_delay: f64, time: f64) -> (f64, f64) {
        let params = VehicleParameters {
            brake_start: 0.5,
            wing_mode: WingMode::Moving,
            wing_delay,
            ..VehicleParameters::DEFAULT
        };
        let mut sim = Simulation::start(params, AeroLoads::NONE, 0.0).expect("starts");
        sim.time = time;
        sim.wing()
    }

    #[test]
    fn the_wing_swings_from_the_braking_decision_plus_its_delay() {
        let d = VehicleParameters::DEFAULT;
        let (rate, max) = (d.wing_rate, d.wing_max_angle);
        let mut swinging = 0;
        for n in 0..=150 {
            let time = n as f64 * 0.01;
            // No delay: the swing from the braking decision, bit for bit as before.
            let before = if time < 0.5 {
                (0.0, 0.0)
            } else if rate * (time - 0.5) >= max {
                (max, 0.0)
            } else {
                (rate * (time - 0.5), rate)
            };
            assert_eq!(wing_at(0.0, time), before, "no delay, t = {time} s");
            // 0.2 s delay: at rest until 0.7 s, then the same swing 0.2 s later.
            let (angle, angle_rate) = wing_at(0.2, time);
            if time < 0.5 + 0.2 {
                assert_eq!((angle, angle_rate), (0.0, 0.0), "delayed, t = {time} s");
            } else if rate * (time - 0.5 - 0.2) < max - 1e-9 {
                swinging += 1;
                let expected = rate * (time - 0.5 - 0.2);
                assert!(
                    (angle - expected).abs() < 1e-12,
                    "delayed, t = {time} s: {angle} rad vs {expected} rad"
                );
                assert_eq!(angle_rate, rate, "delayed, t = {time} s");
            } else if rate * (time - 0.5 - 0.2) > max + 1e-9 {
                assert_eq!((angle, angle_rate), (max, 0.0), "delayed, t = {time} s");
            }
        }
        assert!(swinging >= 10, "{swinging} samples inside the swing");
        // Just either side of the delayed start.
        assert_eq!(wing_at(0.2, 0.7 - 1e-9), (0.0, 0.0));
        assert!(wing_at(0.2, 0.7 + 1e-3).0 > 0.0);
        // A stationary wing stays at 0 whatever the delay.
        let stationary = VehicleParameters {
            wing_delay: 0.2,
            ..VehicleParameters::DEFAULT
        };
        let mut sim = Simulation::start(stationary, AeroLoads::NONE, 0.0).expect("starts");
        sim.time = 1.0;
        assert_eq!(sim.wing(), (0.0, 0.0));
    }

    /// Brakes from 10 m/s in steps of 5 ms until the car stops; returns the time (s).
    fn brake_until_stopped(sim: &mut Simulation) -> f64 {
        let step = 0.005;
        for n in 0..800 {
            if let Advance::Stopped(_) = sim.advance(n as f64 * step, step) {
                return (n + 1) as f64 * step;
            }
        }
        panic!("the car did not stop in 4 s");
    }

    #[test]
    fn a_held_car_stays_where_it_stopped_whatever_the_loads() {
        let params = VehicleParameters {
            initial_speed: 10.0,
            at_standstill: AtStandstill::Hold,
            ..VehicleParameters::DEFAULT
        };
        let mut sim = Simulation::start(params, AeroLoads::NONE, 0.0).expect("starts");
        let end = brake_until_stopped(&mut sim);
        assert!(sim.held());
        let rest = sim.state;
        assert_eq!(
            [
                rest.vx,
                rest.heave_rate,
                rest.pitch_rate,
                rest.vz_front,
                rest.vz_rear
            ],
            [0.0; 5]
        );
        assert_eq!([rest.omega_front, rest.omega_rear], [0.0; 2]);
        // A held car neither moves nor accelerates, under a headwind's drag or a tailwind's
        // push alike.
        for (n, fx) in [-300.0, 0.0, 300.0]
            .into_iter()
            .cycle()
            .take(300)
            .enumerate()
        {
            sim.set_aero(AeroLoads {
                fx,
                fz: -200.0,
                my: 50.0,
            });
            sim.hold_until(end + (n + 1) as f64 * 0.005);
            assert_eq!(sim.state, rest, "step {n} after the stop");
            assert_eq!(sim.eval.ax, 0.0, "step {n} after the stop");
            assert_eq!([sim.eval.heave_acc, sim.eval.pitch_acc], [0.0; 2]);
        }
        // The default ends the run instead: the car is stopped, not held.
        let mut ends = Simulation::start(
            VehicleParameters {
                initial_speed: 10.0,
                ..VehicleParameters::DEFAULT
            },
            AeroLoads::NONE,
            0.0,
        )
        .expect("starts");
        assert_eq!(brake_until_stopped(&mut ends), end);
        assert!(ends.stopped && !ends.held());
    }

    #[test]
    fn a_negative_or_undefined_wing_delay_is_refused_by_name() {
        for wing_delay in [-0.1, f64::NAN, f64::INFINITY] {
            let params = VehicleParameters {
                wing_delay,
                ..VehicleParameters::DEFAULT
            };
            let message = Simulation::start(params, AeroLoads::NONE, 0.0).unwrap_err();
            assert_eq!(
                message,
                format!("wing_delay = {wing_delay} must be finite and >= 0")
            );
        }
    }
}
