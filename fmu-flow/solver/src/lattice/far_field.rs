//! What a lattice sees from outside at each step: the inlet's velocities, the state the
//! outlet's sponge relaxes toward, the road's speed and the uniform body force, set together.

use super::Lattice;
use crate::wall_function::Road;

/// The far field of one step (lattice units).
pub struct FarField<Inlet: FnMut(usize) -> (f64, f64)> {
    /// The inlet velocity of each row.
    pub inlet: Inlet,
    /// The velocity the sponge relaxes toward; `None`: each row's inlet velocity.
    pub sponge_velocity: Option<(f64, f64)>,
    /// The road's speed along x under the slip floor's wall model; `None`: no road.
    pub road_speed: Option<f64>,
    /// The uniform body force per unit volume.
    pub force: (f64, f64),
}

impl Lattice {
    /// Sets the far field for the next step; the road's wall model takes this lattice's
    /// viscosity.
    pub fn set_far_field<Inlet: FnMut(usize) -> (f64, f64)>(&mut self, far: FarField<Inlet>) {
        let FarField {
            mut inlet,
            sponge_velocity,
            road_speed,
            force,
        } = far;
        for (y, velocity) in self.inlet_velocity.iter_mut().enumerate() {
            *velocity = inlet(y);
        }
        self.sponge_velocity = sponge_velocity;
        self.road = road_speed.map(|velocity| Road {
            velocity,
            viscosity: self.relaxation.viscosity(),
        });
        self.force = force;
    }
}
