//! The interior fast path of the step: pull-streaming and the regularized collision in `f32`
//! for runs of cells that need neither walls nor bodies.
//!
//! The collision is [`crate::collision::collide`] (recursive regularized BGK with the
//! third-order equilibrium, Smagorinsky, Guo forcing)
//! rewritten on the stored deviations `d_q = f_q - w_q`: the density is `1 + sum d_q`, and the
//! momentum and the non-equilibrium stress are sums of deviations minus small equilibrium
//! parts, so every intermediate is of the size of the deviations and `f32` round-off stays at
//! the level at which the populations are stored anyway. The equilibrium and the rebuilt
//! non-equilibrium part are written out per direction pair (opposite directions share the
//! even part and differ in the sign of the odd one), with the lattice constants folded.
//!
//! Cells are processed in chunks of [`CHUNK`] held in fixed-size arrays (the source chunk
//! copied in, the results written in place into the destination row), so the per-cell loop
//! has no branches and no bounds checks and the compiler vectorizes it. The run loop is
//! compiled three times, for AVX-512, AVX2 and the x86-64 baseline (SSE2), with the
//! `multiversion` crate, which picks the widest the CPU has at run time; the build itself
//! stays plain x86-64. All three give the same bits (no `mul_add` in the code,
//! and LLVM does not fuse separate multiplications and additions), so results do not depend
//! on the machine either. A chunk of 16 cells is one AVX-512 vector per direction; chunks
//! of 32 ran slower on a lattice in the cache (docs/performance.md).

use multiversion::multiversion;

use crate::collision::Relaxation;
use crate::prefetch::prefetch;

/// Cells per chunk of the fast path: one AVX-512 vector of `f32` per direction.
pub(crate) const CHUNK: usize = 16;

/// How far ahead of the chunk it works on (cells) a run prefetches each of its nine source
/// and twelve destination streams, so that the lines arrive before they are needed
/// ([`prefetch`]; a destination line is read before it is written): four chunks, chosen on
/// the 1000 x 1000 lattice against two and eight (docs/performance.md, "Prefetch
/// instructions"); 21 streams of four lines stay well inside the L1 cache.
const PREFETCH_AHEAD: usize = 4 * CHUNK;

/// Cells per cache line of `f32` populations (64 B lines).
const CELLS_PER_LINE: usize = 16;

/// Prefetches the first [`PREFETCH_AHEAD`] cells of each of a run's nine source streams
/// (`sources` as [`RunKernel`] takes them; `len` cells long), once per cache line: called a
/// row ahead, so that a run's first chunks, which its own look-ahead does not reach, do not
/// wait on memory either.
pub(crate) fn prefetch_run_start(sources: &[&[f32]; 9], len: usize) {
    for source in sources {
        for offset in (0..len.min(PREFETCH_AHEAD)).step_by(CELLS_PER_LINE) {
            prefetch(source, offset);
        }
    }
}

/// The nine populations (deviations from the weights) of a chunk of cells, by direction.
pub(crate) type Chunk = [[f32; CHUNK]; 9];

/// Density and velocity (x, y) of a chunk of cells.
pub(crate) type ChunkMoments = [[f32; CHUNK]; 3];

/// D2Q9 weights in `f32`: rest, axis and diagonal directions.
const W_REST: f32 = 4.0 / 9.0;
const W_AXIS: f32 = 1.0 / 9.0;
const W_DIAGONAL: f32 = 1.0 / 36.0;

/// Deviations smaller than this are stored as zero.
///
/// At the decaying edge of a sound wave running into fluid at rest the deviations pass
/// through every magnitude, and the products of two or three of them in the collision (the
/// stress, the third-order terms) fall below `f32`'s smallest normal number, 1.2e-38. x86
/// CPUs compute with such subnormal numbers in microcode, about a hundred times slower, and
/// one in a vector slows the whole vector. Below 1e-12, a deviation is a part in 10^11 of
/// its population, far below what the population itself could carry in `f32`; flushing it
/// keeps every product of three normal.
pub(crate) const FLUSH_BELOW: f32 = 1e-12;

