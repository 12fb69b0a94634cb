//! `cargo xtask flow-checkerboard`: how much odd-even (checkerboard) pattern the car's held,
//! developed flow carries, per refinement block and by distance from the block's interface and
//! from the bodies.
//!
//! The measure is the velocity filtered by the 3 x 3 stencil `[1 -2 1]/4 x [1 -2 1]/4` on a
//! block's own cells ([`flow_solver::validation::checkerboard::filtered_velocity`]): the
//! amplitude of a pattern `(-1)^(i + j)`, and nothing of a field linear in x or in y. Only
//! cells whose nine neighbours are all fluid are filtered.
//! Reported: the rms of the filtered speed over the sampled snapshots, in m/s, for bands of
//! distance (in the block's cells) from its coupled ring and from solid cells.
//!
//! Usage: flow_checkerboard <wing angle, degrees> <warm-up, s> <snapshots> <interval, s>
//! [--hybrid-share S] [--smagorinsky C] [--pictures DIR]: the collision's hybrid share and
//! the Smagorinsky constant default to the Flow FMU's; `--pictures` writes each block's
//! filtered velocity x at the last snapshot (red positive, saturating at 0.3 m/s).

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use flow_solver::geometry::car::{CarDesign, DEFAULT_RESOLUTION, source_resources};
use flow_solver::kinematics::Kinematics;
use flow_solver::lattice::{Cell, Lattice};
use flow_solver::output::{Fields, write_vorticity_png};
use flow_solver::simulation::{FlowSettings, FlowSimulation};
use flow_solver::units::Scaling;
use flow_solver::validation::checkerboard::filtered_velocity;

#[path = "common/mod.rs"]
mod common;
use common::{option, text};

const SPEED: f64 = 40.31;
/// Upper edges of the distance bands (cells, inclusive); the last band is everything further.
const BANDS: [usize; 4] = [2, 4, 8, 16];
/// Where the pictures' colours saturate (m/s).
const PICTURE_LIMIT: f64 = 0.3;

/// Distance (Chebyshev, in cells) from every cell to the nearest cell that `source` selects;
/// `usize::MAX` where there is none.
fn distance_from(lattice: &Lattice, source: impl Fn(Cell) -> bool) -> Vec<usize> {
    let (nx, ny) = (lattice.nx(), lattice.ny());
    let mut distance = vec![usize::MAX; nx * ny];
    let mut queue = VecDeque::new();
    for y in 0..ny {
        for x in 0..nx {
            if source(lattice.cell(x, y)) {
                distance[y * nx + x] = 0;
                queue.push_back((x, y));
            }
        }
    }
    while let Some((x, y)) = queue.pop_front() {
        let d = distance[y * nx + x] + 1;
        for (dx, dy) in [
            (-1i64, -1i64),
            (0, -1),
            (1, -1),
            (-1, 0),
            (1, 0),
            (-1, 1),
            (0, 1),
            (1, 1),
        ] {
            let (a, b) = (x as i64 + dx, y as i64 + dy);
            if a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                continue;
            }
            let n = b as usize * nx + a as usize;
            if distance[n] > d {
                distance[n] = d;
                queue.push_back((a as usize, b as usize));
            }
        }
    }
    distance
}

fn band(distance: usize) -> usize {
    BANDS
        .iter()
        .position(|&edge| distance <= edge)
        .unwrap_or(BANDS.len())
}

/// Sums of squared filtered velocity and counts: `[by interface band][by body band]`.
#[derive(Clone, Default)]
struct Tally {
    sum: [[f64; BANDS.len() + 1]; BANDS.len() + 1],
    count: [[u64; BANDS.len() + 1]; BANDS.len() + 1],
}

fn tally(lattice: &Lattice, to_m_s: f64, into: &mut Tally) -> Vec<f32> {
    let (nx, ny) = (lattice.nx(), lattice.ny());
    let interface = distance_from(lattice, |c| c == Cell::Coupled);
    let solid = distance_from(lattice, |c| matches!(c, Cell::Body(_) | Cell::Wall(..)));
    let mut map = vec![0.0f32; nx * ny];
    for y in 0..ny {
        for x in 0..nx {
            let Some((cx, cy)) = filtered_velocity(lattice, x, y) else {
                continue;
            };
            let (i, j) = (band(interface[y * nx + x]), band(solid[y * nx + x]));
            into.sum[i][j] += (cx * cx + cy * cy) * to_m_s * to_m_s;
            into.count[i][j] += 1;
            map[y * nx + x] = (cx * to_m_s) as f32;
        }
    }
    map
}

/// The three regions the summary reports: `(name, interface bands, body bands)`, by index
/// into [`BANDS`] (the last index: further than every band).
const REGIONS: [(
    &str,
    std::ops::RangeInclusive<usize>,
    std::ops::RangeInclusive<usize>,
); 3] = [
    (
        "within 4 cells of the interface, 9+ from bodies",
        0..=1,
        3..=4,
    ),
    ("3-8 cells from bodies, 9+ from the interface", 3..=4, 1..=2),
    ("9+ cells from both", 3..=4, 3..=4),
];

