//! Quasi-steady aerodynamics of a section moving across a stream: the beam rig's
//! `model = quasi-steady`.
//!
//! A section of depth D moving across a stream of speed U at the rate y' sees the relative
//! wind turned by alpha = atan(y'/U). Quasi-steady theory (Parkinson & Smith 1964, see
//! [`crate::validation::galloping`]) takes its loads to be those of the section held still at
//! that angle: across the stream `0.5 rho U^2 D L Cy(alpha)`, along it
//! `0.5 rho U^2 D L Cx(alpha)`, both on the mean stream's dynamic pressure. Cy > 0 pushes the
//! section the way it moves, so a positive slope at 0 is a negative damping (galloping).
//!
//! The map holds Cy and Cx at angles from 0 up, each with the standard error of its mean;
//! [`measure_angle`] measures one angle with the CFD, the square held still and turned
//! nose-down by alpha, which is the relative wind of a section moving up. The section is
//! symmetric, so Cy is odd and Cx even in alpha; between the angles they are interpolated
//! linearly and beyond the last angle held at its value. The moment is not mapped (zero).

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{MapError, MeasureError, bracket, load_map, measure_blocks, save_map};
use crate::kinematics::Kinematics;
use crate::simulation::{FlowSettings, Loads, PartLoads};

/// The beam map's angles of attack (degrees): dense below 4 degrees, where the slope at 0
/// (Den Hartog's criterion) is read, and on to 20 degrees, past Parkinson & Smith's peak
/// (about 14 degrees) and past the largest angle of the quasi-steady limit cycle at 4 m/s.
pub const BEAM_MAP_ANGLES_DEG: [f64; 10] = [0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0, 20.0];

/// The largest angle (degrees) whose points enter the slope at 0 ([`SectionMap::slope_at_zero`]).
pub const SLOPE_FIT_DEG: f64 = 4.0;

/// One angle of a section map, measured: the coefficients on the mean stream's dynamic
/// pressure and the section's depth, each with the standard error of its mean.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SectionPoint {
    /// Cy: the force across the mean stream over `q D`, positive along the motion that makes
    /// the angle.
    pub lateral: f64,
    /// Standard error of `lateral`.
    pub lateral_error: f64,
    /// Cx: the force along the mean stream over `q D` (drag is negative).
    pub along: f64,
    /// Standard error of `along`.
    pub along_error: f64,
}

/// Cy and Cx of a section over the angle of attack, and how they were measured.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SectionMap {
    /// The configuration the map is of.
    pub configuration: String,
    /// Grid spacing of the CFD runs (m).
    pub resolution: f64,
    /// The section's depth across the stream, D (m), that the coefficients are on.
    pub depth: f64,
    /// Stream speed of the CFD runs (m/s).
    pub speed: f64,
    /// Inflow turbulence of the runs: rms velocity over the speed.
    pub turbulence_intensity: f64,
    /// Integral length of the inflow turbulence (m).
    pub turbulence_length: f64,
    /// Flow time each run developed from uniform flow before averaging (s).
    pub develop_time: f64,
    /// Flow time each run's loads were averaged over (s).
    pub average_time: f64,
    /// Length of the blocks whose means give the standard errors (s).
    pub block_time: f64,
    /// Angles of attack (rad), increasing from 0.
    pub angle: Vec<f64>,
    /// The coefficients at each angle.
    pub points: Vec<SectionPoint>,
}

impl SectionMap {
    /// Checks the angles and the points; the message names the first problem.
    pub fn check(&self) -> Result<(), String> {
        if !(self.depth.is_finite() && self.depth > 0.0) {
            return Err(format!("depth = {} m is not a positive length", self.depth));
        }
        if self.angle.first() != Some(&0.0) {
            return Err(format!("angle must start at 0: {:?}", self.angle));
        }
        if self.angle.iter().any(|a| !a.is_finite()) || self.angle.windows(2).any(|w| w[1] <= w[0])
        {
            return Err(format!(
                "angle must be finite and increasing: {:?}",
                self.angle
            ));
        }
        if self.points.len() != self.angle.len() {
            return Err(format!(
                "points has {} entries, angle {}",
                self.points.len(),
                self.angle.len()
            ));
        }
        let finite = |p: &SectionPoint| {
            [p.lateral, p.lateral_error, p.along, p.along_error]
                .iter()
                .all(|v| v.is_finite())
        };
        if let Some(bad) = self.points.iter().position(|p| !finite(p)) {
            return Err(format!("points[{bad}] is not finite"));
        }
        Ok(())
    }

