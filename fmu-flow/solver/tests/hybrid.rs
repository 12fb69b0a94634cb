//! The hybrid stress (`Lattice::hybrid_share`, `collision::collide_hybrid`): it damps the
//! odd-even (checkerboard) part of a flow's noise, which the regularized collision keeps
//! for long at air's viscosity, and leaves a resolved flow's viscous decay nearly as it is.

use flow_solver::collision::Relaxation;
use flow_solver::lattice::Lattice;
use flow_solver::validation::checkerboard::filtered_velocity;

/// The amplitude of the shear wave `sin(k (y + 1/2))` in the velocity x, by projection.
fn shear_amplitude(lattice: &Lattice, k: f64) -> f64 {
    let (nx, ny) = (lattice.nx(), lattice.ny());
    let mut projection = 0.0;
    for y in 0..ny {
        for x in 0..nx {
            projection += lattice.moments(x, y).ux * (k * (y as f64 + 0.5)).sin();
        }
    }
    projection * 2.0 / (nx * ny) as f64
}

/// A shear wave `ux = A sin(2 pi y / 32)` at `tau` with the given hybrid share: its decay from
/// step `steps` to step `2 steps` (after the start's transient) against `exp(-nu k^2 t)`,
/// as the measured over the exact amplitude ratio, minus 1.
fn shear_wave_error(tau: f64, hybrid_share: f64, steps: usize) -> f64 {
    let n = 32;
    let k = 2.0 * std::f64::consts::PI / n as f64;
    let relaxation = Relaxation {
        tau,
        smagorinsky: 0.0,
    };
    let mut lattice = Lattice::filled(n, n, relaxation, |_, y| {
        (1.0, 1e-3 * (k * (y as f64 + 0.5)).sin(), 0.0)
    });
    lattice.hybrid_share = hybrid_share;
    for _ in 0..steps {
        lattice.step();
    }
    let first = shear_amplitude(&lattice, k);
    for _ in 0..steps {
        lattice.step();
    }
    let measured = shear_amplitude(&lattice, k) / first;
    let exact = (-relaxation.viscosity() * k * k * steps as f64).exp();
    measured / exact - 1.0
}

/// Central differences of a wave 32 cells long are 0.64 % short of its gradient
/// (`1 - sin(k)/k`). In the stress that streaming carries, the collision's kept part `(1 -
/// 1/tau)` of the non-equilibrium stress nearly cancels what the equilibrium's streaming
/// adds, so the shortfall of the blended share is amplified by `(1 - tau) / (tau - 1/2)` in
/// the viscosity: the hybrid stress is a little more viscous on short waves, the more so the
/// nearer tau is to 1/2 (a hyperviscosity, which is what removes the grid-scale noise).
#[test]
fn the_hybrid_stress_keeps_a_shear_wave_decaying_at_the_viscous_rate() {
    // (tau, limit on the hybrid's extra decay over the plain's, over a decay of e^-0.2)
    for (tau, limit) in [(0.8, 1e-4), (0.6, 5e-4), (0.52, 2e-3)] {
        let steps = (0.2 / ((tau - 0.5) / 3.0 * (2.0 * std::f64::consts::PI / 32.0).powi(2)))
            .round() as usize;
        let plain = shear_wave_error(tau, 0.0, steps);
        let hybrid = shear_wave_error(tau, 0.05, steps);
        println!("tau {tau}: decay error plain {plain:.2e}, hybrid {hybrid:.2e}");
        assert!(plain.abs() < 1e-3, "tau {tau}: plain {plain:.2e}");
        assert!(
            (hybrid - plain).abs() < limit,
            "tau {tau}: hybrid {hybrid:.2e} against plain {plain:.2e}"
        );
    }
}

/// The rms of the velocity x filtered by `validation::checkerboard` over the lattice (its
/// edge rows and columns left out; lattice units).
fn checkerboard_rms(lattice: &Lattice) -> f64 {
    let (mut sum, mut count) = (0.0, 0usize);
    for y in 0..lattice.ny() {
        for x in 0..lattice.nx() {
            if let Some((filtered, _)) = filtered_velocity(lattice, x, y) {
                sum += filtered * filtered;
                count += 1;
            }
        }
    }
    (sum / count as f64).sqrt()
}

/// A periodic 64 x 64 stream at Mach 0.17 and tau - 1/2 = 1e-5 (air on the car's grid is
/// 1e-5 to 1e-4) without a subgrid model, its velocity perturbed by uniform noise of +-1e-3 in
/// every cell: the checkerboard rms after 1200 steps over the initial one.
fn noise_checkerboard_left(hybrid_share: f64) -> f64 {
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut uniform = move || {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let noise: Vec<(f64, f64)> = (0..64 * 64).map(|_| (uniform(), uniform())).collect();
    let relaxation = Relaxation {
        tau: 0.5 + 1e-5,
        smagorinsky: 0.0,
    };
    let mut lattice = Lattice::filled(64, 64, relaxation, |x, y| {
        let (a, b) = noise[y * 64 + x];
        (1.0, 0.1 + 2e-3 * a, 2e-3 * b)
    });
    lattice.hybrid_share = hybrid_share;
    let initial = checkerboard_rms(&lattice);
    for _ in 0..1200 {
        lattice.step();
    }
    checkerboard_rms(&lattice) / initial
}

#[test]
fn the_hybrid_stress_damps_the_checkerboard_of_a_noisy_stream() {
    let (plain, hybrid) = (noise_checkerboard_left(0.0), noise_checkerboard_left(0.05));
    println!("checkerboard left after 1200 steps: plain {plain:.2e}, hybrid (0.05) {hybrid:.2e}");
    assert!(plain > 1e-2, "the plain collision keeps {plain:.2e}");
    assert!(hybrid < 4e-3, "the hybrid stress keeps {hybrid:.2e}");
    assert!(
        hybrid < plain / 4.0,
        "hybrid {hybrid:.2e} against plain {plain:.2e}"
    );
}
