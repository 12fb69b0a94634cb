//! The configuration's refined boxes as nested blocks, moved with the parts' initial pose, and
//! the shift that puts the reference point on a node of the finest level.

use super::FlowSimulation;
use super::pose::turn_nose_down;
use super::settings::{FlowSettings, SettingsError};
use crate::geometry::RefinedBox;
use crate::kinematics::Kinematics;
use crate::lattice::Cell;
use crate::refinement::{RefinementError, Region};

impl FlowSimulation {
    /// Refines the grid in the geometry's boxes up to `refinement_levels`, coarsest first,
    /// with the boxes moved to the initial pose by [`initial_box_shift`].
    pub(super) fn build_refinement(&mut self) -> Result<(), SettingsError> {
        let levels = self.settings.refinement_levels;
        let mut boxes: Vec<(usize, RefinedBox)> = (self.settings.geometry.refinement.iter())
            .copied()
            .enumerate()
            .filter(|(_, refined)| refined.level >= 1 && refined.level <= levels)
            .collect();
        boxes.sort_by_key(|(_, refined)| refined.level);
        let shift = initial_box_shift(&boxes, &self.placed);
        let floor = -self.settings.geometry.domain.below;
        for (_, refined) in &mut boxes {
            refined.x = (refined.x.0 + shift.0, refined.x.1 + shift.0);
            // A box down to the floor stays down to it.
            let bottom = if refined.z.0 <= floor {
                refined.z.0
            } else {
                refined.z.0 + shift.1
            };
            refined.z = (bottom, refined.z.1 + shift.1);
        }
        for (index, refined) in boxes {
            let fail = |reason: String| SettingsError::Refinement {
                index,
                level: refined.level,
                x: refined.x,
                z: refined.z,
                reason,
            };
            // The corners on the root lattice (x forward is the lattice's -X).
            let low = self.to_lattice((refined.x.1, refined.z.0));
            let high = self.to_lattice((refined.x.0, refined.z.1));
            let parent = (0..self.grid.blocks().len())
                .filter(|&b| self.grid.block(b).depth + 1 == refined.level)
                .find(|&b| {
                    let (l, h) = (self.grid.to_block(b, low), self.grid.to_block(b, high));
                    let lattice = &self.grid.block(b).lattice;
                    let (nx, ny) = (lattice.nx() as f64, lattice.ny() as f64);
                    // Down to the floor: the parent must reach it too.
                    let floor = refined.z.0 <= -self.settings.geometry.domain.below
                        && lattice.cell(lattice.nx() / 2, 0) == Cell::SlipWall;
                    l.0 >= 1.0 && h.0 <= nx - 1.0 && (floor || l.1 >= 1.0) && h.1 <= ny - 1.0
                })
                .ok_or_else(|| {
                    fail(format!(
                        "it lies inside no refined box of level {} (and the domain)",
                        refined.level - 1
                    ))
                })?;
            let (l, h) = (
                self.grid.to_block(parent, low),
                self.grid.to_block(parent, high),
            );
            // The parent cells nearest the box's edges; down to the first row above the floor.
            let region = Region {
                x0: (l.0 + 0.5).round().max(1.0) as usize,
                x1: (h.0 + 0.5).round() as usize,
                y0: (l.1 + 0.5).round().max(1.0) as usize,
                y1: (h.1 + 0.5).round() as usize,
            };
            self.grid
                .refine(parent, region)
                .map_err(|error: RefinementError| fail(error.to_string()))?;
        }
        Ok(())
    }
}

/// How far the refined boxes move (m, x forward and z up) for a simulation that starts at
/// the pose of `initial`: the displacement of the finest box's centre as the body heaves and
/// pitches about the reference point. All boxes move by it together, so they stay nested, and
/// without turning, so they stay aligned with the lattice. A run that starts at another pose
/// (a quasi-steady map point at full heave, say) then keeps the design pose's margins
/// between its parts and the boxes' interfaces; the boxes do not follow the body later.
fn initial_box_shift(boxes: &[(usize, RefinedBox)], initial: &Kinematics) -> (f64, f64) {
    let Some((_, finest)) = boxes.iter().max_by_key(|(_, refined)| refined.level) else {
        return (0.0, 0.0);
    };
    let centre = (
        0.5 * (finest.x.0 + finest.x.1),
        0.5 * (finest.z.0 + finest.z.1),
    );
    let moved = turn_nose_down(centre, initial.pitch);
    (moved.0 - centre.0, moved.1 + initial.heave - centre.1)
}

/// How far (root cells, along x) the reference point moves so that it sits on a node of the
/// finest refinement level in use, as it sits on a node of a uniform grid: a refined block's
/// nodes lie a quarter of its parent's spacing off the parent's nodes (cell-centred
/// refinement), so at depth `n` the nodes lie `1/2^(n+1)` root cells off. The inlet is many
/// cells upstream, so the shift changes nothing physical, but the results of a coarse grid
/// depend on where the nodes fall on a sharp-edged part (the beam's drag by 5 % at 20 cells
/// per edge), and the shift keeps a refined grid's results next to the uniform grid's of the
/// same fine spacing.
pub(super) fn finest_node_shift(settings: &FlowSettings) -> f64 {
    let deepest = (settings.geometry.refinement.iter())
        .map(|refined| refined.level)
        .filter(|&level| level <= settings.refinement_levels)
        .max()
        .unwrap_or(0);
    if deepest == 0 {
        0.0
    } else {
        0.5 / (1u64 << deepest) as f64
    }
}
