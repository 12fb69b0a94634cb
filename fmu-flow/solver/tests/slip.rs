//! Free-slip walls: a uniform stream between them keeps its speed, where no-slip walls
//! would brake it.

use flow_solver::collision::Relaxation;
use flow_solver::lattice::Lattice;

/// Worst deviation from the initial stream (0.05, 0) after 2000 steps in a channel periodic
/// in x, bounded at the top and bottom rows by slip (or no-slip) walls.
fn deviation_after_2000_steps(slip: bool) -> f64 {
    let (nx, ny, speed) = (32, 20, 0.05);
    let mut lattice = Lattice::new(
        nx,
        ny,
        Relaxation {
            tau: 0.6,
            smagorinsky: 0.0,
        },
    );
    for x in 0..nx {
        for y in [0, ny - 1] {
            if slip {
                lattice.set_slip_wall(x, y);
            } else {
                lattice.set_wall(x, y, (0.0, 0.0));
            }
        }
        for y in 1..ny - 1 {
            lattice.set_equilibrium(x, y, 1.0, speed, 0.0);
        }
    }
    for _ in 0..2000 {
        lattice.step();
    }
    (1..ny - 1)
        .flat_map(|y| (0..nx).map(move |x| (x, y)))
        .map(|(x, y)| {
            let m = lattice.moments(x, y);
            (m.ux - speed).hypot(m.uy)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_stream_between_slip_walls_keeps_its_speed() {
    let (slip, no_slip) = (
        deviation_after_2000_steps(true),
        deviation_after_2000_steps(false),
    );
    println!("deviation from the stream after 2000 steps: slip {slip:.3e}, no-slip {no_slip:.3e}");
    assert!(slip < 1e-6, "slip walls brake the stream by {slip:.3e}");
    assert!(no_slip > 1e-2, "no-slip walls brake it by {no_slip:.3e}");
}
