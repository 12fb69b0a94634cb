//! The collision operator: recursive regularized BGK (Latt & Chopard 2006; Malaspinas 2015)
//! with a Smagorinsky eddy viscosity and Guo et al. (2002) body forcing.
//!
//! Why regularized: plain BGK turns unstable at the high Reynolds numbers of the study (1e4 for
//! the beam, 1e7 for the car) on under-resolved grids, because the non-hydrodynamic (ghost)
//! parts of the non-equilibrium populations grow unchecked. Regularization rebuilds the
//! non-equilibrium part from the viscous stress alone, which removes them at the cost of one
//! second-moment computation per cell; the Smagorinsky model (Hou et al. 1996) raises the
//! local relaxation time with the strain rate, read from the same stress, to model the
//! unresolved scales. With `smagorinsky = 0` the operator is regularized BGK.
//!
//! Why recursive: the plain (projected) regularization keeps only the second-order Hermite
//! moments, and its Galilean-invariance error at a free-stream Mach number of 0.1 makes it
//! unstable when the relaxation time nears 1/2, as it does for air on any practical grid
//! (tau - 1/2 = 1.3e-4 for the beam at 5 mm): a uniform stream with 1e-3 noise grew to
//! 20 % velocity noise in 2000 steps. Adding the third-order moments of the equilibrium
//! (`rho ux^2 uy`, `rho ux uy^2`) and of the non-equilibrium part, rebuilt recursively from the
//! stress, removes that error; the same noise then decays (measured at tau - 1/2 = 1e-5 and
//! Mach 0.26, `tests/basics.rs`). The third-order terms leave density, momentum and stress
//! unchanged, so viscosity and forcing are as before.

/// D2Q9 lattice velocities (x, y).
pub const VELOCITIES: [(i32, i32); 9] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (-1, 1),
    (-1, -1),
    (1, -1),
];
/// D2Q9 weights.
pub const WEIGHTS: [f64; 9] = [
    4.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 9.0,
    1.0 / 36.0,
    1.0 / 36.0,
    1.0 / 36.0,
    1.0 / 36.0,
];
/// The direction opposite to each direction.
pub const OPPOSITE: [usize; 9] = [0, 3, 4, 1, 2, 7, 8, 5, 6];

/// Relaxation settings in lattice units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Relaxation {
    /// Molecular relaxation time: kinematic viscosity nu = (tau - 1/2) / 3.
    pub tau: f64,
    /// Smagorinsky constant (0 disables the subgrid model; 0.1-0.17 is usual).
    pub smagorinsky: f64,
}

impl Relaxation {
    /// The relaxation time for kinematic viscosity `nu` (lattice units).
    pub fn for_viscosity(nu: f64, smagorinsky: f64) -> Self {
        Self {
            tau: 3.0 * nu + 0.5,
            smagorinsky,
        }
    }

    /// The molecular kinematic viscosity (lattice units).
    pub fn viscosity(&self) -> f64 {
        (self.tau - 0.5) / 3.0
    }
}

/// The macroscopic moments of a cell: density and (force-corrected) velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// Density (lattice units, 1 at rest).
    pub rho: f64,
    /// Velocity x (lattice units).
    pub ux: f64,
    /// Velocity y (lattice units).
    pub uy: f64,
}

/// Equilibrium population of direction `i`: the Hermite expansion to second order in u
/// plus the two third-order terms D2Q9 supports (`rho ux^2 uy`, `rho ux uy^2`).
#[inline]
pub fn equilibrium(i: usize, rho: f64, ux: f64, uy: f64) -> f64 {
    let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
    let cu = cx * ux + cy * uy;
    let (h_xxy, h_xyy) = third_order_hermite(i);
    WEIGHTS[i]
        * rho
        * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy)
            + 13.5 * ux * uy * (h_xxy * ux + h_xyy * uy))
}

/// The third-order Hermite polynomials `(cx^2 - 1/3) cy` and `cx (cy^2 - 1/3)` of direction
/// `i`.
#[inline]
pub fn third_order_hermite(i: usize) -> (f64, f64) {
    let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
    ((cx * cx - 1.0 / 3.0) * cy, cx * (cy * cy - 1.0 / 3.0))
}

