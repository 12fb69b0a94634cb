//! What the solver needs to build a flow (geometry, grid, fluid, numerics; SI units) and the
//! checks that refuse values it cannot run with.

use serde::{Deserialize, Serialize};

use crate::finite_wing::FiniteWing;
use crate::geometry::{Domain, Geometry, PartKind};

/// What the solver needs: the geometry and the numerical and physical settings (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowSettings {
    /// The parts and the domain around them.
    pub geometry: Geometry,
    /// Grid spacing (m).
    pub resolution: f64,
    /// Air density (kg/m^3).
    pub density: f64,
    /// Kinematic viscosity of the air (m^2/s).
    pub viscosity: f64,
    /// The widths each part's 2D loads per metre are multiplied by (m).
    pub spans: Spans,
    /// Lattice Mach number of the fastest free-stream speed: sets the time step.
    pub mach_limit: f64,
    /// The fastest free-stream speed of the run (m/s).
    pub fastest_speed: f64,
    /// Smagorinsky constant of the subgrid model.
    pub smagorinsky: f64,
    /// Inflow turbulence: intensity (rms velocity over the speed, 0 for none) and integral
    /// length scale (m).
    pub turbulence: (f64, f64),
    /// How many levels of the geometry's refined boxes are used (0: a uniform grid).
    #[serde(default)]
    pub refinement_levels: u32,
    /// The share of the non-equilibrium stress taken from central differences of the
    /// velocity (the hybrid recursive regularized collision,
    /// [`crate::collision::collide_hybrid`]); 0: all from the populations.
    #[serde(default)]
    pub hybrid_share: f64,
}

impl FlowSettings {
    /// Air at sea level ([`SEA_LEVEL_DENSITY`], [`SEA_LEVEL_VISCOSITY`]) around `geometry` on
    /// a grid of `resolution` m, with the Flow FMU's numerical defaults ([`DEFAULT_MACH_LIMIT`]
    /// on `fastest_speed` m/s, [`DEFAULT_SMAGORINSKY`], steady inflow, the geometry's default
    /// refinement and hybrid share) and every part's loads over `span` m.
    pub fn in_air(geometry: Geometry, resolution: f64, span: f64, fastest_speed: f64) -> Self {
        Self {
            refinement_levels: geometry.default_refinement_levels,
            resolution,
            density: SEA_LEVEL_DENSITY,
            viscosity: SEA_LEVEL_VISCOSITY,
            spans: Spans::uniform(span),
            mach_limit: DEFAULT_MACH_LIMIT,
            fastest_speed,
            smagorinsky: DEFAULT_SMAGORINSKY,
            turbulence: (0.0, 0.1),
            hybrid_share: geometry.default_hybrid_share,
            geometry,
        }
    }
}

/// How each kind of part's 2D loads per metre become the 3D car's: the width they are
/// multiplied by (m), which differs between the body (its drag-matched width) and the wing
/// (its span), and the wing's finite-span correction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spans {
    /// The body's (m).
    pub body: f64,
    /// The wing's (m).
    pub wing: f64,
    /// The wing's finite-span correction ([`crate::finite_wing`]); `None`: its section's
    /// loads times its width.
    #[serde(default)]
    pub finite_wing: Option<FiniteWing>,
}

impl Spans {
    /// `span` m for every part, without the wing's finite-span correction.
    pub fn uniform(span: f64) -> Self {
        Self {
            body: span,
            wing: span,
            finite_wing: None,
        }
    }

    /// The span of a part of `kind` (m).
    pub fn of(&self, kind: PartKind) -> f64 {
        match kind {
            PartKind::Body => self.body,
            PartKind::Wing => self.wing,
        }
    }
}

/// Air's density at sea level in the standard atmosphere (kg/m^3).
pub const SEA_LEVEL_DENSITY: f64 = 1.225;

/// Air's kinematic viscosity at sea level, rounded (m^2/s).
pub const SEA_LEVEL_VISCOSITY: f64 = 1.5e-5;

/// The lattice Mach number of the fastest free stream by default: the lattice's
/// compressibility error, of order Mach^2, stays near 1 %.
pub const DEFAULT_MACH_LIMIT: f64 = 0.1;

/// The Smagorinsky constant of the subgrid model by default.
pub const DEFAULT_SMAGORINSKY: f64 = 0.1;

/// A settings value the solver cannot run with.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// A part does not fit inside the domain at its initial pose.
    #[error(
        "part \"{part}\" does not fit inside the flow domain at heave = {heave} m, pitch = {pitch} rad: enlarge domain_* or reduce the initial heave and pitch"
    )]
    PartOutside {
        /// The part.
        part: String,
        /// The initial heave (m).
        heave: f64,
        /// The initial pitch (rad).
        pitch: f64,
    },
    /// A refined box cannot be built.
    #[error("refined box {index} (level {level}, x {x:?} m, z {z:?} m): {reason}")]
    Refinement {
        /// The box's place in the geometry's list.
        index: usize,
        /// Its level.
        level: u32,
        /// Its x range (m).
        x: (f64, f64),
        /// Its z range (m).
        z: (f64, f64),
        /// What is wrong.
        reason: String,
    },
    /// A value outside its range, by variable name.
    #[error("{name} = {value}{unit} is invalid: {reason}")]
    OutOfRange {
        /// The variable.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Its unit, with a leading space (empty for dimensionless values).
        unit: String,
        /// What is wrong.
        reason: String,
    },
}

