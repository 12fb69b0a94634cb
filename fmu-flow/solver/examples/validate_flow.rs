//! `cargo xtask validate-flow`: the benchmark cases on finer grids, each printed as ours,
//! reference bounds and error. `validate-flow refinement`, `walls` and `dfg-2d1` run only the
//! refinement cases, the wall-closure comparison and the DFG 2D-1 table.

use std::time::Instant;

use flow_solver::lattice::WallCollision;
use flow_solver::validation::analytic::{
    couette_error, cut_wall_poiseuille_error, poiseuille_error,
};
use flow_solver::validation::moving::{oscillating_cylinder, towed_and_fixed};
use flow_solver::validation::refinement::{pulse_reflection, vortex_crossing};
use flow_solver::validation::{
    DFG_2D1_BOUNDS, DFG_2D2_BOUNDS, DFG_2D3_BOUNDS, PeriodicResult, RefinedSpan,
    SQUARE_RE100_BOUNDS, SquareCylinderResult, channel_relaxation, dfg_2d1, dfg_2d2, dfg_2d3,
    square_cylinder,
};

/// How every DFG case closes the cylinder's wall: the rebuilt wall populations, which hold a
/// cut wall at every tau and converge at second order in drag on the cylinder; the
/// regularized walls that the car and beam use leave the 2D-2 lift about 1 % short at every
/// grid. `validate-flow walls` compares the closures (`docs/validation.md`, "What moves the
/// lift").
const DFG_WALLS: WallCollision = WallCollision::Rebuilt;

/// How far `value` lies outside `(lo, hi)`; 0 inside.
fn outside(value: f64, (lo, hi): (f64, f64)) -> f64 {
    if value < lo {
        value - lo
    } else if value > hi {
        value - hi
    } else {
        0.0
    }
}

fn main() {
    match std::env::args().nth(1).as_deref() {
        None => everything(),
        Some("refinement") => refinement_only(),
        Some("walls") => {
            cut_wall_table();
            wall_closure_table();
        }
        Some("dfg-2d1") => {
            dfg_scaling_note();
            dfg_2d1_table();
        }
        Some(other) => {
            eprintln!(
                "validate-flow: unknown case \"{other}\"; expected none (every case), \
                 refinement, walls or dfg-2d1"
            );
            std::process::exit(2);
        }
    }
}

/// Every case: the analytic flows, the moving bodies, the DFG cases, the square cylinder
/// and the refinement cases.
fn everything() {
    basics_table();
    cut_wall_table();
    moving_body_table();
    dfg_scaling_note();
    dfg_2d1_table();
    let dfg_uniform = dfg_2d2_table();
    dfg_2d2_speed_table(dfg_uniform.map(|(result, _)| result));
    dfg_2d3_table();
    let square_uniform = square_cylinder_table();
    refinement_table(dfg_uniform, square_uniform);
}

/// How the DFG grids scale the lattice speed, and which grid the bounds are judged on.
fn dfg_scaling_note() {
    println!();
    println!(
        "Up to D = 40 each DFG grid halves the lattice inflow speed when it halves the spacing \
         (diffusive scaling), so the Mach number and its compressibility error (about 2.7 % in \
         Cd at a lattice peak inflow of 0.1) vanish with the spacing. At D = 80, 2D-2 and 2D-3 keep \
         D = 40's speed (error about 0.2 %) to halve the cost; 2D-1 halves it once more, as its \
         pressure difference's band (0.3 % wide) is narrower than that error, and runs 50 D/U \
         (at D = 20 that is within 1e-4 of 100 D/U in Cd and 1e-5 in dp). The finest grid is the one the \
         bounds are judged on: D = 80 for every DFG case. Every DFG run closes the \
         cylinder's wall with {DFG_WALLS:?} (`validate-flow walls` compares the closures)."
    );
}