/// What a wall moving with `(ux, uy)` adds to the population it bounces back into direction
/// `i`: the difference of the equilibria (density 1) of `i` and its opposite, so a wall
/// moving with a uniform stream leaves it undisturbed.
#[inline]
pub fn moving_wall_term(i: usize, ux: f64, uy: f64) -> f64 {
    equilibrium(i, 1.0, ux, uy) - equilibrium(OPPOSITE[i], 1.0, ux, uy)
}

/// The non-equilibrium population of direction `i` rebuilt from a viscous stress
/// `[xx, yy, xy]` alone (lattice units): `9/2 w_i (c_i c_i - I/3) : stress`.
#[inline]
pub fn stress_part(i: usize, [pxx, pyy, pxy]: [f64; 3]) -> f64 {
    let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
    4.5 * WEIGHTS[i]
        * ((cx * cx - 1.0 / 3.0) * pxx + (cy * cy - 1.0 / 3.0) * pyy + 2.0 * cx * cy * pxy)
}

/// The magic parameter `Lambda = (tau+ - 1/2)(tau- - 1/2)` of the nodes next to a body's
/// wall (see [`collide_at_wall`]). 3/16 is the value at which bounce-back from a wall half way
/// between nodes is exact for Poiseuille flow at every viscosity (Ginzburg & d'Humieres 2003)
/// when the bulk is TRT too. Next to this solver's regularized bulk it is not: the cut-wall
/// Poiseuille error at q = 1/2 and tau 0.52 falls only from 1.30e-2 to 1.16e-2
/// (`docs/validation.md`).
pub const WALL_MAGIC: f64 = 3.0 / 16.0;

/// Collides the populations `f` (full values, not deviations) of one cell under the body
/// force `(fx, fy)` (lattice units) and returns the post-collision populations and moments.
#[inline]
pub fn collide(f: &[f64; 9], relaxation: Relaxation, force: (f64, f64)) -> ([f64; 9], Moments) {
    relax(&CellState::of(f, relaxation, force), force)
}

/// [`collide`] with the hybrid recursive regularized stress of Jacob, Malaspinas & Sagaut
/// (2018, J. Turbulence 19:1051): the share `hybrid` of the non-equilibrium stress is the
/// viscous stress `-(2/3) rho tau S` of the strain rate `strain` = `[du/dx, dv/dy, (du/dy +
/// dv/dx) / 2]` (per cell and step) from central differences of the velocity, the rest the
/// populations' own.
///
/// Why: at air's viscosity tau is within 1e-4 of 1/2, where the regularized collision
/// returns the non-equilibrium stress with its sign flipped and barely damped; a stress
/// pattern that alternates from cell to cell (a checkerboard, which walls and refinement
/// interfaces send out) then lives on. Central differences do not see such a pattern, so the
/// blend damps it by `1 - hybrid` per step, and leaves the viscous stress of a resolved flow,
/// which both estimates agree on, as it is.
#[inline]
pub fn collide_hybrid(
    f: &[f64; 9],
    relaxation: Relaxation,
    force: (f64, f64),
    strain: [f64; 3],
    hybrid: f64,
) -> ([f64; 9], Moments) {
    let mut state = CellState::of(f, relaxation, force);
    let scale = hybrid * (-2.0 / 3.0) * state.moments.rho * state.tau;
    for (component, s) in state.stress.iter_mut().zip(strain) {
        *component = (1.0 - hybrid) * *component + scale * s;
    }
    relax(&state, force)
}

/// The regularized relaxation of a cell whose moments, stress and relaxation time `state`
/// holds.
#[inline]
fn relax(state: &CellState, force: (f64, f64)) -> ([f64; 9], Moments) {
    let omega = 1.0 / state.tau;
    let Moments { ux, uy, .. } = state.moments;
    let [pxx, pyy, pxy] = state.stress;
    let (fx, fy) = force;
    // Third-order Hermite coefficients of the non-equilibrium part, rebuilt recursively from
    // the stress (Malaspinas 2015).
    let neq_xxy = 2.0 * ux * pxy + uy * pxx;
    let neq_xyy = 2.0 * uy * pxy + ux * pyy;
    let mut out = [0.0; 9];
    for i in 0..9 {
        let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
        let (h_xxy, h_xyy) = third_order_hermite(i);
        // The non-equilibrium part rebuilt from its first moment (-F/2 with Guo forcing),
        // the viscous stress and the stress's recursive third-order moments only.
        let neq = 3.0 * WEIGHTS[i] * (cx * (-0.5 * fx) + cy * (-0.5 * fy))
            + stress_part(i, state.stress)
            + 13.5 * WEIGHTS[i] * (h_xxy * neq_xxy + h_xyy * neq_xyy);
        // Guo's term written out rather than as `odd_source + even_source`: the same value,
        // but this order of operations is what the f32 kernel and every recorded result use.
        let cu = cx * ux + cy * uy;
        let source = (1.0 - 0.5 * omega)
            * WEIGHTS[i]
            * (3.0 * ((cx - ux) * fx + (cy - uy) * fy) + 9.0 * cu * (cx * fx + cy * fy));
        out[i] = state.feq[i] + (1.0 - omega) * neq + source;
    }
    (out, state.moments)
}

