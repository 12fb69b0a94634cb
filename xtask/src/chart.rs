//! Line charts as PNG (plotters): panels stacked in one picture, each with its lines against
//! time and a legend. The studies' plots (`braking`, `beam`) are built from these.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::{Result, anyhow, bail};
use plotters::prelude::*;

/// Where the labels' TrueType font is looked for (DejaVu Sans, Debian/Ubuntu's
/// `fonts-dejavu-core`, or Liberation Sans).
const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

/// Size of one panel (pixels).
const PANEL_SIZE: (u32, u32) = (900, 380);

/// One line of a panel.
pub struct Line {
    /// Legend label.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// (time in s, value) points; non-finite values are left out.
    pub points: Vec<(f64, f64)>,
}

/// One panel: a quantity against time.
pub struct Panel {
    /// Caption.
    pub title: String,
    /// The y axis' label, with its unit.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line>,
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

/// Draws `panels` stacked in one PNG at `path`, over a shared time axis from 0 to the last
/// point of any line.
pub fn draw(path: &Path, panels: &[Panel]) -> Result<PathBuf> {
    ensure_font()?;
    let height = PANEL_SIZE.1 * panels.len() as u32;
    let root = BitMapBackend::new(path, (PANEL_SIZE.0, height)).into_drawing_area();
    let failed = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| failed(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    let finite = |line: &Line| -> Vec<(f64, f64)> {
        line.points
            .iter()
            .copied()
            .filter(|(t, v)| t.is_finite() && v.is_finite())
            .collect()
    };
    let end_time = panels
        .iter()
        .flat_map(|p| &p.lines)
        .flat_map(finite)
        .fold(0.0, |end, (t, _)| f64::max(end, t));
    for (area, panel) in areas.iter().zip(panels) {
        let lines: Vec<Vec<(f64, f64)>> = panel.lines.iter().map(finite).collect();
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
        let margin = 0.05 * (high - low).max(1e-12);
        low -= margin;
        high += margin;
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..end_time.max(1e-3), low..high)
            .map_err(|e| failed(&e))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(&panel.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| failed(&e))?;
        for (points, line) in lines.into_iter().zip(&panel.lines) {
            let color = line.color;
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(|e| failed(&e))?
                .label(&line.label)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panel_is_drawn_as_a_png_and_an_empty_one_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let line = Line {
            label: "sine".into(),
            color: BLUE,
            points: (0..100)
                .map(|n| (n as f64 * 0.01, (n as f64 * 0.1).sin()))
                .collect(),
        };
        let path = dir.path().join("sine.png");
        draw(
            &path,
            &[Panel {
                title: "A sine".into(),
                y_label: "value (1)".into(),
                lines: vec![line],
            }],
        )
        .unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 5000,
            "{} bytes",
            bytes.len()
        );
        let empty = Panel {
            title: "Nothing".into(),
            y_label: "-".into(),
            lines: vec![Line {
                label: "nan".into(),
                color: RED,
                points: vec![(0.0, f64::NAN)],
            }],
        };
        let error = draw(&dir.path().join("empty.png"), &[empty])
            .unwrap_err()
            .to_string();
        assert!(error.contains("no finite values for Nothing"), "{error}");
    }
}
