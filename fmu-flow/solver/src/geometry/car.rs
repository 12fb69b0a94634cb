//! The study's car: the centre-plane profile of a small two-seater (the Honda CRX del Sol
//! class) with a front splitter, and a rear wing on a pivot, read from the resource files
//! `resources/geometry/{car.json, car-body.csv, wing.csv}` (their README gives the frame,
//! the sources and the wing's zero position; `docs/car-profile.svg` draws them).
//!
//! The files are in the car-body frame: metres, x forward, z up, origin on the road below the
//! front axle. [`CarDesign::geometry`] moves them to the reference point the FMU reports its
//! moment about, the centre of gravity, which the Vehicle FMU shares as `cg_to_front_axle`
//! and `cg_height`. The road is the domain's floor, `cg_height` below it.
//!
//! The body's 2D loads per metre are multiplied by an effective width (the `span_body`
//! parameter). Its default, [`CarDesign::effective_width`], matches the 2D profile's drag to
//! the reference car's published drag area (see `car.json`): `width = Cd A / (D' / q)`, with
//! `D'` the 2D drag per metre at the design state and `q` the dynamic pressure. The wing's
//! are multiplied by its own span, [`CarDesign::wing_span`], and corrected to that finite span
//! ([`crate::finite_wing`]).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::finite_wing::FiniteWing;
use crate::simulation::Spans;

use super::{Ceiling, Domain, Floor, Geometry, Part, PartKind, RefinedBox};

/// The default base grid spacing (m), refined [`DEFAULT_REFINEMENT_LEVELS`] times in
/// [`REFINED_BOXES`]: the finest at which a braking run takes about three minutes on two
/// cores. `cargo xtask flow-braking` measured 19.8 s of wall time for the 1 s warm-up and
/// 26.2 s per second of the stop (moving body and wing), so a 6 s run takes about 177 s.
pub const DEFAULT_RESOLUTION: f64 = 0.075;

/// The default number of refined levels: the body on 18.75 mm cells, the wing on 9.4 mm.
pub const DEFAULT_REFINEMENT_LEVELS: u32 = 3;

/// The share of the non-equilibrium stress the car's collision takes from central
/// differences of the velocity ([`crate::collision::collide_hybrid`]): enough to damp the
/// checkerboard that the car's walls and the refinement interfaces send out at air's
/// viscosity, and as little as does it (`docs/study.md#the-checkerboard`).
pub const HYBRID_SHARE: f64 = 0.01;

/// Where the car's grid is refined, in the car-body frame (m, x forward from the front axle,
/// z up from the road; the body spans x -3.155 to 0.85 and z 0.14 to 1.255, the wing turns
/// about (-2.8, 1.18)):
/// 1. the car and 2.8 m of its wake, down to the road;
/// 2. the car itself, with its boundary layers and the gap under it;
/// 3. the wing through its swing, from 8 cm above the boot deck (z 0.98) to 1.5 m.
///
/// The boxes are placed at the pose a simulation starts from (moved with the wing's box, see
/// `FlowSimulation::new`) and then stay fixed while the body pitches under them, so the wing
/// box's bottom is a compromise: the deck rises toward it as the car dives, the wing's
/// leading edge falls toward it as the wing swings. Started from the design pose on the
/// default grid, the body keeps its clearance up to a pitch of 0.03 rad (0.035 rad with
/// 3 mm of rise), and the wing at 40-50 degrees needs the nose-down pitch of a braking car
/// once the CG has dropped 10-15 mm; both hold through the study's stops. Started at any pose
/// of the quasi-steady map (wing 0-50 degrees, pitch 0-0.03 rad, heave -15-0 mm), every
/// part fits. A pose outside fails the step with the part named.
pub const REFINED_BOXES: [RefinedBox; 3] = [
    RefinedBox {
        level: 1,
        x: (-6.0, 1.45),
        z: (-1.0, 2.1),
    },
    RefinedBox {
        level: 2,
        x: (-3.5, 1.2),
        z: (-1.0, 1.55),
    },
    RefinedBox {
        level: 3,
        x: (-3.2, -2.5),
        z: (1.06, 1.5),
    },
];

/// The car's resource files in the source tree, `fmu-flow/resources/`, which the Flow FMU
/// ships (for tools and tests run from the source tree; the FMU reads its own unpacked
/// `resources/`).
pub fn source_resources() -> PathBuf {
    let solver = Path::new(env!("CARGO_MANIFEST_DIR"));
    solver.parent().unwrap_or(solver).join("resources")
}

/// A resource file that could not be read or makes no sense.
#[derive(Debug, thiserror::Error)]
#[error("car geometry file {}: {reason}", file.display())]
pub struct GeometryError {
    /// The file.
    pub file: PathBuf,
    /// What is wrong with it.
    pub reason: String,
}

