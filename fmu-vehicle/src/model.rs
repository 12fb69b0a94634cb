//! The equations of motion of the pitch-plane car: body longitudinal motion, heave and
//! pitch; front and rear unsprung vertical motion; front and rear wheel spin. Each axle
//! lumps its two corners (left/right symmetric).
//!
//! Conventions (ISO 8855): x forward, z up, pitch positive nose-down. Heave, pitch and the
//! unsprung displacements are measured from the design position: the static equilibrium
//! under gravity alone, where the springs and tyres carry their static preloads.
//! No anti-dive or anti-lift geometry: the longitudinal tyre forces load the body as if they
//! acted at ground level.

use serde::{Deserialize, Serialize};

use crate::brakes;
use crate::params::{BrakeMode, GRAVITY, VehicleParameters};
use crate::suspension::{DamperTable, corner_force};
use crate::tyre::slip_ratio;

/// The state the integrator advances (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleState {
    /// Position of the CG along the road (m).
    pub x: f64,
    /// Forward speed (m/s).
    pub vx: f64,
    /// CG vertical displacement from the design position (m, up).
    pub heave: f64,
    /// Heave rate (m/s).
    pub heave_rate: f64,
    /// Pitch angle (rad, nose-down positive).
    pub pitch: f64,
    /// Pitch rate (rad/s).
    pub pitch_rate: f64,
    /// Front unsprung vertical displacement from design (m, up).
    pub z_front: f64,
    /// Its rate (m/s).
    pub vz_front: f64,
    /// Rear unsprung vertical displacement from design (m, up).
    pub z_rear: f64,
    /// Its rate (m/s).
    pub vz_rear: f64,
    /// Front wheel spin (rad/s, positive rolling forward).
    pub omega_front: f64,
    /// Rear wheel spin (rad/s).
    pub omega_rear: f64,
}

/// Aerodynamic loads on the body about the actual CG (ISO 8855 components).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AeroLoads {
    /// Longitudinal force (N; drag is negative).
    pub fx: f64,
    /// Vertical force (N; downforce is negative).
    pub fz: f64,
    /// Pitching moment (N m, nose-down positive).
    pub my: f64,
}

impl AeroLoads {
    /// No aerodynamic load: the Vehicle FMU's start values of its aerodynamic inputs.
    pub const NONE: Self = Self {
        fx: 0.0,
        fz: 0.0,
        my: 0.0,
    };
}

/// Everything computed from a state: accelerations and the forces behind them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Longitudinal acceleration (m/s^2).
    pub ax: f64,
    /// Heave acceleration (m/s^2).
    pub heave_acc: f64,
    /// Pitch acceleration (rad/s^2).
    pub pitch_acc: f64,
    /// Front unsprung vertical acceleration (m/s^2).
    pub z_front_acc: f64,
    /// Rear unsprung vertical acceleration (m/s^2).
    pub z_rear_acc: f64,
    /// Front wheel spin acceleration (rad/s^2).
    pub omega_front_acc: f64,
    /// Rear wheel spin acceleration (rad/s^2).
    pub omega_rear_acc: f64,
    /// d(omega_front_acc)/d(omega_front) (1/s), for the implicit wheel update.
    pub omega_front_jacobian: f64,
    /// d(omega_rear_acc)/d(omega_rear) (1/s).
    pub omega_rear_jacobian: f64,
    /// Front axle normal load from the road (N).
    pub fz_front: f64,
    /// Rear axle normal load (N).
    pub fz_rear: f64,
    /// Front axle longitudinal tyre force (N, braking negative).
    pub fx_front: f64,
    /// Rear axle longitudinal tyre force (N).
    pub fx_rear: f64,
    /// Front slip ratio.
    pub slip_front: f64,
    /// Rear slip ratio.
    pub slip_rear: f64,
    /// Front axle brake torque (N m).
    pub brake_front: f64,
    /// Rear axle brake torque (N m).
    pub brake_rear: f64,
}

/// Things derived once from the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// The parameters.
    pub params: VehicleParameters,
    damper_front: DamperTable,
    damper_rear: DamperTable,
    /// Static suspension preload of the front axle (N).
    preload_front: f64,
    /// Static suspension preload of the rear axle (N).
    preload_rear: f64,
    /// Static deflection of a front tyre (m).
    tyre_deflection_front: f64,
    /// Static deflection of a rear tyre (m).
    tyre_deflection_rear: f64,
    /// The slip the ABS holds (negative, the Magic Formula peak).
    abs_target_slip: f64,
}

