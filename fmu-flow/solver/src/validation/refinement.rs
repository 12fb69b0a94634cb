//! Refinement checks: a vortex carried across a refined block, compared with the same vortex
//! on the uniform coarse lattice.

use crate::collision::Relaxation;
use crate::lattice::Lattice;
use crate::refinement::{Grid, Region};
use crate::validation::checkerboard::filtered_velocity;

/// What a vortex's passage through a refined block changed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VortexCrossing {
    /// Circulation after the passage on the refined grid (lattice units).
    pub circulation_refined: f64,
    /// The same on the uniform coarse lattice.
    pub circulation_uniform: f64,
    /// RMS difference of the vortex's velocity field (stream removed) between the two runs,
    /// over the RMS of the uniform run's.
    pub shape_difference: f64,
    /// Largest relative change of the refined grid's total mass over the run.
    pub mass_drift: f64,
    /// The same for the uniform lattice (the round-off of `f32` storage alone).
    pub mass_drift_uniform: f64,
    /// Steps taken.
    pub steps: usize,
}

/// A Lamb-Oseen vortex of core radius `r0` cells and peak swirl 0.02 (lattice units) in a
/// stream of 0.05 along x, started `6 r0` ahead of a refined block `12 r0` long and carried
/// until it is `6 r0` past it, after `laps` more passes around the periodic lattice
/// (`48 r0` long) and through the block; viscosity from `tau`.
pub fn vortex_crossing(r0: f64, tau: f64, laps: usize) -> VortexCrossing {
    let stream = 0.05;
    let (nx, ny) = ((48.0 * r0) as usize, (16.0 * r0) as usize);
    let start = (8.0 * r0, 0.5 * ny as f64);
    let region = Region {
        x0: (14.0 * r0) as usize,
        x1: (26.0 * r0) as usize,
        y0: (3.0 * r0) as usize,
        y1: ny - (3.0 * r0) as usize,
    };
    let travel = 24.0 * r0 + laps as f64 * nx as f64;
    let steps = (travel / stream).round() as usize;
    // Peak swirl 0.638 Gamma / (2 pi r0) at r = 1.12 r0.
    let gamma = 0.02 * 2.0 * std::f64::consts::PI * r0 / 0.638;
    let (mut uniform, mut refined) = uniform_and_refined((nx, ny), tau, region, |x, y| {
        let (dx, dy) = (x - start.0, y - start.1);
        let r2 = dx * dx + dy * dy;
        let swirl = if r2 > 0.0 {
            gamma / (2.0 * std::f64::consts::PI * r2) * (1.0 - (-r2 / (r0 * r0)).exp())
        } else {
            0.0
        };
        (1.0, stream - swirl * dy, swirl * dx)
    });
    let (mass0, uniform_mass0) = (refined.total_mass(), uniform.total_mass());
    let (mut mass_drift, mut mass_drift_uniform) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        uniform.step();
        refined.step();
        mass_drift = mass_drift.max((refined.total_mass() / mass0 - 1.0).abs());
        mass_drift_uniform =
            mass_drift_uniform.max((uniform.total_mass() / uniform_mass0 - 1.0).abs());
    }
    let centre = (start.0 + 24.0 * r0, start.1);
    let half = (3.0 * r0).round() as i64;
    let window = |lattice: &Lattice| {
        let mut cells = Vec::new();
        for y in centre.1 as i64 - half..=centre.1 as i64 + half {
            for x in centre.0 as i64 - half..=centre.0 as i64 + half {
                cells.push(lattice.moments(x as usize, y as usize));
            }
        }
        cells
    };
    let circulation = |lattice: &Lattice| {
        // The contour integral of the velocity around the window's square.
        let (x0, x1) = (centre.0 as i64 - half, centre.0 as i64 + half);
        let (y0, y1) = (centre.1 as i64 - half, centre.1 as i64 + half);
        let m = |x: i64, y: i64| lattice.moments(x as usize, y as usize);
        let mut sum = 0.0;
        for x in x0..x1 {
            sum += 0.5 * (m(x, y0).ux + m(x + 1, y0).ux);
            sum -= 0.5 * (m(x, y1).ux + m(x + 1, y1).ux);
        }
        for y in y0..y1 {
            sum += 0.5 * (m(x1, y).uy + m(x1, y + 1).uy);
            sum -= 0.5 * (m(x0, y).uy + m(x0, y + 1).uy);
        }
        sum
    };
    let (a, b) = (window(refined.root()), window(&uniform));
    let (mut difference, mut norm) = (0.0, 0.0);
    for (a, b) in a.iter().zip(&b) {
        difference += (a.ux - b.ux).powi(2) + (a.uy - b.uy).powi(2);
        norm += (b.ux - stream).powi(2) + b.uy.powi(2);
    }
    VortexCrossing {
        circulation_refined: circulation(refined.root()),
        circulation_uniform: circulation(&uniform),
        shape_difference: (difference / norm).sqrt(),
        mass_drift,
        mass_drift_uniform,
        steps,
    }
}

