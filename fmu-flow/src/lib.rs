//! The Flow FMU: two-dimensional unsteady CFD of bodies moving through air, by a weakly
//! compressible lattice Boltzmann method on the D2Q9 lattice.
//!
//! Solver core: the lattice with fused pull-streaming and collision ([`lattice`]), the
//! regularized collision with a Smagorinsky subgrid model and Guo body forcing
//! ([`collision`]), rigid polygon bodies ([`body`]) by interpolated bounce-back with
//! Galilean-invariant momentum-exchange forces and refilling of uncovered nodes, velocity
//! inlet, density outlet with an absorbing [`sponge`], moving and free-slip walls. Validated
//! against analytic flows and the DFG cylinder benchmarks ([`validation`], `tests/`,
//! `cargo xtask validate-flow`).
//!
//! The FMU: a `configuration` parameter picks the geometry ([`geometry`]), the inputs move its
//! parts ([`kinematics`]), and [`simulation`] runs the flow in physical units ([`units`]),
//! sub-cycling lattice steps inside each communication step; [`output`] writes flow-field
//! pictures and VTK files. This file holds the FMI variables and the `Slave`.

pub mod warmup_cache;

use std::path::{Path, PathBuf};

use fmi2::{
    DefaultExperimentInfo, InstantiateContext, Logger, ModelInfo, Slave, SlaveError, StepOutcome,
    Variable,
};
use serde::{Deserialize, Serialize};

use flow_solver::geometry::{self, Configuration};
use flow_solver::kinematics::Kinematics;
use flow_solver::output::FieldWriter;
use flow_solver::quasi_steady::{self, CoefficientMap, QuasiSteady};
use flow_solver::simulation::{self, FlowSettings, FlowSimulation, Loads};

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
    /// Span the 2D loads are multiplied by (m; 0: the configuration's default, the beam's
    /// length or the car's effective width).
    pub span: f64,
    /// Lattice Mach number of the fastest free stream.
    pub mach_limit: f64,
    /// The fastest free-stream speed of the run (m/s); 0 takes the initial `speed`.
    pub max_speed: f64,
    /// Smagorinsky constant.
    pub smagorinsky: f64,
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

impl Default for FlowParameters {
    fn default() -> Self {
        Self {
            configuration: "beam".into(),
            model: "cfd".into(),
            resolution: 0.0,
            refinement_levels: -1,
            density: 1.225,
            viscosity: 1.5e-5,
            span: 0.0,
            mach_limit: 0.1,
            max_speed: 0.0,
            smagorinsky: 0.1,
            domain_upstream: 0.0,
            domain_downstream: 0.0,
            domain_below: 0.0,
            domain_above: 0.0,
            warmup_time: 0.0,
            output_dir: String::new(),
            cache_dir: String::new(),
            output_interval: 0.05,
            turbulence_intensity: 0.0,
            turbulence_length: 0.05,
            cg_to_front_axle: DESIGN_CG_TO_FRONT_AXLE,
            cg_height: DESIGN_CG_HEIGHT,
        }
    }
}

/// The most refinement levels the `refinement_levels` parameter accepts.
pub const MAX_REFINEMENT_LEVELS: i32 = 6;

/// The Vehicle FMU's default distance of the centre of gravity behind the front axle (m):
/// 0.44 of its 2.370 m wheelbase.
pub const DESIGN_CG_TO_FRONT_AXLE: f64 = 0.44 * 2.370;

/// The Vehicle FMU's default height of the centre of gravity above the road (m).
pub const DESIGN_CG_HEIGHT: f64 = 0.48;