/// One axle's wheel quantities from `wheel` (the axle's tyre force on the car etc.).
struct Axle {
    fz: f64,
    fx: f64,
    rolling: f64,
    slip: f64,
    radius: f64,
    dfx_domega: f64,
}

impl Model {
    /// Derives the static preloads and tables from valid parameters.
    pub fn new(params: VehicleParameters) -> Self {
        let (a, b, l) = (
            params.cg_to_front_axle,
            params.cg_to_rear_axle(),
            params.wheelbase,
        );
        let weight = params.sprung_mass * GRAVITY;
        let preload_front = weight * b / l;
        let preload_rear = weight * a / l;
        let k_tyre = params.tyre.vertical_stiffness;
        let tyre_deflection_front =
            (preload_front + params.unsprung_mass_front * GRAVITY) / (2.0 * k_tyre);
        let tyre_deflection_rear =
            (preload_rear + params.unsprung_mass_rear * GRAVITY) / (2.0 * k_tyre);
        Self {
            damper_front: params.damper_front.table(),
            damper_rear: params.damper_rear.table(),
            abs_target_slip: -params.tyre.road_magic_formula().peak_slip(),
            preload_front,
            preload_rear,
            tyre_deflection_front,
            tyre_deflection_rear,
            params,
        }
    }

    /// Analytic static axle loads under gravity (N): sprung weight split by the CG position
    /// plus each axle's unsprung weight.
    pub fn static_axle_loads(&self) -> (f64, f64) {
        let p = &self.params;
        (
            self.preload_front + p.unsprung_mass_front * GRAVITY,
            self.preload_rear + p.unsprung_mass_rear * GRAVITY,
        )
    }

    /// The slip ratio the ABS holds.
    pub fn abs_target_slip(&self) -> f64 {
        self.abs_target_slip
    }

    fn axle(&self, deflection: f64, deflection_rate: f64, omega: f64, vx: f64) -> Axle {
        let tyre = &self.params.tyre;
        let fz_wheel = tyre.vertical_force(deflection, deflection_rate);
        let radius = tyre.effective_radius(fz_wheel);
        let slip = slip_ratio(omega, radius, vx, tyre.low_speed);
        let sliding = tyre.sliding_speed_factor(omega * radius - vx);
        let fx_wheel = sliding * tyre.longitudinal_force(fz_wheel, slip);
        // d Fx / d omega through the slip, for the implicit wheel update (the sliding-speed
        // factor changes slowly and is held).
        let h = 1e-6;
        let slope = sliding
            * (tyre.longitudinal_force(fz_wheel, slip + h)
                - tyre.longitudinal_force(fz_wheel, slip - h))
            / (2.0 * h);
        let slip_per_omega = if slip.abs() < 1.0 {
            radius / vx.abs().max(tyre.low_speed)
        } else {
            0.0
        };
        Axle {
            fz: 2.0 * fz_wheel,
            fx: 2.0 * fx_wheel,
            rolling: 2.0 * tyre.rolling_resistance_force(fz_wheel, vx),
            slip,
            radius,
            dfx_domega: 2.0 * slope * slip_per_omega,
        }
    }

