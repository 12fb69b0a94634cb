//! PNG plots of the braking study (plotters): both scenarios on shared axes.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{Context, Result, anyhow, bail};
use plotters::prelude::*;

use super::figures::{GRAVITY, SMOOTHING_WINDOW, Trajectory, moving_average};

/// Where the plots look for a TrueType font for their labels (DejaVu Sans, Debian/Ubuntu's
/// `fonts-dejavu-core`, or Liberation Sans).
const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

/// Plot size (pixels) of one panel.
const PANEL: (u32, u32) = (900, 380);

/// One scenario's run, with the name and colour its lines carry.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// The run.
    pub run: &'a Trajectory,
    /// Line colour.
    pub color: RGBColor,
}

/// Registers the labels' font once per process; the error says what to install.
fn ensure_font() -> Result<()> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let path = FONT_CANDIDATES
                .iter()
                .find(|p| Path::new(p).is_file())
                .ok_or_else(|| {
                    format!(
                        "no font for the plots' labels: install fonts-dejavu-core (looked for {})",
                        FONT_CANDIDATES.join(", ")
                    )
                })?;
            let bytes = std::fs::read(path).map_err(|e| format!("cannot read {path}: {e}"))?;
            plotters::style::register_font("sans-serif", FontStyle::Normal, bytes.leak())
                .map_err(|_| format!("{path} is not a font plotters can read"))
        })
        .clone()
        .map_err(|e| anyhow!(e))
}

/// One quantity against time for every series, one line each.
struct Panel<'a> {
    title: &'a str,
    y_label: &'a str,
    /// The values of a run to plot, row by row.
    values: &'a dyn Fn(&Trajectory) -> Vec<f64>,
}

/// Draws `panels` stacked in one PNG at `path`.
fn draw(path: &Path, series: &[Series], panels: &[Panel]) -> Result<PathBuf> {
    ensure_font()?;
    let height = PANEL.1 * panels.len() as u32;
    let root = BitMapBackend::new(path, (PANEL.0, height)).into_drawing_area();
    let failed = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| failed(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    let end_time = series
        .iter()
        .filter_map(|s| s.run.time.last().copied())
        .fold(0.0, f64::max);
    for (area, panel) in areas.iter().zip(panels) {
        let lines: Vec<Vec<(f64, f64)>> = series
            .iter()
            .map(|s| {
                s.run
                    .time
                    .iter()
                    .copied()
                    .zip((panel.values)(s.run))
                    .filter(|(_, v)| v.is_finite())
                    .collect()
            })
            .collect();
        let (mut low, mut high) = lines
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(l, h), &(_, v)| (l.min(v), h.max(v)));
        if low > high {
            bail!(
                "plotting {}: no finite values for {}",
                path.display(),
                panel.title
            );
        }
        let margin = 0.05 * (high - low).max(1e-9);
        low -= margin;
        high += margin;
        let mut chart = ChartBuilder::on(area)
            .caption(panel.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..end_time.max(1e-3), low..high)
            .map_err(|e| failed(&e))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| failed(&e))?;
        for (line, s) in lines.into_iter().zip(series) {
            let color = s.color;
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map_err(|e| failed(&e))?
                .label(s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| failed(&e))?;
    }
    root.present().map_err(|e| failed(&e))?;
    Ok(path.to_path_buf())
}

/// The samples of [`SMOOTHING_WINDOW`] in a run (at least one).
fn window(run: &Trajectory) -> usize {
    let rows = run.time.len();
    if rows < 2 {
        return 1;
    }
    let step = (run.time[rows - 1] - run.time[0]) / (rows - 1) as f64;
    ((SMOOTHING_WINDOW / step.max(1e-9)).round() as usize).max(1)
}

fn smoothed(run: &Trajectory, signal: &[f64], scale: f64) -> Vec<f64> {
    moving_average(signal, window(run))
        .into_iter()
        .map(|v| scale * v)
        .collect()
}

