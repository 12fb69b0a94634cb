//! The D2Q9 lattice: populations, fused pull-streaming and collision, and walls.
//!
//! Layout (structure of arrays per row): population `q` of cell `(x, y)` lives at
//! `(y * 9 + q) * nx + x`, so a row's nine direction arrays are contiguous and blocks of rows
//! are updated in parallel (rayon) without sharing. Populations are stored as `f32` deviations
//! from the rest weights (`f - w`), which keeps round-off near the level of the small
//! deviations that carry the flow. One buffer, streamed in place: the step reads the
//! post-collision populations of the last step and writes the new ones two rows away, over
//! rows no cell reads any more (`lattice::populations`), so it neither allocates nor waits on
//! memory for the lines it writes.
//!
//! Two paths through the step. Most cells are *interior*: fluid cells away from the first and last
//! column whose eight neighbours are all fluid, inlet or outlet cells, so plain streaming fills all
//! their populations. Each row keeps the runs `[x0, x1)` of its interior cells (rebuilt from the
//! cell kinds whenever they change; a moving body rebuilds only the rows and columns around it,
//! keeping the runs outside). Over a run, direction `q` pulls from a contiguous slice of its source
//! row, so the fast path (the `kernel` module) is a branch-free, vectorized loop over nine input
//! and nine output slices with the collision in `f32`, dispatched at run time to the widest SIMD
//! the CPU has (AVX-512, AVX2, SSE2; the same bits on each). Every other fluid cell (next to
//! walls, bodies, slip walls, or on the periodic seam) takes the general path: it pulls
//! population by population according to its neighbours' kinds and collides in `f64`
//! ([`crate::collision::collide`]).
//!
//! Why `f32` is accurate enough for the fast path: it works on the stored deviations, so the
//! density enters as `1 + sum d_q` and every intermediate (momentum, non-equilibrium stress,
//! rebuilt populations) is of the size of the deviations; its round-off is a few units in the
//! last place of the deviations, the same order as the rounding to `f32` storage that the
//! `f64` path incurs anyway. It is the same operator (same Guo forcing, same Smagorinsky
//! time): computed in `f64` it reproduces the general path bit for bit, and in `f32` a single
//! collision agrees with it to round-off (unit test in the `kernel` module). Steady flows at
//! fine resolution feel the somewhat higher round-off floor (the measured figures:
//! `docs/validation.md#the-collision-and-the-f32-fast-path`).
//!
//! Walls use half-way bounce-back: a population that would come from a wall cell is the
//! cell's own post-collision population in the opposite direction, plus the moving-wall term
//! `f_i^eq(u_wall) - f_opp(i)^eq(u_wall)` (density 1; `6 w_i c_i . u_wall` to second order). Free-slip walls along a row reflect
//! populations specularly (mirrored in y). The domain is periodic; walls bound it where
//! needed.
//!
//! Bodies ([`crate::body`]) use interpolated bounce-back (Bouzidi, Firdaouss & Lallemand
//! 2001, linear): the cut fraction `q` of each link places the no-slip condition on the true
//! surface. With [`WallCollision::Trt`] the fluid nodes with such links collide with
//! [`crate::collision::collide_at_wall`], which relaxes the odd moments with a fixed TRT magic
//! parameter so that the wall's effective position does not move with the viscosity; with
//! [`WallCollision::Rebuilt`] the populations from the body are rebuilt from the velocity and
//! stress the surface implies instead of bounced back (`wall_rebuild`). Their force comes
//! from momentum exchange over the same links (Galilean invariant,
//! so moving bodies feel no spurious force); a moved body refills the nodes it uncovers with
//! the local equilibrium ([`Lattice::move_body`]). An inlet column
//! (left edge) imposes a velocity profile and an outlet column (right edge) a density of 1,
//! both by non-equilibrium extrapolation from the neighbouring column (Guo et al. 2002); an
//! optional sponge ([`crate::sponge`]) in front of the outlet absorbs sound. An open top row
//! ([`Cell::OpenTop`]) lets sound leave upward by a characteristic condition.

use serde::{Deserialize, Serialize};

use crate::body::{Body, Shape, segment_crossing};
use crate::collision::{
    Moments, OPPOSITE, Relaxation, VELOCITIES, WEIGHTS, collide, collide_at_wall, collide_hybrid,
    equilibrium, moving_wall_term, stress_part,
};
use crate::kernel::{
    Neighbourhood, Params, RowOut, RunKernel, flush_tiny, prefetch_run_start, run_kernel,
};
use crate::links::{Link, LinkTable};
use crate::prefetch::prefetch;
use crate::sponge::Sponge;
use crate::units::LATTICE_SOUND_SPEED;
use crate::wall_function::Road;
use absorb::Absorber;
use populations::{Populations, SavedRows, Walk};
use source::Source;

mod absorb;
mod far_field;
mod populations;
mod source;
mod wall_rebuild;

pub use far_field::FarField;

/// Lattices with fewer cells than this step on one thread: waking the thread pool costs more
/// than the rows' work (a finest refinement block around the wing takes a few thousand).
const PARALLEL_CELLS: usize = 8192;

/// Rows per block of a parallel step, at least: a block boundary costs three saved rows
/// (`populations::SavedRows`).
const BLOCK_ROWS: usize = 16;

/// Blocks of rows per thread in a parallel step: more than one, so that a thread that the
/// machine slows down leaves its other block to the rest.
const BLOCKS_PER_THREAD: usize = 2;

/// The direction with the y component of each direction reversed.
const MIRROR_Y: [usize; 9] = [0, 1, 4, 3, 2, 8, 7, 6, 5];

/// What a cell is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Cell {
    /// Fluid, updated every step.
    Fluid,
    /// A wall moving with this velocity (lattice units; (0, 0) at rest).
    Wall(f32, f32),
    /// A free-slip wall along a row (a far-field boundary at the top or bottom): the fluid
    /// slides along it without friction, by specular reflection of the populations.
    SlipWall,
    /// Inside body number n.
    Body(u16),
    /// Velocity inlet (left edge): takes [`Lattice::inlet_velocity`] of its row.
    Inlet,
    /// Density outlet (right edge): density 1, velocity from the column before.
    Outlet,
    /// Non-reflecting far-field row (top edge): lets sound out instead of mirroring it, as a
    /// free-slip ceiling would. Its density and vertical velocity carry the wave arriving
    /// from the row below and nothing back ([`Lattice::open_boundaries`]).
    OpenTop,
    /// Set before every step from another refinement level ([`crate::refinement`]): streamed
    /// from like fluid, never updated by the step itself.
    Coupled,
    /// Covered by a finer refinement level: neither updated nor streamed from.
    Inactive,
}

impl Cell {
    /// Whether fluid cells stream from this cell's populations as they stand.
    #[inline(always)]
    pub fn is_open(self) -> bool {
        matches!(
            self,
            Cell::Fluid | Cell::Inlet | Cell::Outlet | Cell::OpenTop | Cell::Coupled
        )
    }
}

