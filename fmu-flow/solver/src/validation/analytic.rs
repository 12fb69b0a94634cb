//! Analytic flows between walls: Couette (linear) and Poiseuille (parabolic, second-order
//! error decay with half-way bounce-back walls, and between bodies cut at any fraction).

use crate::body::{Body, Shape};
use crate::collision::Relaxation;
use crate::lattice::{Lattice, WallCollision};

/// An `nx` x `ny` lattice at rest with relaxation time `tau` and no subgrid model: the
/// analytic flows are laminar.
fn laminar_lattice(nx: usize, ny: usize, tau: f64) -> Lattice {
    Lattice::new(
        nx,
        ny,
        Relaxation {
            tau,
            smagorinsky: 0.0,
        },
    )
}

/// A channel periodic in x, walls on rows 0 and ny - 1; the top wall moves with `top`
/// (lattice units).
pub fn channel(nx: usize, fluid_rows: usize, tau: f64, top: f64) -> Lattice {
    let ny = fluid_rows + 2;
    let mut lattice = laminar_lattice(nx, ny, tau);
    for x in 0..nx {
        lattice.set_wall(x, 0, (0.0, 0.0));
        lattice.set_wall(x, ny - 1, (top, 0.0));
    }
    lattice
}

/// Couette flow on 16 rows (tau 0.8, top wall at 0.05) run to steady state: the largest
/// velocity error relative to the wall speed.
pub fn couette_error() -> f64 {
    let (rows, tau, wall) = (16, 0.8, 0.05);
    let mut lattice = channel(4, rows, tau, wall);
    let nu = lattice.relaxation.viscosity();
    let steps = (6.0 * (rows * rows) as f64 / nu) as usize;
    for _ in 0..steps {
        lattice.step();
    }
    let mut worst: f64 = 0.0;
    for j in 1..=rows {
        // The walls sit half-way between the wall rows and the first fluid rows.
        let exact = wall * (j as f64 - 0.5) / rows as f64;
        worst = worst.max((lattice.moments(1, j).ux - exact).abs() / wall);
    }
    worst
}

/// Poiseuille flow driven by a body force on `rows` rows (tau 0.8, peak 0.02) run to
/// steady state: the relative L2 error of the velocity profile.
pub fn poiseuille_error(rows: usize) -> f64 {
    let tau = 0.8;
    let mut lattice = channel(4, rows, tau, 0.0);
    // The walls sit half-way between the wall rows and the first fluid rows.
    steady_poiseuille_error(&mut lattice, 1..rows + 1, 0.5, rows as f64)
}

/// Drives the fluid rows `rows` of `lattice` between walls at `bottom` and `bottom + h`
/// (cells) by a body force to a peak of 0.02, runs them to steady state and returns the
/// relative L2 error of the velocity profile against the parabola.
fn steady_poiseuille_error(
    lattice: &mut Lattice,
    rows: std::ops::Range<usize>,
    bottom: f64,
    h: f64,
) -> f64 {
    let nu = lattice.relaxation.viscosity();
    let u_max = 0.02;
    let g = 8.0 * nu * u_max / (h * h);
    lattice.force = (g, 0.0);
    let steps = (8.0 * h * h / nu) as usize;
    for _ in 0..steps {
        lattice.step();
    }
    let (mut error, mut norm) = (0.0, 0.0);
    for j in rows {
        let y = j as f64 - bottom;
        let exact = g / (2.0 * nu) * y * (h - y);
        error += (lattice.moments(1, j).ux - exact).powi(2);
        norm += exact * exact;
    }
    (error / norm).sqrt()
}

/// Poiseuille flow between two flat bodies (interpolated bounce-back, [`crate::body`]) whose
/// walls cut the links of the first and last of `rows` fluid rows at the fraction `q` (0 to
/// 1), driven to a peak of 0.02 by a body force at relaxation time `tau` and run to steady
/// state: the relative L2 error of the velocity profile. With `q = 1/2` the walls sit where
/// half-way bounce-back puts them; other `q` test the interpolation.
pub fn cut_wall_poiseuille_error(q: f64, tau: f64, rows: usize, walls: WallCollision) -> f64 {
    // Two body rows below the fluid, two above, so every link crosses a body's edge.
    let (nx, ny) = (4, rows + 6);
    let mut lattice = laminar_lattice(nx, ny, tau);
    lattice.wall_collision = walls;
    let first = 3;
    let (bottom, top) = (first as f64 - q, (first + rows - 1) as f64 + q);
    // Wider than the periodic lattice, so that the links across its seam cut them too.
    let slab = |y0: f64, y1: f64| Shape::Polygon {
        vertices: vec![
            (-4.0, y0),
            (nx as f64 + 4.0, y0),
            (nx as f64 + 4.0, y1),
            (-4.0, y1),
        ],
    };
    lattice.add_body(Body::at(slab(-1.5, bottom), (0.0, 0.0)));
    lattice.add_body(Body::at(slab(top, ny as f64 + 0.5), (0.0, 0.0)));
    steady_poiseuille_error(&mut lattice, first..first + rows, bottom, top - bottom)
}