/// `Ok` when `ok` holds and `value` is finite, else the out-of-range error naming `name`.
fn require(
    ok: bool,
    name: &'static str,
    value: f64,
    unit: &'static str,
    reason: impl FnOnce() -> String,
) -> Result<(), SettingsError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SettingsError::OutOfRange {
            name,
            value,
            unit: if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            },
            reason: reason(),
        })
    }
}

/// The highest lattice Mach number of the free stream the solver runs with: beyond it the
/// weakly compressible lattice turns inaccurate and soon unstable.
pub const MAX_MACH: f64 = 0.4;

/// The largest lattice the solver accepts (cells): about 1.7 GB of populations and fields,
/// and as much again for each saved FMU state.
pub const MAX_CELLS: usize = 20_000_000;

/// The largest `mach_limit` accepted: beyond it the lattice is no longer only weakly
/// compressible at the fastest speed of the run.
pub const MAX_MACH_LIMIT: f64 = 0.3;

/// The largest hybrid share accepted: all of the stress from the central differences.
pub const MAX_HYBRID_SHARE: f64 = 1.0;

/// The largest Smagorinsky constant accepted (the usual values are 0.1 to 0.2).
pub const MAX_SMAGORINSKY: f64 = 0.5;

/// The largest inflow turbulence intensity accepted (rms velocity over the speed).
pub const MAX_TURBULENCE_INTENSITY: f64 = 0.2;

/// Fails on the first setting outside its range, naming it by its FMU variable.
pub(super) fn check_settings(s: &FlowSettings) -> Result<(), SettingsError> {
    require(s.resolution > 0.0, "resolution", s.resolution, "m", || {
        "the grid spacing must be positive".into()
    })?;
    require(s.density > 0.0, "density", s.density, "kg/m3", || {
        "must be positive".into()
    })?;
    require(s.viscosity > 0.0, "viscosity", s.viscosity, "m2/s", || {
        "must be positive".into()
    })?;
    require(s.spans.body > 0.0, "span_body", s.spans.body, "m", || {
        "must be positive".into()
    })?;
    require(s.spans.wing > 0.0, "span_wing", s.spans.wing, "m", || {
        "must be positive".into()
    })?;
    require(
        s.mach_limit > 0.0 && s.mach_limit <= MAX_MACH_LIMIT,
        "mach_limit",
        s.mach_limit,
        "",
        || format!("must be in (0, {MAX_MACH_LIMIT}]: the lattice is only weakly compressible"),
    )?;
    require(
        s.fastest_speed > 0.0,
        "max_speed",
        s.fastest_speed,
        "m/s",
        || {
            "the fastest free-stream speed must be positive (set max_speed or a positive initial speed)".into()
        },
    )?;
    let (intensity, length) = s.turbulence;
    require(
        (0.0..=MAX_TURBULENCE_INTENSITY).contains(&intensity),
        "turbulence_intensity",
        intensity,
        "",
        || format!("must be in [0, {MAX_TURBULENCE_INTENSITY}]"),
    )?;
    require(
        intensity == 0.0 || length > 0.0,
        "turbulence_length",
        length,
        "m",
        || "must be positive when turbulence_intensity is".into(),
    )?;
    require(
        (0.0..=MAX_SMAGORINSKY).contains(&s.smagorinsky),
        "smagorinsky",
        s.smagorinsky,
        "",
        || format!("must be in [0, {MAX_SMAGORINSKY}]"),
    )?;
    require(
        (0.0..=MAX_HYBRID_SHARE).contains(&s.hybrid_share),
        "hybrid_share",
        s.hybrid_share,
        "",
        || format!("must be in [0, {MAX_HYBRID_SHARE}]"),
    )
}

/// Fails when a domain length is not positive.
pub(super) fn check_domain(d: &Domain) -> Result<(), SettingsError> {
    for (name, value) in [
        ("domain_upstream", d.upstream),
        ("domain_downstream", d.downstream),
        ("domain_below", d.below),
        ("domain_above", d.above),
    ] {
        require(value > 0.0, name, value, "m", || "must be positive".into())?;
    }
    Ok(())
}

/// The lattice's columns and rows for `domain` at grid spacing `dx` (m): one column per
/// spacing plus the inlet, one row per spacing plus the floor and ceiling rows.
pub(super) fn lattice_size(domain: &Domain, dx: f64) -> Result<(usize, usize), SettingsError> {
    let nx = (domain.length() / dx).round() + 1.0;
    let ny = (domain.height() / dx).round() + 2.0;
    require(nx * ny <= MAX_CELLS as f64, "resolution", dx, "m", || {
        format!(
            "the {:.3} m x {:.3} m domain (domain_*) needs {nx} x {ny} cells, more than {MAX_CELLS}",
            domain.length(),
            domain.height()
        )
    })?;
    require(nx >= 16.0 && ny >= 16.0, "resolution", dx, "m", || {
        format!("the domain is only {nx} x {ny} cells; at least 16 x 16 are needed")
    })?;
    Ok((nx as usize, ny as usize))
}