/// The rms over the bands `interface` x `body` of `tally` (m/s), or `None` when no cell lies
/// there.
fn region_rms(
    tally: &Tally,
    interface: &std::ops::RangeInclusive<usize>,
    body: &std::ops::RangeInclusive<usize>,
) -> Option<f64> {
    let (mut sum, mut count) = (0.0, 0u64);
    for i in interface.clone() {
        for j in body.clone() {
            sum += tally.sum[i][j];
            count += tally.count[i][j];
        }
    }
    (count > 0).then(|| (sum / count as f64).sqrt())
}

/// Writes `map` (m/s, one value per cell of `lattice`) as a picture, four pixels a cell.
fn write_picture(path: &Path, lattice: &Lattice, scaling: &Scaling, map: &[f32]) -> Result<()> {
    let fields = Fields::of(lattice, scaling);
    let k = 4;
    let (nx, ny) = (fields.nx * k, fields.ny * k);
    let source = |c: usize| (c / nx / k) * fields.nx + (c % nx) / k;
    let enlarged = Fields {
        nx,
        ny,
        velocity: (0..nx * ny).map(|c| fields.velocity[source(c)]).collect(),
        pressure: (0..nx * ny).map(|c| fields.pressure[source(c)]).collect(),
        vorticity: (0..nx * ny).map(|c| map[source(c)]).collect(),
        solid: (0..nx * ny).map(|c| fields.solid[source(c)]).collect(),
    };
    write_vorticity_png(path, &enlarged, PICTURE_LIMIT)?;
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: flow_checkerboard <wing angle, deg> <warm-up, s> <snapshots> <interval, s> [--hybrid-share S] [--smagorinsky C] [--pictures DIR]";
    let number =
        |i: usize| -> Result<f64> { args.get(i).context(usage)?.parse::<f64>().context(usage) };
    let (wing_deg, warm_up, snapshots, interval) = (number(0)?, number(1)?, number(2)?, number(3)?);
    let options = &args[4.min(args.len())..];
    let car = CarDesign::load(&source_resources())?;
    let mut settings =
        FlowSettings::in_air(car.geometry(car.design_cg), DEFAULT_RESOLUTION, 1.0, SPEED);
    settings.hybrid_share = option(options, "--hybrid-share", settings.hybrid_share, true)?;
    settings.smagorinsky = option(options, "--smagorinsky", settings.smagorinsky, true)?;
    let pictures = text(options, "--pictures")?.map(PathBuf::from);
    if let Some(dir) = &pictures {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let (hybrid_share, smagorinsky) = (settings.hybrid_share, settings.smagorinsky);
    let k = Kinematics {
        speed: SPEED,
        wing_angle: wing_deg.to_radians(),
        ..Default::default()
    };
    let began = std::time::Instant::now();
    let mut flow = FlowSimulation::new(settings, k, 0.0)?;
    flow.warm_up(&k, warm_up)?;
    let scaling = flow.scaling();
    let mut tallies = vec![Tally::default(); flow.grid().blocks().len()];
    let snapshots = snapshots.round() as usize;
    for n in 0..snapshots {
        if n > 0 {
            flow.advance(&k, warm_up + n as f64 * interval, interval)?;
        }
        for (b, block) in flow.grid().blocks().iter().enumerate() {
            let map = tally(&block.lattice, scaling.dx / scaling.dt, &mut tallies[b]);
            if let (Some(dir), true) = (&pictures, n + 1 == snapshots) {
                let path = dir.join(format!("checkerboard-{wing_deg}deg-block{b}.png"));
                write_picture(&path, &block.lattice, &scaling, &map)?;
            }
        }
    }
    println!(
        "wing {wing_deg} deg, hybrid share {hybrid_share}, smagorinsky {smagorinsky}: {warm_up} s developed, {snapshots} snapshots {interval} s apart, {:.0} s",
        began.elapsed().as_secs_f64()
    );
    let label = |i: usize| match i {
        0 => format!("<={}", BANDS[0]),
        i if i < BANDS.len() => format!("{}-{}", BANDS[i - 1] + 1, BANDS[i]),
        _ => format!(">{}", BANDS[BANDS.len() - 1]),
    };
    for (b, tally) in tallies.iter().enumerate() {
        let block = flow.grid().block(b);
        println!(
            "block {b} (depth {}, {} x {} cells): rms of the checkerboard filter (m/s) by distance from the interface (rows) and bodies (columns), with cells per snapshot",
            block.depth,
            block.lattice.nx(),
            block.lattice.ny()
        );
        print!("{:>8}", "");
        for j in 0..=BANDS.len() {
            print!("{:>16}", label(j));
        }
        println!();
        for i in 0..=BANDS.len() {
            print!("{:>8}", label(i));
            for j in 0..=BANDS.len() {
                let count = tally.count[i][j];
                if count == 0 {
                    print!("{:>16}", "-");
                } else {
                    let rms = (tally.sum[i][j] / count as f64).sqrt();
                    print!("{:>9.4} ({:>5})", rms, count / snapshots as u64);
                }
            }
            println!();
        }
        for (name, interface, body) in &REGIONS {
            if let Some(rms) = region_rms(tally, interface, body) {
                println!("  {name}: {rms:.4} m/s");
            }
        }
    }
    Ok(())
}
