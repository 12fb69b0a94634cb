//! Physical units at the FMU boundary, lattice units inside.
//!
//! The lattice has unit cell size, unit time step and unit density. A [`Scaling`] fixes the
//! physical size of those units: the grid spacing `dx` (m), the time step `dt` (s) and the air
//! density (kg/m^3). The time step follows from a Mach limit: the fastest free-stream speed of
//! the run moves `mach * c_s` cells per step, with `c_s = 1/sqrt(3)` the lattice speed of
//! sound, so compressibility errors stay of order `mach^2` while the step is as long as the
//! limit allows.
//!
//! Forces are two-dimensional: the lattice force is per lattice cell of depth, and
//! [`Scaling::force_per_metre`] turns it into newtons per metre of span.

use serde::{Deserialize, Serialize};

/// The lattice speed of sound, `1/sqrt(3)` cells per step.
pub const LATTICE_SOUND_SPEED: f64 = 0.577_350_269_189_625_8;

/// The physical size of the lattice units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// Grid spacing (m).
    pub dx: f64,
    /// Time step (s).
    pub dt: f64,
    /// Fluid density (kg/m^3).
    pub density: f64,
}

impl Scaling {
    /// The scaling for grid spacing `dx` (m) whose time step lets `fastest_speed` (m/s) move
    /// at lattice Mach number `mach`.
    pub fn from_mach_limit(dx: f64, fastest_speed: f64, mach: f64, density: f64) -> Self {
        let dt = dx * mach * LATTICE_SOUND_SPEED / fastest_speed;
        Self { dx, dt, density }
    }

    /// The scaling of a refinement block `depth` levels below this grid: the spacing and the
    /// time step halved per level (acoustic scaling keeps lattice velocities the same).
    pub fn refined(&self, depth: u32) -> Self {
        let factor = (1u64 << depth) as f64;
        Self {
            dx: self.dx / factor,
            dt: self.dt / factor,
            density: self.density,
        }
    }

    /// A length (m) in cells.
    pub fn length(&self, metres: f64) -> f64 {
        metres / self.dx
    }

    /// A speed (m/s) in cells per step.
    pub fn speed(&self, metres_per_second: f64) -> f64 {
        metres_per_second * self.dt / self.dx
    }

    /// An angular rate (rad/s) in rad per step.
    pub fn angular_rate(&self, radians_per_second: f64) -> f64 {
        radians_per_second * self.dt
    }

    /// A kinematic viscosity (m^2/s) in lattice units.
    pub fn viscosity(&self, square_metres_per_second: f64) -> f64 {
        square_metres_per_second * self.dt / (self.dx * self.dx)
    }

    /// An acceleration (m/s^2) in lattice units: as a body force per unit volume on fluid of
    /// lattice density 1.
    pub fn acceleration(&self, metres_per_second_squared: f64) -> f64 {
        metres_per_second_squared * self.dt * self.dt / self.dx
    }

    /// A lattice force on a body (per lattice cell of depth) in N per metre of span.
    pub fn force_per_metre(&self, lattice_force: f64) -> f64 {
        lattice_force * self.density * self.dx.powi(3) / (self.dt * self.dt)
    }

    /// A lattice moment on a body (per lattice cell of depth) in N m per metre of span.
    pub fn moment_per_metre(&self, lattice_moment: f64) -> f64 {
        lattice_moment * self.density * self.dx.powi(4) / (self.dt * self.dt)
    }

    /// A lattice pressure deviation `(rho - 1) c_s^2` in Pa.
    pub fn pressure(&self, lattice_density: f64) -> f64 {
        (lattice_density - 1.0) / 3.0 * self.density * (self.dx / self.dt).powi(2)
    }

    /// A lattice speed in m/s.
    pub fn speed_from_lattice(&self, cells_per_step: f64) -> f64 {
        cells_per_step * self.dx / self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mach_limit_sets_the_step_and_the_units_convert_back_and_forth() {
        let scaling = Scaling::from_mach_limit(0.002, 4.0, 0.1, 1.225);
        assert!((scaling.speed(4.0) - 0.1 * LATTICE_SOUND_SPEED).abs() < 1e-15);
        assert!((scaling.speed_from_lattice(scaling.speed(3.0)) - 3.0).abs() < 1e-12);
        // A dynamic pressure q = rho U^2 / 2 on a plate of one cell gives q dx per metre.
        let u = scaling.speed(4.0);
        let lattice_force = 0.5 * u * u;
        let expected = 0.5 * 1.225 * 16.0 * 0.002;
        assert!((scaling.force_per_metre(lattice_force) - expected).abs() < 1e-12 * expected);
        // Viscosity 1.5e-5 m^2/s: nu dt / dx^2.
        let nu = scaling.viscosity(1.5e-5);
        assert!((nu - 1.5e-5 * scaling.dt / 4e-6).abs() < 1e-18);
    }
}