/// DFG 2D-1 at D = 10, 20, 40 and 80.
fn dfg_2d1_table() {
    println!();
    println!("Schaefer & Turek DFG 2D-1 (Re 20, steady):");
    println!(
        "{:>4} {:>6} {:>8}  {:>9} {:>9}  {:>9} {:>9}  {:>9} {:>9}",
        "D", "u_max", "steps", "Cd", "error", "Cl", "error", "dp", "error"
    );
    for (d, u_max, steps) in [
        (10, 0.05, 30_000),
        (20, 0.025, 120_000),
        (40, 0.0125, 480_000),
        (80, 0.00625, 960_000),
    ] {
        let (cd, cl, dp) = dfg_2d1(d, u_max, steps, DFG_WALLS);
        println!(
            "{d:>4} {u_max:>6} {steps:>8}  {cd:>9.4} {:>+9.4}  {cl:>9.5} {:>+9.5}  {dp:>9.5} {:>+9.5}",
            outside(cd, DFG_2D1_BOUNDS[0]),
            outside(cl, DFG_2D1_BOUNDS[1]),
            outside(dp, DFG_2D1_BOUNDS[2])
        );
    }
    println!(
        "reference bounds: Cd 5.57-5.59, Cl 0.0104-0.0110, dp 0.1172-0.1176 (error: distance outside them)"
    );
}

/// The observed order of accuracy of three values on grids refined by 2 each time, and the
/// Richardson extrapolation to zero spacing.
fn observed_order(coarse: f64, medium: f64, fine: f64) -> (f64, f64) {
    let order = ((coarse - medium) / (medium - fine)).ln() / 2f64.ln();
    (order, fine + (fine - medium) / (2f64.powf(order) - 1.0))
}

/// DFG 2D-2 at four resolutions, settled for 70 D/U (the kick's transient has gone: Cd_max
/// and Cl_max within 0.1 % of 100 D/U at D = 20) and recorded for 15 D/U (about 4.5
/// periods), with the observed order of accuracy of Cd_max on the three diffusively scaled
/// grids.
fn dfg_2d2_table() -> Option<(PeriodicResult, f64)> {
    println!();
    println!("Schaefer & Turek DFG 2D-2 (Re 100, periodic):");
    println!(
        "{:>4} {:>6} {:>8}  {:>8} {:>8}  {:>8} {:>8}  {:>8} {:>8}  {:>8} {:>8} {:>7}",
        "D",
        "u_max",
        "steps",
        "Cd_max",
        "error",
        "Cl_max",
        "error",
        "St",
        "error",
        "dp",
        "error",
        "wall s"
    );
    let mut cd_max = Vec::new();
    let mut d40 = None;
    for (d, u_max) in [(10, 0.1), (20, 0.05), (40, 0.025), (80, 0.025)] {
        let (settle, record) = dfg_2d2_steps(d, u_max);
        let began = Instant::now();
        let result = dfg_2d2(d, u_max, settle, record, None, DFG_WALLS);
        cd_max.push(result.cd_max);
        if d == 40 {
            d40 = Some((result, began.elapsed().as_secs_f64()));
        }
        println!(
            "{d:>4} {u_max:>6} {:>8}  {:>8.4} {:>+8.4}  {:>8.4} {:>+8.4}  {:>8.4} {:>+8.4}  {:>8.4} {:>+8.4} {:>7.0}",
            settle + record,
            result.cd_max,
            outside(result.cd_max, DFG_2D2_BOUNDS[0]),
            result.cl_max,
            outside(result.cl_max, DFG_2D2_BOUNDS[1]),
            result.strouhal,
            outside(result.strouhal, DFG_2D2_BOUNDS[2]),
            result.pressure_difference,
            outside(result.pressure_difference, DFG_2D2_BOUNDS[3]),
            began.elapsed().as_secs_f64(),
        );
    }
    println!(
        "reference bounds: Cd_max 3.22-3.24, Cl_max 0.99-1.01, St 0.295-0.305, dp 2.46-2.50 \
         (half a period after the lift maximum)"
    );
    let (order, extrapolated) = observed_order(cd_max[0], cd_max[1], cd_max[2]);
    println!(
        "grid convergence of Cd_max (D = 10, 20, 40): observed order {order:.2}, \
         extrapolated to zero spacing {extrapolated:.4}"
    );
    d40
}