impl FlowParameters {
    /// The solver settings for the initial kinematics `k`, with the configuration's resource
    /// files (the car's outlines) read from `resources`.
    pub fn settings(&self, k: &Kinematics, resources: &Path) -> Result<FlowSettings, SlaveError> {
        let configuration: Configuration = self
            .configuration
            .parse()
            .map_err(|e: geometry::UnknownConfiguration| SlaveError::new(e.to_string()))?;
        for (name, value) in [
            ("cg_to_front_axle", self.cg_to_front_axle),
            ("cg_height", self.cg_height),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(SlaveError::new(format!(
                    "{name} = {value} m is invalid: must be positive"
                )));
            }
        }
        let cg = (-self.cg_to_front_axle, self.cg_height);
        let mut geometry = configuration
            .geometry(resources, cg)
            .map_err(|e| SlaveError::new(e.to_string()))?;
        if geometry.domain.floor == geometry::Floor::Road
            && self.domain_below != 0.0
            && self.domain_below != self.cg_height
        {
            return Err(SlaveError::new(format!(
                "domain_below = {} m is invalid for the {configuration} configuration: the road lies cg_height = {} m below the centre of gravity (leave domain_below at 0)",
                self.domain_below, self.cg_height
            )));
        }
        let domain = &mut geometry.domain;
        let overrides = [
            (&mut domain.upstream, self.domain_upstream),
            (&mut domain.downstream, self.domain_downstream),
            (&mut domain.below, self.domain_below),
            (&mut domain.above, self.domain_above),
        ];
        for (length, given) in overrides {
            if given != 0.0 {
                *length = given;
            }
        }
        if self.max_speed < 0.0 || !self.max_speed.is_finite() {
            return Err(SlaveError::new(format!(
                "max_speed = {} m/s is invalid: must be 0 (the initial speed) or positive",
                self.max_speed
            )));
        }
        if k.speed < 0.0 || !k.speed.is_finite() {
            return Err(SlaveError::new(format!(
                "speed = {} m/s is invalid: the flow must come from ahead (0 or positive)",
                k.speed
            )));
        }
        for (name, value) in [
            ("warmup_time", self.warmup_time),
            ("output_interval", self.output_interval),
        ] {
            if value < 0.0 || !value.is_finite() {
                return Err(SlaveError::new(format!(
                    "{name} = {value} s is invalid: must be 0 or positive"
                )));
            }
        }
        let fastest_speed = if self.max_speed > 0.0 {
            self.max_speed
        } else {
            k.speed
        };
        let span = if self.span == 0.0 {
            geometry.span
        } else {
            self.span
        };
        let resolution = if self.resolution == 0.0 {
            geometry.resolution
        } else {
            self.resolution
        };
        let refinement_levels = match self.refinement_levels {
            -1 => geometry.default_refinement_levels,
            levels @ 0..=MAX_REFINEMENT_LEVELS => levels as u32,
            other => {
                return Err(SlaveError::new(format!(
                    "refinement_levels = {other} is invalid: must be -1 (the configuration's default) or 0 to {MAX_REFINEMENT_LEVELS}"
                )));
            }
        };
        Ok(FlowSettings {
            geometry,
            resolution,
            refinement_levels,
            density: self.density,
            viscosity: self.viscosity,
            span,
            mach_limit: self.mach_limit,
            fastest_speed,
            smagorinsky: self.smagorinsky,
            turbulence: (self.turbulence_intensity, self.turbulence_length),
        })
    }
}

/// The Flow slave: parameters, held inputs, and the running flow (after initialization).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Flow {
    /// Parameters as set by the host.
    pub params: FlowParameters,
    /// Kinematic inputs.
    pub inputs: Kinematics,
    /// The flow, from initialization on (`model = cfd`).
    pub simulation: Option<FlowSimulation>,
    /// The coefficient map, from initialization on (`model = quasi-steady`).
    pub quasi_steady: Option<QuasiSteady>,
    /// Flow-field output, when `output_dir` is set.
    pub writer: Option<FieldWriter>,
    /// The FMU's unpacked `resources/` directory, where the car's outlines are read from
    /// (the crate's own `resources/` when the host gave none).
    pub resources: PathBuf,
}

impl Flow {
    /// The warm-up cache the `cache_dir` parameter selects, if any.
    fn warmup_cache(&self) -> Option<warmup_cache::WarmupCache> {
        match self.params.cache_dir.trim() {
            "off" => None,
            "" => warmup_cache::WarmupCache::default_dir().map(warmup_cache::WarmupCache::new),
            dir => Some(warmup_cache::WarmupCache::new(dir)),
        }
    }

    fn loads(&self, pick: fn(&simulation::PartLoads) -> Loads) -> Loads {
        let loads = match (&self.simulation, &self.quasi_steady) {
            (Some(simulation), _) => simulation.loads(),
            (None, Some(model)) => model.loads(),
            (None, None) => return Loads::default(),
        };
        pick(&loads)
    }

