//! `cargo xtask flow-grid`: the car's loads at the study's initial speed (40.31 m/s), wing at
//! 0 and 50 degrees, at three grid spacings, with the change between them; and the 2D drag
//! area at the design state, which sets the default effective width (`car.json`).
//!
//! Each run develops the flow from uniform for `WARM_UP` s and averages the loads over the
//! next `AVERAGE` s, per metre of span. Usage: flow_grid [resolutions in m...]
//! (default 0.07, 0.05 and the car's default grid, 0.035).

use std::time::Instant;

use fmu_flow::geometry::car::{CarDesign, DEFAULT_RESOLUTION, source_resources};
use fmu_flow::kinematics::Kinematics;
use fmu_flow::simulation::{FlowSettings, FlowSimulation, PartLoads};

const SPEED: f64 = 40.31;
/// The air density of [`FlowSettings::in_air`] (kg/m^3), for the dynamic pressure.
const DENSITY: f64 = 1.225;
/// Flow time from the uniform start before averaging (s): 15 car lengths of air.
const WARM_UP: f64 = 1.5;
/// Flow time averaged (s): 10 car lengths of air.
const AVERAGE: f64 = 1.0;
const STEP: f64 = 0.005;

struct Run {
    resolution: f64,
    wing_deg: f64,
    cells: usize,
    seconds: f64,
    loads: PartLoads,
}

fn run(car: &CarDesign, resolution: f64, wing_deg: f64) -> anyhow::Result<Run> {
    let settings = FlowSettings::in_air(car.geometry(car.design_cg), resolution, 1.0, SPEED);
    let k = Kinematics {
        speed: SPEED,
        wing_angle: wing_deg.to_radians(),
        ..Default::default()
    };
    let began = Instant::now();
    let mut flow = FlowSimulation::new(settings, k, 0.0)?;
    flow.warm_up(&k, WARM_UP)?;
    let steps = (AVERAGE / STEP).round() as usize;
    let mut sum = PartLoads::default();
    for n in 0..steps {
        flow.advance(&k, n as f64 * STEP, STEP)?;
        let loads = flow.loads();
        for (total, part) in [(&mut sum.body, loads.body), (&mut sum.wing, loads.wing)] {
            total.fx += part.fx / steps as f64;
            total.fz += part.fz / steps as f64;
            total.my += part.my / steps as f64;
        }
    }
    let lattice = flow.lattice();
    Ok(Run {
        resolution,
        wing_deg,
        cells: lattice.nx() * lattice.ny(),
        seconds: began.elapsed().as_secs_f64(),
        loads: sum,
    })
}

fn change(new: f64, old: f64) -> String {
    format!("{:+.1}%", 100.0 * (new - old) / old.abs())
}

fn main() -> anyhow::Result<()> {
    let mut resolutions: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse::<f64>())
        .collect::<Result<_, _>>()?;
    if resolutions.is_empty() {
        resolutions = vec![0.07, 0.05, DEFAULT_RESOLUTION];
    }
    let car = CarDesign::load(&source_resources())?;
    let q = 0.5 * DENSITY * SPEED * SPEED;
    println!(
        "car at {SPEED} m/s, per metre of span: drag = -Fx, downforce = -Fz (N/m); {WARM_UP} s developing, {AVERAGE} s averaged"
    );
    println!(
        "{:>7} {:>5} {:>9} {:>8} {:>10} {:>14} {:>10} {:>14} {:>10}",
        "dx (m)",
        "wing",
        "cells",
        "wall (s)",
        "drag body",
        "downforce body",
        "drag wing",
        "downforce wing",
        "D'/q (m)"
    );
    for wing_deg in [0.0, 50.0] {
        let mut previous: Option<Run> = None;
        for &dx in &resolutions {
            let r = run(&car, dx, wing_deg)?;
            let (b, w) = (r.loads.body, r.loads.wing);
            let drag_area = -(b.fx + w.fx) / q;
            println!(
                "{:>7.4} {:>4.0}° {:>9} {:>8.1} {:>10.1} {:>14.1} {:>10.1} {:>14.1} {:>10.4}",
                r.resolution, r.wing_deg, r.cells, r.seconds, -b.fx, -b.fz, -w.fx, -w.fz, drag_area
            );
            if let Some(p) = &previous {
                let (pb, pw) = (p.loads.body, p.loads.wing);
                // Of the figures as printed: drag and downforce.
                println!(
                    "{:>42} {:>10} {:>14} {:>10} {:>14}",
                    "change from the coarser grid:",
                    change(-b.fx, -pb.fx),
                    change(-b.fz, -pb.fz),
                    change(-w.fx, -pw.fx),
                    change(-w.fz, -pw.fz)
                );
            }
            if wing_deg == 0.0 && dx == DEFAULT_RESOLUTION {
                println!(
                    "  design state on the default grid: D'/q = {drag_area:.4} m; the reference car's drag area {:.4} m^2 over it gives an effective width of {:.3} m",
                    car.drag_area,
                    car.drag_area / drag_area
                );
            }
            previous = Some(r);
        }
    }
    Ok(())
}