/// A periodic D2Q9 lattice (lattice units).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Lattice {
    nx: usize,
    ny: usize,
    /// The populations, streamed in place (`lattice::populations`).
    populations: Populations,
    /// The source rows a step copies aside for the blocks that read them after another block
    /// overwrote them (scratch).
    #[serde(skip)]
    saved_rows: SavedRows,
    /// The first row of each block of a step (scratch).
    #[serde(skip)]
    block_starts: Vec<usize>,
    cells: Vec<Cell>,
    /// Density of every cell after the last collision.
    pub rho: Vec<f32>,
    /// Velocity x of every cell.
    pub ux: Vec<f32>,
    /// Velocity y of every cell.
    pub uy: Vec<f32>,
    /// Relaxation settings.
    pub relaxation: Relaxation,
    /// Uniform body force per unit volume (lattice units).
    pub force: (f64, f64),
    /// The bodies.
    pub bodies: Vec<Body>,
    /// Force (x, y) and moment about its reference point on each body from the last step
    /// (lattice units).
    pub body_loads: Vec<(f64, f64, f64)>,
    /// Inlet velocity of every row (lattice units); also the far-field state the sponge
    /// relaxes toward.
    pub inlet_velocity: Vec<(f64, f64)>,
    /// The absorbing layer before the outlet, if any.
    #[serde(default)]
    pub sponge: Option<Sponge>,
    /// The velocity the sponge relaxes toward (lattice units); `None`: each row's inlet
    /// velocity. Set it when the inlet carries fluctuations the sponge should not copy.
    #[serde(default)]
    pub sponge_velocity: Option<(f64, f64)>,
    /// The road's wall model on the fluid cells right above a slip floor, if any.
    #[serde(default)]
    pub road: Option<Road>,
    /// How the fluid nodes with links into bodies collide.
    #[serde(default)]
    pub wall_collision: WallCollision,
    /// The share of the non-equilibrium stress that the collision takes from central
    /// differences of the velocity instead of the populations (hybrid recursive regularized,
    /// [`crate::collision::collide_hybrid`]); 0: all from the populations. Only cells whose
    /// four axis neighbours are open take it: a wall's has no velocity to difference.
    #[serde(default)]
    pub hybrid_share: f64,
    /// Links into bodies, by cell and incoming direction.
    links: LinkTable,
    /// Scratch list of the cells a moving body left, kept to avoid allocating every move.
    #[serde(skip)]
    uncovered: Vec<(usize, usize)>,
    /// The fast path: per row, the column ranges `[x0, x1)` of interior cells (see
    /// [`Lattice::step`]). A function of the cells, rebuilt (all rows at the next step when
    /// empty, so a restored state rebuilds the same runs) whenever cells change.
    #[serde(skip)]
    runs: Vec<Vec<(usize, usize)>>,
    /// Scratch list for rebuilding one row's runs without allocating.
    #[serde(skip)]
    spare_runs: Vec<(usize, usize)>,
    /// The general path: per row, the column ranges `[x0, x1)` of fluid cells outside the
    /// interior runs, rebuilt with the runs. A row through a body or a refined region's
    /// interior has long stretches of cells that are neither; the step skips them.
    #[serde(skip)]
    general_spans: Vec<Vec<(usize, usize)>>,
    /// Scratch list for rebuilding one row's general spans without allocating.
    #[serde(skip)]
    spare_spans: Vec<(usize, usize)>,
    /// Scratch list of a polygon's placed vertices, for marking its cells.
    #[serde(skip)]
    placed_outline: Vec<(f64, f64)>,
    /// Scratch list of one row's crossings of a polygon's edges.
    #[serde(skip)]
    row_crossings: Vec<f64>,
    /// Under [`WallCollision::Rebuilt`]: each linked node's populations from bodies as the
    /// step's pre-pass rebuilt them, in the link table's order; empty otherwise. Scratch,
    /// kept to avoid allocating every step.
    #[serde(skip)]
    wall_rebuilds: Vec<wall_rebuild::RebuiltNode>,
    /// Under [`WallCollision::Rebuilt`]: each body's mass exchange in the step (scratch).
    #[serde(skip)]
    body_mass: Vec<wall_rebuild::BodyMass>,
    /// With a hybrid share: the velocity (x, y) of every cell before the step, which the
    /// step's central differences read while it overwrites `ux` and `uy` (scratch).
    #[serde(skip)]
    previous_velocity: (Vec<f32>, Vec<f32>),
    /// The sponge's relaxation rate of every column ([`Sponge::rate`]), and the sponge it was
    /// computed for (a cache: `sponge` is public and may change between steps).
    #[serde(skip)]
    sponge_rates: (Option<Sponge>, Vec<f64>),
}

/// How the fluid nodes next to a body (those with links into it) get the populations that
/// come from the body, and collide.
///
/// The configurations (car, beam) use the default; `validate-flow` judges the DFG cylinder
/// benchmarks with `Rebuilt`. `Regularized` leaves the DFG 2D-2 lift about 1 % short at every
/// grid, through a wall position that moves with tau. `Trt` removes that dependence at fixed
/// spacing, but weakens the shedding on coarse grids, and at air's viscosity its odd
/// relaxation time grows without bound (`tests/beam.rs` shows the lift it grows on the coarse
/// beam in a symmetric stream). `Rebuilt` holds a cut wall in steady flow at every tau,
/// conserves mass exactly and converges at second order in the DFG 2D-1 drag, but has not
/// been tried on the car or the beam (tau - 1/2 about 1e-4, Smagorinsky, forced frame). The
/// measured figures: `docs/validation.md#where-the-closures-stand`,
/// `#trt-at-the-wall-nodes`, `#the-steady-wall-error-by-cut-fraction` and
/// `#why-the-balance-is-per-body`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum WallCollision {
    /// Like every other node ([`crate::collision::collide`]); every configuration uses it.
    #[default]
    Regularized,
    /// Two-relaxation-time at a fixed magic parameter
    /// ([`crate::collision::collide_at_wall`]), so that the wall's effective position does
    /// not move with the viscosity.
    Trt,
    /// The populations from the body rebuilt from a velocity extrapolated from the surface,
    /// a finite-difference stress and its third-order companion, scaled per body so that the
    /// body returns the mass its wall nodes sent toward it, then the regularized collision
    /// (the `wall_rebuild` module); the momentum exchange uses the rebuilt populations.
    Rebuilt,
}

impl Lattice {
    /// An `nx` x `ny` lattice of fluid at rest with density 1.
    pub fn new(nx: usize, ny: usize, relaxation: Relaxation) -> Self {
        let cells = nx * ny;
        Self {
            nx,
            ny,
            populations: Populations::new(9 * cells, 9 * nx),
            saved_rows: SavedRows::default(),
            block_starts: Vec::new(),
            cells: vec![Cell::Fluid; cells],
            rho: vec![1.0; cells],
            ux: vec![0.0; cells],
            uy: vec![0.0; cells],
            relaxation,
            force: (0.0, 0.0),
            bodies: Vec::new(),
            body_loads: Vec::new(),
            inlet_velocity: vec![(0.0, 0.0); ny],
            sponge: None,
            sponge_velocity: None,
            road: None,
            wall_collision: WallCollision::default(),
            links: LinkTable::new(cells),
            uncovered: Vec::new(),
            runs: Vec::new(),
            spare_runs: Vec::new(),
            general_spans: Vec::new(),
            spare_spans: Vec::new(),
            placed_outline: Vec::new(),
            row_crossings: Vec::new(),
            wall_rebuilds: Vec::new(),
            body_mass: Vec::new(),
            hybrid_share: 0.0,
            previous_velocity: (Vec::new(), Vec::new()),
            sponge_rates: (None, Vec::new()),
        }
    }

    /// An `nx` x `ny` lattice of fluid in equilibrium at `state(x, y)` = (density, velocity x,
    /// velocity y) in each cell (lattice units).
    pub fn filled(
        nx: usize,
        ny: usize,
        relaxation: Relaxation,
        state: impl Fn(usize, usize) -> (f64, f64, f64),
    ) -> Self {
        let mut lattice = Self::new(nx, ny, relaxation);
        for y in 0..ny {
            for x in 0..nx {
                let (rho, ux, uy) = state(x, y);
                lattice.set_equilibrium(x, y, rho, ux, uy);
            }
        }
        lattice
    }

    /// Makes `(x, y)` an inlet (left edge) or outlet (right edge) cell.
    pub fn set_boundary(&mut self, x: usize, y: usize, cell: Cell) {
        self.cells[y * self.nx + x] = cell;
        self.runs.clear();
    }

    /// Adds a body and marks the cells it covers; returns its index.
    pub fn add_body(&mut self, body: Body) -> usize {
        self.bodies.push(body);
        self.body_loads.push((0.0, 0.0, 0.0));
        self.place_bodies();
        self.runs.clear();
        self.bodies.len() - 1
    }

    /// Marks the cells of every body and finds every link from a fluid node into one.
    fn place_bodies(&mut self) {
        for index in 0..self.bodies.len() {
            self.place_body(index);
        }
    }

    /// Marks the fluid cells body `index` covers and rebuilds its links, scanning only the
    /// body's bounding box (two cells of margin for the links).
    fn place_body(&mut self, index: usize) {
        let nx = self.nx;
        let (xs, ys) = self.bounding_box(index);
        let body = &self.bodies[index];
        let marker = Cell::Body(index as u16);
        if let Shape::Polygon { .. } = body.shape {
            // Even-odd scanlines over the placed outline: the cells of row y inside are those
            // in [c0, c1), [c2, c3), ... of the row's sorted edge crossings, as `contains`
            // decides, at the cost of one pass over the edges per row.
            let mut placed = std::mem::take(&mut self.placed_outline);
            let mut crossings = std::mem::take(&mut self.row_crossings);
            body.placed_vertices(&mut placed);
            let n = placed.len();
            for y in ys.clone() {
                let row = y as f64;
                crossings.clear();
                for i in 0..n {
                    let (a, b) = (placed[i], placed[(i + 1) % n]);
                    if (a.1 > row) != (b.1 > row) {
                        crossings.push(a.0 + (row - a.1) * (b.0 - a.0) / (b.1 - a.1));
                    }
                }
                crossings.sort_by(f64::total_cmp);
                for pair in crossings.chunks_exact(2) {
                    let first = pair[0].ceil().max(xs.start as f64) as usize;
                    let end = pair[1].ceil().min(xs.end as f64) as usize;
                    for x in first..end {
                        if self.cells[y * nx + x] == Cell::Fluid {
                            self.cells[y * nx + x] = marker;
                        }
                    }
                }
            }
            self.placed_outline = placed;
            self.row_crossings = crossings;
        } else {
            for y in ys.clone() {
                for x in xs.clone() {
                    if self.cells[y * nx + x] == Cell::Fluid && body.contains((x as f64, y as f64))
                    {
                        self.cells[y * nx + x] = marker;
                    }
                }
            }
        }
        let cells = &self.cells;
        self.links
            .remove(index as u16, |cell| cells[cell] == Cell::Fluid);
        if let Shape::Polygon { .. } = self.bodies[index].shape {
            self.link_polygon(index);
        } else {
            self.link_into_bodies(xs, ys);
        }
    }