    /// Initialization in `model = quasi-steady`: the configuration's map from the resources.
    fn initialize_quasi_steady(&mut self, log: &Logger) -> Result<(), SlaveError> {
        let settings = self.params.settings(&self.inputs, &self.resources)?;
        let file = quasi_steady::map_path(&self.resources, &self.params.configuration);
        if !file.is_file() {
            return Err(SlaveError::new(format!(
                "model = quasi-steady: configuration {} has no coefficient map ({} is missing; cargo xtask flow-map builds the car's)",
                self.params.configuration,
                file.display()
            )));
        }
        let map = CoefficientMap::load(&file).map_err(|e| SlaveError::new(e.to_string()))?;
        if map.configuration != self.params.configuration {
            return Err(SlaveError::new(format!(
                "quasi-steady map {} is of configuration {}, not {}",
                file.display(),
                map.configuration,
                self.params.configuration
            )));
        }
        log.event(&format!(
            "quasi-steady {} configuration: {} map points (wing angle x pitch x heave), measured by CFD at {} m/s on a {} m grid refined {} times",
            self.params.configuration,
            map.len(),
            map.speed,
            map.resolution,
            map.refinement_levels
        ));
        if !self.params.output_dir.is_empty() {
            log.warning("model = quasi-steady solves no flow: output_dir gets no pictures");
        }
        let span = match map.effective_width {
            Some(width) if self.params.span == 0.0 => {
                log.event(&format!(
                    "quasi-steady loads over the map's own effective width, {width} m"
                ));
                width
            }
            _ => settings.span,
        };
        self.quasi_steady = Some(QuasiSteady::new(map, settings.density, span, &self.inputs));
        Ok(())
    }

    fn time_step(&self) -> f64 {
        self.simulation
            .as_ref()
            .map(|s| s.scaling().dt)
            .unwrap_or(0.0)
    }

    /// Writes the flow field if the output interval has come; a failure stops the output
    /// (with a warning) rather than the run.
    fn write_fields(&mut self, time: f64, log: &Logger) {
        let (Some(writer), Some(simulation)) = (self.writer.as_mut(), self.simulation.as_ref())
        else {
            return;
        };
        let geometry = simulation.geometry();
        let result = writer.maybe_write(
            time,
            simulation.grid(),
            &simulation.scaling(),
            self.inputs.speed,
            geometry.reference_length,
        );
        if let Err(error) = result {
            log.warning(&format!("{error}; no more flow-field output in this run"));
            self.writer = None;
        }
    }
}

type V = Variable<Flow>;

