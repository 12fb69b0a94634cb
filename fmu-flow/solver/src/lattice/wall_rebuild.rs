//! The rebuilt wall closure ([`super::WallCollision::Rebuilt`]): the populations that arrive
//! at a fluid node from a body are rebuilt from a velocity and a stress that put the no-slip
//! condition on the true surface, instead of being bounced back.
//!
//! Why: the regularized collision keeps only the density, velocity and stress of a node, so
//! what interpolated bounce-back writes into the unknown populations reaches the flow only
//! through those moments, and its effective wall sits off the surface by an amount that grows
//! with the cut fraction and as tau nears 1/2 (the cut-wall Poiseuille error at 10 rows, tau
//! 0.505, is 3.6e-2 at q = 0.9; `docs/validation.md`). Building those moments directly, as
//! Verschaeve & Mueller (2010) do for curved walls under a regularized operator, removes it.
//!
//! At a node with links, with the populations it pulled this step:
//! - the node's velocity `u_b` is extrapolated along each link from the surface (its velocity,
//!   at distance `q`) and the two fluid nodes behind the node, by the quadratic through the
//!   three (linear when the second node is not fluid), and averaged over the links;
//! - the viscous stress `-(2/3) rho tau S` comes from differences of the velocity across the
//!   node along x and y, using the surface points where a link cuts the axis (the parabola
//!   through three unevenly spaced points), with `tau` the Smagorinsky time of that strain
//!   rate; where an axis neighbour is neither fluid nor cut by a link, the node's own stress
//!   stands in;
//! - the odd third-order part of the non-equilibrium populations, `3 w_i rho (tau - 1/2)
//!   c_a c_b c_k d_k d_b u_a` to second order in the Chapman-Enskog expansion, from the
//!   velocity's second derivatives along the axes (the mixed ones traded through div u = 0).
//!   The collision discards it, but only some of a node's populations are rebuilt, and over
//!   those it adds to the momentum and stress: without it the cut-wall Poiseuille error grew
//!   in proportion to tau - 1/2, to 1.4e-2 to 2.3e-2 at tau 0.8;
//! - each population from a body becomes `f_i^eq(rho, u_b) + stress part + third-order part -
//!   3 w_i c_i . F/2` (the first moment the Guo-forced collision expects), the non-force part
//!   scaled by one factor per body so that the body's nodes together get back exactly the
//!   mass they sent toward its surface (plus a moving surface's displacement; [`BodyMass`]):
//!   no fluid crosses the wall, and a closed box keeps its mass to round-off (2.2e-9 over
//!   2000 steps in `tests/moving.rs`, where interpolated bounce-back drifts by 3.3e-4).
//!
//! A pre-pass of the step ([`rebuild_wall_nodes`]) rebuilds every wall node once, from the
//! populations the nodes pull, and sums the bodies' mass; the collision and the momentum
//! exchange then read the stored result. The known populations are kept: rebuilding the whole
//! node is more accurate in steady flow but lets a wall-normal velocity grow at the wall in
//! the cut-wall Poiseuille flow at q 0.5 and tau 0.52
//! (`docs/validation.md#rebuilt-wall-populations`). The momentum exchange uses the rebuilt
//! populations as the ones that came from the body, so the force is the momentum the fluid
//! received.

use super::source::Source;
use super::{Cell, StepContext, wrap};
use crate::collision::{
    OPPOSITE, VELOCITIES, WEIGHTS, equilibrium, forced_stress, moving_wall_term, stress_part,
    third_order_hermite,
};
use crate::links::{Link, LinkedNode};

/// The axis neighbours by the direction in which a population arrives from them: the node on
/// the +x side sends direction 3 (-x), and so on.
const AXIS_SIDES: [(usize, (i32, i32)); 4] = [(3, (1, 0)), (1, (-1, 0)), (4, (0, 1)), (2, (0, -1))];

/// Where a velocity is known on one side of a node along an axis: the distance (cells) and
/// the velocity there.
type SidePoint = (f64, (f64, f64));

