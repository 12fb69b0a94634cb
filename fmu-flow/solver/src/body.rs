//! Rigid bodies in the flow: their shapes, and where lattice links cross their surfaces.
//!
//! A link from a fluid node along a lattice direction that ends inside a body is cut by the
//! body's surface at a fraction `q` of its length (0 < q <= 1); interpolated bounce-back
//! uses `q` to place the no-slip condition on the true surface rather than half-way between
//! nodes, which keeps curved and moving surfaces second-order accurate.

use serde::{Deserialize, Serialize};

/// A body's outline in lattice units, relative to its reference point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A circle of this radius.
    Circle {
        /// Radius (lattice units).
        radius: f64,
    },
    /// A closed polygon (vertices in order, either orientation; lattice units).
    Polygon {
        /// The vertices.
        vertices: Vec<(f64, f64)>,
    },
}

impl Shape {
    /// Distance from the reference point to the farthest point of the outline (lattice units).
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Circle { radius } => *radius,
            Shape::Polygon { vertices } => vertices
                .iter()
                .map(|&(x, y)| x.hypot(y))
                .fold(0.0, f64::max),
        }
    }
}

impl Shape {
    /// The smallest axis-aligned box `(x_min, x_max, y_min, y_max)` around the outline placed
    /// at `position` and turned counter-clockwise by `angle` (lattice units, rad).
    pub fn extent(&self, position: (f64, f64), angle: f64) -> (f64, f64, f64, f64) {
        match self {
            Shape::Circle { radius } => (
                position.0 - radius,
                position.0 + radius,
                position.1 - radius,
                position.1 + radius,
            ),
            Shape::Polygon { vertices } => {
                let (s, c) = angle.sin_cos();
                vertices.iter().fold(
                    (f64::MAX, f64::MIN, f64::MAX, f64::MIN),
                    |(x0, x1, y0, y1), &(x, y)| {
                        let (px, py) = (position.0 + c * x - s * y, position.1 + s * x + c * y);
                        (x0.min(px), x1.max(px), y0.min(py), y1.max(py))
                    },
                )
            }
        }
    }

    /// Whether `(x, y)`, relative to the reference point and unturned, lies inside.
    pub fn contains_local(&self, (x, y): (f64, f64)) -> bool {
        match self {
            Shape::Circle { radius } => x * x + y * y < radius * radius,
            Shape::Polygon { vertices } => {
                let mut inside = false;
                let n = vertices.len();
                for i in 0..n {
                    let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                    if (a.1 > y) != (b.1 > y) && x < a.0 + (y - a.1) * (b.0 - a.0) / (b.1 - a.1) {
                        inside = !inside;
                    }
                }
                inside
            }
        }
    }

    /// Whether the shape placed at `position` and turned counter-clockwise by `angle`
    /// (lattice units, rad) overlaps the axis-aligned rectangle `(x0, x1, y0, y1)`: an edge of
    /// the outline enters the rectangle, or the rectangle lies inside the shape.
    /// Allocation-free, one pass over the edges.
    pub fn meets_rectangle(
        &self,
        position: (f64, f64),
        angle: f64,
        (x0, x1, y0, y1): (f64, f64, f64, f64),
    ) -> bool {
        let (s, c) = angle.sin_cos();
        let (px, py) = position;
        let corner = (x0 - px, y0 - py);
        if self.contains_local((c * corner.0 + s * corner.1, -s * corner.0 + c * corner.1)) {
            return true;
        }
        match self {
            Shape::Circle { radius } => {
                let nearest = (px.clamp(x0, x1), py.clamp(y0, y1));
                let (dx, dy) = (nearest.0 - px, nearest.1 - py);
                dx * dx + dy * dy < radius * radius
            }
            Shape::Polygon { vertices } => {
                let place = |&(x, y): &(f64, f64)| (px + c * x - s * y, py + s * x + c * y);
                let n = vertices.len();
                (0..n).any(|i| {
                    let (a, b) = (place(&vertices[i]), place(&vertices[(i + 1) % n]));
                    segment_meets_rectangle(a, b, (x0, x1, y0, y1))
                })
            }
        }
    }
}