    /// Links every fluid node of `xs` x `ys` next to a body cell (of any body: a node this
    /// body uncovered may touch another) to that body.
    fn link_into_bodies(&mut self, xs: std::ops::Range<usize>, ys: std::ops::Range<usize>) {
        let (nx, ny) = (self.nx, self.ny);
        for y in ys {
            for x in xs.clone() {
                if self.cells[y * nx + x] != Cell::Fluid {
                    continue;
                }
                for (p, &(cx, cy)) in VELOCITIES.iter().enumerate().skip(1) {
                    let (sx, sy) = (wrap(x, -cx, nx), wrap(y, -cy, ny));
                    let Cell::Body(other) = self.cells[sy * nx + sx] else {
                        continue;
                    };
                    let from = (x as f64, y as f64);
                    let to = (x as f64 - cx as f64, y as f64 - cy as f64);
                    let fraction = self.bodies[other as usize].crossing(from, to);
                    self.insert_link(y * nx + x, p, other as usize, from, to, fraction);
                }
            }
        }
    }

    /// Links every fluid node whose link toward a neighbour crosses the outline of polygon
    /// `index`, at the first crossing: the links into its cells, and also those that cross a
    /// part thinner than a cell (a wing's trailing edge, a splitter) between two fluid nodes,
    /// which plain streaming would let the flow pass through. Each edge is tested only
    /// against the links of the nodes around it.
    fn link_polygon(&mut self, index: usize) {
        let (nx, ny) = (self.nx, self.ny);
        let mut placed = std::mem::take(&mut self.placed_outline);
        self.bodies[index].placed_vertices(&mut placed);
        let n = placed.len();
        for i in 0..n {
            let (a, b) = (placed[i], placed[(i + 1) % n]);
            let cells_around = |lo: f64, hi: f64, len: usize| {
                let first = (lo.floor() - 1.0).max(0.0) as usize;
                let end = ((hi.ceil() + 2.0).max(0.0) as usize).min(len);
                first..end
            };
            let ys = cells_around(a.1.min(b.1), a.1.max(b.1), ny);
            for y in ys {
                for x in cells_around(a.0.min(b.0), a.0.max(b.0), nx) {
                    if self.cells[y * nx + x] != Cell::Fluid {
                        continue;
                    }
                    for (p, &(cx, cy)) in VELOCITIES.iter().enumerate().skip(1) {
                        let from = (x as f64, y as f64);
                        let to = (x as f64 - cx as f64, y as f64 - cy as f64);
                        let Some(fraction) = segment_crossing(from, to, a, b) else {
                            continue;
                        };
                        let nearer = match self.links.get(y * nx + x, p) {
                            Some(link) => fraction < link.fraction,
                            None => true,
                        };
                        if nearer {
                            self.insert_link(y * nx + x, p, index, from, to, fraction.max(1e-6));
                        }
                    }
                }
            }
        }
        self.placed_outline = placed;
    }

    /// Stores the link of fluid node `cell` in direction `p` into body `body`, cut at
    /// `fraction` of the segment `from` -> `to`.
    fn insert_link(
        &mut self,
        cell: usize,
        p: usize,
        body: usize,
        from: (f64, f64),
        to: (f64, f64),
        fraction: f64,
    ) {
        let point = (
            from.0 + fraction * (to.0 - from.0),
            from.1 + fraction * (to.1 - from.1),
        );
        let link = Link {
            fraction,
            velocity: self.bodies[body].velocity_at(point),
            point,
            body: body as u16,
        };
        self.links.insert(cell, p, link);
    }

    /// The cell ranges that hold body `index` and the fluid nodes linked to it.
    fn bounding_box(&self, index: usize) -> (std::ops::Range<usize>, std::ops::Range<usize>) {
        let body = &self.bodies[index];
        let reach = body.shape.bounding_radius() + 2.0;
        let range = |centre: f64, len: usize| {
            let lo = (centre - reach).floor().max(0.0) as usize;
            let hi = ((centre + reach).ceil() + 1.0).clamp(0.0, len as f64) as usize;
            lo.min(hi)..hi
        };
        (
            range(body.position.0, self.nx),
            range(body.position.1, self.ny),
        )
    }

    /// Moves body `index` to `position` (cells) and `angle` (rad, counter-clockwise) with
    /// `velocity` (cells per step) and `angular_velocity` (rad per step), for the next step.
    ///
    /// The cells the body leaves are refilled with the equilibrium of the surface velocity
    /// there and the mean density of their fluid neighbours; the cells it covers leave the
    /// fluid. Bodies must stay inside the lattice (they are not wrapped periodically).
    pub fn move_body(
        &mut self,
        index: usize,
        position: (f64, f64),
        angle: f64,
        velocity: (f64, f64),
        angular_velocity: f64,
    ) {
        let nx = self.nx;
        let (xs_before, ys_before) = self.bounding_box(index);
        let marker = Cell::Body(index as u16);
        let mut uncovered = std::mem::take(&mut self.uncovered);
        uncovered.clear();
        for y in ys_before.clone() {
            for x in xs_before.clone() {
                if self.cells[y * nx + x] == marker {
                    self.cells[y * nx + x] = Cell::Fluid;
                    uncovered.push((x, y));
                }
            }
        }
        let body = &mut self.bodies[index];
        body.position = position;
        body.angle = angle;
        body.velocity = velocity;
        body.angular_velocity = angular_velocity;
        self.place_body(index);
        let (xs_after, ys_after) = self.bounding_box(index);
        let rows = ys_before.start.min(ys_after.start)..ys_before.end.max(ys_after.end);
        let columns = xs_before.start.min(xs_after.start)..xs_before.end.max(xs_after.end);
        self.rebuild_runs_around(rows, columns);
        for &(x, y) in &uncovered {
            if self.cells[y * nx + x] == Cell::Fluid {
                self.refill(index, x, y);
            }
        }
        self.uncovered = uncovered;
    }

    /// Gives a node that a body uncovered the equilibrium of the body's surface velocity
    /// there and of the mean density of its fluid neighbours.
    fn refill(&mut self, index: usize, x: usize, y: usize) {
        let (nx, ny) = (self.nx, self.ny);
        let (mut sum, mut count) = (0.0, 0usize);
        for &(cx, cy) in VELOCITIES.iter().skip(1) {
            let (sx, sy) = (wrap(x, cx, nx), wrap(y, cy, ny));
            if self.cells[sy * nx + sx] == Cell::Fluid {
                sum += self.rho[sy * nx + sx] as f64;
                count += 1;
            }
        }
        let rho = if count > 0 { sum / count as f64 } else { 1.0 };
        let (ux, uy) = self.bodies[index].velocity_at((x as f64, y as f64));
        self.set_equilibrium(x, y, rho, ux, uy);
    }

    /// Makes `(x, y)` a cell of kind `cell` (for the refinement levels' coupled and
    /// inactive cells; bodies are placed with [`Lattice::add_body`]).
    pub(crate) fn set_cell(&mut self, x: usize, y: usize, cell: Cell) {
        self.cells[y * self.nx + x] = cell;
        self.runs.clear();
    }

    /// The stored post-collision deviation `f_q - w_q` of direction `q` at `(x, y)`.
    #[inline(always)]
    pub(crate) fn population(&self, x: usize, y: usize, q: usize) -> f32 {
        self.populations[(y * 9 + q) * self.nx + x]
    }

    /// Overwrites the post-collision deviation `f_q - w_q` of direction `q` at `(x, y)`.
    #[inline(always)]
    pub(crate) fn set_population(&mut self, x: usize, y: usize, q: usize, value: f32) {
        self.populations[(y * 9 + q) * self.nx + x] = value;
    }

    /// The post-collision deviations of every cell, population `q` of cell `(x, y)` at
    /// `(y * 9 + q) * nx + x`: for the level coupling's precomputed copies.
    pub(crate) fn population_buffer(&self) -> &[f32] {
        self.populations.window()
    }

    /// See [`Lattice::population_buffer`].
    pub(crate) fn population_buffer_mut(&mut self) -> &mut [f32] {
        self.populations.window_mut()
    }

    /// Every cell's kind, cell `(x, y)` at `y * nx + x`.
    pub(crate) fn cell_buffer(&self) -> &[Cell] {
        &self.cells
    }

    /// Sets the density and velocity reported for `(x, y)` to those of its populations as
    /// they stand (lattice units): a refinement block's ghost cell, once its parent has filled
    /// it, so that central differences next to it read a current velocity.
    pub(crate) fn refresh_moments(&mut self, x: usize, y: usize) {
        let nx = self.nx;
        let d: [f64; 9] = std::array::from_fn(|q| self.populations[(y * 9 + q) * nx + x] as f64);
        let rho = 1.0 + d.iter().sum::<f64>();
        let (mut jx, mut jy) = (0.0, 0.0);
        for (q, &(cx, cy)) in VELOCITIES.iter().enumerate() {
            jx += cx as f64 * d[q];
            jy += cy as f64 * d[q];
        }
        self.set_moments(
            x,
            y,
            Moments {
                rho,
                ux: jx / rho,
                uy: jy / rho,
            },
        );
    }

