//! The solver core against analytic solutions: Couette and Poiseuille flow between walls
//! (half-way bounce-back; second-order error decay for Poiseuille, also between bodies cut
//! off the half-way point), Taylor-Green vortex decay, mass conservation, and uniform
//! acceleration under a body force.

use flow_solver::collision::Relaxation;
use flow_solver::lattice::{Lattice, WallCollision};
use flow_solver::validation::analytic::{
    couette_error, cut_wall_poiseuille_error, poiseuille_error,
};

#[test]
fn couette_flow_is_linear_between_the_walls() {
    let worst = couette_error();
    println!("Couette, 16 rows: max error {worst:.2e} of the wall speed");
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn poiseuille_flow_converges_with_second_order() {
    let errors: Vec<f64> = [8, 16, 32]
        .iter()
        .map(|&rows| poiseuille_error(rows))
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("Poiseuille L2 errors at 8, 16, 32 rows: {errors:?}, observed orders {orders:?}");
    for order in orders {
        assert!((1.7..2.5).contains(&order), "order {order}");
    }
    assert!(errors[2] < 1e-3);
}

/// Interpolated bounce-back from bodies cut at a quarter and three quarters of the links
/// (tau 0.8): second order. `cargo xtask validate-flow` prints its error against q and tau.
#[test]
fn poiseuille_flow_between_cut_bodies_converges_with_second_order() {
    for q in [0.25, 0.75] {
        let [coarse, fine] = [10, 20]
            .map(|rows| cut_wall_poiseuille_error(q, 0.8, rows, WallCollision::Regularized));
        let order = (coarse / fine).log2();
        println!("q {q}: L2 errors at 10, 20 rows {coarse:.3e} {fine:.3e}, order {order:.2}");
        assert!((1.7..2.5).contains(&order), "q {q}: order {order}");
        assert!(fine < 6e-3, "q {q}: {fine}");
    }
}

/// The rebuilt wall closure (`WallCollision::Rebuilt`) keeps the wall on the surface as tau
/// nears 1/2, where interpolated bounce-back under the regularized collision moves it: at tau
/// 0.505 on 10 rows the bounce-back error grows with the cut fraction to a few percent.
#[test]
fn rebuilt_walls_hold_a_cut_wall_poiseuille_flow_at_low_viscosity() {
    for q in [0.25, 0.9] {
        let [bounced, rebuilt] = [WallCollision::Regularized, WallCollision::Rebuilt]
            .map(|walls| cut_wall_poiseuille_error(q, 0.505, 10, walls));
        println!(
            "q {q}, tau 0.505, 10 rows: L2 error bounce-back {bounced:.3e}, rebuilt {rebuilt:.3e}"
        );
        assert!(rebuilt < 1e-3, "q {q}: rebuilt {rebuilt:.3e}");
        if q > 0.5 {
            assert!(bounced > 1e-2, "q {q}: bounce-back {bounced:.3e}");
        }
    }
}

#[test]
fn a_taylor_green_vortex_decays_at_the_viscous_rate_and_keeps_its_mass() {
    let (n, tau, u0) = (32, 0.8, 0.01);
    let mut lattice = Lattice::new(
        n,
        n,
        Relaxation {
            tau,
            smagorinsky: 0.0,
        },
    );
    let k = 2.0 * std::f64::consts::PI / n as f64;
    for y in 0..n {
        for x in 0..n {
            let (px, py) = (k * (x as f64 + 0.5), k * (y as f64 + 0.5));
            let ux = -u0 * px.cos() * py.sin();
            let uy = u0 * px.sin() * py.cos();
            let rho = 1.0 - 0.75 * u0 * u0 * ((2.0 * px).cos() + (2.0 * py).cos());
            lattice.set_equilibrium(x, y, rho, ux, uy);
        }
    }
    let energy = |lattice: &Lattice| -> f64 {
        (0..n * n)
            .map(|c| (lattice.ux[c] as f64).powi(2) + (lattice.uy[c] as f64).powi(2))
            .sum()
    };
    let (mass0, energy0) = (lattice.total_mass(), energy(&lattice));
    let steps = 100;
    for _ in 0..steps {
        lattice.step();
    }
    // Kinetic energy decays as exp(-4 nu k^2 t): compare the measured rate.
    let nu = lattice.relaxation.viscosity();
    let expected = 4.0 * nu * k * k;
    let measured = -(energy(&lattice) / energy0).ln() / steps as f64;
    let mass_drift = (lattice.total_mass() - mass0).abs() / mass0;
    println!(
        "Taylor-Green: decay rate {measured:.6e} vs {expected:.6e} per step; mass drift {mass_drift:.1e}"
    );
    assert!(
        (measured - expected).abs() < 0.01 * expected,
        "{measured} vs {expected}"
    );
    assert!(mass_drift < 1e-6, "{mass_drift}");
}

#[test]
fn the_smagorinsky_model_only_adds_viscosity() {
    // Same vortex, with the subgrid model: it decays at least as fast, and mass is conserved.
    let n = 32;
    let run = |smagorinsky: f64| {
        let mut lattice = Lattice::new(
            n,
            n,
            Relaxation {
                tau: 0.51,
                smagorinsky,
            },
        );
        let k = 2.0 * std::f64::consts::PI / n as f64;
        for y in 0..n {
            for x in 0..n {
                let (px, py) = (k * (x as f64 + 0.5), k * (y as f64 + 0.5));
                lattice.set_equilibrium(
                    x,
                    y,
                    1.0,
                    -0.05 * px.cos() * py.sin(),
                    0.05 * px.sin() * py.cos(),
                );
            }
        }
        let mass0 = lattice.total_mass();
        for _ in 0..300 {
            lattice.step();
        }
        let energy: f64 = (0..n * n)
            .map(|c| (lattice.ux[c] as f64).powi(2) + (lattice.uy[c] as f64).powi(2))
            .sum();
        (energy, (lattice.total_mass() - mass0).abs() / mass0)
    };
    let (plain, _) = run(0.0);
    let (modelled, drift) = run(0.15);
    assert!(
        modelled < plain,
        "the eddy viscosity must damp: {modelled} vs {plain}"
    );
    assert!(drift < 1e-6);
}

/// The decelerating frame of the car case is a uniform body force: in a periodic box it must
/// accelerate all the fluid at exactly F / rho, with the force-corrected velocity of the
/// Guo scheme (half a step of force included).
#[test]
fn a_uniform_body_force_accelerates_the_fluid_at_f_over_rho() {
    let (nx, ny, steps) = (16, 12, 500);
    let force = (2e-5, -1e-5);
    let mut lattice = Lattice::new(
        nx,
        ny,
        Relaxation {
            tau: 0.7,
            smagorinsky: 0.1,
        },
    );
    lattice.force = force;
    for _ in 0..steps {
        lattice.step();
    }
    let time = steps as f64 - 0.5;
    let worst = (0..ny)
        .flat_map(|y| (0..nx).map(move |x| (x, y)))
        .map(|(x, y)| {
            let m = lattice.moments(x, y);
            (m.ux - force.0 * time)
                .abs()
                .max((m.uy - force.1 * time).abs())
        })
        .fold(0.0, f64::max);
    println!(
        "uniform acceleration: worst velocity error {worst:.3e} of {:.3e}",
        force.0 * time
    );
    assert!(worst < 1e-4 * force.0 * time, "velocity error {worst:.3e}");
}

/// Root-mean-square cross-stream velocity of a lattice, relative to `speed`.
fn cross_stream_noise(lattice: &Lattice, speed: f64) -> f64 {
    let sum: f64 = lattice.uy.iter().map(|&v| (v as f64).powi(2)).sum();
    (sum / lattice.uy.len() as f64).sqrt() / speed
}

#[test]
fn a_noisy_fast_stream_at_air_like_viscosity_stays_stable() {
    // tau - 1/2 = 1e-5 (air on a coarse grid) at Mach 0.26: the projected regularization
    // blows this noise up a thousandfold within 2000 steps; the recursive one damps it.
    let (nx, ny, speed) = (128, 64, 0.15);
    let mut lattice = Lattice::new(
        nx,
        ny,
        Relaxation {
            tau: 0.50001,
            smagorinsky: 0.0,
        },
    );
    let mut seed = 12345u64;
    for y in 0..ny {
        for x in 0..nx {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((seed >> 33) as f64 / (1u64 << 31) as f64) - 0.5;
            lattice.set_equilibrium(x, y, 1.0, speed, 1e-3 * speed * noise);
        }
    }
    let before = cross_stream_noise(&lattice, speed);
    for _ in 0..3000 {
        lattice.step();
    }
    let after = cross_stream_noise(&lattice, speed);
    println!("cross-stream noise at Mach 0.26, tau - 1/2 = 1e-5: {before:.2e} -> {after:.2e}");
    assert!(
        after < before,
        "the noise grew from {before:.2e} to {after:.2e}"
    );
}
