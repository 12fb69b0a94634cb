//! The Schaefer & Turek (1996) DFG cylinder-in-a-channel benchmarks 2D-1, 2D-2 and 2D-3.

use crate::body::{Body, Shape};
use crate::collision::Relaxation;
use crate::lattice::{Cell, Lattice, WallCollision};
use crate::refinement::{Grid, Region};
use crate::sponge::Sponge;

/// Schaefer & Turek (1996) DFG 2D-1 (Re 20, steady) published bounds: Cd, Cl, pressure
/// difference between the cylinder's front and back points.
pub const DFG_2D1_BOUNDS: [(f64, f64); 3] = [(5.57, 5.59), (0.0104, 0.0110), (0.1172, 0.1176)];

/// Schaefer & Turek (1996) DFG 2D-2 (Re 100, periodic) published bounds: maximum Cd,
/// maximum Cl, Strouhal number, pressure difference half a period after the lift maximum.
pub const DFG_2D2_BOUNDS: [(f64, f64); 4] =
    [(3.22, 3.24), (0.99, 1.01), (0.295, 0.305), (2.46, 2.50)];

/// Schaefer & Turek (1996) DFG 2D-3 (inflow 1.5 sin(pi t / 8) over 0 <= t <= 8 s) published
/// bounds: maximum Cd and maximum Cl.
pub const DFG_2D3_BOUNDS: [(f64, f64); 2] = [(2.93, 2.97), (0.47, 0.49)];

/// The DFG channel (2.2 x 0.41, cylinder D = 0.1 at (0.2, 0.2), parabolic inflow) with `d`
/// cells per diameter around the cylinder, inflow peak `u_max` and Reynolds number `re` (on
/// the mean inflow); optionally the lattice is half as fine outside a refined block around the
/// cylinder.
struct DfgChannel {
    grid: Grid,
    /// The block that holds the cylinder.
    block: usize,
    /// The cylinder's centre in that block's cells.
    centre: (f64, f64),
    d: f64,
    u_max: f64,
}

/// Where the finer block of a refined channel lies: the channel's full height, from `x0` to
/// `x1` (m, the cylinder's centre at 0.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefinedSpan {
    /// Upstream end (m).
    pub x0: f64,
    /// Downstream end (m).
    pub x1: f64,
}

/// The relaxation of a DFG channel lattice with `d` cells per diameter, inflow peak `u_max`
/// (lattice units) and Reynolds number `re` on the mean inflow (2/3 of the peak), without a
/// subgrid model: at fixed `d` and `re` the inflow speed alone sets tau.
pub fn channel_relaxation(d: usize, u_max: f64, re: f64) -> Relaxation {
    Relaxation::for_viscosity(2.0 / 3.0 * u_max * d as f64 / re, 0.0)
}

impl DfgChannel {
    fn new(
        d: usize,
        u_max: f64,
        re: f64,
        refined: Option<RefinedSpan>,
        walls: WallCollision,
    ) -> Self {
        // The root's cells per diameter: half of `d` under a refined block.
        let root_d = if refined.is_some() { d / 2 } else { d };
        let dx = 0.1 / root_d as f64;
        let (nx, ny) = (
            (2.2 / dx).round() as usize + 1,
            (0.41 / dx).round() as usize + 2,
        );
        let mut lattice = Lattice::new(nx, ny, channel_relaxation(root_d, u_max, re));
        lattice.wall_collision = walls;
        for x in 0..nx {
            lattice.set_wall(x, 0, (0.0, 0.0));
            lattice.set_wall(x, ny - 1, (0.0, 0.0));
        }
        for y in 1..ny - 1 {
            lattice.set_boundary(0, y, Cell::Inlet);
            lattice.set_boundary(nx - 1, y, Cell::Outlet);
        }
        // The weakly compressible lattice carries sound the benchmark's incompressible flow
        // has not: without a sponge the channel's quarter-wave resonance (about 1 Hz) rings
        // at +-0.2 in Cd. Two diameters of sponge before the outlet absorb it.
        lattice.sponge = Some(Sponge {
            width: 2 * root_d,
            strength: 0.2,
            inlet_width: 0,
        });
        let mut centre = (2.0 * root_d as f64, 0.5 + 2.0 * root_d as f64);
        let mut grid = Grid::new(lattice);
        let mut block = 0;
        if let Some(span) = refined {
            let region = Region {
                x0: (span.x0 / dx).round() as usize,
                x1: (span.x1 / dx).round() as usize,
                y0: 1,
                y1: ny - 1,
            };
            block = grid
                .refine(0, region)
                .expect("the refined span lies inside the channel");
            // A quarter of a root cell downstream, the centre sits on a fine node as it sits on
            // a node of the uniform grid (see `simulation::finest_node_shift`).
            centre = grid.block(block).from_parent((centre.0 + 0.25, centre.1));
        }
        grid.lattice_mut(block).add_body(Body::at(
            Shape::Circle {
                radius: 0.5 * d as f64,
            },
            centre,
        ));
        let mut channel = Self {
            grid,
            block,
            centre,
            d: d as f64,
            u_max,
        };
        channel.set_inflow(u_max);
        channel
    }

