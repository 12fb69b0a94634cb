//! The Flow FMU's parameters as the host sets them, and the start values the variable table
//! declares and a new instance holds.

use serde::{Deserialize, Serialize};

use flow_solver::finite_wing::FiniteWing;
use flow_solver::simulation::settings::{
    DEFAULT_MACH_LIMIT, DEFAULT_SMAGORINSKY, SEA_LEVEL_DENSITY, SEA_LEVEL_VISCOSITY, Spans,
};
use fmi2::SlaveError;

/// The parameters as the host sets them (SI units; 0 for a domain length means the
/// configuration's default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowParameters {
    /// The `configuration` name.
    pub configuration: String,
    /// The `model`: `cfd` (the flow solved) or `quasi-steady` (a coefficient map).
    pub model: String,
    /// Grid spacing of the base grid (m; 0: the configuration's default).
    pub resolution: f64,
    /// Levels of the configuration's refined boxes used (each halves the spacing; -1: the
    /// configuration's default, 0: a uniform grid).
    pub refinement_levels: i32,
    /// Air density (kg/m^3).
    pub density: f64,
    /// Kinematic viscosity (m^2/s).
    pub viscosity: f64,
    /// Span every part's 2D loads are multiplied by (m; 0: each part's default, the beam's
    /// length, the car body's effective width and the car wing's span).
    pub span: f64,
    /// The body's own span (m; 0: `span`, or its default).
    pub span_body: f64,
    /// The wing's own span (m; 0: `span`, or its default).
    pub span_wing: f64,
    /// The `wing_model`: `finite` (the section corrected to the wing's aspect ratio) or
    /// `section` (the section's loads times the span).
    pub wing_model: String,
    /// Lattice Mach number of the fastest free stream.
    pub mach_limit: f64,
    /// The fastest free-stream speed of the run (m/s); 0 takes the initial `speed`.
    pub max_speed: f64,
    /// Smagorinsky constant.
    pub smagorinsky: f64,
    /// Share of the non-equilibrium stress from the velocity's central differences; -1: the
    /// configuration's default.
    pub hybrid_share: f64,
    /// Domain length ahead of the reference point (m; 0: default).
    pub domain_upstream: f64,
    /// Domain length behind the reference point (m; 0: default).
    pub domain_downstream: f64,
    /// Domain height below the reference point (m; 0: default).
    pub domain_below: f64,
    /// Domain height above the reference point (m; 0: default).
    pub domain_above: f64,
    /// Flow time run at the initial inputs before the start (s).
    pub warmup_time: f64,
    /// Where flow-field pictures and VTK files go (empty: nowhere).
    pub output_dir: String,
    /// `model = quasi-steady`: a map file to use instead of the FMU's own (empty: the FMU's).
    pub map_file: String,
    /// Where warmed-up flows are cached (empty: the user's cache directory; `off`: no
    /// cache).
    pub cache_dir: String,
    /// Interval between flow-field outputs (s).
    pub output_interval: f64,
    /// Inflow turbulence intensity (rms velocity over the speed; 0: steady inflow).
    pub turbulence_intensity: f64,
    /// Integral length scale of the inflow turbulence (m).
    pub turbulence_length: f64,
    /// Car: distance of the centre of gravity behind the front axle (m), as the Vehicle FMU's
    /// parameter of the same name.
    pub cg_to_front_axle: f64,
    /// Car: height of the centre of gravity above the road (m), as the Vehicle FMU's.
    pub cg_height: f64,
}

/// The start values of the parameters and inputs: the variable table declares them, and a
/// new instance holds them ([`FlowParameters::default`], [`start::kinematics`]).
pub mod start {
    use super::*;
    use flow_solver::kinematics::Kinematics;