/// A rigid body: shape, pose and velocity (lattice units; angle in rad, counter-clockwise).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// The outline, in the body frame.
    pub shape: Shape,
    /// Position of the reference point.
    pub position: (f64, f64),
    /// Orientation (rad).
    pub angle: f64,
    /// Velocity of the reference point.
    pub velocity: (f64, f64),
    /// Angular velocity (rad per time step).
    pub angular_velocity: f64,
}

impl Body {
    /// A resting body at `position`.
    pub fn at(shape: Shape, position: (f64, f64)) -> Self {
        Self {
            shape,
            position,
            angle: 0.0,
            velocity: (0.0, 0.0),
            angular_velocity: 0.0,
        }
    }

    fn to_body_frame(&self, point: (f64, f64)) -> (f64, f64) {
        let (dx, dy) = (point.0 - self.position.0, point.1 - self.position.1);
        let (s, c) = self.angle.sin_cos();
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// Whether `point` lies inside the body.
    pub fn contains(&self, point: (f64, f64)) -> bool {
        self.shape.contains_local(self.to_body_frame(point))
    }

    /// The surface velocity at `point` (rigid motion).
    pub fn velocity_at(&self, point: (f64, f64)) -> (f64, f64) {
        let (rx, ry) = (point.0 - self.position.0, point.1 - self.position.1);
        (
            self.velocity.0 - self.angular_velocity * ry,
            self.velocity.1 + self.angular_velocity * rx,
        )
    }

    /// The outline's vertices at the body's pose (lattice units), into `out` (polygons; a
    /// circle leaves it empty).
    pub fn placed_vertices(&self, out: &mut Vec<(f64, f64)>) {
        out.clear();
        if let Shape::Polygon { vertices } = &self.shape {
            let (s, c) = self.angle.sin_cos();
            let (px, py) = self.position;
            out.extend(
                vertices
                    .iter()
                    .map(|&(x, y)| (px + c * x - s * y, py + s * x + c * y)),
            );
        }
    }

    /// Where the segment from `from` (outside) to `to` (inside) first crosses the surface,
    /// as a fraction of its length in (0, 1]: exact for circles and polygons (the nearest
    /// intersection with an edge), by bisection on `contains` (to 2^-40 of a link) should
    /// round-off hide the crossing of a segment that barely enters a corner.
    pub fn crossing(&self, from: (f64, f64), to: (f64, f64)) -> f64 {
        if let Shape::Circle { radius } = self.shape {
            // Exact for a circle: the smaller root of |from + t (to - from) - c| = r.
            let (fx, fy) = (from.0 - self.position.0, from.1 - self.position.1);
            let (dx, dy) = (to.0 - from.0, to.1 - from.1);
            let a = dx * dx + dy * dy;
            let b = 2.0 * (fx * dx + fy * dy);
            let c = fx * fx + fy * fy - radius * radius;
            let discriminant = (b * b - 4.0 * a * c).max(0.0);
            return ((-b - discriminant.sqrt()) / (2.0 * a)).clamp(1e-6, 1.0);
        }
        if let Shape::Polygon { vertices } = &self.shape {
            let (a, b) = (self.to_body_frame(from), self.to_body_frame(to));
            if let Some(t) = first_edge_crossing(vertices, a, b) {
                return t.max(1e-6);
            }
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let point = (
                from.0 + mid * (to.0 - from.0),
                from.1 + mid * (to.1 - from.1),
            );
            if self.contains(point) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi.max(1e-6)
    }
}

/// Whether the segment from `a` to `b` has a point inside the rectangle `(x0, x1, y0, y1)`
/// (Liang-Barsky clipping).
fn segment_meets_rectangle(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> bool {
    let d = (b.0 - a.0, b.1 - a.1);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.0, a.0 - x0),
        (d.0, x1 - a.0),
        (-d.1, a.1 - y0),
        (d.1, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                lo = lo.max(t);
            } else {
                hi = hi.min(t);
            }
        }
    }
    lo <= hi
}