    /// Reads and checks a map file.
    pub fn load(file: &Path) -> Result<Self, MapError> {
        load_map(file, "a section map", Self::check)
    }

    /// Writes the map as JSON.
    pub fn save(&self, file: &Path) -> Result<(), MapError> {
        save_map(self, file, Self::check)
    }

    /// Cy and Cx at the angle of attack `alpha` (rad, either sign): Cy odd, Cx even. Cy at 0
    /// is 0 by symmetry; the mean measured there only shows the measurement's noise.
    pub fn coefficients(&self, alpha: f64) -> (f64, f64) {
        let (i, f) = bracket(&self.angle, alpha.abs());
        // `bracket` gives f = 0 where there is no upper neighbour.
        let upper = (i + 1).min(self.points.len() - 1);
        let lateral = |j: usize| if j == 0 { 0.0 } else { self.points[j].lateral };
        let along = |j: usize| self.points[j].along;
        (
            alpha.signum() * ((1.0 - f) * lateral(i) + f * lateral(upper)),
            (1.0 - f) * along(i) + f * along(upper),
        )
    }

    /// The slope dCy/dalpha at 0 (per rad) with its standard error: the least-squares fit
    /// Cy = a t + b t^3 (t = tan alpha; Cy is odd) over the angles above 0 up to
    /// [`SLOPE_FIT_DEG`], the points weighted alike, and the error of `a` from the points'
    /// standard errors. The cubic term takes up the curve's bend, which a line would read as
    /// a smaller slope (Parkinson & Smith's curve: 2.65 from its samples at 1 to 4 degrees,
    /// against a line's 2.18, for its 2.69). `None` with fewer than two such angles.
    pub fn slope_at_zero(&self) -> Option<(f64, f64)> {
        let limit = SLOPE_FIT_DEG.to_radians() + 1e-12;
        let fit: Vec<(f64, &SectionPoint)> = self
            .angle
            .iter()
            .zip(&self.points)
            .filter(|(a, _)| **a > 0.0 && **a <= limit)
            .map(|(a, p)| (a.tan(), p))
            .collect();
        if fit.len() < 2 {
            return None;
        }
        let sum =
            |f: &dyn Fn(f64, &SectionPoint) -> f64| fit.iter().map(|(t, p)| f(*t, p)).sum::<f64>();
        let s11 = sum(&|t, _| t * t);
        let s13 = sum(&|t, _| t.powi(4));
        let s33 = sum(&|t, _| t.powi(6));
        let determinant = s11 * s33 - s13 * s13;
        // d a / d Cy_i: the weight of each point in the slope.
        let weight = |t: f64| (t * s33 - t.powi(3) * s13) / determinant;
        let slope = sum(&|t, p| weight(t) * p.lateral);
        let variance = sum(&|t, p| (weight(t) * p.lateral_error).powi(2));
        Some((slope, variance.sqrt()))
    }
}

/// The angle of attack (rad) of the relative wind a section moving across the stream sees,
/// the angle its map is read at: atan(heave_rate / speed). `None` at rest, where there is no
/// wind and no load.
pub fn angle_of_attack(k: &Kinematics) -> Option<f64> {
    (k.speed != 0.0).then(|| (k.heave_rate / k.speed).atan())
}

/// The quasi-steady model of a running section: the map, the air and the span.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SectionQuasiSteady {
    /// The coefficients.
    pub map: SectionMap,
    /// Air density (kg/m^3).
    pub density: f64,
    /// Span the per-metre loads are multiplied by (m).
    pub span: f64,
    /// The loads of the last step (N, N m).
    loads: PartLoads,
}

impl SectionQuasiSteady {
    /// The model, with the loads at the initial kinematics `k`.
    pub fn new(map: SectionMap, density: f64, span: f64, k: &Kinematics) -> Self {
        let mut model = Self {
            map,
            density,
            span,
            loads: PartLoads::default(),
        };
        model.loads = model.loads_at(k);
        model
    }

    /// The loads (N) at the kinematics `k`: the section's, on the body; none at rest.
    pub fn loads_at(&self, k: &Kinematics) -> PartLoads {
        let Some(alpha) = angle_of_attack(k) else {
            return PartLoads::default();
        };
        let (lateral, along) = self.map.coefficients(alpha);
        let scale = 0.5 * self.density * k.speed * k.speed.abs() * self.map.depth * self.span;
        PartLoads {
            body: Loads {
                fx: along * scale,
                fz: lateral * scale,
                my: 0.0,
            },
            wing: Loads::default(),
        }
    }