/// DFG 2D-2 at fixed spacing and several lattice inflow speeds: with Re fixed, the speed sets
/// both the Mach number and the relaxation time (tau - 1/2 = 3 nu grows with it), so this
/// separates what the spacing does from what the lattice's time step does. `d40` is the main
/// table's D = 40 run (u_max 0.025), reused rather than run twice.
fn dfg_2d2_speed_table(d40: Option<PeriodicResult>) {
    println!();
    println!("DFG 2D-2 against the lattice inflow speed at fixed spacing (Re 100):");
    println!(
        "{:>4} {:>7} {:>7} {:>6}  {:>8} {:>8} {:>8} {:>8} {:>7}",
        "D", "u_max", "tau", "Mach", "Cd_max", "Cl_max", "Cl_min", "St", "wall s"
    );
    for (d, u_max) in [
        (20, 0.0125),
        (20, 0.025),
        (20, 0.05),
        (20, 0.1),
        (40, 0.025),
        (40, 0.05),
        (40, 0.1),
    ] {
        let began = Instant::now();
        let (result, wall) = match d40 {
            Some(result) if d == 40 && u_max == 0.025 => (result, "above".to_string()),
            _ => {
                let (settle, record) = dfg_2d2_steps(d, u_max);
                let result = dfg_2d2(d, u_max, settle, record, None, DFG_WALLS);
                (result, format!("{:.0}", began.elapsed().as_secs_f64()))
            }
        };
        let tau = channel_relaxation(d, u_max, 100.0).tau;
        println!(
            "{d:>4} {u_max:>7} {tau:>7.4} {:>6.3}  {:>8.4} {:>8.4} {:>8.4} {:>8.4} {wall:>7}",
            u_max * 3f64.sqrt(),
            result.cd_max,
            result.cl_max,
            result.cl_min,
            result.strouhal,
        );
    }
    println!(
        "(Mach: of the peak inflow. At fixed spacing the speed sets both the Mach number and \
         tau; docs/validation.md discusses which of them moves the lift.)"
    );
}

/// The square cylinder at Re 100 through the beam configuration, at two resolutions.
fn square_cylinder_table() -> Option<(SquareCylinderResult, f64)> {
    let mach = 0.1;
    println!();
    println!(
        "Square cylinder, Re 100, beam configuration (6 % blockage), lattice Mach {mach}, \
         60 D/U settling + 60 D/U recorded:"
    );
    println!(
        "{:>6} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "cells", "St", "error", "Cd", "error", "Cl amp", "periods", "wall s"
    );
    let mut twenty = None;
    for cells in [10, 20] {
        let began = Instant::now();
        match square_cylinder(cells, 0, mach, None, 60.0, 60.0) {
            Ok(result) => {
                if cells == 20 {
                    twenty = Some((result, began.elapsed().as_secs_f64()));
                }
                println!(
                    "{cells:>6} {:>8.4} {:>+8.4} {:>8.4} {:>+8.4} {:>8.4} {:>8} {:>8.1}",
                    result.strouhal,
                    outside(result.strouhal, SQUARE_RE100_BOUNDS[0]),
                    result.cd_mean,
                    outside(result.cd_mean, SQUARE_RE100_BOUNDS[1]),
                    result.cl_amplitude,
                    result.periods,
                    began.elapsed().as_secs_f64()
                )
            }
            Err(error) => println!("{cells:>6} failed: {error}"),
        }
    }
    println!("reference bands: St 0.14-0.155, mean Cd 1.45-1.55 (Sohankar 1998, Sharma 2004)");
    twenty
}

/// DFG 2D-3 at four resolutions.
fn dfg_2d3_table() {
    println!();
    println!("Schaefer & Turek DFG 2D-3 (inflow 1.5 sin(pi t / 8), 0-8 s; u_max at the crest):");
    println!(
        "{:>4} {:>6}  {:>8} {:>8}  {:>8} {:>8}",
        "D", "u_max", "Cd_max", "error", "Cl_max", "error"
    );
    for (d, u_max) in [(10, 0.1), (20, 0.05), (40, 0.025), (80, 0.025)] {
        let (cd_max, cl_max) = dfg_2d3(d, u_max, DFG_WALLS);
        println!(
            "{d:>4} {u_max:>6}  {cd_max:>8.4} {:>+8.4}  {cl_max:>8.4} {:>+8.4}",
            outside(cd_max, DFG_2D3_BOUNDS[0]),
            outside(cl_max, DFG_2D3_BOUNDS[1]),
        );
    }
    println!("reference bounds: Cd_max 2.93-2.97, Cl_max 0.47-0.49");
}