/// The fraction `t` in [0, 1] at which the segment `a + t (b - a)` meets the edge from `p`
/// to `q`, if it does (parallel segments never meet).
pub fn segment_crossing(a: (f64, f64), b: (f64, f64), p: (f64, f64), q: (f64, f64)) -> Option<f64> {
    let d = (b.0 - a.0, b.1 - a.1);
    let e = (q.0 - p.0, q.1 - p.1);
    let denominator = d.0 * e.1 - d.1 * e.0;
    if denominator == 0.0 {
        return None;
    }
    // a + t d = p + s e, solved with cross products.
    let w = (p.0 - a.0, p.1 - a.1);
    let t = (w.0 * e.1 - w.1 * e.0) / denominator;
    let s = (w.0 * d.1 - w.1 * d.0) / denominator;
    ((0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)).then_some(t)
}

/// The smallest fraction `t` in [0, 1] at which the segment `a + t (b - a)` meets an edge of
/// the closed polygon `vertices`, if any.
fn first_edge_crossing(vertices: &[(f64, f64)], a: (f64, f64), b: (f64, f64)) -> Option<f64> {
    let n = vertices.len();
    (0..n)
        .filter_map(|i| segment_crossing(a, b, vertices[i], vertices[(i + 1) % n]))
        .min_by(f64::total_cmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_and_square_contain_and_cross_where_expected() {
        let circle = Body::at(Shape::Circle { radius: 2.0 }, (0.0, 0.0));
        assert!(circle.contains((1.0, 1.0)) && !circle.contains((2.0, 1.0)));
        assert!((circle.crossing((3.0, 0.0), (1.0, 0.0)) - 0.5).abs() < 1e-12);
        let square = Body::at(
            Shape::Polygon {
                vertices: vec![(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
            },
            (5.0, 5.0),
        );
        assert!(square.contains((5.5, 4.5)) && !square.contains((6.5, 5.0)));
        assert!((square.crossing((6.5, 5.0), (5.5, 5.0)) - 0.5).abs() < 1e-15);
        // A diagonal link through the corner region: the first of the two edges it meets.
        let t = square.crossing((6.5, 6.2), (5.5, 5.2));
        assert!((t - 0.5).abs() < 1e-15, "{t}");
        let turned = Body {
            angle: std::f64::consts::FRAC_PI_4,
            ..square
        };
        assert!(
            turned.contains((6.3, 5.0)),
            "a diamond reaches sqrt(2) along x"
        );
    }

    #[test]
    fn shapes_meet_the_rectangles_they_overlap_and_no_others() {
        let diamond = Shape::Polygon {
            vertices: vec![(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)],
        };
        let turned = std::f64::consts::FRAC_PI_4;
        // The diamond reaches 1.414 along x: a box from 1.3 meets it, one from 1.5 does not,
        // nor one in the corner beside its tip that its bounding box covers.
        assert!(diamond.meets_rectangle((0.0, 0.0), turned, (1.3, 3.0, -0.1, 0.1)));
        assert!(!diamond.meets_rectangle((0.0, 0.0), turned, (1.5, 3.0, -0.1, 0.1)));
        assert!(!diamond.meets_rectangle((0.0, 0.0), turned, (0.9, 1.4, 0.9, 1.4)));
        // A rectangle inside the shape meets it although no edge enters it.
        assert!(diamond.meets_rectangle((0.0, 0.0), 0.0, (-0.2, 0.2, -0.2, 0.2)));
        let circle = Shape::Circle { radius: 2.0 };
        assert!(circle.meets_rectangle((0.0, 0.0), 0.0, (1.9, 5.0, -5.0, 5.0)));
        assert!(!circle.meets_rectangle((0.0, 0.0), 0.0, (1.5, 5.0, 1.5, 5.0)));
    }
}