    /// A communication step of `step` s from inputs `k`: the loads at the step's middle, as
    /// the car's model takes them.
    pub fn advance(&mut self, k: &Kinematics, step: f64) {
        self.loads = self.loads_at(&k.after(0.5 * step));
    }

    /// The loads of the last step (N, N m).
    pub fn loads(&self) -> PartLoads {
        self.loads
    }
}

/// Cy and Cx from a held section's loads per metre over q, `c_x = Fx'/q` and `c_z = Fz'/q`
/// (m), at the angle of attack `alpha` (the section turned nose-down by alpha): the static
/// force turned back by alpha into the mean stream's axes, over `D / cos^2(alpha)`, since the
/// moving section's relative wind is faster than the mean stream by 1/cos(alpha).
pub fn stream_coefficients(c_x: f64, c_z: f64, alpha: f64, depth: f64) -> (f64, f64) {
    let (sin, cos) = alpha.sin_cos();
    let scale = 1.0 / (depth * cos * cos);
    (
        (c_x * sin + c_z * cos) * scale,
        (c_x * cos - c_z * sin) * scale,
    )
}

/// One angle of a section map, measured: the flow of `settings` (span and depth as they
/// give them) develops from uniform for `develop` s with the section held at `alpha` (rad) in
/// a stream of `speed`, then its loads are averaged over `blocks` blocks of `block` s at
/// communication steps of `step` s. The standard errors take the block means as independent.
pub fn measure_angle(
    settings: FlowSettings,
    speed: f64,
    alpha: f64,
    develop: f64,
    blocks: (usize, f64),
    step: f64,
) -> Result<SectionPoint, MeasureError> {
    let depth = settings.geometry.reference_length;
    let k = Kinematics {
        speed,
        pitch: alpha,
        ..Kinematics::default()
    };
    let means: Vec<(f64, f64)> = measure_blocks(settings, &k, develop, blocks, step)?
        .iter()
        .map(|c| stream_coefficients(c.body.fx, c.body.fz, alpha, depth))
        .collect();
    let (lateral, lateral_error) = mean_and_error(means.iter().map(|m| m.0));
    let (along, along_error) = mean_and_error(means.iter().map(|m| m.1));
    Ok(SectionPoint {
        lateral,
        lateral_error,
        along,
        along_error,
    })
}

