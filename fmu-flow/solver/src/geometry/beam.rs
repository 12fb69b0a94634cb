//! The study's validation rig: a square beam, 50 mm edge, 540 mm long, on springs that let it
//! move across a 4 m/s wind-tunnel stream (PAPER.md, Table 2).
//!
//! The tunnel's walls are not in the study; the default domain puts them far enough away for a
//! blockage of 6 % (height 16 edges), with 10 edges of free stream ahead and 25 behind for the
//! wake before the outflow's sponge.

use super::{Ceiling, Domain, Floor, Geometry, Part, PartKind, RefinedBox};

/// Edge length of the beam's square section (m).
pub const EDGE: f64 = 0.05;

/// The beam's length (m): the span its 2D loads per metre are multiplied by.
pub const LENGTH: f64 = 0.54;

/// How far the beam must be able to move across the stream either way (m): two edges, more
/// than the 1.5 edges of the quasi-steady galloping amplitude at 4 m/s (docs/study.md).
pub const TRAVEL: f64 = 2.0 * EDGE;

/// The beam's section, centred on the reference point, and its default domain.
pub fn geometry() -> Geometry {
    let half = 0.5 * EDGE;
    Geometry {
        parts: vec![Part {
            name: "beam".into(),
            kind: PartKind::Body,
            pivot: (0.0, 0.0),
            outline: vec![(-half, -half), (half, -half), (half, half), (-half, half)],
        }],
        domain: Domain {
            upstream: 10.0 * EDGE,
            downstream: 25.0 * EDGE,
            below: 8.0 * EDGE,
            above: 8.0 * EDGE,
            floor: Floor::FreeSlip,
            ceiling: Ceiling::FreeSlip,
            outlet_sponge: 0.0,
        },
        reference_length: EDGE,
        span: LENGTH,
        wing: None,
        resolution: EDGE / 20.0,
        // Twice as fine over the beam and its near wake, four times around the beam itself;
        // tall enough for the beam to gallop [`TRAVEL`] either way inside the finest box.
        refinement: vec![
            RefinedBox {
                level: 1,
                x: (-10.0 * EDGE, 3.0 * EDGE),
                z: (-5.0 * EDGE, 5.0 * EDGE),
            },
            RefinedBox {
                level: 2,
                x: (-4.0 * EDGE, 2.0 * EDGE),
                z: (-3.0 * EDGE, 3.0 * EDGE),
            },
        ],
        default_refinement_levels: 0,
        // The plain regularized collision: the beam's figures (docs/study.md) are of it, and
        // the hybrid stress has not been measured on it.
        default_hybrid_share: 0.0,
    }
}
