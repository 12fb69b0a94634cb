//! Refinement interfaces on coarse grids: a vortex carried across a refined block keeps its
//! circulation and shape, mass stays, and a sound pulse is hardly reflected.

use flow_solver::validation::refinement::{pulse_reflection, vortex_crossing};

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