impl Slave for Flow {
    const MODEL: ModelInfo = ModelInfo {
        model_name: "Flow",
        model_identifier: "Flow",
        guid: "{6e2b9d41-0c7f-4a53-b8e6-91d3f5a7c204}",
        description: "2D unsteady lattice Boltzmann CFD of moving bodies (square beam rig, braking car with a rotating wing): forces and moment for co-simulation",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperimentInfo {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.005,
        },
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        enumeration_types: &[],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter("resolution", 0, |s| s.params.resolution, |s, v| s.params.resolution = v)
            .describe("Grid spacing of the base lattice, refined boxes aside (0: the configuration's default, 2.5 mm for the beam, 75 mm for the car)")
            .unit("m")
            .min(0.0)
            .start(0.0),
        V::real_parameter("density", 1, |s| s.params.density, |s, v| s.params.density = v)
            .describe("Air density")
            .unit("kg/m3")
            .min(0.0)
            .start(1.225),
        V::real_parameter("viscosity", 2, |s| s.params.viscosity, |s, v| s.params.viscosity = v)
            .describe("Kinematic viscosity of the air")
            .unit("m2/s")
            .min(0.0)
            .start(1.5e-5),
        V::real_parameter("span", 3, |s| s.params.span, |s, v| s.params.span = v)
            .describe("Span the 2D forces per metre are multiplied by (0: the configuration's default, the beam's 0.54 m length or the car's effective width)")
            .unit("m")
            .min(0.0)
            .start(0.0),
        V::real_parameter("mach_limit", 4, |s| s.params.mach_limit, |s, v| s.params.mach_limit = v)
            .describe("Lattice Mach number of the fastest free stream; sets the lattice time step")
            .min(0.0)
            .max(0.3)
            .start(0.1),
        V::real_parameter("max_speed", 5, |s| s.params.max_speed, |s, v| s.params.max_speed = v)
            .describe("Fastest free-stream speed of the run (0: the initial speed input)")
            .unit("m/s")
            .min(0.0)
            .start(0.0),
        V::real_parameter("smagorinsky", 6, |s| s.params.smagorinsky, |s, v| s.params.smagorinsky = v)
            .describe("Smagorinsky constant of the subgrid model (0: none)")
            .min(0.0)
            .max(0.5)
            .start(0.1),
        V::real_parameter("domain_upstream", 7, |s| s.params.domain_upstream, |s, v| s.params.domain_upstream = v)
            .describe("Domain length ahead of the reference point (0: the configuration's default)")
            .unit("m")
            .start(0.0),
        V::real_parameter("domain_downstream", 8, |s| s.params.domain_downstream, |s, v| s.params.domain_downstream = v)
            .describe("Domain length behind the reference point (0: the configuration's default)")
            .unit("m")
            .start(0.0),
        V::real_parameter("domain_below", 9, |s| s.params.domain_below, |s, v| s.params.domain_below = v)
            .describe("Domain height below the reference point (0: the configuration's default)")
            .unit("m")
            .start(0.0),
        V::real_parameter("domain_above", 10, |s| s.params.domain_above, |s, v| s.params.domain_above = v)
            .describe("Domain height above the reference point (0: the configuration's default)")
            .unit("m")
            .start(0.0),
        V::real_parameter("warmup_time", 11, |s| s.params.warmup_time, |s, v| s.params.warmup_time = v)
            .describe("Flow time run at the initial inputs before the start, to develop the flow")
            .unit("s")
            .min(0.0)
            .start(0.0),
        V::real_parameter("output_interval", 12, |s| s.params.output_interval, |s, v| s.params.output_interval = v)
            .describe("Interval between flow-field outputs")
            .unit("s")
            .min(0.0)
            .start(0.05),
        V::real_parameter("turbulence_intensity", 13, |s| s.params.turbulence_intensity, |s, v| s.params.turbulence_intensity = v)
            .describe("Inflow turbulence: rms velocity of each component over the speed (the study's tunnel: 0.04; 0: steady inflow)")
            .min(0.0)
            .max(0.2)
            .start(0.0),
        V::real_parameter("turbulence_length", 14, |s| s.params.turbulence_length, |s, v| s.params.turbulence_length = v)
            .describe("Integral length scale of the inflow turbulence (the study's tunnel: 0.05 m)")
            .unit("m")
            .min(0.0)
            .start(0.05),
        V::real_parameter("cg_to_front_axle", 15, |s| s.params.cg_to_front_axle, |s, v| s.params.cg_to_front_axle = v)
            .describe("Car: distance of the centre of gravity behind the front axle, as the Vehicle FMU's parameter (the moment reference)")
            .unit("m")
            .min(0.0)
            .start(DESIGN_CG_TO_FRONT_AXLE),
        V::real_parameter("cg_height", 16, |s| s.params.cg_height, |s, v| s.params.cg_height = v)
            .describe("Car: height of the centre of gravity above the road, as the Vehicle FMU's parameter")
            .unit("m")
            .min(0.0)
            .start(DESIGN_CG_HEIGHT),
        V::integer_parameter("refinement_levels", 0, |s| s.params.refinement_levels, |s, v| s.params.refinement_levels = v)
            .describe("Levels of the configuration's refined boxes used, each halving the grid spacing inside them (-1: the configuration's default; 0: a uniform grid at resolution)")
            .start_integer(-1),
        V::string_parameter("configuration", 0, |s| &s.params.configuration, |s, v| s.params.configuration = v.to_owned())
            .describe("Geometry: beam (the study's square-beam rig) or car (the study's car with splitter and rotating rear wing, over the road)")
            .start_string("beam"),
        V::string_parameter("model", 3, |s| &s.params.model, |s, v| s.params.model = v.to_owned())
            .describe("Aerodynamics: cfd (the unsteady flow solved) or quasi-steady (steady CFD coefficients over wing angle, pitch and heave from resources/maps/, times the dynamic pressure)")
            .start_string("cfd"),
        V::string_parameter("cache_dir", 2, |s| &s.params.cache_dir, |s, v| s.params.cache_dir = v.to_owned())
            .describe("Directory of warmed-up flows, so a rerun with the same parameters skips the warm-up (empty: $XDG_CACHE_HOME/fmu-flow or ~/.cache/fmu-flow; off: no cache)")
            .start_string(""),
        V::string_parameter("output_dir", 1, |s| &s.params.output_dir, |s, v| s.params.output_dir = v.to_owned())
            .describe("Directory for flow-field pictures (PNG, vorticity) and VTK image data (empty: none)")
            .start_string(""),
        V::real_input("speed", 100, |s| s.inputs.speed, |s, v| s.inputs.speed = v)
            .describe("Forward speed through still air")
            .unit("m/s")
            .start(4.0),
        V::real_input("accel", 101, |s| s.inputs.accel, |s, v| s.inputs.accel = v)
            .describe("Longitudinal acceleration (braking is negative)")
            .unit("m/s2")
            .start(0.0),
        V::real_input("heave", 102, |s| s.inputs.heave, |s, v| s.inputs.heave = v)
            .describe("Vertical displacement of the reference point (CG) from its design position")
            .unit("m")
            .start(0.0),
        V::real_input("heave_rate", 103, |s| s.inputs.heave_rate, |s, v| s.inputs.heave_rate = v)
            .describe("Heave rate")
            .unit("m/s")
            .start(0.0),
        V::real_input("pitch", 104, |s| s.inputs.pitch, |s, v| s.inputs.pitch = v)
            .describe("Pitch angle (nose-down positive)")
            .unit("rad")
            .start(0.0),
        V::real_input("pitch_rate", 105, |s| s.inputs.pitch_rate, |s, v| s.inputs.pitch_rate = v)
            .describe("Pitch rate")
            .unit("rad/s")
            .start(0.0),
        V::real_input("wing_angle", 106, |s| s.inputs.wing_angle, |s, v| s.inputs.wing_angle = v)
            .describe("Wing angle relative to the body, positive leading edge down like pitch (0: zero position; the beam has no wing)")
            .unit("rad")
            .start(0.0),
        V::real_input("wing_rate", 107, |s| s.inputs.wing_rate, |s, v| s.inputs.wing_rate = v)
            .describe("Wing angular rate")
            .unit("rad/s")
            .start(0.0),
        V::real_output("Fx", 200, |s| s.loads(|l| l.total()).fx)
            .describe("Longitudinal force on all parts (drag is negative), mean over the last step")
            .unit("N")
            .depends_on(&[]),
        V::real_output("Fz", 201, |s| s.loads(|l| l.total()).fz)
            .describe("Vertical force on all parts (downforce is negative), mean over the last step")
            .unit("N")
            .depends_on(&[]),
        V::real_output("My", 202, |s| s.loads(|l| l.total()).my)
            .describe("Pitching moment on all parts about the actual reference point (CG), nose-down positive")
            .unit("N.m")
            .depends_on(&[]),
        V::real_output("Fx_body", 203, |s| s.loads(|l| l.body).fx)
            .describe("Longitudinal force on the body parts")
            .unit("N")
            .depends_on(&[]),
        V::real_output("Fz_body", 204, |s| s.loads(|l| l.body).fz)
            .describe("Vertical force on the body parts")
            .unit("N")
            .depends_on(&[]),
        V::real_output("My_body", 205, |s| s.loads(|l| l.body).my)
            .describe("Pitching moment on the body parts about the actual CG")
            .unit("N.m")
            .depends_on(&[]),
        V::real_output("Fx_wing", 206, |s| s.loads(|l| l.wing).fx)
            .describe("Longitudinal force on the wing")
            .unit("N")
            .depends_on(&[]),
        V::real_output("Fz_wing", 207, |s| s.loads(|l| l.wing).fz)
            .describe("Vertical force on the wing")
            .unit("N")
            .depends_on(&[]),
        V::real_output("My_wing", 208, |s| s.loads(|l| l.wing).my)
            .describe("Pitching moment on the wing about the actual CG")
            .unit("N.m")
            .depends_on(&[]),
        V::real_local("lattice_time_step", 300, Flow::time_step)
            .describe("The lattice time step the Mach limit chose (0 before initialization)")
            .unit("s"),
    ];

