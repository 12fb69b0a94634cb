//! The Flow FMU's variables: one entry per variable with its value reference ([`vr`]), start
//! value ([`crate::parameters::start`]), range, unit and description, and how it reads and
//! writes the slave.

use flow_solver::simulation::settings::{
    MAX_HYBRID_SHARE, MAX_MACH_LIMIT, MAX_SMAGORINSKY, MAX_TURBULENCE_INTENSITY,
};
use fmi2::Variable;

use crate::Flow;
use crate::parameters::{MAX_REFINEMENT_LEVELS, start};

type V = Variable<Flow>;

/// The value references, one per variable and unique within its base type (FMI 2.0
/// section 2.2.7): Real parameters from 0, inputs from 100, outputs from 200, locals from 300.
pub mod vr {
    // Real
    /// `resolution`.
    pub const RESOLUTION: u32 = 0;
    /// `density`.
    pub const DENSITY: u32 = 1;
    /// `viscosity`.
    pub const VISCOSITY: u32 = 2;
    /// `span`.
    pub const SPAN: u32 = 3;
    /// `mach_limit`.
    pub const MACH_LIMIT: u32 = 4;
    /// `max_speed`.
    pub const MAX_SPEED: u32 = 5;
    /// `smagorinsky`.
    pub const SMAGORINSKY: u32 = 6;
    /// `domain_upstream`.
    pub const DOMAIN_UPSTREAM: u32 = 7;
    /// `domain_downstream`.
    pub const DOMAIN_DOWNSTREAM: u32 = 8;
    /// `domain_below`.
    pub const DOMAIN_BELOW: u32 = 9;
    /// `domain_above`.
    pub const DOMAIN_ABOVE: u32 = 10;
    /// `warmup_time`.
    pub const WARMUP_TIME: u32 = 11;
    /// `output_interval`.
    pub const OUTPUT_INTERVAL: u32 = 12;
    /// `turbulence_intensity`.
    pub const TURBULENCE_INTENSITY: u32 = 13;
    /// `turbulence_length`.
    pub const TURBULENCE_LENGTH: u32 = 14;
    /// `cg_to_front_axle`.
    pub const CG_TO_FRONT_AXLE: u32 = 15;
    /// `cg_height`.
    pub const CG_HEIGHT: u32 = 16;
    /// `span_body`.
    pub const SPAN_BODY: u32 = 17;
    /// `span_wing`.
    pub const SPAN_WING: u32 = 18;
    /// `hybrid_share`.
    pub const HYBRID_SHARE: u32 = 19;
    /// `speed`.
    pub const SPEED: u32 = 100;
    /// `accel`.
    pub const ACCEL: u32 = 101;
    /// `heave`.
    pub const HEAVE: u32 = 102;
    /// `heave_rate`.
    pub const HEAVE_RATE: u32 = 103;
    /// `pitch`.
    pub const PITCH: u32 = 104;
    /// `pitch_rate`.
    pub const PITCH_RATE: u32 = 105;
    /// `wing_angle`.
    pub const WING_ANGLE: u32 = 106;
    /// `wing_rate`.
    pub const WING_RATE: u32 = 107;
    /// `Fx`.
    pub const FX: u32 = 200;
    /// `Fz`.
    pub const FZ: u32 = 201;
    /// `My`.
    pub const MY: u32 = 202;
    /// `Fx_body`.
    pub const FX_BODY: u32 = 203;
    /// `Fz_body`.
    pub const FZ_BODY: u32 = 204;
    /// `My_body`.
    pub const MY_BODY: u32 = 205;
    /// `Fx_wing`.
    pub const FX_WING: u32 = 206;
    /// `Fz_wing`.
    pub const FZ_WING: u32 = 207;
    /// `My_wing`.
    pub const MY_WING: u32 = 208;
    /// `lattice_time_step`.
    pub const LATTICE_TIME_STEP: u32 = 300;
    // Integer
    /// `refinement_levels`.
    pub const REFINEMENT_LEVELS: u32 = 0;
    // String
    /// `configuration`.
    pub const CONFIGURATION: u32 = 0;
    /// `output_dir`.
    pub const OUTPUT_DIR: u32 = 1;
    /// `cache_dir`.
    pub const CACHE_DIR: u32 = 2;
    /// `model`.
    pub const MODEL: u32 = 3;
    /// `map_file`.
    pub const MAP_FILE: u32 = 4;
    /// `wing_model`.
    pub const WING_MODEL: u32 = 5;
}