/// One wall node's populations from bodies as the pre-pass built them, before its bodies'
/// mass scales (see [`BodyMass`]).
#[derive(Clone, Copy, Debug)]
pub(super) enum RebuiltNode {
    /// Rebuilt (see the module docs), per incoming direction with a link.
    Rebuilt {
        /// The part the body's mass scale multiplies: the equilibrium, stress and
        /// third-order parts.
        scaled: [f64; 9],
        /// The force's first-moment part, never scaled.
        force: [f64; 9],
    },
    /// No link of the node has a fluid node behind it: the populations it pulled, those
    /// from bodies bounced back, kept as they are.
    BouncedBack([f64; 9]),
}

impl Default for RebuiltNode {
    fn default() -> Self {
        Self::BouncedBack([0.0; 9])
    }
}

impl RebuiltNode {
    /// The population arriving in direction `p` from `link`'s body, whose mass is `mass`.
    #[inline]
    pub(super) fn population(&self, p: usize, link: &Link, mass: &[BodyMass]) -> f64 {
        match self {
            Self::Rebuilt { scaled, force } => {
                mass[link.body as usize].scale() * scaled[p] + force[p]
            }
            Self::BouncedBack(pulled) => pulled[p],
        }
    }

    /// The pulled populations `f` of the node, whose links are `links`, with those from
    /// bodies replaced.
    pub(super) fn close(
        &self,
        links: &[Option<Link>; 9],
        f: &[f64; 9],
        mass: &[BodyMass],
    ) -> [f64; 9] {
        std::array::from_fn(|p| match &links[p] {
            Some(link) => self.population(p, link, mass),
            None => f[p],
        })
    }
}

/// The mass one body exchanges with the fluid in a step, summed over its links: what the
/// wall nodes sent toward it (plus a moving surface's displacement) less what they get back
/// unscaled, and the scaled part of what they get back.
///
/// The rebuilt parts of all the body's links take one common scale, so that the body as a
/// whole neither gains nor loses mass while each node may exchange some with it. A curved
/// surface is a staircase of link midpoints that the tangential flow crosses, so the exact
/// lattice flow does exchange mass through single nodes' links; forcing each node's balance
/// to zero would make the DFG 2D-1 drag converge at order 0.67 instead of 2.15
/// (`docs/validation.md#why-the-balance-is-per-body`).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct BodyMass {
    /// Mass sent toward the body, less the unscaled part of what comes back.
    owed: f64,
    /// The scaled part of what comes back, before the scale.
    rebuilt: f64,
}

impl BodyMass {
    /// The factor on the rebuilt parts that returns exactly the mass owed; 1 for a body
    /// without rebuilt links.
    #[inline]
    fn scale(&self) -> f64 {
        if self.rebuilt > 0.0 {
            self.owed / self.rebuilt
        } else {
            1.0
        }
    }
}

/// The pre-pass of a step under rebuilt walls: rebuilds every wall node of `context` into
/// `nodes` (in the link table's order; in parallel when `parallel`) and sums each of the
/// `bodies` bodies' mass exchange into `mass`. Both buffers are reused from step to step.
pub(super) fn rebuild_wall_nodes(
    context: &StepContext,
    nodes: &mut Vec<RebuiltNode>,
    mass: &mut Vec<BodyMass>,
    bodies: usize,
    parallel: bool,
) {
    use rayon::prelude::*;
    let linked = context.links.nodes();
    nodes.resize(linked.len(), RebuiltNode::default());
    let rebuild = |(out, node): (&mut RebuiltNode, &LinkedNode)| {
        *out = context.rebuild_node(node);
    };
    if parallel {
        nodes
            .par_iter_mut()
            .zip(linked.par_iter())
            .for_each(rebuild);
    } else {
        nodes.iter_mut().zip(linked.iter()).for_each(rebuild);
    }
    mass.clear();
    mass.resize(bodies, BodyMass::default());
    let nx = context.nx;
    for (rebuilt, node) in nodes.iter().zip(linked) {
        let (x, y) = (node.cell % nx, node.cell / nx);
        for (p, link) in node.links.iter().enumerate() {
            let Some(link) = link else { continue };
            let body = &mut mass[link.body as usize];
            body.owed += sent_toward_wall(&context.source, nx, (x, y), p, link);
            match rebuilt {
                RebuiltNode::Rebuilt { scaled, force } => {
                    body.owed -= force[p];
                    body.rebuilt += scaled[p];
                }
                RebuiltNode::BouncedBack(pulled) => body.owed -= pulled[p],
            }
        }
    }
}