/// Couette and Poiseuille flow against their exact profiles.
fn basics_table() {
    println!("Analytic flows (half-way bounce-back walls, tau 0.8):");
    let couette = couette_error();
    println!(
        "  Couette, 16 rows: max error {couette:.2e} of the wall speed (reference: exact linear profile)"
    );
    let errors: Vec<f64> = [8, 16, 32].iter().map(|&r| poiseuille_error(r)).collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!(
        "  Poiseuille, 8 / 16 / 32 rows: L2 errors {:.3e} / {:.3e} / {:.3e}, observed orders {:.2} / {:.2} (reference: 2)",
        errors[0], errors[1], errors[2], orders[0], orders[1]
    );
}

/// Poiseuille flow between bodies cut at fraction q: the error of each wall closure against q
/// and tau, and its order at q 0.9.
fn cut_wall_table() {
    println!(
        "Poiseuille between bodies cut at fraction q, 10 rows, L2 error (reference: exact \
         parabola), interpolated bounce-back with regularized / TRT wall nodes, and rebuilt walls:"
    );
    let taus = [0.505, 0.52, 0.6, 0.8];
    println!(
        "{:>6}  {}",
        "q",
        taus.map(|t| format!("{:>29}", format!("tau {t}")))
            .join(" ")
    );
    for q in [0.1, 0.25, 0.5, 0.75, 0.9] {
        let cells = taus.map(|tau| {
            WALL_CLOSURES
                .map(|walls| format!("{:>9.3e}", cut_wall_poiseuille_error(q, tau, 10, walls)))
                .join(" ")
        });
        println!("{q:>6}  {}", cells.join(" "));
    }
    for walls in [WallCollision::Regularized, WallCollision::Rebuilt] {
        let errors = [10, 20, 40].map(|rows| cut_wall_poiseuille_error(0.9, 0.52, rows, walls));
        println!(
            "  q 0.9, tau 0.52, {walls:?}, 10 / 20 / 40 rows: {:.3e} / {:.3e} / {:.3e}, observed orders {:.2} / {:.2} (reference: 2)",
            errors[0],
            errors[1],
            errors[2],
            (errors[0] / errors[1]).log2(),
            (errors[1] / errors[2]).log2()
        );
    }
}

/// The Galilean check and the oscillating cylinder's added mass.
fn moving_body_table() {
    println!();
    println!("Moving bodies (lattice units):");
    let galilean = towed_and_fixed();
    let difference = (galilean.towed - galilean.fixed) / galilean.fixed;
    println!(
        "  cylinder towed through still fluid vs fixed in the stream: drag {:.5e} vs {:.5e}, \
         difference {:+.2} % (reference: 0, within 2 %); largest single-step kick {:.1} %",
        galilean.towed,
        galilean.fixed,
        100.0 * difference,
        100.0 * galilean.worst_step
    );
    let (coefficient, stokes) = oscillating_cylinder();
    println!(
        "  cylinder oscillating in still fluid: added-mass coefficient {coefficient:.4}, \
         Stokes {stokes:.4} (potential flow 1), error {:+.2} % (within 5 %)",
        100.0 * (coefficient - stokes) / stokes
    );
}

/// The settling (70 D/U) and recorded (15 D/U) steps of DFG 2D-2 with `d` cells per diameter
/// and inflow peak `u_max`.
fn dfg_2d2_steps(d: usize, u_max: f64) -> (usize, usize) {
    let mean = 2.0 / 3.0 * u_max;
    (
        (70.0 * d as f64 / mean) as usize,
        (15.0 * d as f64 / mean) as usize,
    )
}