/// Collides a fluid cell next to a body's wall, as [`collide`] but with the odd
/// (antisymmetric) non-equilibrium part kept and relaxed with its own time `tau-`, set so that
/// `(tau - 1/2)(tau- - 1/2)` is [`WALL_MAGIC`] whatever `tau` is (two-relaxation-time, TRT).
///
/// Why: interpolated bounce-back places the wall where it should be only to within an error
/// that depends on that product (Ginzburg & d'Humieres 2003). The regularized operator
/// discards the odd part, which is relaxation with `tau- = 1`, so the product is
/// `(tau - 1/2) / 2` and the wall moves with the viscosity: at fixed spacing the DFG 2D-2
/// lift swing fell from 0.976 to 0.816 between tau 0.54 and 0.505 (`docs/validation.md`).
/// The even part stays regularized (stress only), which keeps the operator's stability.
#[inline]
pub fn collide_at_wall(
    f: &[f64; 9],
    relaxation: Relaxation,
    force: (f64, f64),
) -> ([f64; 9], Moments) {
    let state = CellState::of(f, relaxation, force);
    let omega_plus = 1.0 / state.tau;
    let omega_minus = 1.0 / (0.5 + WALL_MAGIC / (state.tau - 0.5));
    let Moments { ux, uy, .. } = state.moments;
    let mut out = [0.0; 9];
    for i in 0..9 {
        let o = OPPOSITE[i];
        let odd_neq = 0.5 * ((f[i] - state.feq[i]) - (f[o] - state.feq[o]));
        out[i] = state.feq[i]
            + (1.0 - omega_plus) * stress_part(i, state.stress)
            + (1.0 - omega_minus) * odd_neq
            + (1.0 - 0.5 * omega_plus) * even_source(i, ux, uy, force)
            + (1.0 - 0.5 * omega_minus) * odd_source(i, force);
    }
    (out, state.moments)
}

/// The non-equilibrium stress `[xx, yy, xy]` of the populations `f` (full values) under the
/// body force `force`, corrected for the forcing as [`collide`] computes it (lattice units).
pub(crate) fn forced_stress(f: &[f64; 9], force: (f64, f64)) -> [f64; 3] {
    let unused_tau = Relaxation {
        tau: 1.0,
        smagorinsky: 0.0,
    };
    CellState::of(f, unused_tau, force).stress
}

/// What a collision needs to know of one cell before it relaxes: moments, equilibria, the
/// non-equilibrium stress and the local (Smagorinsky) relaxation time.
struct CellState {
    moments: Moments,
    feq: [f64; 9],
    /// Non-equilibrium stress `[xx, yy, xy]`, corrected for the forcing (Guo scheme).
    stress: [f64; 3],
    /// Relaxation time of the viscous stress, molecular plus eddy.
    tau: f64,
}