/// The mass node `(x, y)` sends toward the body across `link`, whose population arrives in
/// direction `p`: its post-collision population in the opposite direction in `source` (the
/// last step's), plus the moving surface's displacement (lattice units).
#[inline]
fn sent_toward_wall(
    source: &Source,
    nx: usize,
    (x, y): (usize, usize),
    p: usize,
    link: &Link,
) -> f64 {
    let toward_wall = OPPOSITE[p];
    source.at(y, toward_wall * nx + x) as f64
        + WEIGHTS[toward_wall]
        + moving_wall_term(p, link.velocity.0, link.velocity.1)
}

impl StepContext<'_, '_> {
    /// The populations arriving at wall node `node` from bodies, rebuilt (see the module
    /// docs) before the mass scale, or bounced back where no link has a fluid node behind it.
    fn rebuild_node(&self, node: &LinkedNode) -> RebuiltNode {
        let nx = self.nx;
        let (x, y) = (node.cell % nx, node.cell / nx);
        let links = &node.links;
        let (f, force) = self.forced_pull(x, y);
        let Some(velocity) = self.velocity_at_wall_node(x, y, links) else {
            return RebuiltNode::BouncedBack(f);
        };
        let rho = 1.0 + f.iter().zip(WEIGHTS).map(|(f, w)| f - w).sum::<f64>();
        let WallNonEquilibrium { stress, third } = self
            .finite_differences(x, y, links, velocity, rho)
            .unwrap_or_else(|| WallNonEquilibrium {
                stress: forced_stress(&f, force),
                third: (0.0, 0.0),
            });
        let (ux, uy) = velocity;
        let (mut scaled, mut force_part) = ([0.0; 9], [0.0; 9]);
        for i in (1..9).filter(|&i| links[i].is_some()) {
            let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
            let (h_xxy, h_xyy) = third_order_hermite(i);
            scaled[i] = equilibrium(i, rho, ux, uy)
                + stress_part(i, stress)
                + 13.5 * WEIGHTS[i] * (h_xxy * third.0 + h_xyy * third.1);
            force_part[i] = 3.0 * WEIGHTS[i] * (cx * (-0.5 * force.0) + cy * (-0.5 * force.1));
        }
        RebuiltNode::Rebuilt {
            scaled,
            force: force_part,
        }
    }

    /// The velocity of node `(x, y)` extrapolated from the surface along each of its links,
    /// averaged; `None` when no link has a fluid node behind it.
    fn velocity_at_wall_node(
        &self,
        x: usize,
        y: usize,
        links: &[Option<Link>; 9],
    ) -> Option<(f64, f64)> {
        let (nx, ny) = (self.nx, self.ny);
        let (mut sum_x, mut sum_y, mut count) = (0.0, 0.0, 0.0);
        for (p, link) in links.iter().enumerate() {
            let Some(link) = link else { continue };
            let (step_x, step_y) = VELOCITIES[p];
            let (x1, y1) = (wrap(x, step_x, nx), wrap(y, step_y, ny));
            if self.cells[y1 * nx + x1] != Cell::Fluid {
                continue;
            }
            let q = link.fraction;
            let (wall, first) = (link.velocity, self.pulled_velocity(x1, y1));
            let (x2, y2) = (wrap(x1, step_x, nx), wrap(y1, step_y, ny));
            let (ex, ey) = if self.cells[y2 * nx + x2] == Cell::Fluid {
                // Lagrange weights at the node of the points at -q (surface), 1 and 2.
                let second = self.pulled_velocity(x2, y2);
                let (w0, w1, w2) = (
                    2.0 / ((q + 1.0) * (q + 2.0)),
                    2.0 * q / (1.0 + q),
                    -q / (2.0 + q),
                );
                (
                    w0 * wall.0 + w1 * first.0 + w2 * second.0,
                    w0 * wall.1 + w1 * first.1 + w2 * second.1,
                )
            } else {
                (
                    (wall.0 + q * first.0) / (1.0 + q),
                    (wall.1 + q * first.1) / (1.0 + q),
                )
            };
            sum_x += ex;
            sum_y += ey;
            count += 1.0;
        }
        (count > 0.0).then(|| (sum_x / count, sum_y / count))
    }

