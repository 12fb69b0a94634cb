//! Schaefer & Turek (1996) DFG benchmarks 2D-1 and 2D-2 on coarse grids (D = 10 cells),
//! with bounds wide enough for that grid but tight enough to catch a broken solver;
//! `cargo xtask validate-flow` runs finer grids. 2D-1: channel 2.2 x 0.41, cylinder D = 0.1
//! at (0.2, 0.2), parabolic inflow with U_max = 0.3, nu = 1e-3 (Re 20, steady). Published
//! bounds: Cd 5.57-5.59, Cl 0.0104-0.0110, pressure difference 0.1172-0.1176.
//!
//! Each case runs with both wall closures that matter: the regularized walls that every
//! configuration uses, and the rebuilt walls that `validate-flow` judges the DFG cases with.

use flow_solver::lattice::WallCollision;
use flow_solver::validation::{dfg_2d1, dfg_2d2, dfg_2d3};

const CLOSURES: [WallCollision; 2] = [WallCollision::Regularized, WallCollision::Rebuilt];

#[test]
fn dfg_2d1_on_a_coarse_grid() {
    for walls in CLOSURES {
        let (cd, cl, dp) = dfg_2d1(10, 0.05, 25_000, walls);
        println!(
            "DFG 2D-1, D = 10 cells, {walls:?}: Cd {cd:.4} (5.57-5.59), Cl {cl:.4} (0.0104-0.0110), dp {dp:.4} (0.1172-0.1176)"
        );
        assert!((cd - 5.58).abs() < 0.3, "{walls:?}: Cd {cd}");
        assert!((dp - 0.1174).abs() < 0.01, "{walls:?}: dp {dp}");
        assert!(cl.abs() < 0.05, "{walls:?}: Cl {cl}");
    }
}

/// 2D-2 (Re 100, U_max = 1.5): vortex shedding. Published bounds: Cd_max 3.22-3.24, Cl_max
/// 0.99-1.01, Strouhal 0.295-0.305, pressure difference 2.46-2.50. D = 10 cells resolves the
/// boundary layer with about one cell (what the two closures give there:
/// `docs/validation.md#coarse-dfg-tests`). The bounds catch a solver that stops shedding, sheds
/// at the wrong rate or loses the force scale.
#[test]
fn dfg_2d2_sheds_vortices_on_a_coarse_grid() {
    for walls in CLOSURES {
        dfg_2d2_sheds_on_a_coarse_grid_with(walls);
    }
}

fn dfg_2d2_sheds_on_a_coarse_grid_with(walls: WallCollision) {
    let result = dfg_2d2(10, 0.1, 22_500, 5_300, None, walls);
    println!("DFG 2D-2, D = 10 cells, {walls:?}: {result:?}");
    assert!(
        (result.strouhal - 0.3).abs() < 0.02,
        "{walls:?}: St {}",
        result.strouhal
    );
    assert!(
        (result.cl_max - 1.0).abs() < 0.15,
        "{walls:?}: Cl_max {}",
        result.cl_max
    );
    assert!(
        result.cd_min > 3.0 && result.cd_max < 4.0,
        "{walls:?}: Cd {}-{}",
        result.cd_min,
        result.cd_max
    );
    assert!(
        (result.pressure_difference - 2.48).abs() < 0.35,
        "{walls:?}: dp {}",
        result.pressure_difference
    );
}

/// 2D-3: the inflow rises and falls as 1.5 sin(pi t / 8) m/s over 8 s, the direct test of a
/// time-varying inflow. Published bounds: Cd_max 2.93-2.97, Cl_max 0.47-0.49. D = 10 cells
/// is coarse for them (`docs/validation.md#coarse-dfg-tests`); `cargo xtask validate-flow`
/// runs up to D = 80.
#[test]
fn dfg_2d3_follows_a_time_varying_inflow_on_a_coarse_grid() {
    for walls in CLOSURES {
        let (cd_max, cl_max) = dfg_2d3(10, 0.1, walls);
        println!("DFG 2D-3, D = 10 cells, {walls:?}: Cd_max {cd_max:.4}, Cl_max {cl_max:.4}");
        assert!(cd_max > 2.8 && cd_max < 3.6, "{walls:?}: Cd_max {cd_max}");
        assert!(cl_max > 0.3 && cl_max < 0.6, "{walls:?}: Cl_max {cl_max}");
    }
}