    /// Spins the cylinder about its centre at `rate` (rad per step of its block).
    fn spin(&mut self, rate: f64) {
        let centre = self.centre;
        self.grid
            .lattice_mut(self.block)
            .move_body(0, centre, 0.0, (0.0, 0.0), rate);
    }

    /// Sets the parabolic inflow profile with peak `peak` (lattice units).
    fn set_inflow(&mut self, peak: f64) {
        let lattice = self.grid.lattice_mut(0);
        let ny = lattice.ny();
        let h = (ny - 2) as f64;
        for y in 1..ny - 1 {
            let yp = y as f64 - 0.5;
            lattice.inlet_velocity[y] = (4.0 * peak * yp * (h - yp) / (h * h), 0.0);
        }
    }

    /// One step of the root lattice (and two of a refined block).
    fn step(&mut self) {
        self.grid.step();
    }

    /// Root steps per unit of the cylinder block's time: 1, or 1/2 under refinement.
    fn root_steps_per_block_step(&self) -> f64 {
        0.5f64.powi(self.grid.block(self.block).depth as i32)
    }

    /// Drag and lift coefficients on the mean inflow speed, averaged over the last root step.
    fn coefficients(&self) -> (f64, f64) {
        let mean = 2.0 / 3.0 * self.u_max;
        let scale = 0.5 * mean * mean * self.d;
        let (fx, fy, _) = self.grid.block(self.block).mean_body_load(0);
        (fx / scale, fy / scale)
    }

    /// Pressure difference between the cylinder's front and back points, in the benchmark's
    /// physical units (mean inflow `u_phys` in m/s, rho = 1).
    ///
    /// Each point's density is extrapolated linearly along x from the two nearest fluid nodes
    /// outside it (interpolated between the rows on either side), so it never reads a node
    /// inside the cylinder, wherever the nodes fall relative to the surface. The densities are
    /// summed in `f64` ([`Lattice::density`]): one `f32` step of the stored density is 2.3e-5
    /// in 2D-1's pressure difference at a lattice peak inflow of 0.0125.
    fn pressure_difference(&self, u_phys: f64) -> f64 {
        let lattice = &self.grid.block(self.block).lattice;
        let y = self.centre.1;
        let (y0, ty) = (y.floor() as usize, y - y.floor());
        let column = |x: usize| {
            let r = |y| lattice.density(x, y);
            (1.0 - ty) * r(y0) + ty * r(y0 + 1)
        };
        let front = self.centre.0 - 0.5 * self.d;
        let near = front.floor();
        let front_density = column(near as usize)
            + (front - near) * (column(near as usize) - column(near as usize - 1));
        let back = self.centre.0 + 0.5 * self.d;
        let near = back.ceil();
        let back_density = column(near as usize)
            - (near - back) * (column(near as usize + 1) - column(near as usize));
        let mean = 2.0 / 3.0 * self.u_max;
        (front_density - back_density) / 3.0 * (u_phys / mean).powi(2)
    }
}

/// Drag coefficient, lift coefficient and pressure difference (physical units) of 2D-1 on a
/// grid with `d` cells per diameter, inflow peak `u_max` (lattice units), after `steps` steps,
/// with the cylinder's wall closed by `walls`.
pub fn dfg_2d1(d: usize, u_max: f64, steps: usize, walls: WallCollision) -> (f64, f64, f64) {
    let mut channel = DfgChannel::new(d, u_max, 20.0, None, walls);
    for _ in 0..steps {
        channel.step();
    }
    let (cd, cl) = channel.coefficients();
    (cd, cl, channel.pressure_difference(0.2))
}

/// What 2D-2 measures over the recorded periods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeriodicResult {
    /// Maximum drag coefficient.
    pub cd_max: f64,
    /// Minimum drag coefficient.
    pub cd_min: f64,
    /// Maximum lift coefficient.
    pub cl_max: f64,
    /// Minimum lift coefficient (with `cl_max`, the lift's swing and its mean).
    pub cl_min: f64,
    /// Strouhal number f D / U_mean, from the mean period between upward zero crossings of
    /// the lift.
    pub strouhal: f64,
    /// Pressure difference (Pa at rho = 1) half a period after the last lift maximum.
    pub pressure_difference: f64,
    /// Cells of all grid levels.
    pub cells: usize,
    /// Cell updates over the run, all levels.
    pub updates: usize,
}

