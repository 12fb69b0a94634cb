//! The level coupling's copies as flat index lists, computed once per block.
//!
//! Explosion and coalescence hand the same populations across an interface every step: which
//! parent cell a ghost lies in, which fine cells leave toward which coarse neighbour, and
//! whether a cell lies inside the refined region depend only on the region and the lattices'
//! sizes, fixed when the block is refined. Only the kinds of the cells read (whether a coarse
//! cell is fluid, whether the next fine cell collides) can change as bodies move, so those
//! stay checks at the time of the copy. A plan holds each copy's buffer indices, so a step's
//! coupling is gathers and scatters without the coordinate arithmetic; it makes the same
//! choices in the same order as the per-cell formulation it replaced (commit 4fdd36c), so the
//! results are the same bits.

use super::{Block, Pass};
use crate::collision::{Moments, VELOCITIES};
use crate::lattice::{Cell, Lattice};

/// Copies per piece of a plan that rayon's threads share: a large block's ring takes nine per
/// ghost cell every step, on one thread 9 % of the refined benchmark's samples while the
/// other waited (docs/performance.md); a small block's stay on one thread.
const PARALLEL_COPIES: usize = 2048;

/// One population a ghost cell takes from its parent in explosion.
#[derive(Clone, Copy, Debug)]
struct GhostCopy {
    /// The ghost's population, in the block's buffer.
    target: usize,
    /// The same direction's population of the parent cell the ghost lies in, and its slope
    /// along the block's edge.
    home: (usize, Option<Slope>),
    /// The same direction's population of the parent cell one fine cell further back along
    /// the direction (its cell, and its slope), taken when that cell is fluid; `None` when it
    /// lies inside the region.
    behind: Option<(usize, usize, Option<Slope>)>,
}

/// The linear part of a parent population along the block's edge at a fine cell: `weight`
/// times the difference of the same population in the parent's two neighbours along the
/// edge, used when both are fluid.
///
/// Why: a ghost cell that takes its parent's population as it stands sees the coarse field as
/// steps of two fine cells along the edge, an odd-even pattern wherever the flow varies along
/// it; at air's viscosity the fine block carries that pattern inward. The slope's weight is
/// +-1/8 (the fine cell's centre a quarter of a parent cell from the parent's, times the half
/// of a central difference), and the two fine cells a parent population feeds lie on either
/// side of its centre, so their slopes cancel and the mass handed over stays as it was.
#[derive(Clone, Copy, Debug)]
struct Slope {
    /// The population of the neighbour ahead along the edge, and that neighbour's cell.
    ahead: (usize, usize),
    /// The same behind.
    back: (usize, usize),
    /// +-1/8.
    weight: f32,
}

/// A block's explosion: every ghost population, for the first and the second substep of
/// the parent's step.
#[derive(Clone, Debug)]
pub(super) struct ExplodePlan {
    substeps: [Vec<GhostCopy>; 2],
}