/// Every variable of the Flow FMU.
pub(crate) const VARIABLES: &[V] = &[
    V::real_parameter("resolution", vr::RESOLUTION, |s| s.params.resolution, |s, v| s.params.resolution = v)
        .describe("Grid spacing of the base lattice, refined boxes aside (0: the configuration's default, 2.5 mm for the beam, 75 mm for the car)")
        .unit("m")
        .min(0.0)
        .start(start::RESOLUTION),
    V::real_parameter("density", vr::DENSITY, |s| s.params.density, |s, v| s.params.density = v)
        .describe("Air density")
        .unit("kg/m3")
        .greater_than(0.0)
        .start(start::DENSITY),
    V::real_parameter("viscosity", vr::VISCOSITY, |s| s.params.viscosity, |s, v| s.params.viscosity = v)
        .describe("Kinematic viscosity of the air")
        .unit("m2/s")
        .greater_than(0.0)
        .start(start::VISCOSITY),
    V::real_parameter("span", vr::SPAN, |s| s.params.span, |s, v| s.params.span = v)
        .describe("Span every part's 2D forces per metre are multiplied by (0: each part's default, the beam's 0.54 m length, the car body's effective width and the car wing's span)")
        .unit("m")
        .min(0.0)
        .start(start::SPAN),
    V::real_parameter("span_body", vr::SPAN_BODY, |s| s.params.span_body, |s, v| s.params.span_body = v)
        .describe("The body's own span for its 2D forces per metre (0: span, or its default)")
        .unit("m")
        .min(0.0)
        .start(start::PART_SPAN),
    V::real_parameter("span_wing", vr::SPAN_WING, |s| s.params.span_wing, |s, v| s.params.span_wing = v)
        .describe("The wing's own span for its 2D forces per metre (0: span, or its default)")
        .unit("m")
        .min(0.0)
        .start(start::PART_SPAN),
    V::real_parameter("mach_limit", vr::MACH_LIMIT, |s| s.params.mach_limit, |s, v| s.params.mach_limit = v)
        .describe("Lattice Mach number of the fastest free stream; sets the lattice time step")
        .greater_than(0.0)
        .max(MAX_MACH_LIMIT)
        .start(start::MACH_LIMIT),
    V::real_parameter("max_speed", vr::MAX_SPEED, |s| s.params.max_speed, |s, v| s.params.max_speed = v)
        .describe("Fastest free-stream speed of the run (0: the initial speed input)")
        .unit("m/s")
        .min(0.0)
        .start(start::MAX_SPEED),
    V::real_parameter("smagorinsky", vr::SMAGORINSKY, |s| s.params.smagorinsky, |s, v| s.params.smagorinsky = v)
        .describe("Smagorinsky constant of the subgrid model (0: none)")
        .min(0.0)
        .max(MAX_SMAGORINSKY)
        .start(start::SMAGORINSKY),
    V::real_parameter("hybrid_share", vr::HYBRID_SHARE, |s| s.params.hybrid_share, |s, v| s.params.hybrid_share = v)
        .describe("Share of the non-equilibrium stress taken from central differences of the velocity (hybrid recursive regularized collision; 0: none, -1: the configuration's default)")
        .min(-1.0)
        .max(MAX_HYBRID_SHARE)
        .start(start::HYBRID_SHARE),
    V::real_parameter("domain_upstream", vr::DOMAIN_UPSTREAM, |s| s.params.domain_upstream, |s, v| s.params.domain_upstream = v)
        .describe("Domain length ahead of the reference point (0: the configuration's default)")
        .unit("m")
        .start(start::DOMAIN),
    V::real_parameter("domain_downstream", vr::DOMAIN_DOWNSTREAM, |s| s.params.domain_downstream, |s, v| s.params.domain_downstream = v)
        .describe("Domain length behind the reference point (0: the configuration's default)")
        .unit("m")
        .start(start::DOMAIN),
    V::real_parameter("domain_below", vr::DOMAIN_BELOW, |s| s.params.domain_below, |s, v| s.params.domain_below = v)
        .describe("Domain height below the reference point (0: the configuration's default)")
        .unit("m")
        .start(start::DOMAIN),
    V::real_parameter("domain_above", vr::DOMAIN_ABOVE, |s| s.params.domain_above, |s, v| s.params.domain_above = v)
        .describe("Domain height above the reference point (0: the configuration's default)")
        .unit("m")
        .start(start::DOMAIN),
    V::real_parameter("warmup_time", vr::WARMUP_TIME, |s| s.params.warmup_time, |s, v| s.params.warmup_time = v)
        .describe("Flow time run at the initial inputs before the start, to develop the flow")
        .unit("s")
        .min(0.0)
        .start(start::WARMUP_TIME),
    V::real_parameter("output_interval", vr::OUTPUT_INTERVAL, |s| s.params.output_interval, |s, v| s.params.output_interval = v)
        .describe("Interval between flow-field outputs")
        .unit("s")
        .min(0.0)
        .start(start::OUTPUT_INTERVAL),
    V::real_parameter("turbulence_intensity", vr::TURBULENCE_INTENSITY, |s| s.params.turbulence_intensity, |s, v| s.params.turbulence_intensity = v)
        .describe("Inflow turbulence: rms velocity of each component over the speed (the study's tunnel: 0.04; 0: steady inflow)")
        .min(0.0)
        .max(MAX_TURBULENCE_INTENSITY)
        .start(start::TURBULENCE_INTENSITY),
    V::real_parameter("turbulence_length", vr::TURBULENCE_LENGTH, |s| s.params.turbulence_length, |s, v| s.params.turbulence_length = v)
        .describe("Integral length scale of the inflow turbulence (the study's tunnel: 0.05 m)")
        .unit("m")
        .min(0.0)
        .start(start::TURBULENCE_LENGTH),
    V::real_parameter("cg_to_front_axle", vr::CG_TO_FRONT_AXLE, |s| s.params.cg_to_front_axle, |s, v| s.params.cg_to_front_axle = v)
        .describe("Car: distance of the centre of gravity behind the front axle, as the Vehicle FMU's parameter (the moment reference)")
        .unit("m")
        .greater_than(0.0)
        .start(start::CG_TO_FRONT_AXLE),
    V::real_parameter("cg_height", vr::CG_HEIGHT, |s| s.params.cg_height, |s, v| s.params.cg_height = v)
        .describe("Car: height of the centre of gravity above the road, as the Vehicle FMU's parameter")
        .unit("m")
        .greater_than(0.0)
        .start(start::CG_HEIGHT),
    V::integer_parameter("refinement_levels", vr::REFINEMENT_LEVELS, |s| s.params.refinement_levels, |s, v| s.params.refinement_levels = v)
        .describe("Levels of the configuration's refined boxes used, each halving the grid spacing inside them (-1: the configuration's default; 0: a uniform grid at resolution)")
        .range_integer(-1, MAX_REFINEMENT_LEVELS)
        .start_integer(start::REFINEMENT_LEVELS),
    V::string_parameter("configuration", vr::CONFIGURATION, |s| &s.params.configuration, |s, v| s.params.configuration = v.to_owned())
        .describe("Geometry: beam (the study's square-beam rig) or car (the study's car with splitter and rotating rear wing, over the road)")
        .start_string(start::CONFIGURATION),
    V::string_parameter("model", vr::MODEL, |s| &s.params.model, |s, v| s.params.model = v.to_owned())
        .describe("Aerodynamics: cfd (the unsteady flow solved) or quasi-steady (steady CFD coefficients from resources/maps/ times the dynamic pressure: the car over wing angle, pitch and heave, the beam over the angle atan(heave_rate / speed) of its relative wind)")
        .start_string(start::MODEL),
    V::string_parameter("wing_model", vr::WING_MODEL, |s| &s.params.wing_model, |s, v| s.params.wing_model = v.to_owned())
        .describe("Car: finite (the wing's 2D section corrected to its aspect ratio span_wing / chord: lifting line below stall, Hoerner's plates above) or section (the 2D section's loads times span_wing)")
        .start_string(start::WING_MODEL),
    V::string_parameter("map_file", vr::MAP_FILE, |s| &s.params.map_file, |s, v| s.params.map_file = v.to_owned())
        .describe("model = quasi-steady: the coefficient map to use instead of the FMU's resources/maps/<configuration>-quasi-steady.json, a file of the same format (empty: the FMU's own)")
        .start_string(""),
    V::string_parameter("cache_dir", vr::CACHE_DIR, |s| &s.params.cache_dir, |s, v| s.params.cache_dir = v.to_owned())
        .describe("Directory of warmed-up flows, so a rerun with the same parameters skips the warm-up (empty: $XDG_CACHE_HOME/fmu-flow or ~/.cache/fmu-flow; off: no cache)")
        .start_string(""),
    V::string_parameter("output_dir", vr::OUTPUT_DIR, |s| &s.params.output_dir, |s, v| s.params.output_dir = v.to_owned())
        .describe("Directory for flow-field pictures (PNG, vorticity) and VTK image data (empty: none)")
        .start_string(""),
    V::real_input("speed", vr::SPEED, |s| s.inputs.speed, |s, v| s.inputs.speed = v)
        .describe("Forward speed through still air")
        .unit("m/s")
        .min(0.0)
        .start(start::SPEED),
    V::real_input("accel", vr::ACCEL, |s| s.inputs.accel, |s, v| s.inputs.accel = v)
        .describe("Longitudinal acceleration (braking is negative)")
        .unit("m/s2")
        .start(start::REST),
    V::real_input("heave", vr::HEAVE, |s| s.inputs.heave, |s, v| s.inputs.heave = v)
        .describe("Vertical displacement of the reference point (CG) from its design position")
        .unit("m")
        .start(start::REST),
    V::real_input("heave_rate", vr::HEAVE_RATE, |s| s.inputs.heave_rate, |s, v| s.inputs.heave_rate = v)
        .describe("Heave rate")
        .unit("m/s")
        .start(start::REST),
    V::real_input("pitch", vr::PITCH, |s| s.inputs.pitch, |s, v| s.inputs.pitch = v)
        .describe("Pitch angle (nose-down positive)")
        .unit("rad")
        .start(start::REST),
    V::real_input("pitch_rate", vr::PITCH_RATE, |s| s.inputs.pitch_rate, |s, v| s.inputs.pitch_rate = v)
        .describe("Pitch rate")
        .unit("rad/s")
        .start(start::REST),
    V::real_input("wing_angle", vr::WING_ANGLE, |s| s.inputs.wing_angle, |s, v| s.inputs.wing_angle = v)
        .describe("Wing angle relative to the body, positive leading edge down like pitch (0: zero position; the beam has no wing)")
        .unit("rad")
        .start(start::REST),
    V::real_input("wing_rate", vr::WING_RATE, |s| s.inputs.wing_rate, |s, v| s.inputs.wing_rate = v)
        .describe("Wing angular rate")
        .unit("rad/s")
        .start(start::REST),
    V::real_output("Fx", vr::FX, |s| s.loads(|l| l.total()).fx)
        .describe("Longitudinal force on all parts (drag is negative), mean over the last step")
        .unit("N")
        .depends_on(&[]),
    V::real_output("Fz", vr::FZ, |s| s.loads(|l| l.total()).fz)
        .describe("Vertical force on all parts (downforce is negative), mean over the last step")
        .unit("N")
        .depends_on(&[]),
    V::real_output("My", vr::MY, |s| s.loads(|l| l.total()).my)
        .describe("Pitching moment on all parts about the actual reference point (CG), nose-down positive")
        .unit("N.m")
        .depends_on(&[]),
    V::real_output("Fx_body", vr::FX_BODY, |s| s.loads(|l| l.body).fx)
        .describe("Longitudinal force on the body parts")
        .unit("N")
        .depends_on(&[]),
    V::real_output("Fz_body", vr::FZ_BODY, |s| s.loads(|l| l.body).fz)
        .describe("Vertical force on the body parts")
        .unit("N")
        .depends_on(&[]),
    V::real_output("My_body", vr::MY_BODY, |s| s.loads(|l| l.body).my)
        .describe("Pitching moment on the body parts about the actual CG")
        .unit("N.m")
        .depends_on(&[]),
    V::real_output("Fx_wing", vr::FX_WING, |s| s.loads(|l| l.wing).fx)
        .describe("Longitudinal force on the wing")
        .unit("N")
        .depends_on(&[]),
    V::real_output("Fz_wing", vr::FZ_WING, |s| s.loads(|l| l.wing).fz)
        .describe("Vertical force on the wing")
        .unit("N")
        .depends_on(&[]),
    V::real_output("My_wing", vr::MY_WING, |s| s.loads(|l| l.wing).my)
        .describe("Pitching moment on the wing about the actual CG")
        .unit("N.m")
        .depends_on(&[]),
    V::real_local("lattice_time_step", vr::LATTICE_TIME_STEP, Flow::time_step)
        .describe("The lattice time step the Mach limit chose (0 before initialization)")
        .unit("s"),
];