/// `validate-flow refinement`: the refinement cases and the two uniform runs they are
/// compared with.
fn refinement_only() {
    let (d, u_max) = (40, 0.025);
    let (settle, record) = dfg_2d2_steps(d, u_max);
    let began = Instant::now();
    let dfg = dfg_2d2(d, u_max, settle, record, None, DFG_WALLS);
    let dfg = Some((dfg, began.elapsed().as_secs_f64()));
    let began = Instant::now();
    let square = square_cylinder(20, 0, 0.1, None, 60.0, 60.0)
        .ok()
        .map(|result| (result, began.elapsed().as_secs_f64()));
    refinement_table(dfg, square);
}

/// Every wall closure, for the comparisons below.
const WALL_CLOSURES: [WallCollision; 3] = [
    WallCollision::Regularized,
    WallCollision::Trt,
    WallCollision::Rebuilt,
];

/// `validate-flow walls`: DFG 2D-1 and 2D-2 with each wall closure (`WallCollision`) at the
/// resolutions and speeds where `docs/validation.md` compares them.
fn wall_closure_table() {
    println!();
    println!(
        "DFG 2D-1 (Re 20) with each wall closure (TRT wall nodes: Lambda {:.4}):",
        flow_solver::collision::WALL_MAGIC
    );
    println!(
        "{:>4} {:>7} {:>6}  {:>11} {:>8} {:>8} {:>8}",
        "D", "u_max", "tau", "walls", "Cd", "Cl", "dp"
    );
    for (d, u_max, steps) in [(10, 0.05, 30_000), (20, 0.025, 120_000)] {
        let tau = channel_relaxation(d, u_max, 20.0).tau;
        for walls in WALL_CLOSURES {
            let (cd, cl, dp) = dfg_2d1(d, u_max, steps, walls);
            println!(
                "{d:>4} {u_max:>7} {tau:>6.4}  {:>11} {cd:>8.4} {cl:>8.5} {dp:>8.5}",
                format!("{walls:?}")
            );
        }
    }
    println!("reference bounds: Cd 5.57-5.59, Cl 0.0104-0.0110, dp 0.1172-0.1176");
    println!();
    println!("DFG 2D-2 (Re 100) with each wall closure:");
    println!(
        "{:>4} {:>7} {:>6}  {:>11} {:>8} {:>8} {:>8} {:>7}",
        "D", "u_max", "tau", "walls", "Cd_max", "Cl_max", "St", "dp"
    );
    for (d, u_max) in [(10, 0.1), (20, 0.0125), (20, 0.025), (20, 0.1), (40, 0.025)] {
        let tau = channel_relaxation(d, u_max, 100.0).tau;
        let (settle, record) = dfg_2d2_steps(d, u_max);
        for walls in WALL_CLOSURES {
            let r = dfg_2d2(d, u_max, settle, record, None, walls);
            println!(
                "{d:>4} {u_max:>7} {tau:>6.4}  {:>11} {:>8.4} {:>8.4} {:>8.4} {:>7.4}",
                format!("{walls:?}"),
                r.cd_max,
                r.cl_max,
                r.strouhal,
                r.pressure_difference
            );
        }
    }
    println!("reference bounds: Cd_max 3.22-3.24, Cl_max 0.99-1.01, St 0.295-0.305, dp 2.46-2.50");
}

/// Signed difference of `value` from `reference` in percent.
fn percent(value: f64, reference: f64) -> f64 {
    100.0 * (value - reference) / reference
}