/// Writes every plot of the study into `dir`, returning the files.
pub fn write_all(dir: &Path, series: &[Series]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let plots: [(&str, Vec<Panel>); 6] = [
        (
            "speed-distance.png",
            vec![
                Panel {
                    title: "Speed",
                    y_label: "speed (m/s)",
                    values: &|r| r.speed.clone(),
                },
                Panel {
                    title: "Distance travelled",
                    y_label: "distance (m)",
                    values: &|r| r.distance.clone(),
                },
            ],
        ),
        (
            "deceleration.png",
            vec![Panel {
                title: "Deceleration (0.1 s moving average)",
                y_label: "deceleration (g)",
                values: &|r| smoothed(r, &r.accel, -1.0 / GRAVITY),
            }],
        ),
        (
            "drag.png",
            vec![
                Panel {
                    title: "Drag, whole car (0.1 s moving average)",
                    y_label: "drag (N)",
                    values: &|r| smoothed(r, &r.loads.fx, -1.0),
                },
                Panel {
                    title: "Drag, body",
                    y_label: "drag (N)",
                    values: &|r| smoothed(r, &r.loads.fx_body, -1.0),
                },
                Panel {
                    title: "Drag, wing",
                    y_label: "drag (N)",
                    values: &|r| smoothed(r, &r.loads.fx_wing, -1.0),
                },
            ],
        ),
        (
            "downforce.png",
            vec![
                Panel {
                    title: "Downforce, whole car (0.1 s moving average)",
                    y_label: "downforce (N)",
                    values: &|r| smoothed(r, &r.loads.fz, -1.0),
                },
                Panel {
                    title: "Downforce, body",
                    y_label: "downforce (N)",
                    values: &|r| smoothed(r, &r.loads.fz_body, -1.0),
                },
                Panel {
                    title: "Downforce, wing",
                    y_label: "downforce (N)",
                    values: &|r| smoothed(r, &r.loads.fz_wing, -1.0),
                },
            ],
        ),
        (
            "pitch.png",
            vec![
                Panel {
                    title: "Pitch angle (nose-down positive)",
                    y_label: "pitch (deg)",
                    values: &|r| r.pitch.iter().map(|p| p.to_degrees()).collect(),
                },
                Panel {
                    title: "Pitch rate",
                    y_label: "pitch rate (rad/s)",
                    values: &|r| r.pitch_rate.clone(),
                },
            ],
        ),
        (
            "load-ratio.png",
            vec![Panel {
                title: "Front/rear axle load ratio (0.1 s moving average)",
                y_label: "front / rear",
                values: &|r| smoothed(r, &r.load_ratio, 1.0),
            }],
        ),
    ];
    plots
        .iter()
        .map(|(name, panels)| draw(&dir.join(name), series, panels))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plot_is_written_as_a_png() {
        let run = Trajectory {
            time: vec![0.0, 0.5, 1.0],
            distance: vec![0.0, 9.0, 16.0],
            speed: vec![20.0, 16.0, 0.0],
            accel: vec![-8.0, -8.0, -8.0],
            pitch: vec![0.0, 0.01, 0.02],
            pitch_rate: vec![0.0, 0.02, 0.0],
            load_ratio: vec![1.2, 2.0, 1.8],
            brake_torque: vec![0.0, 1.0, 1.0],
            loads: super::super::figures::PartLoads {
                fx: vec![-500.0, -400.0, 0.0],
                fz: vec![-100.0, -80.0, 0.0],
                fx_body: vec![-450.0, -360.0, 0.0],
                fz_body: vec![-90.0, -70.0, 0.0],
                fx_wing: vec![-50.0, -40.0, 0.0],
                fz_wing: vec![-10.0, -10.0, 0.0],
            },
        };
        let dir = tempfile::tempdir().unwrap();
        let series = [Series {
            label: "A",
            run: &run,
            color: BLUE,
        }];
        let files = write_all(dir.path(), &series).unwrap();
        assert_eq!(files.len(), 6);
        for file in files {
            let bytes = std::fs::read(&file).unwrap();
            assert!(bytes.starts_with(b"\x89PNG"), "{}", file.display());
            assert!(
                bytes.len() > 5000,
                "{} has {} bytes",
                file.display(),
                bytes.len()
            );
        }
    }
}