/// `value`, or zero when it is smaller than [`FLUSH_BELOW`].
#[inline(always)]
pub(crate) fn flush_tiny(value: f32) -> f32 {
    if value.abs() < FLUSH_BELOW {
        0.0
    } else {
        value
    }
}

/// The collision settings of one step in `f32`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Params {
    /// Molecular relaxation time.
    tau: f32,
    /// Its square, for the Smagorinsky relaxation time.
    tau_squared: f32,
    /// `1 / tau`, the relaxation rate without the subgrid model.
    omega: f32,
    /// `18 sqrt(2) C_s^2`: the Smagorinsky time is `(tau + sqrt(tau^2 + this |Pi| / rho)) / 2`.
    smagorinsky: f32,
    /// Body force per unit volume (lattice units).
    force: (f32, f32),
    /// The share of the non-equilibrium stress taken from the velocity's finite differences
    /// ([`crate::lattice::Lattice::hybrid_share`]); 0: all from the populations.
    hybrid: f32,
}

impl Params {
    /// The `f32` settings of `relaxation` under the body force `force` (lattice units), with
    /// the share `hybrid` of the stress from finite differences.
    pub(crate) fn new(relaxation: Relaxation, force: (f64, f64), hybrid: f64) -> Self {
        let c = relaxation.smagorinsky;
        Self {
            tau: relaxation.tau as f32,
            tau_squared: (relaxation.tau * relaxation.tau) as f32,
            omega: (1.0 / relaxation.tau) as f32,
            smagorinsky: (18.0 * std::f64::consts::SQRT_2 * c * c) as f32,
            force: (force.0 as f32, force.1 as f32),
            hybrid: hybrid as f32,
        }
    }

    /// Whether part of the stress comes from finite differences.
    pub(crate) fn has_hybrid(&self) -> bool {
        self.hybrid > 0.0
    }

    /// Whether the subgrid model is on.
    pub(crate) fn has_smagorinsky(&self) -> bool {
        self.smagorinsky > 0.0
    }

    /// Whether there is a body force.
    pub(crate) fn has_force(&self) -> bool {
        self.force != (0.0, 0.0)
    }
}

/// The outputs of one row of the step: its nine population arrays (`9 nx`, by direction)
/// and its density and velocity (`nx` each).
pub(crate) struct RowOut<'a> {
    /// Post-collision deviations, direction `q` of cell `x` at `q * nx + x`.
    pub(crate) populations: &'a mut [f32],
    /// Density.
    pub(crate) rho: &'a mut [f32],
    /// Velocity x.
    pub(crate) ux: &'a mut [f32],
    /// Velocity y.
    pub(crate) uy: &'a mut [f32],
}

/// The velocity field of the step before, around one row, for the hybrid stress's central
/// differences: `ux[below + x]` is the velocity x of cell `x` in the row below, and so on.
#[derive(Clone, Copy)]
pub(crate) struct Neighbourhood<'a> {
    /// Velocity x of every cell, before the step (lattice units).
    pub(crate) ux: &'a [f32],
    /// Velocity y of every cell, before the step.
    pub(crate) uy: &'a [f32],
    /// Index of the row's first cell.
    pub(crate) row: usize,
    /// Index of the first cell of the row below (periodically).
    pub(crate) below: usize,
    /// Index of the first cell of the row above (periodically).
    pub(crate) above: usize,
}