/// The refinement cases: DFG 2D-2 and the square cylinder on refined grids next to the uniform
/// grids of the same fine spacing (the uniform runs of the tables above), a vortex and a sound
/// pulse crossing an interface, and the mass over a long run.
fn refinement_table(
    dfg_uniform: Option<(PeriodicResult, f64)>,
    square_uniform: Option<(SquareCylinderResult, f64)>,
) {
    println!();
    println!("Grid refinement (2:1 levels, Rohde et al. 2006 volumetric coupling):");
    let (d, u_max) = (40, 0.025);
    let (settle, record) = dfg_2d2_steps(d, u_max);
    let span = RefinedSpan { x0: 0.1, x1: 0.7 };
    let began = Instant::now();
    let refined = dfg_2d2(d, u_max, settle, record, Some(span), DFG_WALLS);
    let seconds = began.elapsed().as_secs_f64();
    println!(
        "  DFG 2D-2, D = 40 around the cylinder (x {}-{} m, full height) in a D = 20 channel, \
         against the uniform D = 40 grid (u_max {u_max}):",
        span.x0, span.x1
    );
    println!(
        "  {:>9} {:>8} {:>8} {:>8} {:>8} {:>9} {:>12} {:>7}",
        "grid", "Cd_max", "Cl_max", "St", "dp", "cells", "updates", "wall s"
    );
    let row = |name: &str, r: &PeriodicResult, wall: f64| {
        println!(
            "  {name:>9} {:>8.4} {:>8.4} {:>8.4} {:>8.4} {:>9} {:>12.3e} {wall:>7.0}",
            r.cd_max, r.cl_max, r.strouhal, r.pressure_difference, r.cells, r.updates as f64
        )
    };
    row("refined", &refined, seconds);
    if let Some((uniform, wall)) = dfg_uniform {
        row("uniform", &uniform, wall);
        println!(
            "  {:>9} {:>+7.2}% {:>+7.2}% {:>+7.2}% {:>+7.2}% {:>8.0}% {:>11.0}% {:>6.0}% (refined vs uniform; target: Cd_max, Cl_max, St within 1 %)",
            "change",
            percent(refined.cd_max, uniform.cd_max),
            percent(refined.cl_max, uniform.cl_max),
            percent(refined.strouhal, uniform.strouhal),
            percent(refined.pressure_difference, uniform.pressure_difference),
            100.0 * refined.cells as f64 / uniform.cells as f64,
            100.0 * refined.updates as f64 / uniform.updates as f64,
            100.0 * seconds / wall,
        );
    }
    println!();
    println!(
        "  Square cylinder, Re 100, beam configuration: 10 cells per edge on the base grid, \
         the beam's refined boxes around it (60 D/U settling + 60 D/U recorded):"
    );
    println!(
        "  {:>7} {:>6} {:>8} {:>8} {:>8} {:>8} {:>10}",
        "levels", "cells", "St", "error", "Cd", "error", "s per D/U"
    );
    for levels in [1, 2] {
        let began = Instant::now();
        match square_cylinder(10, levels, 0.1, None, 60.0, 60.0) {
            Ok(result) => println!(
                "  {levels:>7} {:>6} {:>8.4} {:>+8.4} {:>8.4} {:>+8.4} {:>10.3}",
                10 << levels,
                result.strouhal,
                outside(result.strouhal, SQUARE_RE100_BOUNDS[0]),
                result.cd_mean,
                outside(result.cd_mean, SQUARE_RE100_BOUNDS[1]),
                began.elapsed().as_secs_f64() / 120.0
            ),
            Err(error) => println!("  {levels:>7} failed: {error}"),
        }
    }
    if let Some((uniform, wall)) = square_uniform {
        println!(
            "  uniform {:>6} {:>8.4} {:>+8.4} {:>8.4} {:>+8.4} {:>10.3}",
            20,
            uniform.strouhal,
            outside(uniform.strouhal, SQUARE_RE100_BOUNDS[0]),
            uniform.cd_mean,
            outside(uniform.cd_mean, SQUARE_RE100_BOUNDS[1]),
            wall / 120.0
        );
    }
    println!();
    let crossing = vortex_crossing(8.0, 0.5001, 0);
    println!(
        "  Lamb-Oseen vortex (core 8 cells, tau - 1/2 = 1e-4) carried across a refined block: \
         circulation {:+.3} % of the uniform lattice's, shape (rms velocity) differs by {:.2} % \
         (target: both within 2 %)",
        percent(crossing.circulation_refined, crossing.circulation_uniform),
        100.0 * crossing.shape_difference
    );
    let long = vortex_crossing(8.0, 0.5001, 10);
    println!(
        "  mass over a long run ({} root steps, the vortex through the block 11 times): \
         largest relative drift {:.1e} (the uniform lattice's, from f32 round-off alone: {:.1e})",
        long.steps, long.mass_drift, long.mass_drift_uniform
    );
    for width in [4.0, 8.0] {
        println!(
            "  plane sound pulse ({width} cells wide) into a refined block: {:.2} % of it reflected",
            100.0 * pulse_reflection(width, 0.51)
        );
    }
}