    /// Accelerations and forces at `state`, time `time` (s), under `aero`, with
    /// `previous_ax` (m/s^2) for the ABS feed-forward and `drive` (N) the force the engine
    /// adds at the front contact patches (non-zero only while cruising).
    pub fn evaluate(
        &self,
        state: &VehicleState,
        aero: &AeroLoads,
        time: f64,
        previous_ax: f64,
        drive: f64,
    ) -> Evaluation {
        let p = &self.params;
        let (a, b) = (p.cg_to_front_axle, p.cg_to_rear_axle());
        // Body at the axles: nose-down pitch lowers the front, raises the rear.
        let body_front = state.heave - a * state.pitch;
        let body_rear = state.heave + b * state.pitch;
        let body_front_rate = state.heave_rate - a * state.pitch_rate;
        let body_rear_rate = state.heave_rate + b * state.pitch_rate;
        let suspension = |rate, damper, compression, speed| {
            2.0 * corner_force(
                rate,
                damper,
                p.bump_stop_clearance,
                p.bump_stop_rate,
                compression,
                speed,
            )
        };
        let spring_front = self.preload_front
            + suspension(
                p.spring_rate_front,
                &self.damper_front,
                state.z_front - body_front,
                state.vz_front - body_front_rate,
            );
        let spring_rear = self.preload_rear
            + suspension(
                p.spring_rate_rear,
                &self.damper_rear,
                state.z_rear - body_rear,
                state.vz_rear - body_rear_rate,
            );
        let front = self.axle(
            self.tyre_deflection_front - state.z_front,
            -state.vz_front,
            state.omega_front,
            state.vx,
        );
        let rear = self.axle(
            self.tyre_deflection_rear - state.z_rear,
            -state.vz_rear,
            state.omega_rear,
            state.vx,
        );

        let ramp = brakes::ramp_fraction(time, p.brake_start, p.brake_ramp_time);
        let (demand_front, demand_rear) = (ramp * p.brake_torque_front, ramp * p.brake_torque_rear);
        let axle_inertia = 2.0 * p.wheel_inertia;
        let (brake_front, brake_rear) = match p.brake_mode {
            BrakeMode::Lock => (demand_front, demand_rear),
            BrakeMode::Abs => {
                let abs = |demand, axle: &Axle| {
                    brakes::abs_torque(
                        demand,
                        self.abs_target_slip,
                        axle.slip,
                        axle.fx,
                        axle.radius,
                        axle_inertia,
                        previous_ax,
                        p.abs_gain,
                    )
                };
                (abs(demand_front, &front), abs(demand_rear, &rear))
            }
        };
        // A wheel at rest is held by its brake (static friction) unless the tyre drives it.
        let wheel_acc = |omega: f64, axle: &Axle, brake: f64| {
            let brake = if omega > 0.0 {
                brake
            } else {
                brake.min((-axle.fx * axle.radius).max(0.0))
            };
            (-axle.fx * axle.radius - brake) / axle_inertia
        };
        let omega_front_acc = wheel_acc(state.omega_front, &front, brake_front);
        let omega_rear_acc = wheel_acc(state.omega_rear, &rear, brake_rear);

        let mass = p.total_mass();
        let longitudinal = front.fx + rear.fx + front.rolling + rear.rolling + aero.fx + drive;
        let ax = longitudinal / mass;
        // Without anti-dive geometry the links pass the road's longitudinal forces to the body
        // as if applied at ground level (the force at the wheel centre plus the couple that
        // keeps the upright from rotating); the unsprung masses' own inertia acts at the
        // wheel centres. The wheels' spin reaction (about 2 % of the load transfer) is left
        // out, as in the textbook load-transfer formula.
        let ground = front.fx + front.rolling + rear.fx + rear.rolling + drive;
        let unsprung_inertia = (p.unsprung_mass_front + p.unsprung_mass_rear) * ax;
        let pitch_moment = -spring_front * a + spring_rear * b - p.cg_height * ground
            + (p.cg_height - p.tyre.free_radius) * unsprung_inertia
            + aero.my;
        Evaluation {
            ax,
            heave_acc: (spring_front + spring_rear + aero.fz) / p.sprung_mass - GRAVITY,
            pitch_acc: pitch_moment / p.pitch_inertia,
            z_front_acc: (front.fz - spring_front) / p.unsprung_mass_front - GRAVITY,
            z_rear_acc: (rear.fz - spring_rear) / p.unsprung_mass_rear - GRAVITY,
            omega_front_acc,
            omega_rear_acc,
            omega_front_jacobian: -front.dfx_domega * front.radius / axle_inertia,
            omega_rear_jacobian: -rear.dfx_domega * rear.radius / axle_inertia,
            fz_front: front.fz,
            fz_rear: rear.fz,
            fx_front: front.fx,
            fx_rear: rear.fx,
            slip_front: front.slip,
            slip_rear: rear.slip,
            brake_front,
            brake_rear,
        }
    }