impl Neighbourhood<'_> {
    /// The strain rate `[du/dx, dv/dy, (du/dy + dv/dx) / 2]` of cells `x..x + CHUNK` of the
    /// row by central differences (per cell and step); every axis neighbour must hold a
    /// current velocity.
    ///
    /// The same arithmetic as [`Self::strain_at`] on whole slices of the chunk, so the loop
    /// has no bounds checks and vectorizes.
    #[inline(always)]
    fn strain_chunk(&self, x: usize, strain: &mut [[f32; CHUNK]; 3]) {
        let chunk = |field: &[f32], first: usize| -> [f32; CHUNK] {
            let cells = &field[first..first + CHUNK];
            std::array::from_fn(|i| cells[i])
        };
        let row = self.row + x;
        let (ux_left, ux_right) = (chunk(self.ux, row - 1), chunk(self.ux, row + 1));
        let (uy_left, uy_right) = (chunk(self.uy, row - 1), chunk(self.uy, row + 1));
        let (ux_down, ux_up) = (
            chunk(self.ux, self.below + x),
            chunk(self.ux, self.above + x),
        );
        let (uy_down, uy_up) = (
            chunk(self.uy, self.below + x),
            chunk(self.uy, self.above + x),
        );
        let [dudx, dvdy, shear] = strain;
        for i in 0..CHUNK {
            dudx[i] = 0.5 * (ux_right[i] - ux_left[i]);
            dvdy[i] = 0.5 * (uy_up[i] - uy_down[i]);
            shear[i] = 0.25 * ((ux_up[i] - ux_down[i]) + (uy_right[i] - uy_left[i]));
        }
    }

    /// The strain rate of cell `x` of the row, as [`Self::strain_chunk`] computes it.
    #[inline(always)]
    pub(crate) fn strain_at(&self, x: usize) -> [f32; 3] {
        let (ux, uy) = (self.ux, self.uy);
        let (left, right) = (self.row + x - 1, self.row + x + 1);
        let (down, up) = (self.below + x, self.above + x);
        [
            0.5 * (ux[right] - ux[left]),
            0.5 * (uy[up] - uy[down]),
            0.25 * ((ux[up] - ux[down]) + (uy[right] - uy[left])),
        ]
    }
}

/// Streams and collides a run of `len` cells starting at column `x0` of a row: direction `q`
/// of the run is read from `sources[q][..len]` (the neighbours the run pulls from, contiguous
/// within their row; the slice may go on, and is prefetched ahead where it does); the
/// velocities around the row feed the hybrid stress.
pub(crate) type RunKernel = fn(&[&[f32]; 9], &mut RowOut, usize, usize, &Params, &Neighbourhood);

/// `function::<SMAGORINSKY, FORCED, HYBRID>` with the three terms as `params` has them on.
macro_rules! with_terms {
    ($function:ident, $params:expr) => {{
        let params: &Params = $params;
        match (
            params.has_smagorinsky(),
            params.has_force(),
            params.has_hybrid(),
        ) {
            (true, true, false) => $function::<true, true, false>,
            (true, false, false) => $function::<true, false, false>,
            (false, true, false) => $function::<false, true, false>,
            (false, false, false) => $function::<false, false, false>,
            (true, true, true) => $function::<true, true, true>,
            (true, false, true) => $function::<true, false, true>,
            (false, true, true) => $function::<false, true, true>,
            (false, false, true) => $function::<false, false, true>,
        }
    }};
}

/// The run kernel for `params`, with the zero terms compiled out.
pub(crate) fn run_kernel(params: &Params) -> RunKernel {
    with_terms!(stream_collide_run, params)
}

