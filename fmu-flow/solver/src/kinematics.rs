//! The motion of the parts in the car's (or rig's) frame, from the FMU's inputs.
//!
//! The inputs hold at each communication point; inside the step the solver extrapolates them
//! with their rates (`heave + heave_rate t`, `speed + accel t`, ...), so the parts move
//! smoothly through the step's lattice substeps and arrive where the next inputs will put
//! them, up to an error of second order in the step.

use serde::{Deserialize, Serialize};

use crate::geometry::{Part, PartKind};

/// The Flow FMU's kinematic inputs (SI; ISO 8855 signs, pitch positive nose-down).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Kinematics {
    /// Forward speed through still air (m/s).
    pub speed: f64,
    /// Longitudinal acceleration (m/s^2; braking is negative).
    pub accel: f64,
    /// Vertical displacement of the reference point from its design position (m, up).
    pub heave: f64,
    /// Heave rate (m/s).
    pub heave_rate: f64,
    /// Pitch angle (rad, nose-down positive).
    pub pitch: f64,
    /// Pitch rate (rad/s).
    pub pitch_rate: f64,
    /// Wing angle relative to the body (rad), positive leading edge down like pitch: it
    /// raises an inverted (downforce) wing's angle of attack.
    pub wing_angle: f64,
    /// Wing rate (rad/s).
    pub wing_rate: f64,
}

impl Kinematics {
    /// The inputs extrapolated by `elapsed` (s) with their rates. A braking car that comes
    /// to rest inside the step stays at rest (speed 0, no frame acceleration) rather than
    /// reversing: the speed is extrapolated no further than zero.
    pub fn after(&self, elapsed: f64) -> Self {
        let speed = self.speed + self.accel * elapsed;
        let (speed, accel) = if self.speed >= 0.0 && speed < 0.0 && self.accel < 0.0 {
            (0.0, 0.0)
        } else {
            (speed, self.accel)
        };
        Self {
            speed,
            accel,
            heave: self.heave + self.heave_rate * elapsed,
            pitch: self.pitch + self.pitch_rate * elapsed,
            wing_angle: self.wing_angle + self.wing_rate * elapsed,
            ..*self
        }
    }
}

/// Where a part is and how it moves, in the body frame (m, rad, m/s, rad/s; x forward,
/// z up, angles nose-down positive), relative to the reference point's design position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PartPose {
    /// The pivot's position.
    pub pivot: (f64, f64),
    /// The part's rotation from its design orientation.
    pub angle: f64,
    /// The pivot's velocity.
    pub velocity: (f64, f64),
    /// The part's angular rate.
    pub angular_rate: f64,
}

/// Turns `(x, z)` nose-down by `angle` (clockwise in the x-z plane seen with x right and z
/// up).
pub fn turn_nose_down((x, z): (f64, f64), angle: f64) -> (f64, f64) {
    let (s, c) = angle.sin_cos();
    (c * x + s * z, -s * x + c * z)
}

/// The pose of `part` for the kinematics `k`: the body heaves and pitches about the
/// reference point; a wing also turns about its pivot by the wing angle.
pub fn part_pose(part: &Part, k: &Kinematics) -> PartPose {
    let arm = turn_nose_down(part.pivot, k.pitch);
    // The velocity of a point at `arm` on a body pitching nose-down at rate w: w x r with
    // the rotation vector along +y (ISO y points left): (w r_z, -w r_x).
    let velocity = (k.pitch_rate * arm.1, k.heave_rate - k.pitch_rate * arm.0);
    let (angle, angular_rate) = match part.kind {
        PartKind::Body => (k.pitch, k.pitch_rate),
        PartKind::Wing => (k.pitch + k.wing_angle, k.pitch_rate + k.wing_rate),
    };
    PartPose {
        pivot: (arm.0, arm.1 + k.heave),
        angle,
        velocity,
        angular_rate,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nose_down_pitch_lowers_the_nose_and_moves_it_down() {
        let nose = Part {
            name: "nose".into(),
            kind: PartKind::Body,
            pivot: (2.0, 0.0),
            outline: vec![],
        };
        let k = Kinematics {
            pitch: 0.1,
            pitch_rate: 0.5,
            heave_rate: 0.0,
            ..Default::default()
        };
        let pose = part_pose(&nose, &k);
        assert!(pose.pivot.1 < 0.0, "the nose goes down: {pose:?}");
        let rate = part_pose(&nose, &k.after(1e-6)).pivot;
        let numeric = (
            (rate.0 - pose.pivot.0) / 1e-6,
            (rate.1 - pose.pivot.1) / 1e-6,
        );
        assert!(
            (numeric.0 - pose.velocity.0).abs() < 1e-5,
            "{numeric:?} {pose:?}"
        );
        assert!(
            (numeric.1 - pose.velocity.1).abs() < 1e-5,
            "{numeric:?} {pose:?}"
        );
    }

    #[test]
    fn a_car_that_stops_inside_a_step_stays_at_rest() {
        let braking = Kinematics {
            speed: 0.02,
            accel: -8.0,
            ..Kinematics::default()
        };
        let before = braking.after(0.002);
        assert!(
            (before.speed - 0.004).abs() < 1e-15 && before.accel == -8.0,
            "{before:?}"
        );
        let after = braking.after(0.005);
        assert_eq!((after.speed, after.accel), (0.0, 0.0));
        // Only a stop is held: a car accelerating from rest, or one already going
        // backwards, extrapolates as it is.
        let reversing = Kinematics {
            speed: -1.0,
            accel: -1.0,
            ..Kinematics::default()
        };
        assert_eq!(reversing.after(1.0).speed, -2.0);
    }
}