    /// `configuration`: the study's square-beam rig.
    pub const CONFIGURATION: &str = "beam";
    /// `model`: the flow solved.
    pub const MODEL: &str = "cfd";
    /// `wing_model`: the wing of finite span.
    pub const WING_MODEL: &str = "finite";
    /// `resolution` (m): the configuration's default.
    pub const RESOLUTION: f64 = 0.0;
    /// `refinement_levels`: the configuration's default.
    pub const REFINEMENT_LEVELS: i32 = -1;
    /// `density` (kg/m^3).
    pub const DENSITY: f64 = SEA_LEVEL_DENSITY;
    /// `viscosity` (m^2/s).
    pub const VISCOSITY: f64 = SEA_LEVEL_VISCOSITY;
    /// `span` (m): the configuration's default.
    pub const SPAN: f64 = 0.0;
    /// `span_body` and `span_wing` (m): `span`, or each part's default.
    pub const PART_SPAN: f64 = 0.0;
    /// `mach_limit`.
    pub const MACH_LIMIT: f64 = DEFAULT_MACH_LIMIT;
    /// `max_speed` (m/s): the initial speed.
    pub const MAX_SPEED: f64 = 0.0;
    /// `smagorinsky`.
    pub const SMAGORINSKY: f64 = DEFAULT_SMAGORINSKY;
    /// `hybrid_share`: the configuration's default (the car's
    /// [`flow_solver::geometry::car::HYBRID_SHARE`], none for the beam).
    pub const HYBRID_SHARE: f64 = -1.0;
    /// `domain_upstream`, `domain_downstream`, `domain_below`, `domain_above` (m): the
    /// configuration's defaults.
    pub const DOMAIN: f64 = 0.0;
    /// `warmup_time` (s).
    pub const WARMUP_TIME: f64 = 0.0;
    /// `output_interval` (s).
    pub const OUTPUT_INTERVAL: f64 = 0.05;
    /// `turbulence_intensity`: steady inflow.
    pub const TURBULENCE_INTENSITY: f64 = 0.0;
    /// `turbulence_length` (m): the study's tunnel.
    pub const TURBULENCE_LENGTH: f64 = 0.05;
    /// `cg_to_front_axle` (m): the Vehicle FMU's default, 0.44 of its 2.370 m wheelbase.
    pub const CG_TO_FRONT_AXLE: f64 = 0.44 * 2.370;
    /// `cg_height` (m): the Vehicle FMU's default.
    pub const CG_HEIGHT: f64 = 0.48;
    /// `speed` (m/s): the beam rig's tunnel speed.
    pub const SPEED: f64 = 4.0;
    /// `accel`, `heave`, `heave_rate`, `pitch`, `pitch_rate`, `wing_angle`, `wing_rate`: at
    /// rest in the design pose, as [`Kinematics::default`] holds them.
    pub const REST: f64 = 0.0;

    /// The kinematic inputs at their start values: `speed` at [`SPEED`], everything else at
    /// rest in the design pose.
    pub fn kinematics() -> Kinematics {
        Kinematics {
            speed: SPEED,
            ..Kinematics::default()
        }
    }
}

impl FlowParameters {
    /// How each part's 2D loads become the 3D car's: the body's width is `span_body`, else
    /// `span`, else `body_default` (m); the wing's is `span_wing`, else `span`, else the
    /// configuration's `wing` span (or `body_default` without one); `wing_model = finite`
    /// corrects the wing for its span.
    pub fn spans(&self, body_default: f64, wing: Option<FiniteWing>) -> Result<Spans, SlaveError> {
        let own = |given: f64, default: f64| match (given, self.span) {
            (0.0, 0.0) => default,
            (0.0, every) => every,
            (given, _) => given,
        };
        let wing_span = own(self.span_wing, wing.map_or(body_default, |wing| wing.span));
        let finite_wing = match self.wing_model.as_str() {
            "finite" => wing.map(|wing| FiniteWing {
                span: wing_span,
                ..wing
            }),
            "section" => None,
            other => {
                return Err(SlaveError::new(format!(
                    "wing_model = \"{other}\" is unknown: use finite or section"
                )));
            }
        };
        Ok(Spans {
            body: own(self.span_body, body_default),
            wing: wing_span,
            finite_wing,
        })
    }
}

impl Default for FlowParameters {
    fn default() -> Self {
        Self {
            configuration: start::CONFIGURATION.into(),
            model: start::MODEL.into(),
            resolution: start::RESOLUTION,
            refinement_levels: start::REFINEMENT_LEVELS,
            density: start::DENSITY,
            viscosity: start::VISCOSITY,
            span: start::SPAN,
            span_body: start::PART_SPAN,
            span_wing: start::PART_SPAN,
            wing_model: start::WING_MODEL.into(),
            mach_limit: start::MACH_LIMIT,
            max_speed: start::MAX_SPEED,
            smagorinsky: start::SMAGORINSKY,
            hybrid_share: start::HYBRID_SHARE,
            domain_upstream: start::DOMAIN,
            domain_downstream: start::DOMAIN,
            domain_below: start::DOMAIN,
            domain_above: start::DOMAIN,
            warmup_time: start::WARMUP_TIME,
            output_dir: String::new(),
            map_file: String::new(),
            cache_dir: String::new(),
            output_interval: start::OUTPUT_INTERVAL,
            turbulence_intensity: start::TURBULENCE_INTENSITY,
            turbulence_length: start::TURBULENCE_LENGTH,
            cg_to_front_axle: start::CG_TO_FRONT_AXLE,
            cg_height: start::CG_HEIGHT,
        }
    }
}

/// The most refinement levels the `refinement_levels` parameter accepts.
pub const MAX_REFINEMENT_LEVELS: i32 = 6;
