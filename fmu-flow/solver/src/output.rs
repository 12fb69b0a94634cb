//! Flow-field output: vorticity and speed pictures (PNG) and VTK image data (`.vti`, for
//! ParaView).
//!
//! Both show the lattice as the solver sees it: the flow runs left to right, the parts face
//! left, y is up. Vorticity is counter-clockwise positive in that picture (1/s); velocities
//! are relative to the moving frame (m/s), pressure is the deviation from the far field (Pa).
//! Solid cells are grey in the pictures and flagged `solid = 1` in the VTK files.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::lattice::{Cell, Lattice};
use crate::refinement::Grid;
use crate::units::Scaling;

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct OutputError {
    /// The file or directory.
    pub path: PathBuf,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

fn failed(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes a numbered series of field snapshots into a directory at a fixed interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldWriter {
    directory: PathBuf,
    interval: f64,
    start_time: f64,
    /// The next output is due at `start_time + slot * interval`.
    slot: u64,
    /// The number of the next file.
    index: u32,
}

impl FieldWriter {
    /// A writer into `directory` (created if missing) every `interval` s from `start_time`.
    pub fn new(directory: &Path, interval: f64, start_time: f64) -> Result<Self, OutputError> {
        std::fs::create_dir_all(directory).map_err(failed(directory))?;
        let probe = directory.join(".write-test");
        std::fs::write(&probe, b"").map_err(failed(&probe))?;
        std::fs::remove_file(&probe).map_err(failed(&probe))?;
        Ok(Self {
            directory: directory.to_path_buf(),
            interval,
            start_time,
            slot: 0,
            index: 0,
        })
    }

    /// Writes `flow-NNNNN.png` (vorticity), `flow-NNNNN-speed.png` (velocity magnitude, up to
    /// 1.5 times the reference speed) and `flow-NNNNN.vti` if `time` (s) has reached the next
    /// output time; returns the paths written. The pictures show the first refined level
    /// and [`PICTURE_MARGIN`] root cells around it (the whole domain on a uniform grid); the
    /// VTK file holds the whole domain.
    pub fn maybe_write(
        &mut self,
        time: f64,
        grid: &Grid,
        scaling: &Scaling,
        reference_speed: f64,
        reference_length: f64,
    ) -> Result<Vec<PathBuf>, OutputError> {
        // Slots count from the start, so a long run does not accumulate round-off.
        let reached = ((time - self.start_time) / self.interval + 1e-9).floor();
        if reached < self.slot as f64 {
            return Ok(Vec::new());
        }
        let stem = format!("flow-{:05}", self.index);
        let (fields, picture_scaling) = Fields::of_grid(grid, scaling);
        let factor = (scaling.dx / picture_scaling.dx).round() as usize;
        let (columns, rows) = picture_window(grid, factor);
        let pictured = fields.window(columns, rows);
        let scaling = &picture_scaling;
        let png = self.directory.join(format!("{stem}.png"));
        let speed = reference_speed.abs().max(1e-6);
        write_vorticity_png(&png, &pictured, 5.0 * speed / reference_length)?;
        let speed_png = self.directory.join(format!("{stem}-speed.png"));
        write_speed_png(&speed_png, &pictured, 1.5 * speed)?;
        let vti = self.directory.join(format!("{stem}.vti"));
        write_vti(&vti, &fields, scaling, time)?;
        self.index += 1;
        self.slot = reached as u64 + 1;
        Ok(vec![png, speed_png, vti])
    }
}

/// The physical fields of a lattice, cell by cell (row-major from the bottom row).
pub struct Fields {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Velocity (m/s) along the picture's x and y.
    pub velocity: Vec<(f32, f32)>,
    /// Pressure deviation from the far field (Pa).
    pub pressure: Vec<f32>,
    /// Vorticity (1/s, counter-clockwise positive in the picture).
    pub vorticity: Vec<f32>,
    /// Whether the cell is inside a part or a wall.
    pub solid: Vec<bool>,
}

impl Fields {
    /// The fields of `lattice` in SI units.
    pub fn of(lattice: &Lattice, scaling: &Scaling) -> Self {
        let (nx, ny) = (lattice.nx(), lattice.ny());
        let to_speed = scaling.dx / scaling.dt;
        let solid: Vec<bool> = (0..nx * ny)
            .map(|c| !lattice.cell(c % nx, c / nx).is_open())
            .collect();
        let velocity = (0..nx * ny)
            .map(|c| {
                if solid[c] {
                    (0.0, 0.0)
                } else {
                    (
                        (lattice.ux[c] as f64 * to_speed) as f32,
                        (lattice.uy[c] as f64 * to_speed) as f32,
                    )
                }
            })
            .collect();
        let pressure = (0..nx * ny)
            .map(|c| {
                if solid[c] {
                    0.0
                } else {
                    scaling.pressure(lattice.rho[c] as f64) as f32
                }
            })
            .collect();
        // A refined block's ring of coupled cells carries populations but not current
        // velocities, so differences do not reach into it.
        let current: Vec<bool> = (0..nx * ny)
            .map(|c| !solid[c] && lattice.cell(c % nx, c / nx) != Cell::Coupled)
            .collect();
        let vorticity = (0..nx * ny)
            .map(|c| vorticity_at(lattice, &current, c % nx, c / nx) / scaling.dt)
            .map(|w| w as f32)
            .collect();
        Self {
            nx,
            ny,
            velocity,
            pressure,
            vorticity,
            solid,
        }
    }
}

/// Root cells of the domain shown around the first refined level in the pictures.
pub const PICTURE_MARGIN: usize = 8;

/// The columns and rows of a composed picture (`factor` picture cells per root cell) that
/// the pictures show: the first refined level's region and [`PICTURE_MARGIN`] root cells
/// around it, within the domain; all of it without refinement.
fn picture_window(grid: &Grid, factor: usize) -> (Range<usize>, Range<usize>) {
    let (nx, ny) = (grid.root().nx(), grid.root().ny());
    let first_level = grid.blocks().iter().find(|block| block.depth == 1);
    let (x, y) = match first_level {
        Some(block) => {
            let r = block.region;
            (
                r.x0.saturating_sub(PICTURE_MARGIN)..(r.x1 + PICTURE_MARGIN).min(nx),
                r.y0.saturating_sub(PICTURE_MARGIN)..(r.y1 + PICTURE_MARGIN).min(ny),
            )
        }
        None => (0..nx, 0..ny),
    };
    (
        x.start * factor..x.end * factor,
        y.start * factor..y.end * factor,
    )
}

/// The most cells a composed picture of a refined grid has: finer levels are sampled at a
/// coarser spacing beyond it.
pub const MAX_PICTURE_CELLS: usize = 8_000_000;

impl Fields {
    /// The fields of every block of `grid` (root spacing and time step in `root`) composed
    /// on one picture of the whole domain, each cell taken from the finest block over it; the
    /// picture's spacing is the finest level's, or coarser so that it keeps within
    /// [`MAX_PICTURE_CELLS`]. Returns the fields and the picture's scaling (its `dx`).
    pub fn of_grid(grid: &Grid, root: &Scaling) -> (Self, Scaling) {
        let block_fields: Vec<Fields> = grid
            .blocks()
            .iter()
            .map(|block| Fields::of(&block.lattice, &root.refined(block.depth)))
            .collect();
        let (nx, ny) = (grid.root().nx(), grid.root().ny());
        let deepest = grid.blocks().iter().map(|b| b.depth).max().unwrap_or(0);
        let mut level = deepest;
        while level > 0 && (nx * ny) << (2 * level) > MAX_PICTURE_CELLS {
            level -= 1;
        }
        let factor = 1usize << level;
        let (px, py) = (nx * factor, ny * factor);
        let mut fields = Fields {
            nx: px,
            ny: py,
            velocity: vec![(0.0, 0.0); px * py],
            pressure: vec![0.0; px * py],
            vorticity: vec![0.0; px * py],
            solid: vec![false; px * py],
        };
        for j in 0..py {
            for i in 0..px {
                // The picture cell's centre in root cells.
                let centre = (
                    (i as f64 + 0.5) / factor as f64 - 0.5,
                    (j as f64 + 0.5) / factor as f64 - 0.5,
                );
                let (index, source) = (0..grid.blocks().len())
                    .rev()
                    .find_map(|b| {
                        let (x, y) = grid.to_block(b, centre);
                        let lattice = &grid.block(b).lattice;
                        let (x, y) = (x.round(), y.round());
                        let border = if b == 0 { 0.0 } else { 1.0 };
                        let inside = x >= border
                            && y >= border
                            && x <= (lattice.nx() - 1) as f64 - border
                            && y <= (lattice.ny() - 1) as f64 - border;
                        inside.then(|| (b, y as usize * lattice.nx() + x as usize))
                    })
                    .unwrap_or((0, 0));
                let from = &block_fields[index];
                let to = j * px + i;
                fields.velocity[to] = from.velocity[source];
                fields.pressure[to] = from.pressure[source];
                fields.vorticity[to] = from.vorticity[source];
                fields.solid[to] = from.solid[source];
            }
        }
        (fields, root.refined(level))
    }
}

impl Fields {
    /// The fields in `columns` and `rows` (cells of these fields).
    pub fn window(&self, columns: Range<usize>, rows: Range<usize>) -> Fields {
        let cells = || {
            rows.clone()
                .flat_map(|y| columns.clone().map(move |x| y * self.nx + x))
        };
        Fields {
            nx: columns.len(),
            ny: rows.len(),
            velocity: cells().map(|c| self.velocity[c]).collect(),
            pressure: cells().map(|c| self.pressure[c]).collect(),
            vorticity: cells().map(|c| self.vorticity[c]).collect(),
            solid: cells().map(|c| self.solid[c]).collect(),
        }
    }
}

/// Lattice vorticity `d uy / dx - d ux / dy` at a cell with a `current` velocity by central
/// differences (one-sided next to cells without one and at edges; 0 elsewhere).
fn vorticity_at(lattice: &Lattice, current: &[bool], x: usize, y: usize) -> f64 {
    let (nx, ny) = (lattice.nx(), lattice.ny());
    if !current[y * nx + x] {
        return 0.0;
    }
    let fluid = |x: usize, y: usize| current[y * nx + x];
    let lo_x = if x > 0 && fluid(x - 1, y) { x - 1 } else { x };
    let hi_x = if x + 1 < nx && fluid(x + 1, y) {
        x + 1
    } else {
        x
    };
    let lo_y = if y > 0 && fluid(x, y - 1) { y - 1 } else { y };
    let hi_y = if y + 1 < ny && fluid(x, y + 1) {
        y + 1
    } else {
        y
    };
    let mut vorticity = 0.0;
    if hi_x > lo_x {
        let (a, b) = (lattice.uy[y * nx + lo_x], lattice.uy[y * nx + hi_x]);
        vorticity += (b as f64 - a as f64) / (hi_x - lo_x) as f64;
    }
    if hi_y > lo_y {
        let (a, b) = (lattice.ux[lo_y * nx + x], lattice.ux[hi_y * nx + x]);
        vorticity -= (b as f64 - a as f64) / (hi_y - lo_y) as f64;
    }
    vorticity
}

/// A blue-white-red colour for `value` in `[-limit, limit]`.
fn diverging(value: f32, limit: f64) -> [u8; 3] {
    let t = (value as f64 / limit).clamp(-1.0, 1.0);
    let fade = |t: f64| (255.0 * (1.0 - t)).round() as u8;
    if t >= 0.0 {
        [255, fade(t), fade(t)]
    } else {
        [fade(-t), fade(-t), 255]
    }
}

/// Writes the vorticity as an RGB PNG, one pixel per cell, top row first, colours saturating
/// at `limit` (1/s); solid cells grey.
pub fn write_vorticity_png(path: &Path, fields: &Fields, limit: f64) -> Result<(), OutputError> {
    write_field_png(path, fields, |c| diverging(fields.vorticity[c], limit))
}

/// A dark-blue, teal, yellow ramp for `value` in `[0, limit]`.
fn sequential(value: f64, limit: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 4] = [
        [20.0, 20.0, 80.0],
        [30.0, 120.0, 160.0],
        [120.0, 200.0, 110.0],
        [250.0, 230.0, 60.0],
    ];
    let t = (value / limit).clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    std::array::from_fn(|k| (STOPS[i][k] + f * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8)
}

/// Writes the speed (velocity magnitude in the moving frame) as an RGB PNG, one pixel per
/// cell, top row first, from dark blue at rest to yellow at `limit` (m/s); solid cells grey.
pub fn write_speed_png(path: &Path, fields: &Fields, limit: f64) -> Result<(), OutputError> {
    write_field_png(path, fields, |c| {
        let (u, v) = fields.velocity[c];
        sequential((u as f64).hypot(v as f64), limit)
    })
}

/// Writes one pixel per cell, top row first: grey for solid cells, `colour(cell)` for the
/// others.
fn write_field_png(
    path: &Path,
    fields: &Fields,
    colour: impl Fn(usize) -> [u8; 3],
) -> Result<(), OutputError> {
    let (nx, ny) = (fields.nx, fields.ny);
    let mut pixels = Vec::with_capacity(3 * nx * ny);
    for y in (0..ny).rev() {
        for x in 0..nx {
            let c = y * nx + x;
            let rgb = if fields.solid[c] {
                [90, 90, 90]
            } else {
                colour(c)
            };
            pixels.extend_from_slice(&rgb);
        }
    }
    let file = File::create(path).map_err(failed(path))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), nx as u32, ny as u32);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let as_io = |e: png::EncodingError| std::io::Error::other(e.to_string());
    let mut writer = encoder
        .write_header()
        .map_err(as_io)
        .map_err(failed(path))?;
    writer
        .write_image_data(&pixels)
        .map_err(as_io)
        .map_err(failed(path))?;
    writer.finish().map_err(as_io).map_err(failed(path))
}