    /// One semi-implicit Euler substep of `dt` (s): velocities from the accelerations (the
    /// wheel spins linearly implicit in their own stiff slip dynamics), then positions from
    /// the new velocities. Wheels never spin backwards (a brake holds them at rest).
    pub fn substep(&self, state: &mut VehicleState, eval: &Evaluation, dt: f64) {
        let wheel = |omega: f64, acc: f64, jacobian: f64| {
            // Implicit only where it stabilises (before the tyre peak the slope is negative).
            let damping = (1.0 - dt * jacobian).max(1.0);
            (omega + dt * acc / damping).max(0.0)
        };
        state.vx += dt * eval.ax;
        state.heave_rate += dt * eval.heave_acc;
        state.pitch_rate += dt * eval.pitch_acc;
        state.vz_front += dt * eval.z_front_acc;
        state.vz_rear += dt * eval.z_rear_acc;
        state.omega_front = wheel(
            state.omega_front,
            eval.omega_front_acc,
            eval.omega_front_jacobian,
        );
        state.omega_rear = wheel(
            state.omega_rear,
            eval.omega_rear_acc,
            eval.omega_rear_jacobian,
        );
        state.x += dt * state.vx;
        state.heave += dt * state.heave_rate;
        state.pitch += dt * state.pitch_rate;
        state.z_front += dt * state.vz_front;
        state.z_rear += dt * state.vz_rear;
    }

    /// The static equilibrium of heave, pitch and the unsprung masses under gravity, `aero`
    /// and a `drive` force (N) at the front contact patches holding the speed, with the
    /// wheels rolling freely at `vx` (m/s). Newton's method on the four vertical/pitch
    /// accelerations; converges in a few iterations (the model is linear until a bump stop
    /// or a lift-off).
    pub fn equilibrium(
        &self,
        aero: &AeroLoads,
        vx: f64,
        drive: f64,
    ) -> Result<VehicleState, String> {
        let mut state = VehicleState {
            vx,
            ..VehicleState::default()
        };
        let roll_freely = |state: &mut VehicleState| {
            let tyre = &self.params.tyre;
            let fz_front = tyre.vertical_force(self.tyre_deflection_front - state.z_front, 0.0);
            let fz_rear = tyre.vertical_force(self.tyre_deflection_rear - state.z_rear, 0.0);
            state.omega_front = vx / tyre.effective_radius(fz_front);
            state.omega_rear = vx / tyre.effective_radius(fz_rear);
        };
        let residual = |state: &VehicleState| {
            let e = self.evaluate(state, aero, f64::NEG_INFINITY, 0.0, drive);
            [e.heave_acc, e.pitch_acc, e.z_front_acc, e.z_rear_acc]
        };
        for _ in 0..50 {
            roll_freely(&mut state);
            let r = residual(&state);
            if r.iter().all(|v| v.abs() < 1e-10) {
                return Ok(state);
            }
            // Column j: the change of every residual per unit change of unknown j.
            let mut jacobian = [[0.0; 4]; 4];
            let h = 1e-7;
            let columns: [[f64; 4]; 4] = std::array::from_fn(|j| {
                let mut probe = state;
                *coordinate(&mut probe, j) += h;
                let rp = residual(&probe);
                std::array::from_fn(|i| (rp[i] - r[i]) / h)
            });
            for (j, column) in columns.iter().enumerate() {
                for (row, value) in jacobian.iter_mut().zip(column) {
                    row[j] = *value;
                }
            }
            let delta = solve4(jacobian, r).ok_or("the static equilibrium is singular")?;
            for (j, d) in delta.iter().enumerate() {
                *coordinate(&mut state, j) -= d;
            }
        }
        Err(
            "the static equilibrium did not converge (is the car resting on its bump stops?)"
                .into(),
        )
    }
}

fn coordinate(state: &mut VehicleState, index: usize) -> &mut f64 {
    match index {
        0 => &mut state.heave,
        1 => &mut state.pitch,
        2 => &mut state.z_front,
        _ => &mut state.z_rear,
    }
}

/// Solves a 4x4 linear system by Gaussian elimination with partial pivoting.
fn solve4(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for column in 0..4 {
        let pivot =
            (column..4).max_by(|&i, &j| a[i][column].abs().total_cmp(&a[j][column].abs()))?;
        if a[pivot][column].abs() < 1e-300 {
            return None;
        }
        a.swap(column, pivot);
        b.swap(column, pivot);
        let pivot_row = a[column];
        for row in column + 1..4 {
            let factor = a[row][column] / pivot_row[column];
            for (value, pivot_value) in a[row][column..].iter_mut().zip(&pivot_row[column..]) {
                *value -= factor * pivot_value;
            }
            b[row] -= factor * b[column];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let sum: f64 = (row + 1..4).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - sum) / a[row][row];
    }
    Some(x)
}
