//! The Flow FMU's kinematic inputs and their extrapolation through a communication step (the
//! parts' poses from them: [`crate::simulation`]'s `pose`).
//!
//! The inputs hold at each communication point; inside the step the solver extrapolates them
//! with their rates (`heave + heave_rate t`, `speed + accel t`, ...), so the parts move
//! smoothly through the step's lattice substeps and arrive where the next inputs will put
//! them, up to an error of second order in the step.

use serde::{Deserialize, Serialize};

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

#[cfg(test)]
mod tests {
    use super::*;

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
