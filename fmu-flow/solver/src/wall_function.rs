//! The road under the car: a free-slip floor that drags the air next to it toward the road's
//! speed with the wall shear stress of the law of the wall (an LES wall model).
//!
//! Why not a no-slip moving wall: bounce-back from a wall that moves along itself at the free
//! stream's lattice speed (Mach 0.1) is linearly unstable with the regularized collision at
//! air's viscosity (tau - 1/2 ~ 1e-6). Air moving with the road, which has no shear and so no
//! eddy viscosity, grew from round-off to velocity errors of twice the speed in a few hundred
//! steps (measured with a periodic strip, a wet-node wall and a halfway wall alike; plain BGK
//! was stable only at tau = 0.51). A free-slip floor moving with the air is exact for that
//! air; where the air moves relative to the road, under and behind the car, the road's
//! friction comes from the wall model instead, as it would on any grid this coarse: the
//! road's real boundary layer is a fraction of a millimetre thick.
//!
//! The model: the first row of cells (its centre half a cell above the slip plane) moves at
//! `du` relative to the road. The friction velocity `u_tau` solves the log law
//! `du / u_tau = ln(E y u_tau / nu) / kappa` (kappa 0.41, E 9.8), or the viscous sublayer's
//! `du = u_tau^2 y / nu` below `y+ = 11.81`, and the row feels the force
//! `-rho u_tau^2 sign(du)` per unit area, capped so that one step never reverses `du`.

use serde::{Deserialize, Serialize};

/// von Karman's constant.
const KAPPA: f64 = 0.41;
/// The log law's constant for a smooth wall.
const E: f64 = 9.8;
/// Where the viscous sublayer meets the log law (y+).
const SUBLAYER_EDGE: f64 = 11.81;

/// A road under the first row of cells above the floor (lattice units).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Road {
    /// The road's speed along the lattice's x axis (cells per step).
    pub velocity: f64,
    /// The air's molecular kinematic viscosity (lattice units).
    pub viscosity: f64,
}

impl Road {
    /// The distance of the first row's cell centres from the slip plane (cells).
    pub const FIRST_ROW_HEIGHT: f64 = 0.5;

    /// The shear force per unit area (lattice units) the road exerts along x on a first-row
    /// cell of density `rho` moving at `ux`: opposite to the relative velocity.
    pub fn shear(&self, rho: f64, ux: f64) -> f64 {
        let du = ux - self.velocity;
        let magnitude = du.abs();
        if magnitude == 0.0 {
            return 0.0;
        }
        let u_tau = friction_velocity(magnitude, Self::FIRST_ROW_HEIGHT, self.viscosity);
        // A cell one unit high whose relative momentum rho du the force removes in one step
        // at most halfway, so the explicit update cannot overshoot.
        let stress = (rho * u_tau * u_tau).min(0.5 * rho * magnitude);
        -stress * du.signum()
    }
}

/// The friction velocity of the law of the wall for the speed `du > 0` at height `y` above a
/// smooth wall in a fluid of viscosity `nu` (any consistent units).
pub fn friction_velocity(du: f64, y: f64, nu: f64) -> f64 {
    let viscous = (nu * du / y).sqrt();
    if viscous * y / nu <= SUBLAYER_EDGE {
        return viscous;
    }
    // Newton's method on g(u) = u ln(E y u / nu) - kappa du, which is convex and increasing
    // beyond the sublayer: from the viscous guess (left of the root, where g < 0) the first
    // step lands right of the root and the rest fall monotonically onto it, quadratically,
    // in four or five steps (the fixed-point form takes a dozen, and each costs a logarithm).
    let mut u_tau = viscous;
    for _ in 0..30 {
        let log = (E * y * u_tau / nu).ln();
        let next = u_tau - (u_tau * log - KAPPA * du) / (log + 1.0);
        if (next - u_tau).abs() <= 1e-12 * u_tau {
            return next;
        }
        u_tau = next;
    }
    u_tau
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_friction_velocity_satisfies_the_law_of_the_wall() {
        let (y, nu) = (0.0125, 1.5e-5);
        for du in [1.0, 10.0, 40.0] {
            let u_tau = friction_velocity(du, y, nu);
            let y_plus = y * u_tau / nu;
            assert!(y_plus > SUBLAYER_EDGE, "{y_plus}");
            let law = u_tau * (E * y_plus).ln() / KAPPA;
            assert!((law - du).abs() < 1e-9 * du, "{du}: {law}");
        }
        // In the viscous sublayer the stress is the laminar nu du / y.
        let u_tau = friction_velocity(1e-4, y, nu);
        assert!((u_tau * u_tau - nu * 1e-4 / y).abs() < 1e-18);
    }

    #[test]
    fn the_road_drags_the_air_toward_its_speed_and_not_air_moving_with_it() {
        let road = Road {
            velocity: 0.05,
            viscosity: 1e-6,
        };
        assert_eq!(road.shear(1.0, 0.05), 0.0);
        assert!(road.shear(1.0, 0.03) > 0.0 && road.shear(1.0, 0.07) < 0.0);
        // Never more than half the relative momentum in one step.
        let huge_viscosity = Road {
            viscosity: 10.0,
            ..road
        };
        assert!((huge_viscosity.shear(1.0, 0.03) - 0.01).abs() < 1e-15);
    }
}
