//! The sponge layer: a sound pulse running into the outlet comes back much weaker with it
//! than without it.

use flow_solver::collision::Relaxation;
use flow_solver::lattice::{Cell, Lattice};
use flow_solver::sponge::Sponge;

const NX: usize = 400;

/// The half amplitude of the pulse as it leaves, and the largest density deviation in
/// columns 200-300 while the wave reflected at the outlet passes
/// (steps 300-420), for a Gaussian pulse (amplitude 1e-2, well above the f32 resolution of
/// the stored density) started at column 300 in a quasi-1D channel
/// (periodic in y) of fluid at rest; the inlet's own reflection arrives only after step 520.
fn reflected_amplitude(sponge: Option<Sponge>) -> (f64, f64) {
    let ny = 4;
    let mut lattice = Lattice::new(
        NX,
        ny,
        Relaxation {
            tau: 0.51,
            smagorinsky: 0.0,
        },
    );
    for y in 0..ny {
        lattice.set_boundary(0, y, Cell::Inlet);
        lattice.set_boundary(NX - 1, y, Cell::Outlet);
        for x in 1..NX - 1 {
            let r = (x as f64 - 300.0) / 6.0;
            lattice.set_equilibrium(x, y, 1.0 + 1e-2 * (-r * r).exp(), 0.0, 0.0);
        }
    }
    lattice.sponge = sponge;
    let deviation = |lattice: &Lattice| {
        (200..300)
            .map(|x| (lattice.moments(x, 1).rho - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let (mut outgoing, mut reflected) = (0.0f64, 0.0f64);
    for step in 1..=420 {
        lattice.step();
        if (60..=120).contains(&step) {
            // The left-running half passes columns 200-300 with the original half amplitude.
            outgoing = outgoing.max(deviation(&lattice));
        }
        if step >= 300 {
            reflected = reflected.max(deviation(&lattice));
        }
    }
    (outgoing, reflected)
}

#[test]
fn the_sponge_absorbs_sound_that_the_outlet_would_reflect() {
    let (outgoing, bare) = reflected_amplitude(None);
    let sponge = Sponge {
        width: 50,
        strength: 0.2,
        inlet_width: 0,
    };
    let (_, absorbed) = reflected_amplitude(Some(sponge));
    println!(
        "pulse half amplitude {outgoing:.3e}; reflected: bare outlet {bare:.3e} ({:.1} %), \
         with sponge {absorbed:.3e} ({:.2} %)",
        100.0 * bare / outgoing,
        100.0 * absorbed / outgoing
    );
    assert!(
        bare > 0.3 * outgoing,
        "the bare outlet reflects ({bare:.3e})"
    );
    assert!(
        absorbed < 0.01 * outgoing,
        "the sponge lets {absorbed:.3e} of {outgoing:.3e} back"
    );
}