/// See [`RunKernel`].
///
/// Compiled for AVX-512 and for AVX2 (with FMA allowed) besides the baseline (SSE2), and the
/// widest the CPU has is chosen at run time (once). The results are the same bit for bit on
/// every path: the code has no `mul_add`, and LLVM does not contract separate multiplications
/// and additions into fused ones, so only the vector width differs.
#[multiversion(targets(
    "x86_64+avx512f+avx512bw+avx512dq+avx512vl+avx2+fma",
    "x86_64+avx2+fma"
))]
fn stream_collide_run<const SMAGORINSKY: bool, const FORCED: bool, const HYBRID: bool>(
    sources: &[&[f32]; 9],
    out: &mut RowOut,
    x0: usize,
    len: usize,
    params: &Params,
    around: &Neighbourhood,
) {
    let nx = out.rho.len();
    let mut f: Chunk = [[0.0; CHUNK]; 9];
    let mut strain = [[0.0f32; CHUNK]; 3];
    if len < CHUNK {
        let mut post: Chunk = [[0.0; CHUNK]; 9];
        let mut moments: ChunkMoments = [[0.0; CHUNK]; 3];
        // A run shorter than a chunk, padded with rest populations (zero deviations).
        for (direction, source) in f.iter_mut().zip(sources) {
            direction[..len].copy_from_slice(&source[..len]);
        }
        if HYBRID {
            for i in 0..len {
                for (component, value) in strain.iter_mut().zip(around.strain_at(x0 + i)) {
                    component[i] = value;
                }
            }
        }
        collide_chunk::<SMAGORINSKY, FORCED, HYBRID>(
            &f,
            &strain,
            post.each_mut(),
            moments.each_mut(),
            params,
        );
        for (q, direction) in post.iter().enumerate() {
            out.populations[q * nx + x0..q * nx + x0 + len].copy_from_slice(&direction[..len]);
        }
        for (field, values) in [&mut *out.rho, &mut *out.ux, &mut *out.uy]
            .into_iter()
            .zip(&moments)
        {
            field[x0..x0 + len].copy_from_slice(&values[..len]);
        }
        return;
    }
    // Whole chunks; the last one ends at the run's end and overlaps the one before, so no
    // chunk is partial. The cells of the overlap are computed twice, to the same bits. Each
    // chunk is collided straight into the destination row: a copy through the stack doubled
    // the stores, which wait on the destination lines' reads from memory.
    let mut offset = 0;
    loop {
        for source in sources {
            prefetch(source, offset + PREFETCH_AHEAD);
        }
        let ahead = x0 + offset + PREFETCH_AHEAD;
        for q in 0..9 {
            prefetch(out.populations, q * nx + ahead);
        }
        for field in [&*out.rho, &*out.ux, &*out.uy] {
            prefetch(field, ahead);
        }
        for (direction, source) in f.iter_mut().zip(sources) {
            direction.copy_from_slice(&source[offset..offset + CHUNK]);
        }
        let x = x0 + offset;
        if HYBRID {
            around.strain_chunk(x, &mut strain);
        }
        let mut directions = out.populations.chunks_exact_mut(nx);
        let post = std::array::from_fn(|_| {
            let direction = directions.next().expect("nine directions");
            chunk_of(direction, x)
        });
        let moments = [
            chunk_of(out.rho, x),
            chunk_of(out.ux, x),
            chunk_of(out.uy, x),
        ];
        collide_chunk::<SMAGORINSKY, FORCED, HYBRID>(&f, &strain, post, moments, params);
        if offset + CHUNK == len {
            return;
        }
        offset = (offset + CHUNK).min(len - CHUNK);
    }
}

/// The [`CHUNK`] cells of `values` from `x` on, as an array the kernel writes in place.
#[inline(always)]
fn chunk_of(values: &mut [f32], x: usize) -> &mut [f32; CHUNK] {
    (&mut values[x..x + CHUNK])
        .try_into()
        .expect("a slice of CHUNK cells")
}

/// Collides the [`CHUNK`] cells of `f` (deviations) into `post`, with their density and
/// velocity (x, y) in `moments`.
///
/// `SMAGORINSKY`, `FORCED` and `HYBRID` must match [`Params::has_smagorinsky`],
/// [`Params::has_force`] and [`Params::has_hybrid`]: they drop the work of the terms that are
/// zero. `strain` is each cell's finite-difference strain rate, read only under `HYBRID`.
#[inline(always)]
fn collide_chunk<const SMAGORINSKY: bool, const FORCED: bool, const HYBRID: bool>(
    f: &Chunk,
    strain: &[[f32; CHUNK]; 3],
    mut post: [&mut [f32; CHUNK]; 9],
    mut moments: [&mut [f32; CHUNK]; 3],
    params: &Params,
) {
    for i in 0..CHUNK {
        let d = std::array::from_fn(|q| f[q][i]);
        let cell_strain = [strain[0][i], strain[1][i], strain[2][i]];
        let (values, cell_moments) =
            collide_cell::<SMAGORINSKY, FORCED, HYBRID>(d, cell_strain, params);
        for (direction, value) in post.iter_mut().zip(values) {
            direction[i] = flush_tiny(value);
        }
        for (moment, value) in moments.iter_mut().zip(cell_moments) {
            moment[i] = value;
        }
    }
}