/// A plane sound pulse (Gaussian, `width` cells, density amplitude 0.01 in fluid at rest,
/// viscosity from `tau`) runs into a refined block: the largest density difference between
/// the refined grid and the uniform lattice on the pulse's upstream side, once the pulse is
/// 10 widths into the block, over the amplitude of the half of the pulse that met the
/// interface (the interface's reflection coefficient).
pub fn pulse_reflection(width: f64, tau: f64) -> f64 {
    let (nx, ny) = ((80.0 * width) as usize, 8);
    let start = 20.0 * width;
    let region = Region {
        x0: (40.0 * width) as usize,
        x1: (60.0 * width) as usize,
        y0: 1,
        y1: ny - 1,
    };
    let amplitude = 0.01;
    let (mut uniform, mut refined) = uniform_and_refined((nx, ny), tau, region, |x, _| {
        let r = (x - start) / width;
        (1.0 + amplitude * (-r * r).exp(), 0.0, 0.0)
    });
    let travel = region.x0 as f64 + 10.0 * width - start;
    let steps = (travel / crate::units::LATTICE_SOUND_SPEED).round() as usize;
    for _ in 0..steps {
        uniform.step();
        refined.step();
    }
    let y = ny / 2;
    let upstream = (start as usize + (5.0 * width) as usize)..region.x0 - 1;
    let reflected = upstream
        .map(|x| (refined.root().moments(x, y).rho - uniform.moments(x, y).rho).abs())
        .fold(0.0, f64::max);
    reflected / (0.5 * amplitude)
}

/// A shear flow `ux = 0.05 + 0.02 sin(2 pi y / 64)` on a periodic 160 x 64 lattice through a
/// refined block 40 x 48 coarse cells, at `tau` without a subgrid model, after 2000 steps:
/// the rms of the fine block's velocity x filtered by `[1 -2 1]/4 x [1 -2 1]/4` (which returns
/// the amplitude of a pattern `(-1)^(i + j)`) over its cells within 4 cells of its edge, over
/// the shear's amplitude. The flow varies along the block's upstream and downstream edges, so
/// an explosion that hands the fine block steps of two cells shows here.
pub fn edge_checkerboard(tau: f64) -> f64 {
    let (nx, ny) = (160, 64);
    let k = 2.0 * std::f64::consts::PI / ny as f64;
    let amplitude = 0.02;
    let region = Region {
        x0: 60,
        x1: 100,
        y0: 8,
        y1: 56,
    };
    let (_, mut refined) = uniform_and_refined((nx, ny), tau, region, |_, y| {
        (1.0, 0.05 + amplitude * (k * (y + 0.5)).sin(), 0.0)
    });
    for _ in 0..2000 {
        refined.step();
    }
    let fine = &refined.block(1).lattice;
    let (fnx, fny) = (fine.nx(), fine.ny());
    let (mut sum, mut count) = (0.0, 0usize);
    for y in 0..fny {
        for x in 0..fnx {
            if x.min(fnx - 1 - x).min(y).min(fny - 1 - y) > 4 {
                continue;
            }
            if let Some((filtered, _)) = filtered_velocity(fine, x, y) {
                sum += filtered * filtered;
                count += 1;
            }
        }
    }
    (sum / count as f64).sqrt() / amplitude
}

/// The same initial flow twice, on an `nx` x `ny` periodic lattice without a subgrid model
/// (relaxation time `tau`) and on that lattice with `region` refined: `initial(x, y)` gives
/// each cell's density and velocity (lattice units).
fn uniform_and_refined(
    (nx, ny): (usize, usize),
    tau: f64,
    region: Region,
    initial: impl Fn(f64, f64) -> (f64, f64, f64),
) -> (Lattice, Grid) {
    let relaxation = Relaxation {
        tau,
        smagorinsky: 0.0,
    };
    let lattice = Lattice::filled(nx, ny, relaxation, |x, y| initial(x as f64, y as f64));
    let mut refined = Grid::new(lattice.clone());
    refined
        .refine(0, region)
        .expect("the block fits the lattice");
    (lattice, refined)
}