/// DFG 2D-2 (Re 100) with `d` cells per diameter and inflow peak `u_max` (lattice units) around
/// the cylinder, on a uniform grid or one half as fine outside `refined`: `settle` steps of the
/// cylinder's grid to reach periodic shedding, then `record` steps measured. `walls` chooses
/// how the cylinder's wall is closed (the solver's default: regularized).
pub fn dfg_2d2(
    d: usize,
    u_max: f64,
    settle: usize,
    record: usize,
    refined: Option<RefinedSpan>,
    walls: WallCollision,
) -> PeriodicResult {
    let mut channel = DfgChannel::new(d, u_max, 100.0, refined, walls);
    // Everything below counts root steps; the cylinder's grid takes 1 / ratio per root step.
    let ratio = channel.root_steps_per_block_step();
    let (settle, record) = (
        (settle as f64 * ratio).round() as usize,
        (record as f64 * ratio).round() as usize,
    );
    // The channel's slight asymmetry alone takes well over 100 D/U to start the shedding
    // once the sponge has removed the acoustic noise; spinning the cylinder for the first
    // 5 D/U (surface speed half the mean inflow) starts it within the settling time.
    let mean = 2.0 / 3.0 * u_max;
    let kick = ((5.0 * d as f64 / mean * ratio) as usize).min(settle);
    let spin = 0.5 * mean / (0.5 * d as f64);
    channel.spin(spin);
    for n in 0..settle {
        if n == kick {
            channel.spin(0.0);
        }
        channel.step();
    }
    let mut history = Vec::with_capacity(record);
    for _ in 0..record {
        channel.step();
        let (cd, cl) = channel.coefficients();
        history.push((cd, cl, channel.pressure_difference(1.0)));
    }
    let cd_max = history.iter().map(|h| h.0).fold(f64::MIN, f64::max);
    let cd_min = history.iter().map(|h| h.0).fold(f64::MAX, f64::min);
    let cl_max = history.iter().map(|h| h.1).fold(f64::MIN, f64::max);
    let cl_min = history.iter().map(|h| h.1).fold(f64::MAX, f64::min);
    let crossings: Vec<f64> = history
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|(n, w)| n as f64 + w[0].1 / (w[0].1 - w[1].1))
        .collect();
    let period = match (crossings.first(), crossings.last()) {
        (Some(first), Some(last)) if crossings.len() > 1 => {
            (last - first) / (crossings.len() - 1) as f64
        }
        _ => f64::NAN,
    };
    let mean = 2.0 / 3.0 * u_max;
    let strouhal = d as f64 * ratio / (period * mean);
    // The last lift maximum with half a period recorded after it.
    let half = (0.5 * period).round() as usize;
    let last_peak = (1..history.len().saturating_sub(half + 1))
        .rev()
        .find(|&n| {
            let lift = history[n].1;
            lift > 0.5 * cl_max && lift >= history[n - 1].1 && lift >= history[n + 1].1
        });
    let pressure_difference = match last_peak {
        Some(n) if period.is_finite() => history[n + half].2,
        _ => f64::NAN,
    };
    PeriodicResult {
        cd_max,
        cd_min,
        cl_max,
        cl_min,
        strouhal,
        pressure_difference,
        cells: channel.grid.cell_count(),
        updates: channel.grid.updates_per_step() * (settle + record),
    }
}

/// DFG 2D-3 on a grid with `d` cells per diameter and inflow peak `u_max` (lattice units) at
/// the sine's crest: maximum Cd and Cl over the 8 s of rising and falling inflow, both on the
/// crest's mean speed (1 m/s), as the benchmark defines them. `walls` closes the cylinder's
/// wall.
pub fn dfg_2d3(d: usize, u_max: f64, walls: WallCollision) -> (f64, f64) {
    let mut channel = DfgChannel::new(d, u_max, 100.0, None, walls);
    // 1.5 m/s is u_max and 0.1 m is d cells, so one step is this many seconds.
    let dt = u_max * (0.1 / d as f64) / 1.5;
    let steps = (8.0 / dt).round() as usize;
    let (mut cd_max, mut cl_max) = (f64::MIN, f64::MIN);
    for n in 1..=steps {
        let t = n as f64 * dt;
        channel.set_inflow(u_max * (std::f64::consts::PI * t / 8.0).sin());
        channel.step();
        let (cd, cl) = channel.coefficients();
        cd_max = cd_max.max(cd);
        cl_max = cl_max.max(cl);
    }
    (cd_max, cl_max)
}
