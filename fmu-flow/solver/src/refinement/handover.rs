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

/// One population a ghost cell takes from its parent in explosion.
#[derive(Clone, Copy, Debug)]
struct GhostCopy {
    /// The ghost's population, in the block's buffer.
    target: usize,
    /// The same direction's population of the parent cell the ghost lies in.
    home: usize,
    /// The same direction's population of the parent cell one fine cell further back along
    /// the direction, taken when that cell is fluid; `None` when it lies inside the region.
    behind: Option<(usize, usize)>,
}

/// A block's explosion: every ghost population, for the first and the second substep of
/// the parent's step.
#[derive(Clone, Debug)]
pub(super) struct ExplodePlan {
    substeps: [Vec<GhostCopy>; 2],
    /// The ghost cells, whose moments are refreshed after the copy when the fine lattice
    /// takes central differences of the velocity (its hybrid stress).
    ghosts: Vec<(usize, usize)>,
}

impl ExplodePlan {
    /// The plan of `fine`'s ghost cells in a parent `coarse_nx` cells wide.
    pub(super) fn new(fine: &Block, coarse_nx: usize) -> Self {
        let fine_nx = fine.lattice.nx();
        let substeps = [0, 1].map(|substep: i64| {
            let mut copies = Vec::with_capacity(9 * fine.ghosts.len());
            for &(i, j) in &fine.ghosts {
                let home = fine.parent_cell(i as i64, j as i64);
                for (q, &(cx, cy)) in VELOCITIES.iter().enumerate() {
                    let behind = fine.parent_cell(
                        i as i64 - substep * cx as i64,
                        j as i64 - substep * cy as i64,
                    );
                    let population =
                        |(x, y): (i64, i64)| (y as usize * 9 + q) * coarse_nx + x as usize;
                    // Directions that point out of the block are never streamed from a
                    // ghost: any value does; the home cell's keeps them finite.
                    copies.push(GhostCopy {
                        target: (j * 9 + q) * fine_nx + i,
                        home: population(home),
                        behind: (!fine.region.contains(behind.0, behind.1)).then(|| {
                            (
                                population(behind),
                                behind.1 as usize * coarse_nx + behind.0 as usize,
                            )
                        }),
                    });
                }
            }
            copies
        });
        Self {
            substeps,
            ghosts: fine.ghosts.clone(),
        }
    }

    /// Fills `fine`'s ghost cells from `coarse`'s post-collision populations for the child's
    /// first (`substep` 0) or second (1) step of the parent's step.
    pub(super) fn apply(&self, substep: usize, coarse: &Lattice, fine: &mut Lattice) {
        let (source, cells) = (coarse.population_buffer(), coarse.cell_buffer());
        let target = fine.population_buffer_mut();
        for copy in &self.substeps[substep] {
            let from = match copy.behind {
                Some((population, cell)) if cells[cell] == Cell::Fluid => population,
                _ => copy.home,
            };
            target[copy.target] = source[from];
        }
        if fine.hybrid_share > 0.0 {
            for &(i, j) in &self.ghosts {
                fine.refresh_moments(i, j);
            }
        }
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