impl CellState {
    #[inline]
    fn of(f: &[f64; 9], relaxation: Relaxation, force: (f64, f64)) -> Self {
        // Summed as deviations from the weights, so a cell at rest (f = w) has exactly rho = 1
        // and collides to exactly f = w: a sum of the weights themselves rounds to 1 +- 1e-16,
        // and deviations of that size in fluid at rest turn into subnormal products (very slow
        // on x86) in the f32 kernel.
        let rho = 1.0 + f.iter().zip(WEIGHTS).map(|(f, w)| f - w).sum::<f64>();
        let mut jx = 0.0;
        let mut jy = 0.0;
        for i in 1..9 {
            jx += VELOCITIES[i].0 as f64 * f[i];
            jy += VELOCITIES[i].1 as f64 * f[i];
        }
        let (fx, fy) = force;
        let ux = (jx + 0.5 * fx) / rho;
        let uy = (jy + 0.5 * fy) / rho;
        let mut pxx = 0.5 * (fx * ux + ux * fx);
        let mut pyy = 0.5 * (fy * uy + uy * fy);
        let mut pxy = 0.5 * (fx * uy + ux * fy);
        let mut feq = [0.0; 9];
        for i in 0..9 {
            feq[i] = equilibrium(i, rho, ux, uy);
            let neq = f[i] - feq[i];
            let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
            pxx += cx * cx * neq;
            pyy += cy * cy * neq;
            pxy += cx * cy * neq;
        }
        let tau0 = relaxation.tau;
        let tau = if relaxation.smagorinsky > 0.0 {
            let norm = (pxx * pxx + pyy * pyy + 2.0 * pxy * pxy).sqrt();
            let c = relaxation.smagorinsky;
            0.5 * (tau0
                + (tau0 * tau0 + 18.0 * std::f64::consts::SQRT_2 * c * c * norm / rho).sqrt())
        } else {
            tau0
        };
        Self {
            moments: Moments { rho, ux, uy },
            feq,
            stress: [pxx, pyy, pxy],
            tau,
        }
    }
}

/// The odd part of Guo's forcing term for direction `i`, before its `(1 - omega/2)` factor.
#[inline]
fn odd_source(i: usize, (fx, fy): (f64, f64)) -> f64 {
    let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
    3.0 * WEIGHTS[i] * (cx * fx + cy * fy)
}