/// The fields of `car.json` the solver uses.
#[derive(Debug, Deserialize)]
struct Metadata {
    body: String,
    wing: String,
    wing_pivot: [f64; 2],
    cg: [f64; 2],
    length: f64,
    drag_area_m2: f64,
    effective_width_m: f64,
    wing_span_m: f64,
    wing_chord: f64,
}

/// The car as its resource files describe it (car-body frame: m, x forward, z up, origin
/// on the road below the front axle).
#[derive(Clone, Debug, PartialEq)]
pub struct CarDesign {
    /// The body's outline, splitter included (closed polygon, counter-clockwise).
    pub body: Vec<(f64, f64)>,
    /// The wing section at its zero position, relative to its pivot.
    pub wing: Vec<(f64, f64)>,
    /// The wing's pivot.
    pub wing_pivot: (f64, f64),
    /// The design centre of gravity (the Vehicle FMU's defaults).
    pub design_cg: (f64, f64),
    /// Overall length (m), the reference length of the car's coefficients.
    pub length: f64,
    /// The reference car's drag area Cd A (m^2), from public data (`car.json`).
    pub drag_area: f64,
    /// The default effective width (m) the body's 2D loads per metre are multiplied by.
    pub effective_width: f64,
    /// The wing's span (m), its loads' default width (an estimate, `car.json`).
    pub wing_span: f64,
    /// The wing section's chord (m), `car.json`'s `wing_chord`; the outline's extent along x,
    /// [`CarDesign::wing_chord`], is a little shorter, the section sitting at its zero angle.
    pub chord: f64,
}

impl CarDesign {
    /// Reads `geometry/car.json` and the outlines it names under `resources`.
    pub fn load(resources: &Path) -> Result<Self, GeometryError> {
        let directory = resources.join("geometry");
        let metadata = load_metadata(&directory)?;
        Ok(Self {
            body: read_outline(&directory.join(&metadata.body))?,
            wing: read_outline(&directory.join(&metadata.wing))?,
            wing_pivot: (metadata.wing_pivot[0], metadata.wing_pivot[1]),
            design_cg: (metadata.cg[0], metadata.cg[1]),
            length: metadata.length,
            drag_area: metadata.drag_area_m2,
            effective_width: metadata.effective_width_m,
            wing_span: metadata.wing_span_m,
            chord: metadata.wing_chord,
        })
    }

    /// The parts about the centre of gravity at `cg` (car-body frame, m) and the default
    /// domain: 6 m of air ahead of the CG (about one car length ahead of the nose), 10 m
    /// behind it (two lengths of wake), the road `cg.1` below and an open top 5 m
    /// above (4.5 car heights over the road).
    pub fn geometry(&self, cg: (f64, f64)) -> Geometry {
        let relative = |points: &[(f64, f64)], origin: (f64, f64)| {
            points
                .iter()
                .map(|&(x, z)| (x - origin.0, z - origin.1))
                .collect()
        };
        Geometry {
            parts: vec![
                Part {
                    name: "body".into(),
                    kind: PartKind::Body,
                    pivot: (0.0, 0.0),
                    outline: relative(&self.body, cg),
                },
                Part {
                    name: "wing".into(),
                    kind: PartKind::Wing,
                    pivot: (self.wing_pivot.0 - cg.0, self.wing_pivot.1 - cg.1),
                    outline: self.wing.clone(),
                },
            ],
            domain: Domain {
                upstream: 6.0,
                downstream: 10.0,
                below: cg.1,
                above: 5.0,
                floor: Floor::Road,
                // A free-slip ceiling rang at its first acoustic mode with the road, c/2H
                // (docs/study.md, "The loads' spectrum in held flow").
                ceiling: Ceiling::Open,
                // The last 5 m, from the end of the level-1 box on: with the default eighth
                // (2 m) a strong wake vortex stayed trapped 4-8 m behind the CG, held
                // against the stream by its image in the road.
                outlet_sponge: 5.0,
            },
            reference_length: self.length,
            span: self.effective_width,
            wing: Some(self.finite_wing(cg)),
            resolution: DEFAULT_RESOLUTION,
            refinement: REFINED_BOXES
                .iter()
                .map(|refined| RefinedBox {
                    level: refined.level,
                    x: (refined.x.0 - cg.0, refined.x.1 - cg.0),
                    z: (refined.z.0 - cg.1, refined.z.1 - cg.1),
                })
                .collect(),
            default_refinement_levels: DEFAULT_REFINEMENT_LEVELS,
            default_hybrid_share: HYBRID_SHARE,
        }
    }

    /// The wing at its span, about the centre of gravity at `cg` (car-body frame, m).
    pub fn finite_wing(&self, cg: (f64, f64)) -> FiniteWing {
        FiniteWing {
            span: self.wing_span,
            chord: self.chord,
            pivot: (self.wing_pivot.0 - cg.0, self.wing_pivot.1 - cg.1),
        }
    }