impl ExplodePlan {
    /// The plan of `fine`'s ghost cells in a parent of `coarse_nx` x `coarse_ny` cells.
    pub(super) fn new(fine: &Block, (coarse_nx, coarse_ny): (usize, usize)) -> Self {
        let (fine_nx, fine_ny) = (fine.lattice.nx(), fine.lattice.ny());
        let substeps = [0, 1].map(|substep: i64| {
            let mut copies = Vec::with_capacity(9 * fine.ghosts.len());
            for &(i, j) in &fine.ghosts {
                // The edge's direction (none at a corner).
                let (side, end) = (i == 0 || i + 1 == fine_nx, j == 0 || j + 1 == fine_ny);
                let along = match (side, end) {
                    (true, false) => Some((0, 1)),
                    (false, true) => Some((1, 0)),
                    _ => None,
                };
                for (q, &(cx, cy)) in VELOCITIES.iter().enumerate() {
                    let population =
                        |(x, y): (i64, i64)| (y as usize * 9 + q) * coarse_nx + x as usize;
                    let cell = |(x, y): (i64, i64)| y as usize * coarse_nx + x as usize;
                    // The parent of fine cell (a, b) and its population's slope there.
                    let source = |(a, b): (i64, i64)| {
                        let parent = fine.parent_cell(a, b);
                        let inside = |(x, y): (i64, i64)| {
                            (0..coarse_nx as i64).contains(&x) && (0..coarse_ny as i64).contains(&y)
                        };
                        let slope = along.and_then(|(tx, ty)| {
                            // Fine cell `s` is the parent's lower child when `s - 1` is even.
                            let s = if tx == 1 { a } else { b };
                            let weight = if (s - 1).rem_euclid(2) == 0 {
                                -0.125
                            } else {
                                0.125
                            };
                            let ahead = (parent.0 + tx, parent.1 + ty);
                            let back = (parent.0 - tx, parent.1 - ty);
                            (inside(ahead) && inside(back)).then(|| Slope {
                                ahead: (population(ahead), cell(ahead)),
                                back: (population(back), cell(back)),
                                weight,
                            })
                        });
                        (parent, slope)
                    };
                    let (home, home_slope) = source((i as i64, j as i64));
                    let (behind, behind_slope) = source((
                        i as i64 - substep * cx as i64,
                        j as i64 - substep * cy as i64,
                    ));
                    // Directions that point out of the block are never streamed from a
                    // ghost: any value does; the home cell's keeps them finite.
                    copies.push(GhostCopy {
                        target: (j * 9 + q) * fine_nx + i,
                        home: (population(home), home_slope),
                        behind: (!fine.region.contains(behind.0, behind.1))
                            .then(|| (population(behind), cell(behind), behind_slope)),
                    });
                }
            }
            // In the order of their targets, so that a plan splits into pieces that write
            // disjoint parts of the block's buffer; each target is written once.
            copies.sort_by_key(|copy| copy.target);
            debug_assert!(
                copies
                    .windows(2)
                    .all(|pair| pair[0].target < pair[1].target)
            );
            copies
        });
        Self { substeps }
    }

    /// Fills `fine`'s ghost cells from `coarse`'s post-collision populations for the child's
    /// first (`substep` 0) or second (1) step of the parent's step.
    pub(super) fn apply(&self, substep: usize, coarse: &Lattice, fine: &mut Lattice) {
        let (source, cells) = (coarse.population_buffer(), coarse.cell_buffer());
        fill_ghosts(
            &self.substeps[substep],
            source,
            cells,
            fine.population_buffer_mut(),
            0,
        );
    }
}

/// Carries out `copies` (in the order of their targets) from the parent's populations
/// `source` and cells `cells` into `target`, the block's buffer from index `first` on; in
/// pieces on rayon's threads when there are many.
fn fill_ghosts(
    copies: &[GhostCopy],
    source: &[f32],
    cells: &[Cell],
    target: &mut [f32],
    first: usize,
) {
    if copies.len() >= 2 * PARALLEL_COPIES {
        let middle = copies.len() / 2;
        let split = copies[middle].target - first;
        let (low, high) = target.split_at_mut(split);
        rayon::join(
            || fill_ghosts(&copies[..middle], source, cells, low, first),
            || fill_ghosts(&copies[middle..], source, cells, high, first + split),
        );
        return;
    }
    for copy in copies {
        let (from, slope) = match copy.behind {
            Some((population, cell, slope)) if cells[cell] == Cell::Fluid => (population, slope),
            _ => copy.home,
        };
        let linear = match slope {
            Some(s) if cells[s.ahead.1] == Cell::Fluid && cells[s.back.1] == Cell::Fluid => {
                s.weight * (source[s.ahead.0] - source[s.back.0])
            }
            _ => 0.0,
        };
        target[copy.target - first] = source[from] + linear;
    }
}

/// One fine cell's share of a coupled coarse population in coalescence.
#[derive(Clone, Copy, Debug)]
struct FineShare {
    /// The population leaving in the child's first step: the fine cell's own.
    first: usize,
    /// The population leaving in the second step: the next fine cell's along the direction.
    second: usize,
    /// The next fine cell, which sends the population out in the second step when it is
    /// fluid (it collides it first).
    next_cell: usize,
}

/// One coupled coarse population that coalescence builds.
#[derive(Clone, Copy, Debug)]
struct CoarseBuild {
    /// The coarse population, in the parent's buffer.
    target: usize,
    /// The coarse cell the population streams into: it is read when that cell is fluid.
    into: usize,
    /// When `into` is a slip wall (the road), the cell beside it, which reads what the wall
    /// mirrors; `None` when it lies inside the region.
    beside: Option<usize>,
    /// The four fine cells of the coarse cell, in the order their parts are summed.
    shares: [FineShare; 4],
}