    /// The non-equilibrium moments at node `(x, y)`, whose velocity is `velocity`, from
    /// differences along x and y over the axis neighbours, or the surface where a link cuts
    /// the axis; `None` when an axis neighbour is neither.
    fn finite_differences(
        &self,
        x: usize,
        y: usize,
        links: &[Option<Link>; 9],
        velocity: (f64, f64),
        rho: f64,
    ) -> Option<WallNonEquilibrium> {
        let (nx, ny) = (self.nx, self.ny);
        let side = |arrive: usize, (step_x, step_y): (i32, i32)| -> Option<SidePoint> {
            if let Some(link) = links[arrive].as_ref() {
                return Some((link.fraction, link.velocity));
            }
            let (sx, sy) = (wrap(x, step_x, nx), wrap(y, step_y, ny));
            (self.cells[sy * nx + sx] == Cell::Fluid).then(|| (1.0, self.pulled_velocity(sx, sy)))
        };
        let [plus_x, minus_x, plus_y, minus_y] =
            AXIS_SIDES.map(|(arrive, step)| side(arrive, step));
        let along_x = Parabola::through(velocity, plus_x?, minus_x?);
        let along_y = Parabola::through(velocity, plus_y?, minus_y?);
        let (sxx, syy) = (along_x.slope.0, along_y.slope.1);
        let sxy = 0.5 * (along_y.slope.0 + along_x.slope.1);
        let tau = self.relaxation.tau
            + 3.0
                * self.relaxation.smagorinsky.powi(2)
                * (2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy)).sqrt();
        let k = -2.0 / 3.0 * rho * tau;
        // The odd third-order moments of the non-equilibrium part, (tau - 1/2) rho times
        // the second derivatives they carry, the mixed ones traded for axis ones through
        // div u = 0.
        let [x_axis, y_axis] = [
            [AXIS_SIDES[0], AXIS_SIDES[1]],
            [AXIS_SIDES[2], AXIS_SIDES[3]],
        ];
        let uxx = self.curvature_along(x, y, links, x_axis, along_x.curvature);
        let uyy = self.curvature_along(x, y, links, y_axis, along_y.curvature);
        let third_scale = (tau - 0.5) * rho * 2.0 / 9.0;
        Some(WallNonEquilibrium {
            stress: [k * sxx, k * syy, k * sxy],
            third: (
                third_scale * (uxx.1 - 2.0 * uyy.1),
                third_scale * (uyy.0 - 2.0 * uxx.0),
            ),
        })
    }

    /// The second derivative of the velocity at node `(x, y)` along the axis whose two sides
    /// are `sides` (as in [`AXIS_SIDES`], plus side first). Where a link cuts the axis on one
    /// side only, it is the parabola's through the surface point and the two fluid nodes on the
    /// other side, which lie at least a cell apart, so that a surface close to the node does
    /// not amplify the noise of the node's own velocity; otherwise `through_node`, the
    /// parabola's through the node.
    fn curvature_along(
        &self,
        x: usize,
        y: usize,
        links: &[Option<Link>; 9],
        [(arrive_plus, step_plus), (arrive_minus, step_minus)]: [(usize, (i32, i32)); 2],
        through_node: (f64, f64),
    ) -> (f64, f64) {
        let (wall, away, sign) = match (&links[arrive_plus], &links[arrive_minus]) {
            (Some(link), None) => (link, step_minus, 1.0),
            (None, Some(link)) => (link, step_plus, -1.0),
            _ => return through_node,
        };
        let (nx, ny) = (self.nx, self.ny);
        let (x1, y1) = (wrap(x, away.0, nx), wrap(y, away.1, ny));
        let (x2, y2) = (wrap(x1, away.0, nx), wrap(y1, away.1, ny));
        if self.cells[y1 * nx + x1] != Cell::Fluid || self.cells[y2 * nx + x2] != Cell::Fluid {
            return through_node;
        }
        let points = [
            (sign * wall.fraction, wall.velocity),
            (-sign, self.pulled_velocity(x1, y1)),
            (-2.0 * sign, self.pulled_velocity(x2, y2)),
        ];
        second_derivative(points)
    }

    /// The velocity of fluid node `(x, y)` from the populations it pulls this step, corrected
    /// for the body force as the collision computes it.
    fn pulled_velocity(&self, x: usize, y: usize) -> (f64, f64) {
        let f = self.pull(x, y);
        let rho = 1.0 + f.iter().zip(WEIGHTS).map(|(f, w)| f - w).sum::<f64>();
        let (mut jx, mut jy) = (0.0, 0.0);
        for (q, f) in f.iter().enumerate().skip(1) {
            jx += VELOCITIES[q].0 as f64 * f;
            jy += VELOCITIES[q].1 as f64 * f;
        }
        (
            (jx + 0.5 * self.force.0) / rho,
            (jy + 0.5 * self.force.1) / rho,
        )
    }
}

