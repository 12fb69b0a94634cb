//! The car's flow through the study's whole emergency stop on the default grid, driven by the
//! prescribed input history of [`flow_solver::prescribed_stop`] (the wing swinging to 50
//! degrees, the body diving): the flow stays finite, the held flow's drag is flow-grid's, the
//! air brake adds drag, the stop's drag follows the dynamic pressure with the held flows' drag
//! areas, and the loads jump from one communication step to the next no more than the
//! developed flow at full speed already does with the wing held at 0 or 50 degrees. Nodes that
//! the moving parts cover and uncover would show as jumps on top of those.

use flow_solver::geometry::car::{CarDesign, DEFAULT_RESOLUTION, source_resources};
use flow_solver::kinematics::Kinematics;
use flow_solver::prescribed_stop::{SPEED, STEP, prescribed_stop};
use flow_solver::simulation::{FlowSettings, FlowSimulation, PartLoads};

/// How much larger a jump in the stop may be than the largest of the held flows.
const ALLOWANCE: f64 = 1.5;
/// The 2D drag area D'/q (m) of the developed flow on this grid at the study's speed with the
/// wing at 0: `cargo xtask flow-grid`'s 3 s mean (`docs/study.md#grid`).
const FLOW_GRID_DRAG_AREA: f64 = 1.138;
/// How far the drag areas here may lie from the references: flow-grid's 0.5 s means scatter
/// by about 5 % and its grids by 4-8 %, and the held flow here is a 1 s mean after a shorter
/// development; a wrong force scale or sign lies far outside.
const TOLERANCE: f64 = 0.3;
const NAMES: [&str; 4] = ["Fx", "Fz", "Fx_wing", "Fz_wing"];

fn picked(loads: &PartLoads) -> [f64; 4] {
    let total = loads.total();
    [total.fx, total.fz, loads.wing.fx, loads.wing.fz]
}

/// The largest step-to-step change of each picked load (N/m).
fn largest_jumps(history: &[[f64; 4]]) -> [f64; 4] {
    let mut largest = [0.0f64; 4];
    for pair in history.windows(2) {
        for (i, worst) in largest.iter_mut().enumerate() {
            *worst = worst.max((pair[1][i] - pair[0][i]).abs());
        }
    }
    largest
}

/// Runs `duration` s of communication steps at the held inputs `k`, from the flow's time.
fn held(flow: &mut FlowSimulation, k: &Kinematics, duration: f64) -> Vec<[f64; 4]> {
    let start = flow.time();
    (0..(duration / STEP).round() as usize)
        .map(|n| {
            flow.advance(k, start + n as f64 * STEP, STEP).unwrap();
            picked(&flow.loads())
        })
        .collect()
}

#[test]
fn a_whole_stop_with_the_wing_swinging_stays_finite_without_load_spikes() {
    let car = CarDesign::load(&source_resources()).expect("the shipped car loads");
    let settings =
        FlowSettings::in_air(car.geometry(car.design_cg), DEFAULT_RESOLUTION, 1.0, SPEED);
    // The developed flow with the wing at 50 degrees, held.
    let air_brake = Kinematics {
        wing_angle: 50f64.to_radians(),
        ..prescribed_stop(0.0, STEP)
    };
    let density = settings.density;
    let full_speed_q = 0.5 * density * SPEED * SPEED;
    let mean_drag_area = |history: &[[f64; 4]]| {
        -history.iter().map(|loads| loads[0]).sum::<f64>() / (history.len() as f64 * full_speed_q)
    };
    let mut flow = FlowSimulation::new(settings.clone(), air_brake, 0.0).unwrap();
    flow.warm_up(&air_brake, 0.7).unwrap();
    let history = held(&mut flow, &air_brake, 1.0);
    let (held_air_brake, air_brake_area) = (largest_jumps(&history), mean_drag_area(&history));
    // The stop, from the developed flow with the wing at 0 degrees held for a second.
    let start = prescribed_stop(0.0, STEP);
    let mut flow = FlowSimulation::new(settings, start, 0.0).unwrap();
    flow.warm_up(&start, 1.0).unwrap();
    let history = held(&mut flow, &start, 1.0);
    let (held_zero, zero_area) = (largest_jumps(&history), mean_drag_area(&history));
    let began = flow.time();
    let mut stop = Vec::new();
    // The stop's drag impulse (N s/m) without the Froude-Krylov force of the decelerating
    // frame (-rho A a per metre, forward while braking), and the time integral of q (Pa s).
    let displaced = density * car.profile_area();
    let (mut drag_impulse, mut q_integral) = (0.0, 0.0);
    for n in 0.. {
        let t = n as f64 * STEP;
        let k = prescribed_stop(t, STEP);
        flow.advance(&k, began + t, STEP).unwrap();
        let loads = picked(&flow.loads());
        assert!(loads.iter().all(|l| l.is_finite()), "t = {t} s: {loads:?}");
        drag_impulse += (-loads[0] - displaced * k.accel) * STEP;
        q_integral += 0.5 * density * k.speed * k.speed * STEP;
        stop.push(loads);
        if k.speed == 0.0 {
            break;
        }
    }
    let stop_area = drag_impulse / q_integral;
    let in_stop = largest_jumps(&stop);
    println!(
        "a {:.2} s stop, {} communication steps: largest step-to-step jumps (N/m), stop / held at 0 deg / held at 50 deg:",
        stop.len() as f64 * STEP,
        stop.len()
    );
    for (i, name) in NAMES.iter().enumerate() {
        println!(
            "  {name:>8}: {:8.1} / {:8.1} / {:8.1}",
            in_stop[i], held_zero[i], held_air_brake[i]
        );
    }
    println!(
        "drag area D'/q (m): held at 0 deg {zero_area:.3} (flow-grid: {FLOW_GRID_DRAG_AREA}), at 50 deg {air_brake_area:.3}; the stop's drag impulse over the integral of q {stop_area:.3}"
    );
    assert!(
        (zero_area / FLOW_GRID_DRAG_AREA - 1.0).abs() <= TOLERANCE,
        "held at 0 degrees: D'/q {zero_area:.3} m, more than {TOLERANCE} off flow-grid's {FLOW_GRID_DRAG_AREA}"
    );
    // The air brake's own drag: past stall the wing drags like an inclined plate, a drag
    // coefficient on the chord near 1 (Hoerner 1965, ch. 3); a tenth of that is the floor. The
    // held air brake has developed for only 0.7 s, so flow-grid's developed mean is no
    // reference for it.
    let chord = car.wing_chord();
    assert!(
        air_brake_area - zero_area > 0.1 * chord,
        "the air brake adds {:.3} m of drag area, less than 0.1 c = {:.3} m",
        air_brake_area - zero_area,
        0.1 * chord
    );
    let range = (
        (1.0 - TOLERANCE) * zero_area,
        (1.0 + TOLERANCE) * air_brake_area,
    );
    assert!(
        (range.0..=range.1).contains(&stop_area),
        "the stop's drag follows q with D'/q {stop_area:.3} m, outside the held flows' {range:?}"
    );
    for (i, name) in NAMES.iter().enumerate() {
        let bound = ALLOWANCE * held_zero[i].max(held_air_brake[i]);
        assert!(
            in_stop[i] <= bound,
            "{name} jumps by {:.1} N/m in the stop, more than {ALLOWANCE} x the held flows' {:.1}",
            in_stop[i],
            bound / ALLOWANCE
        );
    }
}