    /// Overwrites the density and velocity reported for `(x, y)` (lattice units).
    pub(crate) fn set_moments(&mut self, x: usize, y: usize, moments: Moments) {
        let cell = y * self.nx + x;
        self.rho[cell] = moments.rho as f32;
        self.ux[cell] = moments.ux as f32;
        self.uy[cell] = moments.uy as f32;
    }

    /// Width (cells).
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Height (cells).
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// Makes `(x, y)` a free-slip wall (use along the top or bottom row).
    pub fn set_slip_wall(&mut self, x: usize, y: usize) {
        self.cells[y * self.nx + x] = Cell::SlipWall;
        self.runs.clear();
    }

    /// Makes `(x, y)` a wall moving with `velocity` (lattice units).
    pub fn set_wall(&mut self, x: usize, y: usize, velocity: (f64, f64)) {
        self.cells[y * self.nx + x] = Cell::Wall(velocity.0 as f32, velocity.1 as f32);
        self.runs.clear();
    }

    /// The kind of cell `(x, y)`.
    pub fn cell(&self, x: usize, y: usize) -> Cell {
        self.cells[y * self.nx + x]
    }

    /// Sets `(x, y)` to the equilibrium of `rho`, `(ux, uy)`.
    pub fn set_equilibrium(&mut self, x: usize, y: usize, rho: f64, ux: f64, uy: f64) {
        let (nx, cell) = (self.nx, y * self.nx + x);
        for (q, weight) in WEIGHTS.iter().enumerate() {
            self.populations[(y * 9 + q) * nx + x] = (equilibrium(q, rho, ux, uy) - weight) as f32;
        }
        self.rho[cell] = rho as f32;
        self.ux[cell] = ux as f32;
        self.uy[cell] = uy as f32;
    }

    /// The moments of `(x, y)` from the last collision.
    pub fn moments(&self, x: usize, y: usize) -> Moments {
        let cell = y * self.nx + x;
        Moments {
            rho: self.rho[cell] as f64,
            ux: self.ux[cell] as f64,
            uy: self.uy[cell] as f64,
        }
    }

    /// The density of `(x, y)` (lattice units), summed in `f64` from its stored populations.
    ///
    /// Collision conserves mass, so outside a sponge (which relaxes the populations after the
    /// collision) this is the density of [`Lattice::moments`] without the rounding to `f32`
    /// storage, whose step (1.2e-7) is too coarse for pressure differences at low lattice
    /// speed: the dynamic pressure there is only about 1e-5.
    pub fn density(&self, x: usize, y: usize) -> f64 {
        (0..9)
            .map(|q| self.populations[(y * 9 + q) * self.nx + x] as f64 + WEIGHTS[q])
            .sum()
    }

    /// Total mass of the fluid cells (sum of densities, accumulated in f64).
    pub fn total_mass(&self) -> f64 {
        let nx = self.nx;
        (0..self.ny)
            .flat_map(|y| (0..nx).map(move |x| (x, y)))
            .filter(|&(x, y)| self.cells[y * nx + x] == Cell::Fluid)
            .map(|(x, y)| self.density(x, y))
            .sum()
    }

    /// Bytes the lattice holds on the heap (B): the population buffer, the moments, the
    /// cell kinds, the link table, the runs and the smaller per-row and per-body arrays, as
    /// allocated. Divided by the cells (`nx ny`) it is the memory per cell that `cargo xtask
    /// bench flow` prints.
    pub fn heap_bytes(&self) -> usize {
        fn bytes<T>(values: &Vec<T>) -> usize {
            values.capacity() * std::mem::size_of::<T>()
        }
        self.populations.heap_bytes()
            + self.saved_rows.heap_bytes()
            + bytes(&self.block_starts)
            + bytes(&self.cells)
            + bytes(&self.rho)
            + bytes(&self.ux)
            + bytes(&self.uy)
            + bytes(&self.bodies)
            + bytes(&self.body_loads)
            + bytes(&self.inlet_velocity)
            + self.links.heap_bytes()
            + bytes(&self.uncovered)
            + bytes(&self.runs)
            + self.runs.iter().map(bytes).sum::<usize>()
            + bytes(&self.spare_runs)
            + bytes(&self.general_spans)
            + self.general_spans.iter().map(bytes).sum::<usize>()
            + bytes(&self.spare_spans)
            + bytes(&self.placed_outline)
            + bytes(&self.row_crossings)
            + bytes(&self.wall_rebuilds)
            + bytes(&self.body_mass)
            + bytes(&self.previous_velocity.0)
            + bytes(&self.previous_velocity.1)
            + bytes(&self.sponge_rates.1)
    }

    /// One time step: every fluid cell pulls its populations from its neighbours (bouncing
    /// back from walls) and collides.
    ///
    /// The runs of interior cells of each row go through the vectorized `f32` kernel
    /// (the `kernel` module), all other fluid cells through the general path. The rows are
    /// written in place, two rows away from those they read (`lattice::populations`), in
    /// blocks of rows on rayon's threads for a large lattice.
    pub fn step(&mut self) {
        if self.runs.len() != self.ny {
            self.rebuild_all_runs();
        }
        if self.hybrid_share > 0.0 {
            let (ux, uy) = &mut self.previous_velocity;
            ux.clone_from(&self.ux);
            uy.clone_from(&self.uy);
        }
        self.update_sponge_rates();
        let (nx, ny) = (self.nx, self.ny);
        let row = 9 * nx;
        let parallel = self.cells.len() >= PARALLEL_CELLS;
        self.block_starts.clear();
        let blocks = if parallel {
            (rayon::current_num_threads() * BLOCKS_PER_THREAD).clamp(1, (ny / BLOCK_ROWS).max(1))
        } else {
            1
        };
        self.block_starts
            .extend((0..blocks).map(|block| block * ny / blocks));
        let (walk, buffer) = self.populations.begin_step(row);
        let window = &buffer[walk.source_area(0) * row..walk.source_area(ny) * row];
        let context = StepContext {
            source: Source::whole(window, row),
            cells: &self.cells,
            links: &self.links,
            nx,
            ny,
            relaxation: self.relaxation,
            force: self.force,
            road: self.road,
            walls: self.wall_collision,
            wall_rebuilds: &[],
            body_mass: &[],
            hybrid: (self.hybrid_share > 0.0).then_some(Hybrid {
                share: self.hybrid_share,
                ux: &self.previous_velocity.0,
                uy: &self.previous_velocity.1,
            }),
        };
        let context = if self.wall_collision == WallCollision::Rebuilt {
            wall_rebuild::rebuild_wall_nodes(
                &context,
                &mut self.wall_rebuilds,
                &mut self.body_mass,
                self.bodies.len(),
                parallel,
            );
            StepContext {
                wall_rebuilds: &self.wall_rebuilds,
                body_mass: &self.body_mass,
                ..context
            }
        } else {
            context
        };
        // The momentum exchange reads only the last step's populations and the pre-pass's
        // rebuilt ones, so it runs before the rows overwrite them.
        context.momentum_exchange(&self.bodies, &mut self.body_loads);
        self.saved_rows
            .save(buffer, walk, row, ny, &self.block_starts);
        let params = Params::new(self.relaxation, self.force, self.hybrid_share);
        let absorber = Absorber::new(
            self.sponge,
            nx,
            &self.sponge_rates.1,
            self.sponge_velocity,
            &self.inlet_velocity,
            &self.cells,
        );
        let step = RowStep {
            // Each row reads through a source of its own.
            context: context.with_source(Source::whole(&[], row)),
            saved: &self.saved_rows,
            runs: &self.runs,
            general_spans: &self.general_spans,
            params,
            kernel: run_kernel(&params),
            absorber,
            walk,
        };
        step.blocks(
            BlockSlices {
                areas: buffer,
                first_area: 0,
                rows: 0..ny,
                rho: &mut self.rho,
                ux: &mut self.ux,
                uy: &mut self.uy,
            },
            &self.block_starts,
        );
        self.populations.end_step(walk);
        self.open_boundaries();
    }

    /// Recomputes the interior runs and general spans of every row.
    fn rebuild_all_runs(&mut self) {
        self.runs.resize_with(self.ny, Vec::new);
        self.general_spans.resize_with(self.ny, Vec::new);
        for y in 0..self.ny {
            self.runs[y].clear();
            self.general_spans[y].clear();
            self.rebuild_runs(y, 0..self.nx);
        }
    }

    /// Recomputes the interior runs of the rows `rows` and of the row on either side
    /// (periodically), whose runs depend on their cells, after cells in `rows` x `columns`
    /// changed; does nothing while the runs are stale anyway (the next step rebuilds them all).
    fn rebuild_runs_around(
        &mut self,
        rows: std::ops::Range<usize>,
        columns: std::ops::Range<usize>,
    ) {
        let ny = self.ny;
        if self.runs.len() != ny {
            return;
        }
        if rows.len() + 2 >= ny {
            self.rebuild_all_runs();
            return;
        }
        // A cell's interior status depends on the columns on either side of it.
        let columns = columns.start.saturating_sub(1)..columns.end + 1;
        for y in rows.start + ny - 1..=rows.end + ny {
            self.rebuild_runs(y % ny, columns.clone());
        }
    }

