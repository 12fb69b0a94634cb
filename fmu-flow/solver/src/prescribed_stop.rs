//! The study's emergency stop as a prescribed input history, for running the car's flow
//! through a whole stop without the Vehicle FMU (`cargo xtask flow-braking` and the stop's
//! stability test): the speed falls from 40.31 m/s at up to 0.95 g after a 0.5 s brake ramp,
//! the body dives (heave and pitch settle with a first-order lag of 0.2 s), and the wing
//! swings 50 degrees into the air-brake position at 5.82 rad/s from the start, as in the
//! study's scenario B.

use crate::geometry::car::{CarDesign, GeometryError, source_resources};
use crate::kinematics::Kinematics;
use crate::simulation::FlowSettings;

/// The study's initial speed (m/s).
pub const SPEED: f64 = 40.31;
/// The communication step of the braking scenarios (`scenarios/braking-*.toml`), which the
/// runs of the stop without the Vehicle FMU take too (s).
pub const STEP: f64 = 0.005;
/// The deceleration the brakes reach (m/s^2).
pub const PEAK_DECELERATION: f64 = 0.95 * 9.81;
/// How long the deceleration takes to build up (s).
pub const RAMP: f64 = 0.5;
/// The wing's air-brake position (degrees).
pub const WING_ANGLE_DEG: f64 = 50.0;
/// The wing's swing rate (rad/s).
pub const WING_RATE: f64 = 5.82;
/// The heave the dive settles to (m).
pub const DIVE_HEAVE: f64 = -0.03;
/// The nose-down pitch the dive settles to (rad).
pub const DIVE_PITCH: f64 = 0.025;
/// The dive's time constant (s).
pub const DIVE_LAG: f64 = 0.2;

/// The Flow FMU's car as the braking study flies it, for runs of the stop without the
/// Vehicle FMU: the shipped design at its design ride height, on a grid of spacing
/// `resolution` (m) with the car's default refinement, with the body's drag-area-matched
/// span and the time step for the stop's initial speed [`SPEED`].
pub fn car_settings(resolution: f64) -> Result<FlowSettings, GeometryError> {
    let car = CarDesign::load(&source_resources())?;
    Ok(FlowSettings::in_air(
        car.geometry(car.design_cg),
        resolution,
        car.effective_width,
        SPEED,
    ))
}

/// The inputs `t` s into the stop, for a communication step of `step` s: the last step
/// brakes only as much speed as is left, so the flow never runs backward, and the car then
/// stays at rest.
pub fn prescribed_stop(t: f64, step: f64) -> Kinematics {
    // Deceleration ramps over RAMP s, then holds; the speed is its integral.
    let a = -PEAK_DECELERATION * (t / RAMP).min(1.0);
    let lost = if t < RAMP {
        0.5 * PEAK_DECELERATION * t * t / RAMP
    } else {
        0.5 * PEAK_DECELERATION * RAMP + PEAK_DECELERATION * (t - RAMP)
    };
    let speed = (SPEED - lost).max(0.0);
    let stopped = speed == 0.0;
    let lag = 1.0 - (-t / DIVE_LAG).exp();
    let rate = (-t / DIVE_LAG).exp() / DIVE_LAG;
    let swing = WING_ANGLE_DEG.to_radians() / WING_RATE;
    let accel = if stopped { 0.0 } else { a.max(-speed / step) };
    Kinematics {
        speed,
        accel,
        heave: DIVE_HEAVE * lag,
        heave_rate: DIVE_HEAVE * rate,
        pitch: DIVE_PITCH * lag,
        pitch_rate: DIVE_PITCH * rate,
        wing_angle: WING_RATE * t.min(swing),
        wing_rate: if t < swing { WING_RATE } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stop_ends_at_rest_with_the_wing_in_its_air_brake_position() {
        let start = prescribed_stop(0.0, 0.005);
        assert_eq!(
            (start.speed, start.accel, start.wing_angle),
            (SPEED, 0.0, 0.0)
        );
        // 40.31 m/s lost at 0.95 g after the ramp: at rest after 4.575 s.
        let end = prescribed_stop(4.6, 0.005);
        assert_eq!((end.speed, end.accel), (0.0, 0.0));
        assert!((end.wing_angle - WING_ANGLE_DEG.to_radians()).abs() < 1e-12);
        assert!((end.heave - DIVE_HEAVE).abs() < 1e-9 && (end.pitch - DIVE_PITCH).abs() < 1e-9);
        let moving = prescribed_stop(4.57, 0.005);
        assert!(moving.speed > 0.0 && moving.speed + moving.accel * 0.005 >= -1e-12);
    }
}
