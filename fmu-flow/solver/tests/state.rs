//! A lattice with a body saved with serde (postcard, as the FMU state will be) and restored
//! steps on bit for bit.

use flow_solver::body::{Body, Shape};
use flow_solver::collision::Relaxation;
use flow_solver::lattice::{Cell, Lattice};

fn channel_with_cylinder() -> Lattice {
    let (nx, ny) = (60, 24);
    let mut lattice = Lattice::new(
        nx,
        ny,
        Relaxation {
            tau: 0.6,
            smagorinsky: 0.1,
        },
    );
    for x in 0..nx {
        lattice.set_wall(x, 0, (0.0, 0.0));
        lattice.set_wall(x, ny - 1, (0.0, 0.0));
    }
    for y in 1..ny - 1 {
        lattice.set_boundary(0, y, Cell::Inlet);
        lattice.set_boundary(nx - 1, y, Cell::Outlet);
        lattice.inlet_velocity[y] = (0.05, 0.0);
    }
    lattice.add_body(Body::at(Shape::Circle { radius: 4.0 }, (15.3, 11.7)));
    lattice
}

/// Every velocity and density (f32) and the body's loads (f64), as their bits.
fn bits(lattice: &Lattice) -> Vec<u64> {
    let mut bits: Vec<u64> = lattice
        .ux
        .iter()
        .chain(&lattice.uy)
        .chain(&lattice.rho)
        .map(|v| u64::from(v.to_bits()))
        .collect();
    let (fx, fy, m) = lattice.body_loads[0];
    bits.extend([fx, fy, m].iter().map(|v| v.to_bits()));
    bits
}

#[test]
fn a_restored_lattice_continues_bit_for_bit() {
    let mut lattice = channel_with_cylinder();
    for _ in 0..200 {
        lattice.step();
    }
    let saved = postcard::to_allocvec(&lattice).expect("serializes");
    for _ in 0..100 {
        lattice.step();
    }
    let mut restored: Lattice = postcard::from_bytes(&saved).expect("deserializes");
    for _ in 0..100 {
        restored.step();
    }
    assert_eq!(bits(&restored), bits(&lattice));
    assert!(
        lattice.body_loads[0].0 > 0.0,
        "the flow drags the cylinder downstream"
    );
}