    /// Recomputes the interior runs of row `y` in the columns `columns`, keeping its runs
    /// outside them: the maximal ranges of columns (never the first or last, where the
    /// periodic wrap is) of fluid cells whose eight neighbours are fluid, inlet or outlet
    /// cells, so that plain streaming fills all their populations.
    fn rebuild_runs(&mut self, y: usize, columns: std::ops::Range<usize>) {
        self.rebuild_interior_runs(y, columns.clone());
        self.rebuild_general_spans(y, columns);
    }

    /// Recomputes the interior runs of row `y` in the columns `columns` (see
    /// [`Lattice::rebuild_runs`]).
    fn rebuild_interior_runs(&mut self, y: usize, columns: std::ops::Range<usize>) {
        let (nx, ny) = (self.nx, self.ny);
        let (lo, hi) = (columns.start.max(1), columns.end.min(nx.saturating_sub(1)));
        if lo >= hi {
            return;
        }
        let row = |y: usize| &self.cells[y * nx..(y + 1) * nx];
        let (below, here, above) = (row((y + ny - 1) % ny), row(y), row((y + 1) % ny));
        // Whether column x's three cells (below, here, above) are all open: a cell is
        // interior when it is linkless fluid and its column and the two beside it are open.
        let column_open = |x: usize| below[x].is_open() && here[x].is_open() && above[x].is_open();
        let links = &self.links;
        let mut open_before = column_open(lo - 1);
        let mut open_here = column_open(lo);
        let interior = |x: usize| {
            let open_after = column_open(x + 1);
            let result = open_before
                && open_here
                && open_after
                && here[x] == Cell::Fluid
                && !links.has_links(y * nx + x);
            (open_before, open_here) = (open_here, open_after);
            result
        };
        let runs = splice_ranges(&self.runs[y], &mut self.spare_runs, lo..hi, interior);
        self.spare_runs = std::mem::replace(&mut self.runs[y], runs);
    }

    /// Recomputes the general spans of row `y` in the columns `columns` from its cells and
    /// its (rebuilt) interior runs, keeping its spans outside them.
    fn rebuild_general_spans(&mut self, y: usize, columns: std::ops::Range<usize>) {
        let nx = self.nx;
        let (lo, hi) = (columns.start, columns.end.min(nx));
        if lo >= hi {
            return;
        }
        let here = &self.cells[y * nx..(y + 1) * nx];
        let mut runs = self.runs[y].iter().skip_while(|run| run.1 <= lo).peekable();
        let general = |x: usize| {
            while runs.next_if(|run| run.1 <= x).is_some() {}
            let in_run = runs.peek().is_some_and(|run| run.0 <= x);
            !in_run && here[x] == Cell::Fluid
        };
        let spans = splice_ranges(
            &self.general_spans[y],
            &mut self.spare_spans,
            lo..hi,
            general,
        );
        self.spare_spans = std::mem::replace(&mut self.general_spans[y], spans);
    }

    /// The non-equilibrium stress `sum_i c_i c_i (f_i - f_i^eq)` (xx, yy, xy) of cell `(x, y)`
    /// with moments `(rho, ux, uy)`.
    fn non_equilibrium_stress(&self, x: usize, y: usize, moments: (f64, f64, f64)) -> [f64; 3] {
        let (nx, (rho, ux, uy)) = (self.nx, moments);
        let mut stress = [0.0; 3];
        for (q, weight) in WEIGHTS.iter().enumerate() {
            let f = self.populations[(y * 9 + q) * nx + x] as f64 + weight;
            let neq = f - equilibrium(q, rho, ux, uy);
            let (cx, cy) = (VELOCITIES[q].0 as f64, VELOCITIES[q].1 as f64);
            stress[0] += cx * cx * neq;
            stress[1] += cy * cy * neq;
            stress[2] += cx * cy * neq;
        }
        stress
    }

    /// Sets the inlet and outlet columns and the open top row from their neighbours
    /// (regularized non-equilibrium extrapolation): inlet at its row's `inlet_velocity`,
    /// outlet at density 1. Only the neighbour's viscous stress is carried over (Latt et al.
    /// 2008): copying its whole non-equilibrium part, as Guo et al. (2002) do, also copies
    /// grid-scale (ghost) modes, which grow at the inlet when the viscosity is as low as air's
    /// on a coarse grid.
    ///
    /// The open top takes the characteristic condition of linear acoustics normal to it
    /// (Thompson 1987, "Time dependent boundary conditions for hyperbolic systems", J. Comput.
    /// Phys. 68): of the Riemann invariants `c_s rho' +- v` (rest density 1, `v` upward), the
    /// outgoing one, `w = c_s rho' + v`, is extrapolated linearly from the two rows below
    /// and the incoming one is held at zero, the far field's. That gives `rho' = w / 2 c_s`
    /// and `v = w / 2`; the velocity along the row is the row below's. Taking `w` from the
    /// row below alone lagged it by a row and sent back 2 % of a pulse 10 rows wide; the
    /// linear extrapolation sends back 0.3 % (`tests/open_top.rs`).
    fn open_boundaries(&mut self) {
        let (nx, ny) = (self.nx, self.ny);
        for y in 0..ny {
            for x in [0, nx - 1] {
                let cell = y * nx + x;
                match self.cells[cell] {
                    Cell::Inlet => {
                        let n = cell + 1;
                        self.extrapolate(cell, n, self.rho[n] as f64, self.inlet_velocity[y]);
                    }
                    Cell::Outlet => {
                        let n = cell - 1;
                        let velocity = (self.ux[n] as f64, self.uy[n] as f64);
                        self.extrapolate(cell, n, 1.0, velocity);
                    }
                    _ => {}
                }
            }
        }
        let top = (ny - 1) * nx;
        for cell in top..top + nx {
            if self.cells[cell] == Cell::OpenTop {
                let n = cell - nx;
                let invariant =
                    |c: usize| LATTICE_SOUND_SPEED * (self.rho[c] as f64 - 1.0) + self.uy[c] as f64;
                let outgoing = 2.0 * invariant(n) - invariant(n - nx);
                let ux = self.ux[n] as f64;
                let density = 1.0 + outgoing / (2.0 * LATTICE_SOUND_SPEED);
                self.extrapolate(cell, n, density, (ux, outgoing / 2.0));
            }
        }
    }

    /// Sets boundary cell `cell` to the equilibrium of `rho` and `(ux, uy)` plus the viscous
    /// stress of fluid cell `neighbour`.
    fn extrapolate(&mut self, cell: usize, neighbour: usize, rho: f64, (ux, uy): (f64, f64)) {
        let nx = self.nx;
        let (x, y) = (cell % nx, cell / nx);
        let moments = (
            self.rho[neighbour] as f64,
            self.ux[neighbour] as f64,
            self.uy[neighbour] as f64,
        );
        let stress = self.non_equilibrium_stress(neighbour % nx, neighbour / nx, moments);
        for (q, weight) in WEIGHTS.iter().enumerate() {
            let value = equilibrium(q, rho, ux, uy) + stress_part(q, stress);
            self.populations[(y * 9 + q) * nx + x] = (value - weight) as f32;
        }
        self.rho[cell] = rho as f32;
        self.ux[cell] = ux as f32;
        self.uy[cell] = uy as f32;
    }
}

/// What the rows of a step share: the last step's populations (as far as the row or pass
/// at hand reads them, lifetime `'s`) and the geometry.
#[derive(Clone, Copy)]
struct StepContext<'a, 's> {
    /// The populations the step pulls.
    source: Source<'s>,
    cells: &'a [Cell],
    links: &'a LinkTable,
    nx: usize,
    ny: usize,
    relaxation: Relaxation,
    force: (f64, f64),
    road: Option<Road>,
    /// How the nodes with body links close their wall populations and collide.
    walls: WallCollision,
    /// Under [`WallCollision::Rebuilt`], once the pre-pass has run: the rebuilt wall nodes,
    /// in the link table's order, and each body's mass exchange.
    wall_rebuilds: &'a [wall_rebuild::RebuiltNode],
    body_mass: &'a [wall_rebuild::BodyMass],
    /// The hybrid stress's share and the velocities it differences, if it is on.
    hybrid: Option<Hybrid<'a>>,
}

/// What the hybrid stress needs in a step: its share and the velocity before the step.
#[derive(Clone, Copy)]
struct Hybrid<'a> {
    share: f64,
    ux: &'a [f32],
    uy: &'a [f32],
}