/// The mean of `values` and its standard error (sample standard deviation over the square
/// root of the count; 0 for a single value).
fn mean_and_error(values: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let count = values.clone().count() as f64;
    let mean = values.clone().sum::<f64>() / count;
    if count < 2.0 {
        return (mean, 0.0);
    }
    let variance = values.map(|v| (v - mean).powi(2)).sum::<f64>() / (count - 1.0);
    (mean, (variance / count).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map with Cy = 3 alpha up to 0.1 rad, then 0.3 - 2 (alpha - 0.1); Cx = -2 - alpha.
    fn map() -> SectionMap {
        let angle = vec![0.0, 0.05, 0.1, 0.2];
        let points = angle
            .iter()
            .map(|&a: &f64| SectionPoint {
                lateral: if a <= 0.1 {
                    3.0 * a
                } else {
                    0.3 - 2.0 * (a - 0.1)
                },
                lateral_error: 0.01,
                along: -2.0 - a,
                along_error: 0.02,
            })
            .collect();
        SectionMap {
            configuration: "beam".into(),
            resolution: 0.0025,
            depth: 0.05,
            speed: 4.0,
            turbulence_intensity: 0.04,
            turbulence_length: 0.05,
            develop_time: 1.0,
            average_time: 4.0,
            block_time: 0.5,
            angle,
            points,
        }
    }

    #[test]
    fn cy_is_odd_cx_even_interpolated_and_held_beyond_the_last_angle() {
        let map = map();
        let (cy, cx) = map.coefficients(0.075);
        assert!((cy - 0.225).abs() < 1e-12 && (cx + 2.075).abs() < 1e-12);
        let (cy, cx) = map.coefficients(-0.075);
        assert!((cy + 0.225).abs() < 1e-12 && (cx + 2.075).abs() < 1e-12);
        assert!((map.coefficients(0.15).0 - 0.2).abs() < 1e-12);
        assert!((map.coefficients(1.0).0 - 0.1).abs() < 1e-12, "held");
        let mut noisy = map.clone();
        noisy.points[0].lateral = 0.01;
        assert_eq!(noisy.coefficients(0.0).0, 0.0, "Cy(0) is 0 by symmetry");
        assert!((noisy.coefficients(-0.025).0 + 0.075).abs() < 1e-12);
    }

    #[test]
    fn the_slope_at_zero_fits_the_small_angles_with_their_bend_and_errors() {
        let mut map = map();
        map.angle = [0.0, 1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|d: &f64| d.to_radians())
            .collect();
        map.points = vec![map.points[0]; 5];
        for (p, a) in map.points.iter_mut().zip(&map.angle) {
            p.lateral = 2.5 * a.tan() - 100.0 * a.tan().powi(3);
        }
        map.points[4].lateral = -5.0; // beyond the fit's 4 degrees
        let (slope, error) = map.slope_at_zero().unwrap();
        assert!((slope - 2.5).abs() < 1e-9, "{slope}");
        // The error of the fit's a from 0.01 on each of the three points, by hand.
        let t: Vec<f64> = [1.0f64, 2.0, 4.0]
            .iter()
            .map(|d| d.to_radians().tan())
            .collect();
        let (s11, s13, s33) = t.iter().fold((0.0, 0.0, 0.0), |(a, b, c), t| {
            (a + t * t, b + t.powi(4), c + t.powi(6))
        });
        let det = s11 * s33 - s13 * s13;
        let expected = 0.01
            * t.iter()
                .map(|t| ((t * s33 - t.powi(3) * s13) / det).powi(2))
                .sum::<f64>()
                .sqrt();
        assert!(
            (error - expected).abs() < 1e-9 * expected,
            "{error} against {expected}"
        );
        map.angle.truncate(2);
        map.points.truncate(2);
        assert_eq!(
            map.slope_at_zero(),
            None,
            "one angle cannot fix a slope and a bend"
        );
    }

    #[test]
    fn the_loads_follow_the_angle_of_the_relative_wind() {
        let model = SectionQuasiSteady::new(map(), 1.2, 0.5, &Kinematics::default());
        assert_eq!(model.loads(), PartLoads::default(), "no stream, no load");
        let k = Kinematics {
            speed: 4.0,
            heave_rate: 0.2,
            ..Kinematics::default()
        };
        let q_area = 0.5 * 1.2 * 16.0 * 0.05 * 0.5;
        let loads = model.loads_at(&k);
        let alpha = (k.heave_rate / k.speed).atan();
        assert!(
            (loads.body.fz - 3.0 * alpha * q_area).abs() < 1e-12,
            "{loads:?}"
        );
        assert!(
            (loads.body.fx + (2.0 + alpha) * q_area).abs() < 1e-12,
            "{loads:?}"
        );
        let steep = model.loads_at(&Kinematics {
            speed: 4.0,
            heave_rate: 4.0,
            ..Kinematics::default()
        });
        // Moving up at the stream's speed: 45 degrees, past the map's 0.2 rad, held at Cy = 0.1.
        assert!((steep.body.fz - 0.1 * q_area).abs() < 1e-12, "{steep:?}");
        assert_eq!(steep.wing, Loads::default());
    }

    #[test]
    fn the_static_force_turns_into_the_mean_stream() {
        // Held at 30 degrees, a pure drag along the relative wind (c_x < 0, c_z = 0) becomes
        // drag along the stream and a force across it against the motion.
        let alpha = 30f64.to_radians();
        let (cy, cx) = stream_coefficients(-1.0, 0.0, alpha, 0.5);
        let scale = 1.0 / (0.5 * 0.75);
        assert!((cy + 0.5 * scale).abs() < 1e-12, "{cy}");
        assert!((cx + 0.75f64.sqrt() * scale).abs() < 1e-12, "{cx}");
    }

    #[test]
    fn a_broken_section_map_is_named_with_its_problem() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("beam-quasi-steady.json");
        let mut broken = map();
        broken.points.pop();
        std::fs::write(&file, serde_json::to_string(&broken).unwrap()).unwrap();
        let error = SectionMap::load(&file).unwrap_err().to_string();
        assert!(
            error.contains("beam-quasi-steady.json: points has 3 entries, angle 4"),
            "{error}"
        );
        let mut shifted = map();
        shifted.angle[0] = 0.01;
        assert!(
            shifted
                .check()
                .unwrap_err()
                .contains("angle must start at 0")
        );
        map().save(&file).unwrap();
        assert_eq!(SectionMap::load(&file).unwrap(), map());
    }
}
