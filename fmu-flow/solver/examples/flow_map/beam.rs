//! The beam's map: the square section held still at the angles of attack of
//! [`BEAM_MAP_ANGLES_DEG`] (or `--angles`), turned nose-down in the tunnel's 4 m/s stream with
//! its turbulence (`--turbulence`, default the study's 4 %, at the beam's 50 mm scale), on the
//! beam's default grid unless `--resolution` says otherwise. Each angle develops from uniform
//! flow for `--develop` s (default 1) and averages over `--average` s (default 8) in blocks of
//! `--block` s (default 0.5, about six shedding periods), whose spread gives each mean's
//! standard error. Prints Cy and Cx next to Parkinson & Smith's Cy and the slope at 0, and
//! writes the map to `fmu-flow/resources/maps/beam-quasi-steady.json` or `--out`.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use flow_solver::geometry::beam::{self, EDGE};
use flow_solver::geometry::car::source_resources;
use flow_solver::quasi_steady::map_path;
use flow_solver::quasi_steady::section::{
    BEAM_MAP_ANGLES_DEG, SLOPE_FIT_DEG, SectionMap, measure_angle,
};
use flow_solver::simulation::FlowSettings;
use flow_solver::validation::galloping::PARKINSON_SMITH_SQUARE;

use crate::common::{option, text};

/// The options this map takes.
pub const OPTIONS: [&str; 7] = [
    "--resolution",
    "--develop",
    "--average",
    "--block",
    "--turbulence",
    "--angles",
    "--out",
];

/// The tunnel speed (m/s).
const SPEED: f64 = 4.0;
/// The communication step the loads are averaged at (s): the rig's coupling step.
const STEP: f64 = 0.0025;

/// The angles (degrees) of `--angles`, a comma-separated list, or the map's own.
fn angles(args: &[String]) -> Result<Vec<f64>> {
    let Some(list) = text(args, "--angles")? else {
        return Ok(BEAM_MAP_ANGLES_DEG.to_vec());
    };
    let angles = list
        .split(',')
        .map(|a| {
            a.trim()
                .parse::<f64>()
                .with_context(|| format!("--angles {list}: {a} is not a number"))
        })
        .collect::<Result<Vec<f64>>>()?;
    let increasing = angles.windows(2).all(|w| w[1] > w[0]);
    if angles.first() != Some(&0.0) || !increasing || angles.iter().any(|a| *a >= 90.0) {
        bail!("--angles {list}: must start at 0 and increase, below 90 degrees");
    }
    Ok(angles)
}

/// Measures the beam's map with the options `args` and writes it.
pub fn build(args: &[String]) -> Result<()> {
    let geometry = beam::geometry();
    let resolution = option(args, "--resolution", geometry.resolution, false)?;
    let develop = option(args, "--develop", 1.0, true)?;
    let average = option(args, "--average", 8.0, false)?;
    let block = option(args, "--block", 0.5, false)?;
    let intensity = option(args, "--turbulence", 0.04, true)?;
    let degrees = angles(args)?;
    let file = match text(args, "--out")? {
        Some(out) => PathBuf::from(out),
        None => map_path(&source_resources(), "beam"),
    };
    let blocks = ((average / block).round() as usize).max(2);
    println!(
        "square {EDGE} m at {SPEED} m/s, {resolution} m grid, inflow turbulence {intensity} at a {EDGE} m scale; {develop} s developing, {blocks} blocks of {block} s averaged per angle"
    );
    println!(
        "{:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "alpha", "wall (s)", "Cx", "+- (se)", "Cy", "+- (se)", "P&S Cy"
    );
    let mut map = SectionMap {
        configuration: "beam".into(),
        resolution,
        depth: geometry.reference_length,
        speed: SPEED,
        turbulence_intensity: intensity,
        turbulence_length: EDGE,
        develop_time: develop,
        average_time: blocks as f64 * block,
        block_time: block,
        angle: Vec::new(),
        points: Vec::new(),
    };
    let began = Instant::now();
    for deg in degrees {
        let alpha = deg.to_radians();
        let mut settings = FlowSettings::in_air(geometry.clone(), resolution, beam::LENGTH, SPEED);
        settings.turbulence = (intensity, EDGE);
        let started = Instant::now();
        let point = measure_angle(settings, SPEED, alpha, develop, (blocks, block), STEP)?;
        println!(
            "{deg:>5.1}° {:>9.1} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
            started.elapsed().as_secs_f64(),
            point.along,
            point.along_error,
            point.lateral,
            point.lateral_error,
            PARKINSON_SMITH_SQUARE.lateral_force_coefficient(alpha.tan())
        );
        map.angle.push(alpha);
        map.points.push(point);
    }
    if let Some((slope, error)) = map.slope_at_zero() {
        println!(
            "dCy/dalpha at 0 (Cy = a tan + b tan^3 fitted over 0 to {SLOPE_FIT_DEG} degrees): {slope:.3} +- {error:.3} (1 se) per rad; Parkinson & Smith (smooth flow): {}",
            PARKINSON_SMITH_SQUARE.slope_at_zero()
        );
    }
    map.save(&file)?;
    println!(
        "wrote {} ({:.0} s)",
        file.display(),
        began.elapsed().as_secs_f64()
    );
    Ok(())
}