impl<'a, 's> StepContext<'a, 's> {
    /// The same context reading `source`.
    fn with_source<'t>(&self, source: Source<'t>) -> StepContext<'a, 't> {
        StepContext {
            source,
            cells: self.cells,
            links: self.links,
            nx: self.nx,
            ny: self.ny,
            relaxation: self.relaxation,
            force: self.force,
            road: self.road,
            walls: self.walls,
            wall_rebuilds: self.wall_rebuilds,
            body_mass: self.body_mass,
            hybrid: self.hybrid,
        }
    }

    /// The velocities around row `y` before the step, for the kernel's central differences
    /// (empty without the hybrid stress, which is then never read).
    fn neighbourhood(&self, y: usize) -> Neighbourhood<'_> {
        let nx = self.nx;
        let (ux, uy) = self.hybrid.map_or((&[][..], &[][..]), |h| (h.ux, h.uy));
        Neighbourhood {
            ux,
            uy,
            row: y * nx,
            below: wrap(y, -1, self.ny) * nx,
            above: wrap(y, 1, self.ny) * nx,
        }
    }

    /// The strain rate at cell `(x, y)` by central differences of the velocity before the
    /// step (periodic at the edges, as streaming is), when the hybrid stress is on and all
    /// four axis neighbours hold a velocity.
    fn hybrid_strain(&self, x: usize, y: usize) -> Option<(f64, [f64; 3])> {
        let hybrid = self.hybrid?;
        let (nx, ny) = (self.nx, self.ny);
        let (left, right) = (y * nx + wrap(x, -1, nx), y * nx + wrap(x, 1, nx));
        let (down, up) = (wrap(y, -1, ny) * nx + x, wrap(y, 1, ny) * nx + x);
        if ![left, right, down, up]
            .iter()
            .all(|&c| self.cells[c].is_open())
        {
            return None;
        }
        let (ux, uy) = (hybrid.ux, hybrid.uy);
        let difference = |v: &[f32], a: usize, b: usize| v[a] as f64 - v[b] as f64;
        let strain = [
            0.5 * difference(ux, right, left),
            0.5 * difference(uy, up, down),
            0.25 * (difference(ux, up, down) + difference(uy, right, left)),
        ];
        Some((hybrid.share, strain))
    }
    /// Prefetches what row `y`, whose interior runs are `runs` and general spans `spans`,
    /// will read first: the start of each run's nine source streams and the populations its
    /// general cells pull by plain streaming. Called one row ahead, it has the lines arrive
    /// while the row before is updated; without it the general cells of the periodic seam,
    /// whose sources lie at the far ends of three rows, waited on memory
    /// (docs/performance.md).
    fn prefetch_row(&self, y: usize, runs: &[(usize, usize)], spans: &[(usize, usize)]) {
        for &(x0, x1) in spans {
            for x in x0..x1 {
                self.prefetch_sources(x, y);
            }
        }
        for &(x0, x1) in runs {
            prefetch_run_start(&self.run_sources(y, x0), x1 - x0);
        }
    }

    /// Prefetches the nine populations that cell `(x, y)` pulls by plain streaming.
    fn prefetch_sources(&self, x: usize, y: usize) {
        let (nx, ny) = (self.nx, self.ny);
        for (q, &(cx, cy)) in VELOCITIES.iter().enumerate() {
            let (sx, sy) = (wrap(x, -cx, nx), wrap(y, -cy, ny));
            prefetch(self.source.row(sy), q * nx + sx);
        }
    }

    /// Where the run of row `y` starting at column `x0 > 0` reads each direction: the
    /// source row's populations from the one its first cell pulls on to the row's end.
    fn run_sources(&self, y: usize, x0: usize) -> [&'s [f32]; 9] {
        let (nx, ny) = (self.nx, self.ny);
        std::array::from_fn(|q| {
            let (cx, cy) = VELOCITIES[q];
            let row = self.source.row(wrap(y, -cy, ny));
            &row[(q * nx + x0).wrapping_add_signed(-cx as isize)..]
        })
    }

    /// Force and moment on every body (into `loads`, one per body): the momentum the links
    /// carried into it this step, `f*_q(x) (c_q - u_w) - f_p(x, t+1) (c_p - u_w)` per link,
    /// with `u_w` the surface velocity: the Galilean-invariant momentum exchange of Wen et al.
    /// (2014), which for a resting body is Ladd's `(f*_q + f_p) c_q` and for a moving one
    /// removes the spurious force of the moving frame. `f_p` is what the node received from
    /// the body: bounced back, or rebuilt under [`WallCollision::Rebuilt`].
    fn momentum_exchange(&self, bodies: &[Body], loads: &mut [(f64, f64, f64)]) {
        let (nx, ny) = (self.nx, self.ny);
        loads.fill((0.0, 0.0, 0.0));
        for (index, node) in self.links.nodes().iter().enumerate() {
            let (x, y) = (node.cell % nx, node.cell / nx);
            let rebuilt = self.wall_rebuilds.get(index);
            for (p, link) in node.links.iter().enumerate().skip(1) {
                let Some(link) = link else { continue };
                let q = OPPOSITE[p];
                let outgoing = self.source.at(y, q * nx + x) as f64 + WEIGHTS[q];
                let incoming = match rebuilt {
                    Some(rebuilt) => rebuilt.population(p, link, self.body_mass),
                    None => bounce_from_body(&self.source, self.cells, link, nx, ny, x, y, p),
                };
                let (cx, cy) = (VELOCITIES[q].0 as f64, VELOCITIES[q].1 as f64);
                let (wx, wy) = link.velocity;
                let (sum, difference) = (outgoing + incoming, outgoing - incoming);
                let (fx, fy) = (sum * cx - difference * wx, sum * cy - difference * wy);
                let body = &bodies[link.body as usize];
                let (rx, ry) = (
                    link.point.0 - body.position.0,
                    link.point.1 - body.position.1,
                );
                let load = &mut loads[link.body as usize];
                load.0 += fx;
                load.1 += fy;
                load.2 += rx * fy - ry * fx;
            }
        }
    }

    /// Streams and collides the cells `xs` of row `y`, a general span (all fluid), one by
    /// one, with every kind of neighbour and the `f64` collision.
    fn general_cells(&self, out: &mut RowOut, y: usize, xs: std::ops::Range<usize>) {
        let nx = self.nx;
        for x in xs {
            let (f, force) = self.wall_closed_populations(x, y);
            let (post, moments) =
                if self.walls == WallCollision::Trt && self.links.has_links(y * nx + x) {
                    collide_at_wall(&f, self.relaxation, force)
                } else if let Some((share, strain)) = self.hybrid_strain(x, y) {
                    collide_hybrid(&f, self.relaxation, force, strain, share)
                } else {
                    collide(&f, self.relaxation, force)
                };
            for (q, value) in post.iter().enumerate() {
                out.populations[q * nx + x] = flush_tiny((value - WEIGHTS[q]) as f32);
            }
            out.rho[x] = moments.rho as f32;
            out.ux[x] = moments.ux as f32;
            out.uy[x] = moments.uy as f32;
        }
    }

    /// The populations (full values) fluid cell `(x, y)` collides this step, with those from
    /// bodies rebuilt under [`WallCollision::Rebuilt`], and the body force on it (the uniform
    /// force plus the road's wall shear right above a slip floor).
    fn wall_closed_populations(&self, x: usize, y: usize) -> ([f64; 9], (f64, f64)) {
        let (f, force) = self.forced_pull(x, y);
        match self.links.index(y * self.nx + x) {
            Some(index) if index < self.wall_rebuilds.len() => {
                let links = &self.links.nodes()[index].links;
                (
                    self.wall_rebuilds[index].close(links, &f, self.body_mass),
                    force,
                )
            }
            _ => (f, force),
        }
    }

    /// The populations (full values) fluid cell `(x, y)` pulls this step, and the body force
    /// on it: the uniform force plus the road's wall shear right above a slip floor.
    fn forced_pull(&self, x: usize, y: usize) -> ([f64; 9], (f64, f64)) {
        let nx = self.nx;
        let f = self.pull(x, y);
        let force = match self.road {
            Some(road) if y > 0 && self.cells[(y - 1) * nx + x] == Cell::SlipWall => {
                let rho: f64 = f.iter().sum();
                let jx: f64 = (1..9).map(|q| VELOCITIES[q].0 as f64 * f[q]).sum();
                (self.force.0 + road.shear(rho, jx / rho), self.force.1)
            }
            _ => self.force,
        };
        (f, force)
    }

    /// The populations (full values) that fluid cell `(x, y)` pulls from its neighbours,
    /// bounced back from walls and bodies and reflected by slip walls.
    fn pull(&self, x: usize, y: usize) -> [f64; 9] {
        let (nx, ny, source, cells) = (self.nx, self.ny, &self.source, self.cells);
        // Periodic neighbours without division: index [c + 1] is the row (column) that a
        // population moving with velocity c comes from.
        let rows = [wrap(y, 1, ny), y, wrap(y, -1, ny)];
        let source_rows = rows.map(|row| source.row(row));
        let own = source_rows[1];
        let left = if x == 0 { nx - 1 } else { x - 1 };
        let right = if x + 1 == nx { 0 } else { x + 1 };
        let columns = [right, x, left];
        let links = self.links.node(y * nx + x);
        std::array::from_fn(|q| {
            let (cx, cy) = VELOCITIES[q];
            let sx = columns[(cx + 1) as usize];
            let sy = rows[(cy + 1) as usize];
            let pulled_row = source_rows[(cy + 1) as usize];
            if let Some(link) = links.and_then(|links| links[q].as_ref()) {
                // Also across a part too thin to hold a cell between two fluid nodes.
                return bounce_from_body(source, cells, link, nx, ny, x, y, q);
            }
            match cells[sy * nx + sx] {
                Cell::Fluid | Cell::Inlet | Cell::Outlet | Cell::OpenTop | Cell::Coupled => {
                    pulled_row[q * nx + sx] as f64 + WEIGHTS[q]
                }
                Cell::Wall(wx, wy) => {
                    let back = OPPOSITE[q];
                    let moving = moving_wall_term(q, wx as f64, wy as f64);
                    own[back * nx + x] as f64 + WEIGHTS[back] + moving
                }
                // A body cell without a link: bounced back at half way, at rest.
                Cell::Body(_) => {
                    let back = OPPOSITE[q];
                    own[back * nx + x] as f64 + WEIGHTS[back]
                }
                // Never next to fluid by construction; a resting wall if it were.
                Cell::Inactive => {
                    let back = OPPOSITE[q];
                    own[back * nx + x] as f64 + WEIGHTS[back]
                }
                Cell::SlipWall => {
                    // Mirrored in y: it left (sx, y) toward the wall.
                    let mirrored = MIRROR_Y[q];
                    let beside = cells[y * nx + sx];
                    if cy != 0 && beside.is_open() {
                        own[mirrored * nx + sx] as f64 + WEIGHTS[mirrored]
                    } else {
                        let back = OPPOSITE[q];
                        own[back * nx + x] as f64 + WEIGHTS[back]
                    }
                }
            }
        })
    }
}