/// One coupled coarse cell's mean density and velocity over its four fine cells.
#[derive(Clone, Copy, Debug)]
struct CoarseMean {
    /// The coarse cell, in the parent's coordinates.
    cell: (usize, usize),
    /// Its fine cells, in the order they are averaged.
    children: [(usize, usize); 4],
}

/// A block's coalescence: every coupled coarse population it builds, and the means.
#[derive(Clone, Debug)]
pub(super) struct CoalescePlan {
    builds: Vec<CoarseBuild>,
    means: Vec<CoarseMean>,
}

/// The four fine cells of a coarse cell, in the order coalescence sums them.
const QUARTERS: [(usize, usize); 4] = [(0, 0), (1, 0), (0, 1), (1, 1)];

impl CoalescePlan {
    /// The plan of the parent cells that `fine` feeds, in a parent `coarse_nx` cells wide.
    pub(super) fn new(fine: &Block, coarse_nx: usize) -> Self {
        let fine_nx = fine.lattice.nx();
        let mut builds = Vec::new();
        let mut means = Vec::with_capacity(fine.feeds.len());
        for &(x, y) in &fine.feeds {
            for (q, &(cx, cy)) in VELOCITIES.iter().enumerate().skip(1) {
                let into = (x as i64 + cx as i64, y as i64 + cy as i64);
                if fine.region.contains(into.0, into.1) {
                    continue;
                }
                let shares = QUARTERS.map(|(a, b)| {
                    let (i, j) = fine.child_cell(x, y, a, b);
                    let next = (
                        (i as i64 + cx as i64) as usize,
                        (j as i64 + cy as i64) as usize,
                    );
                    FineShare {
                        first: (j * 9 + q) * fine_nx + i,
                        second: (next.1 * 9 + q) * fine_nx + next.0,
                        next_cell: next.1 * fine_nx + next.0,
                    }
                });
                builds.push(CoarseBuild {
                    target: (y * 9 + q) * coarse_nx + x,
                    into: into.1 as usize * coarse_nx + into.0 as usize,
                    beside: (!fine.region.contains(into.0, y as i64))
                        .then(|| y * coarse_nx + into.0 as usize),
                    shares,
                });
            }
            means.push(CoarseMean {
                cell: (x, y),
                children: QUARTERS.map(|(a, b)| fine.child_cell(x, y, a, b)),
            });
        }
        Self { builds, means }
    }

    /// Builds `coarse`'s coupled cells from the fine populations that leave the block: the
    /// part leaving in the child's first step from the populations before it, the rest (and
    /// the mean) after it.
    pub(super) fn apply(&self, pass: Pass, coarse: &mut Lattice, fine: &Lattice) {
        let (fine_populations, fine_cells) = (fine.population_buffer(), fine.cell_buffer());
        for build in &self.builds {
            let cells = coarse.cell_buffer();
            let read = match cells[build.into] {
                Cell::Fluid => true,
                // A slip wall (the road) mirrors what reaches it into the fluid cell beside
                // the target, which reads it from this cell.
                Cell::SlipWall => build
                    .beside
                    .is_some_and(|beside| cells[beside] == Cell::Fluid),
                _ => false,
            };
            if !read {
                continue;
            }
            let mut sum = 0.0f64;
            for share in &build.shares {
                // Leaves in the first step unless the next fine cell is fluid, which collides
                // it and sends it out in the second.
                let leaves_second = fine_cells[share.next_cell] == Cell::Fluid;
                match (pass, leaves_second) {
                    (Pass::BeforeFirstStep, false) => sum += fine_populations[share.first] as f64,
                    (Pass::AfterFirstStep, true) => sum += fine_populations[share.second] as f64,
                    _ => {}
                }
            }
            let populations = coarse.population_buffer_mut();
            let value = match pass {
                Pass::BeforeFirstStep => 0.25 * sum,
                Pass::AfterFirstStep => populations[build.target] as f64 + 0.25 * sum,
            };
            populations[build.target] = value as f32;
        }
        if pass == Pass::AfterFirstStep {
            for mean in &self.means {
                let mut sum = Moments::default();
                for &(i, j) in &mean.children {
                    let m = fine.moments(i, j);
                    sum.rho += 0.25 * m.rho;
                    sum.ux += 0.25 * m.ux;
                    sum.uy += 0.25 * m.uy;
                }
                coarse.set_moments(mean.cell.0, mean.cell.1, sum);
            }
        }
    }
}
