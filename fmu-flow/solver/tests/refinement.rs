//! Refinement interfaces on coarse grids: a vortex carried across a refined block keeps its
//! circulation and shape, mass stays, a sound pulse is hardly reflected, and a shear flow
//! enters a block without an odd-even pattern along its edges.

use flow_solver::validation::refinement::{edge_checkerboard, pulse_reflection, vortex_crossing};

#[test]
fn a_vortex_crosses_a_refined_block_unchanged() {
    // Core radius 4 cells, near-inviscid (tau - 1/2 = 1e-3).
    let crossing = vortex_crossing(4.0, 0.501, 0);
    println!("{crossing:?}");
    let change = crossing.circulation_refined / crossing.circulation_uniform - 1.0;
    assert!(change.abs() < 0.02, "circulation changed by {change:+.2e}");
    assert!(
        crossing.shape_difference < 0.02,
        "shape differs by {:.2e}",
        crossing.shape_difference
    );
    assert!(
        crossing.mass_drift < 1e-6,
        "mass drift {:.1e}",
        crossing.mass_drift
    );
}

#[test]
fn a_sound_pulse_passes_into_a_refined_block_with_little_reflection() {
    let reflected = pulse_reflection(4.0, 0.51);
    println!("reflected {reflected:.2e} of the pulse");
    assert!(reflected < 0.01, "reflected {reflected:.2e} of the pulse");
}

#[test]
fn a_shear_flow_enters_a_refined_block_without_a_checkerboard() {
    // Air-like viscosity: tau - 1/2 = 1e-4. Handing the parent's populations over as they
    // stand gave 1.3e-3 of the shear's amplitude (2026-12-25), with their linear part along
    // the edge 4.5e-5.
    let left = edge_checkerboard(0.5 + 1e-4);
    println!("checkerboard near the edge: {left:.2e} of the shear's amplitude");
    assert!(left < 2e-4, "checkerboard near the edge: {left:.2e}");
}