/// What every row of a step shares: the step's settings and what the rows read besides the
/// populations.
struct RowStep<'a> {
    /// The step's context, its source unused: each row reads through one of its own.
    context: StepContext<'a, 'a>,
    /// The rows copied aside before the step.
    saved: &'a SavedRows,
    /// Each row's interior runs.
    runs: &'a [Vec<(usize, usize)>],
    /// Each row's general spans.
    general_spans: &'a [Vec<(usize, usize)>],
    params: Params,
    kernel: RunKernel,
    absorber: Option<Absorber<'a>>,
    walk: Walk,
}

/// A block of consecutive rows of a step: the buffer areas (row-sized places) it owns, from
/// the area `first_area` on, and its rows of density and velocity.
struct BlockSlices<'a> {
    areas: &'a mut [f32],
    first_area: usize,
    rows: std::ops::Range<usize>,
    rho: &'a mut [f32],
    ux: &'a mut [f32],
    uy: &'a mut [f32],
}

impl BlockSlices<'_> {
    /// The block's rows before `row` and those from it on, each with the areas it writes and
    /// reads unless saved (the step writes row `y` into `walk.destination_area(y)`).
    fn split(self, row: usize, walk: Walk, nx: usize) -> (Self, Self) {
        let area = walk.destination_area(row);
        let (areas_low, areas_high) = self.areas.split_at_mut((area - self.first_area) * 9 * nx);
        let cells = (row - self.rows.start) * nx;
        let (rho_low, rho_high) = self.rho.split_at_mut(cells);
        let (ux_low, ux_high) = self.ux.split_at_mut(cells);
        let (uy_low, uy_high) = self.uy.split_at_mut(cells);
        (
            Self {
                areas: areas_low,
                first_area: self.first_area,
                rows: self.rows.start..row,
                rho: rho_low,
                ux: ux_low,
                uy: uy_low,
            },
            Self {
                areas: areas_high,
                first_area: area,
                rows: row..self.rows.end,
                rho: rho_high,
                ux: ux_high,
                uy: uy_high,
            },
        )
    }
}

impl RowStep<'_> {
    /// Steps the rows of `slices`, in blocks starting at `starts` (the first at the slices'
    /// first row), the blocks in parallel on rayon's threads.
    fn blocks(&self, slices: BlockSlices, starts: &[usize]) {
        if starts.len() <= 1 {
            self.block(slices);
            return;
        }
        let (before, after) = starts.split_at(starts.len() / 2);
        let (low, high) = slices.split(after[0], self.walk, self.context.nx);
        rayon::join(|| self.blocks(low, before), || self.blocks(high, after));
    }

    /// Steps the rows of one block in the order of the walk.
    fn block(&self, slices: BlockSlices) {
        let BlockSlices {
            areas,
            first_area,
            rows,
            rho,
            ux,
            uy,
        } = slices;
        let (nx, walk) = (self.context.nx, self.walk);
        let row = 9 * nx;
        for i in 0..rows.len() {
            let y = walk.row(&rows, i);
            let area = walk.destination_area(y) - first_area;
            // The areas the row has not written yet lie after it walking up, before it down.
            let (populations, source) = match walk {
                Walk::Upward => {
                    let (written, unread) = areas.split_at_mut((area + 1) * row);
                    let source = Source::rows(unread, y + 1, walk, self.saved, row);
                    (&mut written[area * row..], source)
                }
                Walk::Downward => {
                    let (unread, written) = areas.split_at_mut(area * row);
                    let source = Source::rows(unread, first_area, walk, self.saved, row);
                    (&mut written[..row], source)
                }
            };
            let cells = (y - rows.start) * nx..(y - rows.start + 1) * nx;
            let out = RowOut {
                populations,
                rho: &mut rho[cells.clone()],
                ux: &mut ux[cells.clone()],
                uy: &mut uy[cells],
            };
            let next = (i + 1 < rows.len()).then(|| walk.row(&rows, i + 1));
            self.row(y, next, source, out);
        }
    }

    /// Streams and collides row `y` from `source` into `out`, and prefetches what row `next`,
    /// the block's next, reads first.
    fn row(&self, y: usize, next: Option<usize>, source: Source, mut out: RowOut) {
        let context = self.context.with_source(source);
        if let Some(next) = next {
            context.prefetch_row(next, &self.runs[next], &self.general_spans[next]);
        }
        for &(x0, x1) in &self.general_spans[y] {
            context.general_cells(&mut out, y, x0..x1);
        }
        let around = context.neighbourhood(y);
        for &(x0, x1) in &self.runs[y] {
            (self.kernel)(
                &context.run_sources(y, x0),
                &mut out,
                x0,
                x1 - x0,
                &self.params,
                &around,
            );
        }
        if let Some(absorber) = &self.absorber {
            absorber.absorb_row(y, out.populations, out.rho, out.ux, out.uy);
        }
    }
}

/// A row's column ranges after the columns `window` changed: those of `old` clipped to the
/// columns before the window, then the ranges of the window's columns `x` (in order) for which
/// `inside(x)` holds, then those of `old` clipped to the columns after it, touching ranges
/// joined; built in `spare` (cleared first), whose allocation it takes.
fn splice_ranges(
    old: &[(usize, usize)],
    spare: &mut Vec<(usize, usize)>,
    window: std::ops::Range<usize>,
    mut inside: impl FnMut(usize) -> bool,
) -> Vec<(usize, usize)> {
    let (lo, hi) = (window.start, window.end);
    let mut ranges = std::mem::take(spare);
    ranges.clear();
    for &(x0, x1) in old.iter().take_while(|range| range.0 < lo) {
        push_joined(&mut ranges, (x0, x1.min(lo)));
    }
    let mut start = None;
    for x in window {
        if inside(x) {
            start.get_or_insert(x);
        } else if let Some(x0) = start.take() {
            push_joined(&mut ranges, (x0, x));
        }
    }
    if let Some(x0) = start {
        push_joined(&mut ranges, (x0, hi));
    }
    for &(x0, x1) in old.iter().skip_while(|range| range.1 <= hi) {
        push_joined(&mut ranges, (x0.max(hi), x1));
    }
    ranges
}

/// Appends the column range `[x0, x1)` to `ranges`, joining it to the last if they touch;
/// an empty range adds nothing.
fn push_joined(ranges: &mut Vec<(usize, usize)>, (x0, x1): (usize, usize)) {
    if x0 >= x1 {
        return;
    }
    match ranges.last_mut() {
        Some(last) if last.1 == x0 => last.1 = x1,
        _ => ranges.push((x0, x1)),
    }
}

/// Index `i + step` (`step` one of -1, 0, 1) on a periodic axis of `len` cells, without a
/// division.
#[inline(always)]
fn wrap(i: usize, step: i32, len: usize) -> usize {
    let j = i.wrapping_add_signed(step as isize);
    if j >= len {
        // Past either end: -1 wrapped to usize::MAX, or len.
        if step < 0 { len - 1 } else { 0 }
    } else {
        j
    }
}