    /// Each part's default width at the design centre of gravity, the wing corrected to its
    /// finite span: how the Flow FMU's defaults turn the 2D loads into the car's.
    pub fn spans(&self) -> Spans {
        Spans {
            body: self.effective_width,
            wing: self.wing_span,
            finite_wing: Some(self.finite_wing(self.design_cg)),
        }
    }

    /// The wing's chord (m): the extent of its section along x at its zero position.
    pub fn wing_chord(&self) -> f64 {
        let xs = self.wing.iter().map(|p| p.0);
        xs.clone().fold(f64::MIN, f64::max) - xs.fold(f64::MAX, f64::min)
    }

    /// The area of the profile (body and wing, m^2): the air it displaces per metre.
    pub fn profile_area(&self) -> f64 {
        polygon_area(&self.body).abs() + polygon_area(&self.wing).abs()
    }
}

/// The signed (shoelace) area of a closed polygon: positive when counter-clockwise.
pub fn polygon_area(points: &[(f64, f64)]) -> f64 {
    let n = points.len();
    0.5 * (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum::<f64>()
}

fn read(file: &Path) -> Result<String, GeometryError> {
    std::fs::read_to_string(file).map_err(|e| GeometryError {
        file: file.to_owned(),
        reason: e.to_string(),
    })
}

/// Reads an outline: header `x,z`, then one vertex per row (m).
/// The car's default effective width (m) from `geometry/car.json` under `resources`, without
/// reading the outlines: the span of a model that solves no flow.
pub fn effective_width(resources: &Path) -> Result<f64, GeometryError> {
    Ok(load_metadata(&resources.join("geometry"))?.effective_width_m)
}

/// Reads `car.json` in `directory` and checks its positive quantities.
fn load_metadata(directory: &Path) -> Result<Metadata, GeometryError> {
    let metadata_file = directory.join("car.json");
    let text = read(&metadata_file)?;
    let metadata: Metadata = serde_json::from_str(&text).map_err(|e| GeometryError {
        file: metadata_file.clone(),
        reason: e.to_string(),
    })?;
    let positive = [
        ("length", metadata.length),
        ("drag_area_m2", metadata.drag_area_m2),
        ("effective_width_m", metadata.effective_width_m),
        ("wing_span_m", metadata.wing_span_m),
        ("wing_chord", metadata.wing_chord),
    ];
    for (name, value) in positive {
        if !(value > 0.0 && value.is_finite()) {
            return Err(GeometryError {
                file: metadata_file,
                reason: format!("{name} = {value} must be positive"),
            });
        }
    }
    Ok(metadata)
}

fn read_outline(file: &Path) -> Result<Vec<(f64, f64)>, GeometryError> {
    let text = read(file)?;
    let fail = |reason: String| GeometryError {
        file: file.to_owned(),
        reason,
    };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, header)) if header.trim() == "x,z" => {}
        _ => return Err(fail("the first line must be the header x,z".into())),
    }
    let mut points = Vec::new();
    for (index, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let parsed = line.split_once(',').and_then(|(x, z)| {
            let (x, z) = (x.trim().parse::<f64>().ok()?, z.trim().parse::<f64>().ok()?);
            (x.is_finite() && z.is_finite()).then_some((x, z))
        });
        match parsed {
            Some(point) => points.push(point),
            None => {
                return Err(fail(format!(
                    "line {}: \"{line}\" is not two finite numbers x,z",
                    index + 1
                )));
            }
        }
    }
    if points.len() < 3 {
        return Err(fail(format!(
            "an outline needs at least 3 vertices, found {}",
            points.len()
        )));
    }
    if polygon_area(&points).abs() < 1e-9 {
        return Err(fail("the outline encloses no area".into()));
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_car_loads_with_its_documented_dimensions() {
        let car = CarDesign::load(&source_resources()).expect("the shipped car loads");
        let (min_x, max_x) = car.body.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
        assert!(
            (max_x - min_x - 4.005).abs() < 1e-3,
            "length {}",
            max_x - min_x
        );
        assert!(
            (car.profile_area() - 3.260).abs() < 0.01,
            "{}",
            car.profile_area()
        );
        let geometry = car.geometry(car.design_cg);
        assert_eq!(geometry.domain.floor, Floor::Road);
        assert_eq!(geometry.domain.below, 0.48);
        // The lowest point of the floor is the 0.14 m ground clearance above the road.
        let lowest = geometry.parts[0]
            .outline
            .iter()
            .map(|p| p.1)
            .fold(f64::MAX, f64::min);
        assert!((lowest + 0.48 - 0.14).abs() < 1e-6, "{lowest}");
    }

    #[test]
    fn a_broken_outline_names_its_file_and_line() {
        let dir = std::env::temp_dir().join(format!("car-geometry-{}", std::process::id()));
        let file = dir.join("wing.csv");
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(&file, "x,z\n0,0\n1,0\n1,one\n").unwrap();
        let error = read_outline(&file).unwrap_err().to_string();
        assert!(
            error.contains("wing.csv") && error.contains("line 4"),
            "{error}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
