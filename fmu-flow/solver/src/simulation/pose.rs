//! Where each part is and how it moves: in the body frame from the kinematics (the body heaves
//! and pitches about the reference point, a wing also turns about its pivot), and on the
//! lattice of the block that holds it.

use super::FlowSimulation;
use crate::geometry::{Part, PartKind};
use crate::kinematics::Kinematics;
use crate::units::Scaling;

/// A part's pose and motion on the lattice of its block (cells, rad; per step of the block).
pub(super) struct LatticePose {
    /// The pivot's position (cells).
    pub(super) position: (f64, f64),
    /// The rotation from the design orientation (rad, counter-clockwise on the lattice).
    pub(super) angle: f64,
    /// The pivot's velocity (cells per step).
    pub(super) velocity: (f64, f64),
    /// The angular rate (rad per step).
    pub(super) angular_velocity: f64,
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

impl FlowSimulation {
    /// The scaling of block `block`: the root's spacing and time step halved per level.
    pub(super) fn block_scaling(&self, block: usize) -> Scaling {
        self.scaling.refined(self.grid.block(block).depth)
    }

    /// Where part `index` is and how it moves on block `block`'s lattice for the kinematics
    /// `k`.
    pub(super) fn lattice_pose(&self, index: usize, block: usize, k: &Kinematics) -> LatticePose {
        let pose = part_pose(&self.settings.geometry.parts[index], k);
        let s = self.block_scaling(block);
        LatticePose {
            position: self.grid.to_block(block, self.to_lattice(pose.pivot)),
            // Nose-down is counter-clockwise once x points backward.
            angle: pose.angle,
            velocity: (-s.speed(pose.velocity.0), s.speed(pose.velocity.1)),
            angular_velocity: s.angular_rate(pose.angular_rate),
        }
    }

    /// A body-frame point (m, from the reference point's design position) in root cells.
    pub(super) fn to_lattice(&self, (x, z): (f64, f64)) -> (f64, f64) {
        (
            self.reference.0 - self.scaling.length(x),
            self.reference.1 + self.scaling.length(z),
        )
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
}
