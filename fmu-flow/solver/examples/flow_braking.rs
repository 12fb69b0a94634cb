//! `cargo xtask flow-braking`: the car's flow through a whole emergency stop with a
//! prescribed speed history (no Vehicle FMU): speed 40.31 m/s braked at up to 0.95 g after a
//! 0.5 s brake ramp, the body diving (heave and pitch), the wing swinging 50 degrees into the
//! air-brake position at 5.82 rad/s, after a warm-up of 1 s at the initial speed (the
//! study started from a developed flow). It reports the wall time, whether the flow stayed
//! finite, and the largest step-to-step jumps of the loads next to their typical jump (a
//! spike from nodes the moving parts uncover would stand out), and writes the loads to
//! `out/flow-braking/loads.csv`.
//!
//! Usage: flow_braking [resolution m] [duration s] [refinement levels] (defaults: the car's
//! default grid and refinement, 6 s).

use std::io::Write;
use std::time::Instant;

use flow_solver::geometry::car::{DEFAULT_REFINEMENT_LEVELS, DEFAULT_RESOLUTION};
use flow_solver::kinematics::Kinematics;
use flow_solver::prescribed_stop::{SPEED, STEP, car_settings, prescribed_stop};
use flow_solver::simulation::{FlowSettings, FlowSimulation};

/// Flow developed at the initial speed before the stop, as the Flow FMU's warm-up (s).
const WARM_UP: f64 = 1.0;

/// The prescribed kinematics at `t` s into the stop.
fn kinematics(t: f64) -> Kinematics {
    prescribed_stop(t, STEP)
}

fn main() -> anyhow::Result<()> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>())
        .collect::<Result<_, _>>()?;
    let resolution = args.first().copied().unwrap_or(DEFAULT_RESOLUTION);
    let duration = args.get(1).copied().unwrap_or(6.0);
    let levels = args
        .get(2)
        .map_or(DEFAULT_REFINEMENT_LEVELS, |&levels| levels as u32);
    let settings = FlowSettings {
        refinement_levels: levels,
        ..car_settings(resolution)?
    };
    let began = Instant::now();
    let mut flow = FlowSimulation::new(settings, kinematics(0.0), 0.0)?;
    let (nx, ny) = (flow.lattice().nx(), flow.lattice().ny());
    println!(
        "car braking from {SPEED} m/s, grid {resolution} m ({nx} x {ny} cells), lattice step {:.3e} s, {duration} s of flow",
        flow.scaling().dt
    );
    let grid = flow.grid();
    if levels > 0 {
        for (index, block) in grid.blocks().iter().enumerate().skip(1) {
            println!(
                "  refined block {index}: level {}, {} m, {} x {} cells",
                block.depth,
                resolution / (1u64 << block.depth) as f64,
                block.lattice.nx(),
                block.lattice.ny()
            );
        }
        println!(
            "  {} cells in all, {} cell updates per base step; body on level {}, wing on level {}",
            grid.cell_count(),
            grid.updates_per_step(),
            grid.block(flow.part_body(0).0).depth,
            grid.block(flow.part_body(1).0).depth
        );
    }
    flow.warm_up(&kinematics(0.0), WARM_UP)?;
    let warmed = began.elapsed().as_secs_f64();
    println!("warm-up of {WARM_UP} s at {SPEED} m/s: {warmed:.1} s wall time");
    std::fs::create_dir_all("out/flow-braking")?;
    let mut csv = std::io::BufWriter::new(std::fs::File::create("out/flow-braking/loads.csv")?);
    writeln!(
        csv,
        "time,speed,wing_angle,Fx,Fz,My,Fx_body,Fz_body,Fx_wing,Fz_wing"
    )?;
    let steps = (duration / STEP).round() as usize;
    let mut history = Vec::with_capacity(steps);
    for n in 0..steps {
        let t = n as f64 * STEP;
        let k = kinematics(t);
        if let Err(error) = flow.advance(&k, t, STEP) {
            println!("stopped at t = {t:.3} s: {error}");
            break;
        }
        let l = flow.loads();
        let total = l.total();
        writeln!(
            csv,
            "{:.3},{:.4},{:.4},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3}",
            t + STEP,
            k.speed,
            k.wing_angle,
            total.fx,
            total.fz,
            total.my,
            l.body.fx,
            l.body.fz,
            l.wing.fx,
            l.wing.fz
        )?;
        history.push((total.fx, total.fz, l.wing.fx, l.wing.fz));
        if k.speed == 0.0 {
            break;
        }
    }
    let seconds = began.elapsed().as_secs_f64() - warmed;
    println!(
        "the stop: {} communication steps in {seconds:.1} s wall time ({:.2} s per second of flow)",
        history.len(),
        seconds / (history.len() as f64 * STEP)
    );
    let names = ["Fx", "Fz", "Fx_wing", "Fz_wing"];
    for (i, name) in names.iter().enumerate() {
        let pick = |h: &(f64, f64, f64, f64)| [h.0, h.1, h.2, h.3][i];
        let mut jumps: Vec<f64> = history
            .windows(2)
            .map(|w| (pick(&w[1]) - pick(&w[0])).abs())
            .collect();
        jumps.sort_by(f64::total_cmp);
        if jumps.is_empty() {
            continue;
        }
        let (median, largest) = (jumps[jumps.len() / 2], jumps[jumps.len() - 1]);
        let range = history.iter().map(pick).fold(f64::MIN, f64::max)
            - history.iter().map(pick).fold(f64::MAX, f64::min);
        println!(
            "{name:>8}: range {range:9.1} N, largest step-to-step jump {largest:8.1} N ({:.1} x the median jump {median:.1} N)",
            largest / median.max(1e-12)
        );
    }
    println!("loads written to out/flow-braking/loads.csv");
    Ok(())
}