    fn instantiate(context: &InstantiateContext) -> Result<Self, SlaveError> {
        let resources = match context.resource_dir {
            Some(dir) => dir.to_owned(),
            None => geometry::car::source_resources(),
        };
        Ok(Flow {
            params: FlowParameters::default(),
            inputs: Kinematics::default(),
            simulation: None,
            quasi_steady: None,
            writer: None,
            resources,
        })
    }

    fn initialize(&mut self, start_time: f64, log: &Logger) -> Result<(), SlaveError> {
        match self.params.model.as_str() {
            "cfd" => {}
            "quasi-steady" => return self.initialize_quasi_steady(log),
            other => {
                return Err(SlaveError::new(format!(
                    "model = \"{other}\" is unknown: use cfd or quasi-steady"
                )));
            }
        }
        let settings = self.params.settings(&self.inputs, &self.resources)?;
        let writer = if self.params.output_dir.is_empty() {
            None
        } else {
            if self.params.output_interval <= 0.0 {
                return Err(SlaveError::new(format!(
                    "output_interval = {} s is invalid: must be positive when output_dir is set",
                    self.params.output_interval
                )));
            }
            let directory = PathBuf::from(&self.params.output_dir);
            let writer = FieldWriter::new(&directory, self.params.output_interval, start_time)
                .map_err(|e| SlaveError::new(format!("output_dir: {e}")))?;
            Some(writer)
        };
        let warmup_time = self.params.warmup_time;
        let cache = self.warmup_cache().filter(|_| warmup_time > 0.0);
        let cached = cache
            .as_ref()
            .and_then(|c| c.load(&settings, &self.inputs, start_time, warmup_time));
        let from_cache = cached.is_some();
        let mut simulation = match cached {
            Some(simulation) => simulation,
            None => FlowSimulation::new(settings.clone(), self.inputs, start_time)
                .map_err(|e| SlaveError::new(e.to_string()))?,
        };
        let scaling = simulation.scaling();
        let lattice = simulation.lattice();
        let tau = lattice.relaxation.tau;
        log.event(&format!(
            "{} configuration: {} x {} cells of {} m, lattice time step {:.3e} s, tau {tau:.6}",
            self.params.configuration,
            lattice.nx(),
            lattice.ny(),
            scaling.dx,
            scaling.dt,
        ));
        let grid = simulation.grid();
        if let Some(deepest) = grid
            .blocks()
            .iter()
            .map(|b| b.depth)
            .max()
            .filter(|&d| d > 0)
        {
            log.event(&format!(
                "{} refined blocks, {deepest} levels down to {} m: {} cells in all, {} cell updates per base step",
                grid.blocks().len() - 1,
                scaling.refined(deepest).dx,
                grid.cell_count(),
                grid.updates_per_step(),
            ));
        }
        if tau - 0.5 < 1e-3 && self.params.smagorinsky == 0.0 {
            log.warning(&format!(
                "tau - 1/2 = {:.1e} without a subgrid model (smagorinsky = 0): an under-resolved flow this close to zero viscosity may not stay stable",
                tau - 0.5
            ));
        }
        if from_cache {
            log.event(&format!(
                "warm-up of {warmup_time} s read from the cache in {}",
                cache
                    .as_ref()
                    .map(|c| c.dir().display().to_string())
                    .unwrap_or_default()
            ));
        } else {
            simulation
                .warm_up(&self.inputs, warmup_time)
                .map_err(|e| SlaveError::new(e.to_string()))?;
            if let Some(cache) = &cache {
                match cache.store(
                    &settings,
                    &self.inputs,
                    start_time,
                    warmup_time,
                    &simulation,
                ) {
                    Ok(file) => log.event(&format!("warm-up cached in {}", file.display())),
                    Err(error) => log.warning(&format!("{error}; the warm-up is not cached")),
                }
            }
        }
        self.writer = writer;
        self.simulation = Some(simulation);
        self.write_fields(start_time, log);
        Ok(())
    }

    fn do_step(&mut self, time: f64, step: f64, log: &Logger) -> Result<StepOutcome, SlaveError> {
        if let Some(model) = self.quasi_steady.as_mut() {
            if self.inputs.speed < 0.0 {
                return Err(SlaveError::new(format!(
                    "speed = {} m/s at t = {time} s is negative: the map is of air from ahead",
                    self.inputs.speed
                )));
            }
            model.advance(&self.inputs, step);
            return Ok(StepOutcome::Complete);
        }
        let Some(simulation) = self.simulation.as_mut() else {
            return Err(SlaveError::new("the flow was not initialized"));
        };
        simulation
            .advance(&self.inputs, time, step)
            .map_err(|e| SlaveError::new(e.to_string()))?;
        self.write_fields(time + step, log);
        Ok(StepOutcome::Complete)
    }
}

fmi2::export_fmi2!(Flow);
