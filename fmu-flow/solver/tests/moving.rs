//! Moving bodies: the moving-wall bounce-back, the refilling of uncovered nodes and the
//! Galilean-invariant momentum exchange, checked against frame changes that must not matter,
//! and the in-line force of an oscillating cylinder against Stokes' added mass.

use flow_solver::lattice::{Lattice, WallCollision};
use flow_solver::refinement::{Grid, Region};
use flow_solver::validation::moving::{
    circle, oscillating_cylinder, run_with_moving_body, towed_and_fixed, uniform_box,
};

#[test]
fn a_body_carried_with_the_stream_feels_no_force() {
    let stream = (0.05, 0.02);
    let mut carried = uniform_box(100, 60, stream);
    carried.add_body(circle(6.0, (30.3, 25.2), stream));
    let forces = run_with_moving_body(&mut carried, 300);
    let worst = forces.iter().map(|f| f.0.hypot(f.1)).fold(0.0, f64::max);

    let mut held = uniform_box(100, 60, stream);
    held.add_body(circle(6.0, (30.3, 25.2), (0.0, 0.0)));
    let drag: f64 = (0..300)
        .map(|_| {
            held.step();
            held.body_loads[0].0.hypot(held.body_loads[0].1)
        })
        .sum::<f64>()
        / 300.0;
    println!("carried body: worst |F| {worst:.3e}; held body: mean |F| {drag:.3e}");
    assert!(
        worst < 1e-3 * drag,
        "a body moving with the stream feels {worst:.3e}, a held one {drag:.3e}"
    );
}

#[test]
fn a_towed_cylinder_feels_the_force_of_the_fixed_one_in_moving_fluid() {
    let result = towed_and_fixed();
    let error = (result.towed - result.fixed).abs() / result.fixed;
    println!(
        "drag: fixed {:.5e}, towed {:.5e}, difference {error:.3e}; worst single step {:.3e}",
        result.fixed, result.towed, result.worst_step
    );
    assert!(
        result.fixed > 0.0,
        "the stream pushes the fixed cylinder downstream"
    );
    // Covering and uncovering nodes makes the force spike at each crossing; keep it bounded.
    assert!(
        result.worst_step < 0.25,
        "node crossings kick the force by {:.3e}",
        result.worst_step
    );
    assert!(error < 0.02, "{result:?}");
}

#[test]
fn a_cylinder_oscillating_in_still_fluid_feels_its_added_mass() {
    let (coefficient, stokes) = oscillating_cylinder();
    let error = (coefficient - stokes).abs() / stokes;
    println!(
        "added-mass coefficient {coefficient:.4} (potential flow 1, Stokes {stokes:.4}), error {error:.3e}"
    );
    assert!(error < 0.05, "k' {coefficient:.4} vs Stokes {stokes:.4}");
}

/// The TRT wall collision (`WallCollision::Trt`) and the rebuilt walls
/// (`WallCollision::Rebuilt`) each reach the nodes next to a body, keep a body carried with
/// the stream force-free, and are inherited by refined blocks.
#[test]
fn wall_closures_keep_a_carried_body_force_free_and_reach_refined_blocks() {
    let stream = (0.05, 0.02);
    let held_drag = |lattice: &mut Lattice| {
        lattice.add_body(circle(6.0, (30.3, 25.2), (0.0, 0.0)));
        for _ in 0..300 {
            lattice.step();
        }
        lattice.body_loads[0].0
    };
    let regularized_drag = held_drag(&mut uniform_box(100, 60, stream));
    for walls in [WallCollision::Trt, WallCollision::Rebuilt] {
        let with = |mut lattice: Lattice| {
            lattice.wall_collision = walls;
            lattice
        };
        let mut carried = with(uniform_box(100, 60, stream));
        carried.add_body(circle(6.0, (30.3, 25.2), stream));
        let forces = run_with_moving_body(&mut carried, 300);
        let worst = forces.iter().map(|f| f.0.hypot(f.1)).fold(0.0, f64::max);
        let drag = held_drag(&mut with(uniform_box(100, 60, stream)));
        println!(
            "{walls:?} walls: carried body worst |F| {worst:.3e}; held body Fx {drag:.5e} (regularized {regularized_drag:.5e})"
        );
        assert!(worst < 1e-3 * drag.abs(), "{walls:?}: {worst:.3e}");
        assert!(
            (drag - regularized_drag).abs() > 1e-4 * regularized_drag.abs(),
            "the {walls:?} walls changed nothing: {drag} {regularized_drag}"
        );
        assert!(
            (drag - regularized_drag).abs() < 0.1 * regularized_drag.abs(),
            "the {walls:?} walls changed the drag too much: {drag} {regularized_drag}"
        );

        let mut grid = Grid::new(with(uniform_box(40, 20, stream)));
        let block = grid
            .refine(
                0,
                Region {
                    x0: 10,
                    x1: 20,
                    y0: 5,
                    y1: 15,
                },
            )
            .unwrap();
        assert_eq!(grid.block(block).lattice.wall_collision, walls);
    }
}

/// The rebuilt walls (`WallCollision::Rebuilt`) give the node back the mass it sent toward
/// the surface, so a closed (periodic) box with a held body in a decaying stream keeps its
/// mass to the round-off of the `f32` populations, where interpolated bounce-back, which
/// conserves mass only for walls half way between nodes, lets it drift.
#[test]
fn rebuilt_walls_keep_the_mass_of_a_closed_box() {
    let drift = |walls: WallCollision| {
        let mut lattice = uniform_box(100, 60, (0.05, 0.02));
        lattice.wall_collision = walls;
        lattice.add_body(circle(6.0, (30.3, 25.2), (0.0, 0.0)));
        let start = lattice.total_mass();
        let mut worst: f64 = 0.0;
        for _ in 0..2000 {
            lattice.step();
            worst = worst.max((lattice.total_mass() / start - 1.0).abs());
        }
        worst
    };
    let [bounced, rebuilt] = [WallCollision::Regularized, WallCollision::Rebuilt].map(drift);
    println!(
        "largest relative mass drift over 2000 steps: bounce-back {bounced:.2e}, rebuilt {rebuilt:.2e}"
    );
    assert!(rebuilt < 1e-6, "rebuilt walls: {rebuilt:.2e}");
}
