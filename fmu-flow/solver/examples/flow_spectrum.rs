//! `cargo xtask flow-spectrum`: the car's loads in held, developed flow at the study's initial
//! speed (40.31 m/s) on the default grid, sampled every millisecond, for their power spectra;
//! with the frequencies the loads' peaks could come from: the domain's acoustic modes (at the
//! simulation's own sound speed, set by the lattice's Mach scaling) and the body's shedding.
//!
//! Writes `<out>/loads-<wing>deg.csv` (time; drag and lift of body and wing, N/m) and
//! `<out>/facts-<wing>deg.json`.
//!
//! Usage: flow_spectrum <wing angle, degrees> <seconds recorded> <out dir> [height above the
//! CG, m [lattice Mach limit]]: the height moves the top, to tell the domain's vertical modes
//! from the flow's own frequencies; the Mach limit (default the Flow FMU's 0.1) sets the
//! lattice's sound speed, to tell any acoustic mode (which moves with it) from the flow's.

use std::io::Write as _;
use std::time::Instant;

use anyhow::{Context, Result};
use flow_solver::geometry::car::{CarDesign, DEFAULT_RESOLUTION, source_resources};
use flow_solver::kinematics::Kinematics;
use flow_solver::simulation::{FlowSettings, FlowSimulation};
use flow_solver::units::LATTICE_SOUND_SPEED;

const SPEED: f64 = 40.31;
/// Flow time from the uniform start before recording (s), as `flow-grid` develops it.
const WARM_UP: f64 = 1.5;
/// The sampling interval (s): 1 kHz, far above the shedding and the lowest acoustic modes.
const SAMPLE: f64 = 0.001;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: flow_spectrum <wing angle, degrees> <seconds recorded> <out dir> [above, m [Mach limit]]";
    let wing_deg: f64 = args.first().context(usage)?.parse().context(usage)?;
    let seconds: f64 = args.get(1).context(usage)?.parse().context(usage)?;
    let out = std::path::PathBuf::from(args.get(2).context(usage)?);
    std::fs::create_dir_all(&out)?;
    let car = CarDesign::load(&source_resources())?;
    let mut geometry = car.geometry(car.design_cg);
    if let Some(above) = args.get(3) {
        geometry.domain.above = above.parse().context(usage)?;
    }
    let body_height = {
        let z = geometry.parts[0].outline.iter().map(|p| p.1);
        z.clone().fold(f64::MIN, f64::max) - z.fold(f64::MAX, f64::min)
    };
    let domain = geometry.domain;
    let mut settings = FlowSettings::in_air(geometry, DEFAULT_RESOLUTION, 1.0, SPEED);
    if let Some(mach) = args.get(4) {
        settings.mach_limit = mach.parse().context(usage)?;
    }
    let k = Kinematics {
        speed: SPEED,
        wing_angle: wing_deg.to_radians(),
        ..Default::default()
    };
    let began = Instant::now();
    let mut flow = FlowSimulation::new(settings, k, 0.0)?;
    flow.warm_up(&k, WARM_UP)?;
    let scaling = flow.scaling();
    let sound_speed = LATTICE_SOUND_SPEED * scaling.dx / scaling.dt;
    let path = out.join(format!("loads-{wing_deg}deg.csv"));
    let mut csv = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(csv, "time,drag_body,lift_body,drag_wing,lift_wing")?;
    let samples = (seconds / SAMPLE).round() as usize;
    for n in 0..samples {
        flow.advance(&k, n as f64 * SAMPLE, SAMPLE)?;
        let loads = flow.loads();
        writeln!(
            csv,
            "{},{},{},{},{}",
            (n + 1) as f64 * SAMPLE,
            -loads.body.fx,
            loads.body.fz,
            -loads.wing.fx,
            loads.wing.fz
        )?;
    }
    csv.flush()?;
    let facts = serde_json::json!({
        "wing_deg": wing_deg,
        "speed_m_s": SPEED,
        "dx_m": scaling.dx,
        "dt_s": scaling.dt,
        "sound_speed_m_s": sound_speed,
        "domain_length_m": domain.length(),
        "domain_height_m": domain.height(),
        "body_height_m": body_height,
        "sample_s": SAMPLE,
        "warm_up_s": WARM_UP,
        "wall_time_s": began.elapsed().as_secs_f64(),
    });
    std::fs::write(
        out.join(format!("facts-{wing_deg}deg.json")),
        serde_json::to_string_pretty(&facts)? + "\n",
    )?;
    println!(
        "wing {wing_deg} deg: {samples} samples in {:.0} s; sound speed {sound_speed:.1} m/s",
        began.elapsed().as_secs_f64()
    );
    Ok(())
}
