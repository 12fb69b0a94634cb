//! Suspension per corner: the linear wheel-rate spring, the bump stops, and the damper as an
//! asymmetric piecewise-linear force-velocity table.

use serde::{Deserialize, Serialize};

/// A two-stage damper's settings per corner: low-speed damping up to `knee` and high-speed
/// damping beyond it, separately in bump and rebound.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamperSettings {
    /// Speed where low-speed damping hands over to high-speed damping (m/s).
    pub knee: f64,
    /// Low-speed bump damping (N s/m).
    pub bump_low: f64,
    /// High-speed bump damping (N s/m).
    pub bump_high: f64,
    /// Low-speed rebound damping (N s/m).
    pub rebound_low: f64,
    /// High-speed rebound damping (N s/m).
    pub rebound_high: f64,
}

impl DamperSettings {
    /// Default front corner: an adjustable sports-car damper set to low-speed damping
    /// ratios of about 0.27 in bump and 0.53 in rebound of critical (the usual sports-car
    /// targets of 0.25-0.3, and about twice that in rebound, e.g. Milliken & Milliken, Race
    /// Car Vehicle Dynamics, ch. 21), knee at 0.1 m/s, high-speed slopes 40 % of low-speed.
    /// Critical damping of a front corner: 2 sqrt(61 N/mm x 364 kg) = 9.4 kN s/m.
    pub const SPORTS_FRONT: Self = Self {
        knee: 0.1,
        bump_low: 2500.0,
        bump_high: 1000.0,
        rebound_low: 5000.0,
        rebound_high: 2000.0,
    };
    /// Default rear corner, same targets: critical 2 sqrt(44 N/mm x 286 kg) = 7.1 kN s/m.
    pub const SPORTS_REAR: Self = Self {
        knee: 0.1,
        bump_low: 1900.0,
        bump_high: 760.0,
        rebound_low: 3800.0,
        rebound_high: 1520.0,
    };

    /// The force table of these settings.
    pub fn table(&self) -> DamperTable {
        DamperTable::two_stage(
            self.knee,
            self.bump_low,
            self.bump_high,
            self.rebound_low,
            self.rebound_high,
        )
    }
}

/// A damper's force (N, resisting) against its compression speed (m/s, positive in bump),
/// piecewise linear through the origin and extended with the end slopes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamperTable {
    /// (velocity m/s, force N) points, sorted by velocity, including (0, 0).
    points: Vec<(f64, f64)>,
}

impl DamperTable {
    /// A two-stage damper: low-speed damping up to `knee` (m/s) and high-speed damping beyond
    /// it, separately in bump and rebound (N s/m).
    pub fn two_stage(
        knee: f64,
        bump_low: f64,
        bump_high: f64,
        rebound_low: f64,
        rebound_high: f64,
    ) -> Self {
        let (bump_knee, rebound_knee) = (bump_low * knee, rebound_low * knee);
        Self {
            points: vec![
                (-2.0 * knee, -rebound_knee - rebound_high * knee),
                (-knee, -rebound_knee),
                (0.0, 0.0),
                (knee, bump_knee),
                (2.0 * knee, bump_knee + bump_high * knee),
            ],
        }
    }

    /// The damper force (N) at compression speed `velocity` (m/s).
    pub fn force(&self, velocity: f64) -> f64 {
        let points = &self.points;
        let segment = points
            .windows(2)
            .position(|w| velocity <= w[1].0)
            .unwrap_or(points.len() - 2);
        let ((v0, f0), (v1, f1)) = (points[segment], points[segment + 1]);
        f0 + (f1 - f0) * (velocity - v0) / (v1 - v0)
    }
}

/// Suspension force of one corner on the body (N, upward), without the static preload:
/// the spring at `rate` (N/m) times the compression (m, positive in bump), plus the bump
/// stop beyond `clearance` either way, plus the damper at the compression speed (m/s).
pub fn corner_force(
    rate: f64,
    damper: &DamperTable,
    clearance: f64,
    bump_stop_rate: f64,
    compression: f64,
    compression_speed: f64,
) -> f64 {
    let beyond = compression.abs() - clearance;
    let bump_stop = if beyond > 0.0 {
        bump_stop_rate * beyond * compression.signum()
    } else {
        0.0
    };
    rate * compression + bump_stop + damper.force(compression_speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_damper_is_asymmetric_two_stage_and_passes_the_origin() {
        let damper = DamperTable::two_stage(0.1, 2500.0, 1000.0, 5000.0, 2000.0);
        assert_eq!(damper.force(0.0), 0.0);
        assert!((damper.force(0.05) - 125.0).abs() < 1e-9);
        assert!((damper.force(0.1) - 250.0).abs() < 1e-9);
        assert!(
            (damper.force(0.3) - 450.0).abs() < 1e-9,
            "high-speed slope beyond the table"
        );
        assert!((damper.force(-0.05) + 250.0).abs() < 1e-9);
        assert!((damper.force(-0.3) + 900.0).abs() < 1e-9);
    }

    #[test]
    fn bump_stops_engage_beyond_the_clearance_both_ways() {
        let damper = DamperTable::two_stage(0.1, 0.0, 0.0, 0.0, 0.0);
        assert_eq!(corner_force(1000.0, &damper, 0.05, 1e5, 0.04, 0.0), 40.0);
        assert!(
            (corner_force(1000.0, &damper, 0.05, 1e5, 0.06, 0.0) - (60.0 + 1000.0)).abs() < 1e-9
        );
        assert!(
            (corner_force(1000.0, &damper, 0.05, 1e5, -0.06, 0.0) + (60.0 + 1000.0)).abs() < 1e-9
        );
    }
}
