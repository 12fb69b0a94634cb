//! The parts on the grid: the block each part lives on, whether a part fits in its block at a
//! pose (clear of outer walls, refinement interfaces and the blocks refined inside it), and
//! moving the parts as the kinematics change.

use super::FlowSimulation;
use super::error::FlowError;
use crate::body::{Body, Shape};
use crate::kinematics::Kinematics;
use crate::lattice::Cell;

/// Cells a part keeps from a refinement interface (its block's cells, from the ghost ring):
/// two of the parent's, so the two fine layers under the parent's coupled ring, whose
/// populations coalesce into it, stay fluid.
const INTERFACE_MARGIN: f64 = 4.0;

/// Cells a part keeps from the lattice's outer rows and columns.
const EDGE_MARGIN: f64 = 2.0;

/// How far (cells of the parent) a part keeps outside a block refined in its own block,
/// measured from the centres of the region's edge cells: one whole cell beyond the region,
/// the ring of parent cells that feeds the block's ghost cells, stays clear of the part.
const RING_CLEARANCE: f64 = 1.5;

impl FlowSimulation {
    /// The finest block part `index` fits in at the pose of `k`, if any.
    pub(super) fn home_block(&self, index: usize, k: &Kinematics) -> Option<usize> {
        (0..self.grid.blocks().len())
            .filter(|&block| {
                let body = self.lattice_body(index, block, k);
                self.fits(block, &body.shape, body.position, body.angle)
            })
            .max_by_key(|&block| self.grid.block(block).depth)
    }

    /// Whether `shape` placed at `position` and turned by `angle` (cells of `block`) keeps
    /// [`EDGE_MARGIN`] cells from the block's outer walls and [`INTERFACE_MARGIN`] from its
    /// refinement interfaces, and stays clear of the blocks refined inside it.
    pub(super) fn fits(
        &self,
        block: usize,
        shape: &Shape,
        position: (f64, f64),
        angle: f64,
    ) -> bool {
        let (x0, x1, y0, y1) = shape.extent(position, angle);
        let lattice = &self.grid.block(block).lattice;
        let (nx, ny) = (lattice.nx(), lattice.ny());
        // A side is an interface where the block's ring is fed by its parent.
        let margin = |x: usize, y: usize| {
            if lattice.cell(x, y) == Cell::Coupled {
                INTERFACE_MARGIN
            } else {
                EDGE_MARGIN
            }
        };
        let (nxf, nyf) = (nx as f64, ny as f64);
        let inside = x0 >= margin(0, ny / 2)
            && x1 <= nxf - 1.0 - margin(nx - 1, ny / 2)
            && y0 >= margin(nx / 2, 0)
            && y1 <= nyf - 1.0 - margin(nx / 2, ny - 1);
        let clear = || {
            self.grid.children(block).iter().all(|&child| {
                // The child's region with its ring of parent cells and the margin.
                let r = self.grid.block(child).region;
                let m = RING_CLEARANCE;
                let rectangle = (
                    r.x0 as f64 - m,
                    r.x1 as f64 - 1.0 + m,
                    r.y0 as f64 - m,
                    r.y1 as f64 - 1.0 + m,
                );
                let apart =
                    x1 < rectangle.0 || x0 > rectangle.1 || y1 < rectangle.2 || y0 > rectangle.3;
                apart || !shape.meets_rectangle(position, angle, rectangle)
            })
        };
        inside && clear()
    }

    /// Part `index` as a body of block `block` for the kinematics `k` (builds its outline:
    /// for placing the parts at the start).
    pub(super) fn lattice_body(&self, index: usize, block: usize, k: &Kinematics) -> Body {
        let s = self.block_scaling(block);
        let vertices = self.settings.geometry.parts[index]
            .outline
            .iter()
            .map(|&(x, z)| (-s.length(x), s.length(z)))
            .collect();
        let pose = self.lattice_pose(index, block, k);
        Body {
            shape: Shape::Polygon { vertices },
            position: pose.position,
            angle: pose.angle,
            velocity: pose.velocity,
            angular_velocity: pose.angular_velocity,
        }
    }

    /// Moves every part to its pose for `k`, if it changed.
    pub(super) fn place_parts(&mut self, k: &Kinematics) -> Result<(), FlowError> {
        let moved = k.heave != self.placed.heave
            || k.pitch != self.placed.pitch
            || k.wing_angle != self.placed.wing_angle
            || k.heave_rate != self.placed.heave_rate
            || k.pitch_rate != self.placed.pitch_rate
            || k.wing_rate != self.placed.wing_rate;
        if !moved {
            return Ok(());
        }
        self.check_reach(k)?;
        for index in 0..self.settings.geometry.parts.len() {
            let (block, number) = self.part_bodies[index];
            let pose = self.lattice_pose(index, block, k);
            let lattice = self.grid.lattice_mut(block);
            let body = &lattice.bodies[number];
            let unchanged = body.position == pose.position
                && body.angle == pose.angle
                && body.velocity == pose.velocity
                && body.angular_velocity == pose.angular_velocity;
            if unchanged {
                // The body holds still while only the wing turns.
                continue;
            }
            lattice.move_body(
                number,
                pose.position,
                pose.angle,
                pose.velocity,
                pose.angular_velocity,
            );
        }
        self.placed = *k;
        Ok(())
    }

    /// Fails when a part would leave its block at the pose of `k`: the check every step
    /// makes before it moves the parts, for a caller that wants to know in advance whether a
    /// pose is within this grid's reach.
    pub fn check_reach(&self, k: &Kinematics) -> Result<(), FlowError> {
        for index in 0..self.settings.geometry.parts.len() {
            let (block, number) = self.part_bodies[index];
            let pose = self.lattice_pose(index, block, k);
            let shape = &self.grid.block(block).lattice.bodies[number].shape;
            if !self.fits(block, shape, pose.position, pose.angle) {
                return Err(FlowError::LeftDomain {
                    part: self.settings.geometry.parts[index].name.clone(),
                    time: self.time(),
                });
            }
        }
        Ok(())
    }
}