/// The regularized collision of one cell on deviations `d` from the weights: returns the
/// post-collision deviations and (density, velocity x, velocity y). Under `HYBRID` the stress
/// blends in `-(2/3) rho tau strain` ([`crate::collision::collide_hybrid`]).
#[inline(always)]
fn collide_cell<const SMAGORINSKY: bool, const FORCED: bool, const HYBRID: bool>(
    d: [f32; 9],
    strain: [f32; 3],
    params: &Params,
) -> ([f32; 9], [f32; 3]) {
    let [d0, d1, d2, d3, d4, d5, d6, d7, d8] = d;
    let (fx, fy) = params.force;
    let diagonal = (d5 + d6) + (d7 + d8);
    let drho = d0 + ((d1 + d2) + (d3 + d4)) + diagonal;
    let rho = 1.0 + drho;
    let inv_rho = 1.0 / rho;
    let jx = (d1 - d3) + (d5 - d6) - (d7 - d8);
    let jy = (d2 - d4) + (d5 + d6) - (d7 + d8);
    // rho u, with half the force (Guo): used as it is in the odd parts, so the momentum of
    // the result does not round through u = j / rho.
    let (jx, jy) = if FORCED {
        (jx + 0.5 * fx, jy + 0.5 * fy)
    } else {
        (jx, jy)
    };
    let (ux, uy) = (jx * inv_rho, jy * inv_rho);
    // Non-equilibrium stress: second moments of d minus those of (f_eq - w), which are
    // drho / 3 + rho u u (and rho ux uy off the diagonal); plus the Guo correction.
    let third = drho * (1.0 / 3.0);
    let mut pxx = (d1 + d3 + diagonal) - third - jx * ux;
    let mut pyy = (d2 + d4 + diagonal) - third - jy * uy;
    let mut pxy = ((d5 - d6) + (d7 - d8)) - jx * uy;
    if FORCED {
        pxx += fx * ux;
        pyy += fy * uy;
        pxy += 0.5 * (fx * uy + ux * fy);
    }
    let tau = if SMAGORINSKY {
        let norm = (pxx * pxx + pyy * pyy + 2.0 * pxy * pxy).sqrt();
        0.5 * (params.tau + (params.tau_squared + params.smagorinsky * norm * inv_rho).sqrt())
    } else {
        params.tau
    };
    if HYBRID {
        blend_stress(
            [&mut pxx, &mut pyy, &mut pxy],
            strain,
            rho * tau,
            params.hybrid,
        );
    }
    let omega = if SMAGORINSKY { 1.0 / tau } else { params.omega };
    let keep = 1.0 - omega;
    let rebuild = Rebuild::<FORCED>::new(drho, (jx, jy), (ux, uy), keep, omega, params.force);
    let trace = pxx + pyy;
    // Third-order Hermite coefficients (xxy, xyy): the equilibrium's rho ux^2 uy and
    // rho ux uy^2 plus the kept part of the recursive non-equilibrium ones.
    let xxy = jx * ux * uy + keep * (2.0 * ux * pxy + uy * pxx);
    let xyy = jy * ux * uy + keep * (2.0 * uy * pxy + ux * pyy);
    let rest = rebuild.rest(keep * (-1.5 * trace));
    let (east, west) = rebuild.pair(
        W_AXIS,
        jx,
        ux,
        fx,
        keep * (3.0 * pxx - 1.5 * pyy),
        -4.5 * xyy,
    );
    let (north, south) = rebuild.pair(
        W_AXIS,
        jy,
        uy,
        fy,
        keep * (3.0 * pyy - 1.5 * pxx),
        -4.5 * xxy,
    );
    let diagonal_neq = keep * (3.0 * trace);
    let diagonal_shear = keep * (9.0 * pxy);
    let (north_east, south_west) = rebuild.pair(
        W_DIAGONAL,
        jx + jy,
        ux + uy,
        fx + fy,
        diagonal_neq + diagonal_shear,
        9.0 * (xxy + xyy),
    );
    let (north_west, south_east) = rebuild.pair(
        W_DIAGONAL,
        jy - jx,
        uy - ux,
        fy - fx,
        diagonal_neq - diagonal_shear,
        9.0 * (xxy - xyy),
    );
    (
        [
            rest, east, north, west, south, north_east, north_west, south_west, south_east,
        ],
        [rho, ux, uy],
    )
}

