//! Synthetic inflow turbulence: the free stream of a wind tunnel is never quite steady (the
//! study's beam rig ran at 4 % turbulence intensity with a 50 mm length scale), and without
//! any disturbance a symmetric body in a symmetric domain sheds vortices only once round-off
//! has grown into the wake's instability.
//!
//! Frozen two-dimensional turbulence convected with the mean flow: a stream function made of
//! random Fourier modes, `psi = sum a sin(k . (x - U t) + phase)`, whose velocity
//! `(d psi / dy, -d psi / dx)` is divergence-free, so the inflow adds no mass. The wavenumbers
//! spread over a factor of four around `2 pi / length`, in every direction, with equal
//! amplitudes scaled so that each velocity component has the root-mean-square
//! `intensity * speed`. The modes come from a fixed seed: runs repeat bit for bit.

use serde::{Deserialize, Serialize};

/// Modes in the synthetic field.
const MODES: usize = 32;

/// One Fourier mode of the stream function (wavenumbers in rad/m, amplitude in m^2/s per
/// unit of the speed).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Mode {
    kx: f64,
    ky: f64,
    phase: f64,
}

/// A frozen synthetic turbulent field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InflowTurbulence {
    /// Root-mean-square velocity of each component over the mean speed.
    pub intensity: f64,
    /// Integral length scale (m).
    pub length: f64,
    modes: Vec<Mode>,
    /// Stream-function amplitude per unit of intensity times speed (m).
    amplitude: f64,
}

impl InflowTurbulence {
    /// A field of `intensity` (rms velocity over the mean speed) and `length` (m).
    pub fn new(intensity: f64, length: f64) -> Self {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 11) as f64 / (1u64 << 53) as f64
        };
        let base = 2.0 * std::f64::consts::PI / length;
        let modes: Vec<Mode> = (0..MODES)
            .map(|_| {
                let k = base * 4f64.powf(uniform() - 0.5);
                let direction = 2.0 * std::f64::consts::PI * uniform();
                Mode {
                    kx: k * direction.cos(),
                    ky: k * direction.sin(),
                    phase: 2.0 * std::f64::consts::PI * uniform(),
                }
            })
            .collect();
        let squares: f64 = modes.iter().map(|m| m.kx * m.kx + m.ky * m.ky).sum();
        Self {
            intensity,
            length,
            modes,
            amplitude: 2.0 / squares.sqrt(),
        }
    }

    /// The fluctuation (m/s, along and across the stream) at height `y` (m) and time `t` (s)
    /// where the mean flow enters at `speed` (m/s).
    pub fn velocity(&self, y: f64, t: f64, speed: f64) -> (f64, f64) {
        let scale = self.amplitude * self.intensity * speed;
        let (mut along, mut across) = (0.0, 0.0);
        for m in &self.modes {
            let c = (m.kx * (-speed * t) + m.ky * y + m.phase).cos();
            along += m.ky * c;
            across -= m.kx * c;
        }
        (scale * along, scale * across)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_field_has_the_asked_intensity_and_no_mean() {
        let field = InflowTurbulence::new(0.04, 0.05);
        let speed = 4.0;
        let (mut n, mut su, mut sv, mut suu, mut svv) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..400 {
            for j in 0..50 {
                let (u, v) = field.velocity(j as f64 * 0.02, i as f64 * 0.005, speed);
                n += 1.0;
                su += u;
                sv += v;
                suu += u * u;
                svv += v * v;
            }
        }
        let (rms_u, rms_v) = ((suu / n).sqrt(), (svv / n).sqrt());
        let total = ((rms_u * rms_u + rms_v * rms_v) / 2.0).sqrt() / speed;
        assert!((total - 0.04).abs() < 0.01, "intensity {total}");
        assert!((su / n).abs() < 0.3 * rms_u && (sv / n).abs() < 0.3 * rms_v);
    }
}