/// The even part of Guo's forcing term for direction `i` at velocity `(ux, uy)`, before its
/// `(1 - omega/2)` factor.
#[inline]
fn even_source(i: usize, ux: f64, uy: f64, (fx, fy): (f64, f64)) -> f64 {
    let (cx, cy) = (VELOCITIES[i].0 as f64, VELOCITIES[i].1 as f64);
    let cu = cx * ux + cy * uy;
    WEIGHTS[i] * (-3.0 * (ux * fx + uy * fy) + 9.0 * cu * (cx * fx + cy * fy))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_equilibrium_has_the_right_moments() {
        let (rho, ux, uy) = (1.02, 0.03, -0.05);
        let f: Vec<f64> = (0..9).map(|i| equilibrium(i, rho, ux, uy)).collect();
        let sum: f64 = f.iter().sum();
        let jx: f64 = (0..9).map(|i| VELOCITIES[i].0 as f64 * f[i]).sum();
        let jy: f64 = (0..9).map(|i| VELOCITIES[i].1 as f64 * f[i]).sum();
        assert!((sum - rho).abs() < 1e-15);
        assert!((jx - rho * ux).abs() < 1e-15 && (jy - rho * uy).abs() < 1e-15);
    }

    #[test]
    fn collision_conserves_mass_and_momentum_without_force() {
        let mut f = [0.0; 9];
        for (i, value) in f.iter_mut().enumerate() {
            *value = equilibrium(i, 1.0, 0.02, 0.01) + 1e-3 * ((i as f64) - 4.0).sin();
        }
        let (out, _) = collide(
            &f,
            Relaxation {
                tau: 0.7,
                smagorinsky: 0.15,
            },
            (0.0, 0.0),
        );
        let moments = |g: &[f64; 9]| {
            let rho: f64 = g.iter().sum();
            let jx: f64 = (0..9).map(|i| VELOCITIES[i].0 as f64 * g[i]).sum();
            let jy: f64 = (0..9).map(|i| VELOCITIES[i].1 as f64 * g[i]).sum();
            (rho, jx, jy)
        };
        let (a, b) = (moments(&f), moments(&out));
        assert!(
            (a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-15 && (a.2 - b.2).abs() < 1e-15
        );
    }

    #[test]
    fn the_force_adds_its_momentum() {
        let f: [f64; 9] = std::array::from_fn(|i| equilibrium(i, 1.0, 0.0, 0.0));
        let (out, _) = collide(
            &f,
            Relaxation {
                tau: 0.8,
                smagorinsky: 0.0,
            },
            (1e-4, -2e-4),
        );
        let jx: f64 = (0..9).map(|i| VELOCITIES[i].0 as f64 * out[i]).sum();
        let jy: f64 = (0..9).map(|i| VELOCITIES[i].1 as f64 * out[i]).sum();
        assert!(
            (jx - 1e-4).abs() < 1e-12 && (jy + 2e-4).abs() < 1e-12,
            "{jx} {jy}"
        );
    }

    /// A cell's populations: the equilibrium at `(rho, ux, uy)` plus `perturbation`.
    fn perturbed(rho: f64, ux: f64, uy: f64, perturbation: [f64; 9]) -> [f64; 9] {
        std::array::from_fn(|i| equilibrium(i, rho, ux, uy) + perturbation[i])
    }

    fn first_moments(g: &[f64; 9]) -> (f64, f64, f64) {
        let rho: f64 = g.iter().sum();
        let jx: f64 = (0..9).map(|i| VELOCITIES[i].0 as f64 * g[i]).sum();
        let jy: f64 = (0..9).map(|i| VELOCITIES[i].1 as f64 * g[i]).sum();
        (rho, jx, jy)
    }

    #[test]
    fn the_wall_collision_conserves_mass_and_adds_the_force() {
        let noise: [f64; 9] = std::array::from_fn(|i| 1e-3 * ((i as f64) - 4.0).sin());
        let f = perturbed(1.0, 0.02, 0.01, noise);
        let relaxation = Relaxation {
            tau: 0.5001,
            smagorinsky: 0.15,
        };
        let (rho, jx, jy) = first_moments(&f);
        let (out, _) = collide_at_wall(&f, relaxation, (0.0, 0.0));
        let after = first_moments(&out);
        assert!((after.0 - rho).abs() < 1e-15, "mass {}", after.0 - rho);
        assert!((after.1 - jx).abs() < 1e-15 && (after.2 - jy).abs() < 1e-15);
        let (out, _) = collide_at_wall(&f, relaxation, (1e-4, -2e-4));
        let after = first_moments(&out);
        assert!(
            (after.1 - jx - 1e-4).abs() < 1e-12 && (after.2 - jy + 2e-4).abs() < 1e-12,
            "{after:?}"
        );
    }

    /// The third-order (odd) non-equilibrium part relaxes with tau- = 1/2 + Lambda/(tau - 1/2)
    /// at the wall and is rebuilt from the stress (here: removed) in the bulk.
    #[test]
    fn the_wall_collision_relaxes_the_odd_part_with_the_magic_parameter() {
        // (cx^2 - 1/3) cy weighted: odd, no mass, no momentum, no stress.
        let odd: [f64; 9] = std::array::from_fn(|i| 1e-4 * WEIGHTS[i] * third_order_hermite(i).0);
        let f = perturbed(1.0, 0.0, 0.0, odd);
        let relaxation = Relaxation {
            tau: 0.52,
            smagorinsky: 0.0,
        };
        let tau_minus = 0.5 + WALL_MAGIC / (relaxation.tau - 0.5);
        let (wall, _) = collide_at_wall(&f, relaxation, (0.0, 0.0));
        let (bulk, _) = collide(&f, relaxation, (0.0, 0.0));
        for i in 0..9 {
            let kept = (1.0 - 1.0 / tau_minus) * odd[i];
            assert!((wall[i] - WEIGHTS[i] - kept).abs() < 1e-17, "wall {i}");
            assert!((bulk[i] - WEIGHTS[i]).abs() < 1e-17, "bulk {i}");
        }
    }

    /// Without odd non-equilibrium content the wall and bulk collisions agree: they differ
    /// only in what they do with it.
    #[test]
    fn the_wall_collision_matches_the_bulk_on_a_viscous_stress() {
        let stress = [2e-4, -1e-4, 3e-4];
        let f: [f64; 9] =
            std::array::from_fn(|i| equilibrium(i, 1.01, 0.0, 0.0) + stress_part(i, stress));
        let relaxation = Relaxation {
            tau: 0.53,
            smagorinsky: 0.1,
        };
        let (wall, _) = collide_at_wall(&f, relaxation, (0.0, 0.0));
        let (bulk, _) = collide(&f, relaxation, (0.0, 0.0));
        for i in 0..9 {
            assert!(
                (wall[i] - bulk[i]).abs() < 1e-16,
                "{i}: {} {}",
                wall[i],
                bulk[i]
            );
        }
    }
}