/// Replaces the share `hybrid` of the stress `p` (from the populations) by the viscous stress
/// `-(2/3) rho tau S` of the finite-difference strain rate `S`; `rho_tau` is `rho tau`.
#[inline(always)]
fn blend_stress(p: [&mut f32; 3], strain: [f32; 3], rho_tau: f32, hybrid: f32) {
    let scale = hybrid * (-2.0 / 3.0) * rho_tau;
    for (component, s) in p.into_iter().zip(strain) {
        *component = (1.0 - hybrid) * *component + scale * s;
    }
}

/// The parts of the post-collision deviations `f_eq - w + (1 - omega) f_neq + S` common to
/// all directions.
struct Rebuild<const FORCED: bool> {
    /// `drho - 3/2 rho u^2`: the isotropic part of `(f_eq - w) / w`.
    base: f32,
    /// Guo forcing, odd part: `(3 (1 - omega/2) - 3/2 (1 - omega)) c.F`.
    force_odd: f32,
    /// Guo forcing, even part: `9 (1 - omega/2) (c.u)(c.F) - 3 (1 - omega/2) u.F`.
    force_even: f32,
    force_isotropic: f32,
}

impl<const FORCED: bool> Rebuild<FORCED> {
    /// The common parts for density deviation `drho`, momentum `j = rho u`, velocity `u`,
    /// the kept fraction `1 - omega` of the non-equilibrium part and the force.
    #[inline(always)]
    fn new(
        drho: f32,
        j: (f32, f32),
        u: (f32, f32),
        keep: f32,
        omega: f32,
        force: (f32, f32),
    ) -> Self {
        let base = drho - 1.5 * (j.0 * u.0 + j.1 * u.1);
        if FORCED {
            let source = 1.0 - 0.5 * omega;
            Self {
                base,
                force_odd: 3.0 * source - 1.5 * keep,
                force_even: 9.0 * source,
                force_isotropic: 3.0 * source * (u.0 * force.0 + u.1 * force.1),
            }
        } else {
            Self {
                base,
                force_odd: 0.0,
                force_even: 0.0,
                force_isotropic: 0.0,
            }
        }
    }

    /// The rest direction, with the relaxed non-equilibrium part `neq`.
    #[inline(always)]
    fn rest(&self, neq: f32) -> f32 {
        if FORCED {
            W_REST * (self.base + neq - self.force_isotropic)
        } else {
            W_REST * (self.base + neq)
        }
    }