/// The population arriving at fluid node `(x, y)` in direction `p` from a body across
/// `link`, by linear interpolated bounce-back with the moving-wall term.
#[allow(clippy::too_many_arguments)]
fn bounce_from_body(
    source: &Source,
    cells: &[Cell],
    link: &Link,
    nx: usize,
    ny: usize,
    x: usize,
    y: usize,
    p: usize,
) -> f64 {
    let q = OPPOSITE[p];
    let post = |x: usize, y: usize, d: usize| source.at(y, d * nx + x) as f64 + WEIGHTS[d];
    let toward_wall = post(x, y, q);
    let moving = moving_wall_term(p, link.velocity.0, link.velocity.1);
    let fraction = link.fraction;
    if fraction < 0.5 {
        // The node behind, on the far side from the wall.
        let (bx, by) = (wrap(x, VELOCITIES[p].0, nx), wrap(y, VELOCITIES[p].1, ny));
        if cells[by * nx + bx] != Cell::Fluid {
            return toward_wall + moving;
        }
        2.0 * fraction * toward_wall + (1.0 - 2.0 * fraction) * post(bx, by, q) + moving
    } else {
        (toward_wall + (2.0 * fraction - 1.0) * post(x, y, p) + moving) / (2.0 * fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Shape;

    #[test]
    fn a_plate_thinner_than_a_cell_still_blocks_the_flow() {
        let relaxation = Relaxation {
            tau: 0.6,
            smagorinsky: 0.0,
        };
        let (u, height) = (0.05, 12.0);
        let mut lattice = Lattice::new(80, 40, relaxation);
        for y in 0..40 {
            for x in 0..80 {
                lattice.set_equilibrium(x, y, 1.0, u, 0.0);
            }
        }
        // 0.3 cells thick between the columns 20 and 21: it covers no node.
        let plate = vec![(-0.15, -6.0), (0.15, -6.0), (0.15, 6.0), (-0.15, 6.0)];
        lattice.add_body(Body::at(Shape::Polygon { vertices: plate }, (20.5, 20.5)));
        assert!((0..80 * 40).all(|c| lattice.cells[c] == Cell::Fluid));
        for _ in 0..200 {
            lattice.step();
        }
        let drag = lattice.body_loads[0].0 / (0.5 * u * u * height);
        assert!(drag > 1.0, "drag coefficient {drag}");
        // Nothing streams through: the velocity just behind the plate's middle is reversed
        // or nearly stopped.
        assert!(
            lattice.moments(21, 20).ux < 0.2 * u,
            "{:?}",
            lattice.moments(21, 20)
        );
    }

    #[test]
    fn the_f64_density_is_the_stored_density_without_its_f32_rounding() {
        let relaxation = Relaxation {
            tau: 0.6,
            smagorinsky: 0.0,
        };
        let (nx, ny) = (60, 30);
        let mut lattice = Lattice::new(nx, ny, relaxation);
        for y in 0..ny {
            for x in 0..nx {
                lattice.set_equilibrium(x, y, 1.0, 0.05, 0.0);
            }
        }
        lattice.add_body(Body::at(Shape::Circle { radius: 4.3 }, (20.2, 15.1)));
        for _ in 0..300 {
            lattice.step();
        }
        let (mut fluid_sum, mut finer) = (0.0, 0);
        for y in 0..ny {
            for x in (0..nx).filter(|&x| lattice.cell(x, y) == Cell::Fluid) {
                let (precise, stored) = (lattice.density(x, y), lattice.moments(x, y).rho);
                // The f32 density is rounded at 1.2e-7 (and summed in f32 on the fast path).
                assert!(
                    (precise - stored).abs() < 3e-7,
                    "({x}, {y}): {precise} against {stored}"
                );
                finer += usize::from(precise != stored);
                fluid_sum += precise;
            }
        }
        assert!(finer > nx * ny / 2, "only {finer} cells carry more digits");
        assert!((fluid_sum - lattice.total_mass()).abs() < 1e-9);
    }

    #[test]
    fn a_turned_concave_polygon_covers_exactly_the_cells_it_contains() {
        let relaxation = Relaxation {
            tau: 0.6,
            smagorinsky: 0.0,
        };
        let mut lattice = Lattice::new(40, 40, relaxation);
        // An L shape, with vertices on lattice rows and columns before it turns.
        let vertices = vec![
            (-8.0, -8.0),
            (8.0, -8.0),
            (8.0, -2.0),
            (-2.0, -2.0),
            (-2.0, 8.0),
            (-8.0, 8.0),
        ];
        lattice.add_body(Body::at(Shape::Polygon { vertices }, (20.0, 20.0)));
        for n in 0..12 {
            let angle = 0.3 * n as f64;
            let position = (20.0 + 0.37 * n as f64, 20.0 - 0.21 * n as f64);
            lattice.move_body(0, position, angle, (0.0, 0.0), 0.0);
            let body = &lattice.bodies[0];
            for y in 0..40 {
                for x in 0..40 {
                    let inside = body.contains((x as f64, y as f64));
                    let marked = lattice.cell(x, y) == Cell::Body(0);
                    assert_eq!(inside, marked, "cell ({x}, {y}) at angle {angle}");
                }
            }
        }
    }

    /// A lattice of 10 000 cells (stepped in blocks) with a moving cylinder, a stream across
    /// the periodic seam and the hybrid stress, after `steps` steps on a pool of `threads`
    /// threads.
    fn stepped_in_blocks(threads: usize, steps: usize) -> Lattice {
        use crate::validation::moving::{circle, uniform_box};
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool");
        pool.install(|| {
            let mut lattice = uniform_box(125, 80, (0.05, 0.02));
            lattice.add_body(circle(6.3, (40.2, 30.6), (0.0, 0.01)));
            lattice.hybrid_share = 0.05;
            for n in 0..steps {
                lattice.step();
                let position = (40.2, 30.6 + 0.01 * (n + 1) as f64);
                lattice.move_body(0, position, 0.0, (0.0, 0.01), 0.0);
            }
            lattice
        })
    }

    /// The bits of every fluid cell's populations and moments and of the loads on the
    /// bodies. A step writes no other cell, and leaves in them whatever the place it writes
    /// to held: that depends on the way the step walked, and nothing reads it.
    fn bits(lattice: &Lattice) -> Vec<u64> {
        let nx = lattice.nx;
        let mut bits = Vec::new();
        for y in 0..lattice.ny {
            for x in (0..nx).filter(|&x| lattice.cell(x, y) == Cell::Fluid) {
                let cell = y * nx + x;
                let moments = [lattice.rho[cell], lattice.ux[cell], lattice.uy[cell]];
                let populations = (0..9).map(|q| lattice.population(x, y, q));
                bits.extend(
                    moments
                        .into_iter()
                        .chain(populations)
                        .map(|v| v.to_bits() as u64),
                );
            }
        }
        for &(fx, fy, moment) in &lattice.body_loads {
            bits.extend([fx, fy, moment].map(f64::to_bits));
        }
        bits
    }

    /// Asserts that `a` and `b` hold the same bits, saying how many differ.
    fn assert_same_bits(a: &Lattice, b: &Lattice) {
        let (a, b) = (bits(a), bits(b));
        assert_eq!(a.len(), b.len());
        let differ = a.iter().zip(&b).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "{differ} of {} values differ", a.len());
    }

    #[test]
    fn the_in_place_step_gives_the_same_bits_in_any_blocks() {
        // 2 blocks of rows (one thread) against 5 (80 rows of at least 16, three threads):
        // different block boundaries and so different saved rows, over both walks.
        let (one, three) = (stepped_in_blocks(1, 7), stepped_in_blocks(3, 7));
        assert_same_bits(&one, &three);
        assert!(
            one.body_loads[0].0.abs() > 0.0,
            "the cylinder feels a force"
        );
    }

    #[test]
    fn a_restored_lattice_steps_to_the_same_bits() {
        let mut original = stepped_in_blocks(2, 3);
        let saved = postcard::to_allocvec(&original).expect("the lattice serializes");
        let mut restored: Lattice = postcard::from_bytes(&saved).expect("and deserializes");
        assert_same_bits(&original, &restored);
        // The original steps down the buffer from here, the restored one (loaded without the
        // margin) up it.
        for _ in 0..2 {
            original.step();
            restored.step();
        }
        assert_same_bits(&original, &restored);
    }

    #[test]
    fn moving_a_body_keeps_the_runs_those_of_its_cells() {
        let relaxation = Relaxation {
            tau: 0.6,
            smagorinsky: 0.0,
        };
        let mut lattice = Lattice::new(40, 30, relaxation);
        // Starting on the first rows, whose runs depend on the last row (periodic).
        lattice.add_body(Body::at(Shape::Circle { radius: 4.0 }, (10.2, 4.1)));
        lattice.step();
        for n in 1..40 {
            let position = (10.2 + 0.5 * n as f64, 4.1 + 0.4 * n as f64);
            lattice.move_body(0, position, 0.0, (0.5, 0.4), 0.0);
            let incremental = (lattice.runs.clone(), lattice.general_spans.clone());
            lattice.rebuild_all_runs();
            let rebuilt = (lattice.runs.clone(), lattice.general_spans.clone());
            assert_eq!(incremental, rebuilt, "after move {n}");
        }
        assert_eq!(lattice.runs[20].len(), 2, "the body splits its rows");
        // Every fluid cell lies in a run or a general span, and no other cell in either.
        for y in 0..lattice.ny {
            let ranges = lattice.runs[y].iter().chain(&lattice.general_spans[y]);
            let mut covered = vec![0; lattice.nx];
            for &(x0, x1) in ranges {
                covered[x0..x1].iter_mut().for_each(|count| *count += 1);
            }
            for (x, &count) in covered.iter().enumerate() {
                let fluid = lattice.cell(x, y) == Cell::Fluid;
                assert_eq!(count, usize::from(fluid), "cell ({x}, {y})");
            }
        }
    }
}