/// Writes VTK XML image data (`.vti`, raw appended little-endian binary): velocity (m/s),
/// pressure (Pa), vorticity (1/s) and the solid flag at every cell, spacing `dx` (m), with
/// the time (s) as field data.
pub fn write_vti(
    path: &Path,
    fields: &Fields,
    scaling: &Scaling,
    time: f64,
) -> Result<(), OutputError> {
    let velocity: Vec<f32> = fields
        .velocity
        .iter()
        .flat_map(|&(u, v)| [u, v, 0.0])
        .collect();
    let solid: Vec<u8> = fields.solid.iter().map(|&s| u8::from(s)).collect();
    let arrays: [(&str, &str, usize, Vec<u8>); 4] = [
        ("velocity", "Float32", 3, f32_bytes(&velocity)),
        ("pressure", "Float32", 1, f32_bytes(&fields.pressure)),
        ("vorticity", "Float32", 1, f32_bytes(&fields.vorticity)),
        ("solid", "UInt8", 1, solid),
    ];
    let time_block = time.to_le_bytes().to_vec();
    let mut header = String::new();
    header.push_str("<?xml version=\"1.0\"?>\n");
    header.push_str("<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
    header.push_str(&format!(
        "  <ImageData WholeExtent=\"0 {} 0 {} 0 0\" Origin=\"0 0 0\" Spacing=\"{dx} {dx} {dx}\">\n",
        fields.nx - 1,
        fields.ny - 1,
        dx = scaling.dx
    ));
    header.push_str("    <FieldData>\n");
    header.push_str("      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"appended\" offset=\"0\"/>\n");
    header.push_str("    </FieldData>\n");
    header.push_str(&format!(
        "    <Piece Extent=\"0 {} 0 {} 0 0\">\n      <PointData Scalars=\"pressure\" Vectors=\"velocity\">\n",
        fields.nx - 1,
        fields.ny - 1
    ));
    let mut offset = 8 + time_block.len();
    for (name, kind, components, bytes) in &arrays {
        header.push_str(&format!(
            "        <DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"appended\" offset=\"{offset}\"/>\n"
        ));
        offset += 8 + bytes.len();
    }
    header.push_str("      </PointData>\n    </Piece>\n  </ImageData>\n");
    header.push_str("  <AppendedData encoding=\"raw\">\n   _");
    let file = File::create(path).map_err(failed(path))?;
    let mut out = BufWriter::new(file);
    let mut write = || -> std::io::Result<()> {
        out.write_all(header.as_bytes())?;
        out.write_all(&(time_block.len() as u64).to_le_bytes())?;
        out.write_all(&time_block)?;
        for (_, _, _, bytes) in &arrays {
            out.write_all(&(bytes.len() as u64).to_le_bytes())?;
            out.write_all(bytes)?;
        }
        out.write_all(b"\n  </AppendedData>\n</VTKFile>\n")?;
        out.flush()
    };
    write().map_err(failed(path))
}

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Relaxation;
    use crate::refinement::Region;

    /// A root of 40 x 20 cells with one block refined over columns 10-30, rows 5-15, all in
    /// a uniform stream `(0.05, 0)`, then the stream changed to `(0.08, 0)` everywhere but on
    /// the block's ring, which (as during a run) keeps the velocity it was made with.
    fn refined_stream() -> Grid {
        let relaxation = Relaxation::for_viscosity(0.01, 0.0);
        let mut grid = Grid::new(Lattice::filled(40, 20, relaxation, |_, _| (1.0, 0.05, 0.0)));
        let region = Region {
            x0: 10,
            x1: 30,
            y0: 5,
            y1: 15,
        };
        grid.refine(0, region).unwrap();
        for block in 0..grid.blocks().len() {
            let lattice = grid.lattice_mut(block);
            for y in 0..lattice.ny() {
                for x in 0..lattice.nx() {
                    if lattice.cell(x, y) != Cell::Coupled {
                        lattice.set_equilibrium(x, y, 1.0, 0.08, 0.0);
                    }
                }
            }
        }
        grid
    }

    #[test]
    fn a_uniform_stream_on_a_refined_grid_pictures_without_vorticity() {
        let grid = refined_stream();
        let scaling = Scaling::from_mach_limit(0.01, 10.0, 0.1, 1.2);
        let (fields, _) = Fields::of_grid(&grid, &scaling);
        let worst = fields.vorticity.iter().fold(0.0f32, |m, w| m.max(w.abs()));
        assert_eq!(worst, 0.0, "no vorticity along the block's edges");
    }

    #[test]
    fn the_pictures_show_the_first_refined_level_and_a_margin() {
        let grid = refined_stream();
        // The block covers root columns 10-30 and rows 5-15; two picture cells per root cell.
        let (columns, rows) = picture_window(&grid, 2);
        assert_eq!(columns, 4..76);
        assert_eq!(rows, 0..40);
        let scaling = Scaling::from_mach_limit(0.01, 10.0, 0.1, 1.2);
        let (fields, _) = Fields::of_grid(&grid, &scaling);
        let window = fields.window(columns, rows);
        assert_eq!((window.nx, window.ny), (72, 40));
        assert_eq!(window.velocity[0], fields.velocity[4]);
        let uniform = Grid::new(Lattice::new(12, 6, Relaxation::for_viscosity(0.01, 0.0)));
        assert_eq!(picture_window(&uniform, 1), (0..12, 0..6));
    }
}