    /// A direction `c` and its opposite `-c` of weight `w`, with `cj = c.j`, `cu = c.u`,
    /// `cf = c.F`, the relaxed non-equilibrium part `neq` (even in `c`) and the third-order
    /// terms `third` (odd in `c`).
    #[inline(always)]
    fn pair(&self, w: f32, cj: f32, cu: f32, cf: f32, neq: f32, third: f32) -> (f32, f32) {
        let mut even = self.base + 4.5 * cj * cu + neq;
        let mut odd = 3.0 * cj + third;
        if FORCED {
            even += self.force_even * cu * cf - self.force_isotropic;
            odd += self.force_odd * cf;
        }
        (w * (even + odd), w * (even - odd))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{WEIGHTS, collide, collide_hybrid, equilibrium};

    /// A small deterministic generator (xorshift64*) of numbers in [-1, 1).
    struct Noise(u64);

    impl Noise {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
            bits as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    #[test]
    fn a_chunk_s_strain_is_each_cell_s_to_the_bit() {
        let nx = 3 * CHUNK;
        let mut noise = Noise(0x2545_f491_4f6c_dd1d);
        let field = |noise: &mut Noise| -> Vec<f32> {
            (0..3 * nx).map(|_| (0.1 * noise.next()) as f32).collect()
        };
        let (ux, uy) = (field(&mut noise), field(&mut noise));
        let around = Neighbourhood {
            ux: &ux,
            uy: &uy,
            row: nx,
            below: 0,
            above: 2 * nx,
        };
        for x in [1, CHUNK, 2 * CHUNK - 1] {
            let mut strain = [[0.0f32; CHUNK]; 3];
            around.strain_chunk(x, &mut strain);
            for i in 0..CHUNK {
                let cell = around.strain_at(x + i);
                for (component, value) in strain.iter().zip(cell) {
                    assert_eq!(component[i].to_bits(), value.to_bits(), "cell {}", x + i);
                }
            }
        }
    }

    /// Random near-equilibrium cells (deviations from the weights, as stored).
    fn random_chunk(noise: &mut Noise) -> Chunk {
        let mut f: Chunk = [[0.0; CHUNK]; 9];
        for i in 0..CHUNK {
            let (rho, ux, uy) = (
                1.0 + 0.03 * noise.next(),
                0.1 * noise.next(),
                0.1 * noise.next(),
            );
            for (q, direction) in f.iter_mut().enumerate() {
                let neq = 2e-3 * WEIGHTS[q] * noise.next();
                direction[i] = (equilibrium(q, rho, ux, uy) + neq - WEIGHTS[q]) as f32;
            }
        }
        f
    }

    /// Worst relative difference between the `f32` kernel and `collide` (or, with a hybrid
    /// share, `collide_hybrid` on random strain rates) over random cells.
    fn worst_difference(relaxation: Relaxation, force: (f64, f64), hybrid: f64) -> f64 {
        let params = Params::new(relaxation, force, hybrid);
        let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
        let mut worst: f64 = 0.0;
        // 2048 cells, whatever the chunk size.
        for _ in 0..2048 / CHUNK {
            let before = random_chunk(&mut noise);
            let strain: [[f32; CHUNK]; 3] =
                std::array::from_fn(|_| std::array::from_fn(|_| (2e-3 * noise.next()) as f32));
            let mut after: Chunk = [[0.0; CHUNK]; 9];
            let mut moments: ChunkMoments = [[0.0; CHUNK]; 3];
            let fast = with_terms!(collide_chunk, &params);
            fast(
                &before,
                &strain,
                after.each_mut(),
                moments.each_mut(),
                &params,
            );
            for i in 0..CHUNK {
                let f: [f64; 9] = std::array::from_fn(|q| before[q][i] as f64 + WEIGHTS[q]);
                let (post, exact) = if hybrid > 0.0 {
                    let s = std::array::from_fn(|c| strain[c][i] as f64);
                    collide_hybrid(&f, relaxation, force, s, hybrid)
                } else {
                    collide(&f, relaxation, force)
                };
                for q in 0..9 {
                    let fast = after[q][i] as f64 + WEIGHTS[q];
                    worst = worst.max((fast - post[q]).abs() / post[q]);
                }
                worst = worst.max((moments[0][i] as f64 - exact.rho).abs() / exact.rho);
                // Velocities absolutely: they are small, the lattice speed is of order 1.
                for (fast, exact) in [(moments[1][i], exact.ux), (moments[2][i], exact.uy)] {
                    worst = worst.max((fast as f64 - exact).abs());
                }
            }
        }
        worst
    }

    /// The run kernel as dispatched (the widest SIMD the CPU has) gives the same bits as the
    /// baseline chunk collision, over a run that ends in an overlapping chunk and over a run
    /// shorter than a chunk.
    #[test]
    fn the_dispatched_run_kernel_matches_the_baseline_bit_for_bit() {
        let relaxation = Relaxation {
            tau: 0.52,
            smagorinsky: 0.1,
        };
        for (force, len) in [
            ((0.0, 0.0), 3 * CHUNK - 5),
            ((1e-4, -2e-4), 3 * CHUNK - 5),
            ((1e-4, -2e-4), CHUNK - 3),
        ] {
            let params = Params::new(relaxation, force, 0.0);
            let mut noise = Noise(0x2545_f491_4f6c_dd1d);
            let chunks: Vec<Chunk> = (0..3).map(|_| random_chunk(&mut noise)).collect();
            // One row of `nx` cells whose direction q is the chunks' direction q, end to end.
            let x0 = 2;
            let nx = len + 4;
            let mut source = vec![0.0f32; 9 * nx];
            for (q, direction) in source.chunks_mut(nx).enumerate() {
                for (i, value) in direction[x0..x0 + len].iter_mut().enumerate() {
                    *value = chunks[i / CHUNK][q][i % CHUNK];
                }
            }
            let sources = std::array::from_fn(|q| &source[q * nx + x0..]);
            let (mut populations, mut rho, mut ux, mut uy) = (
                vec![0.0; 9 * nx],
                vec![0.0; nx],
                vec![0.0; nx],
                vec![0.0; nx],
            );
            let mut out = RowOut {
                populations: &mut populations,
                rho: &mut rho,
                ux: &mut ux,
                uy: &mut uy,
            };
            let around = Neighbourhood {
                ux: &[],
                uy: &[],
                row: 0,
                below: 0,
                above: 0,
            };
            run_kernel(&params)(&sources, &mut out, x0, len, &params, &around);
            for (c, chunk) in chunks.iter().enumerate() {
                let mut post: Chunk = [[0.0; CHUNK]; 9];
                let mut moments: ChunkMoments = [[0.0; CHUNK]; 3];
                let strain = [[0.0; CHUNK]; 3];
                if params.has_force() {
                    collide_chunk::<true, true, false>(
                        chunk,
                        &strain,
                        post.each_mut(),
                        moments.each_mut(),
                        &params,
                    );
                } else {
                    collide_chunk::<true, false, false>(
                        chunk,
                        &strain,
                        post.each_mut(),
                        moments.each_mut(),
                        &params,
                    );
                }
                for i in 0..CHUNK.min(len.saturating_sub(c * CHUNK)) {
                    let x = x0 + c * CHUNK + i;
                    for (q, direction) in post.iter().enumerate() {
                        assert_eq!(populations[q * nx + x].to_bits(), direction[i].to_bits());
                    }
                    for (field, moment) in [&rho, &ux, &uy].into_iter().zip(&moments) {
                        assert_eq!(field[x].to_bits(), moment[i].to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn the_f32_kernel_agrees_with_the_f64_collision() {
        for smagorinsky in [0.0, 0.1, 0.17] {
            for force in [(0.0, 0.0), (1e-4, -2e-4)] {
                for tau in [0.52, 0.8] {
                    for hybrid in [0.0, 0.05] {
                        let relaxation = Relaxation { tau, smagorinsky };
                        let worst = worst_difference(relaxation, force, hybrid);
                        println!("{relaxation:?} {force:?} hybrid {hybrid}: worst {worst:.2e}");
                        assert!(
                            worst < 1e-6,
                            "{relaxation:?} {force:?} {hybrid}: {worst:.2e}"
                        );
                    }
                }
            }
        }
    }
}