/// What the rebuilt populations carry besides the equilibrium and the force's first moment:
/// the viscous stress `[xx, yy, xy]` and the odd third-order Hermite coefficients
/// `(xxy, xyy)` of the non-equilibrium part (lattice units).
struct WallNonEquilibrium {
    stress: [f64; 3],
    third: (f64, f64),
}

/// The velocity along one axis through a node: the parabola through the node's velocity and
/// the velocities at distance `a` on the plus side and `b` on the minus side.
struct Parabola {
    /// First derivative at the node (per cell), of (ux, uy).
    slope: (f64, f64),
    /// Second derivative (per cell squared), of (ux, uy).
    curvature: (f64, f64),
}

impl Parabola {
    fn through(centre: (f64, f64), (a, plus): SidePoint, (b, minus): SidePoint) -> Self {
        let slope =
            |u0: f64, ua: f64, ub: f64| (b * b * (ua - u0) + a * a * (u0 - ub)) / (a * b * (a + b));
        let curvature =
            |u0: f64, ua: f64, ub: f64| 2.0 * (b * (ua - u0) + a * (ub - u0)) / (a * b * (a + b));
        Self {
            slope: (
                slope(centre.0, plus.0, minus.0),
                slope(centre.1, plus.1, minus.1),
            ),
            curvature: (
                curvature(centre.0, plus.0, minus.0),
                curvature(centre.1, plus.1, minus.1),
            ),
        }
    }
}

/// The second derivative of the parabola through three `(position, velocity)` points.
fn second_derivative([(s0, u0), (s1, u1), (s2, u2)]: [SidePoint; 3]) -> (f64, f64) {
    let (w0, w1, w2) = (
        2.0 / ((s0 - s1) * (s0 - s2)),
        2.0 / ((s1 - s0) * (s1 - s2)),
        2.0 / ((s2 - s0) * (s2 - s1)),
    );
    (
        w0 * u0.0 + w1 * u1.0 + w2 * u2.0,
        w0 * u0.1 + w1 * u1.1 + w2 * u2.1,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_uneven_difference_is_exact_for_a_parabola() {
        // u = 1 + 2 s + 3 s^2 at s = 0, 0.3 (surface) and -1: du/ds = 2.
        let u = |s: f64| 1.0 + 2.0 * s + 3.0 * s * s;
        let parabola = Parabola::through(
            (u(0.0), -u(0.0)),
            (0.3, (u(0.3), -u(0.3))),
            (1.0, (u(-1.0), -u(-1.0))),
        );
        assert!(
            (parabola.slope.0 - 2.0).abs() < 1e-12,
            "{:?}",
            parabola.slope
        );
        assert!(
            (parabola.slope.1 + 2.0).abs() < 1e-12,
            "{:?}",
            parabola.slope
        );
        assert!(
            (parabola.curvature.0 - 6.0).abs() < 1e-12,
            "{:?}",
            parabola.curvature
        );
        let points = [0.3, -1.0, -2.0].map(|s| (s, (u(s), 0.0)));
        assert!((second_derivative(points).0 - 6.0).abs() < 1e-12);
    }

    /// The mass each body and each wall node exchanged with the fluid in the step `lattice`
    /// just took from the populations `before`: (per body, largest per node), relative to
    /// the mass the body's nodes sent toward it.
    fn exchanged_mass(lattice: &super::super::Lattice, before: &[f32]) -> (Vec<f64>, f64) {
        let nx = lattice.nx;
        let mut sent = vec![0.0; lattice.bodies.len()];
        let mut net = vec![0.0; lattice.bodies.len()];
        let mut largest_node: f64 = 0.0;
        for (rebuilt, node) in lattice.wall_rebuilds.iter().zip(lattice.links.nodes()) {
            let (x, y) = (node.cell % nx, node.cell / nx);
            let mut node_net = 0.0;
            for (p, link) in node.links.iter().enumerate() {
                let Some(link) = link else { continue };
                let out = sent_toward_wall(&Source::whole(before, 9 * nx), nx, (x, y), p, link);
                let back = rebuilt.population(p, link, &lattice.body_mass);
                sent[link.body as usize] += out;
                net[link.body as usize] += back - out;
                node_net += back - out;
            }
            largest_node = largest_node.max(node_net.abs());
        }
        let total: f64 = sent.iter().sum();
        (
            net.iter()
                .zip(&sent)
                .map(|(net, sent)| net / sent)
                .collect(),
            largest_node / total,
        )
    }

    #[test]
    fn each_body_returns_the_mass_its_nodes_send_while_single_nodes_exchange_some() {
        use crate::validation::moving::{circle, uniform_box};
        let mut lattice = uniform_box(120, 60, (0.05, 0.01));
        lattice.wall_collision = super::super::WallCollision::Rebuilt;
        lattice.add_body(circle(6.3, (30.2, 20.4), (0.0, 0.0)));
        lattice.add_body(circle(4.1, (70.6, 38.3), (0.0, 0.01)));
        for _ in 0..300 {
            lattice.step();
        }
        let before = lattice.population_buffer().to_vec();
        lattice.step();
        let (per_body, largest_node) = exchanged_mass(&lattice, &before);
        println!("per body {per_body:?}, largest node {largest_node:.2e}");
        for (body, net) in per_body.iter().enumerate() {
            assert!(
                net.abs() < 1e-12,
                "body {body} exchanged {net:.2e} of its mass"
            );
        }
        // A node-wise balance would make this zero; the staircase of a curved surface lets
        // the tangential flow through single nodes' links.
        assert!(
            largest_node > 1e-5,
            "largest node exchange {largest_node:.2e}"
        );
    }

    #[test]
    fn axis_sides_arrive_from_their_neighbours() {
        for (arrive, (sx, sy)) in AXIS_SIDES {
            assert_eq!(VELOCITIES[arrive], (-sx, -sy));
            assert_eq!(VELOCITIES[OPPOSITE[arrive]], (sx, sy));
        }
    }
}
