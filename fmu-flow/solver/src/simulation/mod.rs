//! A configuration's flow in physical units: the grid built around the parts (a root lattice
//! over the domain and, with `refinement_levels`, the configuration's refined boxes as nested
//! blocks, [`crate::refinement`]), the parts moved by the kinematic inputs, each on the finest
//! block that holds it, and the loads on them, sub-cycled inside each communication step.
//!
//! Frame: the reference point's frame, moving forward at `speed` through air at rest far
//! away. In it the air enters ahead of the parts at `speed` (backward), the road (if any)
//! moves backward at `speed`, and the frame's acceleration `accel` adds the uniform
//! fictitious force `-rho accel` per unit volume to the air. The lattice's x axis points
//! backward (the flow runs left to right in it), its y axis up.
//!
//! Each communication step of length `h` takes as many lattice steps as bring the lattice's
//! time nearest to the end of the step (the step count follows the total time, so
//! communication steps that are not multiples of the lattice step lose nothing). The loads
//! reported for a step are the mean over its lattice steps (root steps; a refined block's loads
//! are first averaged over its own steps), which smooths the small jumps a moving body makes
//! when it crosses lattice nodes.
//!
//! The jobs, one module each: [`settings`] (what the solver needs and its checks), placing
//! the parts on the grid and checking they fit (`placement`, with the parts' poses in
//! `pose`), the refined boxes around the initial pose (`refined_boxes`), the inlet, outlet,
//! road and frame force (`far_field`), the loads of each step (`loads`) and the errors of a
//! running flow (`error`); this file builds the flow and steps it.

mod error;
mod far_field;
mod loads;
mod placement;
mod pose;
mod refined_boxes;
pub mod settings;

use serde::{Deserialize, Serialize};

use crate::collision::Relaxation;
use crate::geometry::Geometry;
use crate::kinematics::Kinematics;
use crate::lattice::{Cell, Lattice};
use crate::refinement::Grid;
use crate::turbulence::InflowTurbulence;
use crate::units::Scaling;

pub use error::FlowError;
pub use loads::{Loads, PartLoads};
use refined_boxes::finest_node_shift;
pub use settings::{FlowSettings, MAX_CELLS, MAX_MACH, SettingsError, Spans};
use settings::{check_domain, check_settings, lattice_size};

/// The flow of one configuration, its grid and the loads of the last step.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FlowSimulation {
    settings: FlowSettings,
    /// The base (root) grid's scaling; a block `n` levels down has `dx` and `dt` over `2^n`.
    scaling: Scaling,
    grid: Grid,
    /// The block that holds each part, and the part's body number in it.
    part_bodies: Vec<(usize, usize)>,
    /// The reference point's design position on the root lattice (cells).
    reference: (f64, f64),
    /// The time of lattice step 0 (s).
    start_time: f64,
    /// Root lattice steps taken since `start_time`.
    steps: u64,
    /// The kinematics the parts were last placed with.
    placed: Kinematics,
    /// Mean loads over the last communication step.
    loads: PartLoads,
    /// The inflow's synthetic turbulence, if any.
    turbulence: Option<InflowTurbulence>,
}

impl FlowSimulation {
    /// Builds the grid for `settings` with the air moving at the kinematics' speed everywhere
    /// and the parts at their pose, at time `start_time` (s). The refined boxes move with the
    /// parts' initial heave and pitch (the displacement of the finest box's centre), so any
    /// starting pose keeps the design pose's room between parts and interfaces.
    pub fn new(
        settings: FlowSettings,
        kinematics: Kinematics,
        start_time: f64,
    ) -> Result<Self, SettingsError> {
        check_settings(&settings)?;
        let domain = settings.geometry.domain;
        check_domain(&domain)?;
        let dx = settings.resolution;
        let scaling = Scaling::from_mach_limit(
            dx,
            settings.fastest_speed,
            settings.mach_limit,
            settings.density,
        );
        let (nx, ny) = lattice_size(&domain, dx)?;
        let relaxation =
            Relaxation::for_viscosity(scaling.viscosity(settings.viscosity), settings.smagorinsky);
        let reference = (
            domain.upstream / dx + finest_node_shift(&settings),
            0.5 + domain.below / dx,
        );
        let mut simulation = Self {
            settings,
            scaling,
            grid: Grid::new(Lattice::new(nx, ny, relaxation)),
            part_bodies: Vec::new(),
            reference,
            start_time,
            steps: 0,
            placed: kinematics,
            loads: PartLoads::default(),
            turbulence: None,
        };
        let (intensity, length) = simulation.settings.turbulence;
        if intensity > 0.0 {
            simulation.turbulence = Some(InflowTurbulence::new(intensity, length));
        }
        simulation.build_boundaries();
        let u = scaling.speed(kinematics.speed);
        let root = simulation.grid.lattice_mut(0);
        root.hybrid_share = simulation.settings.hybrid_share;
        for y in 0..ny {
            for x in 0..nx {
                root.set_equilibrium(x, y, 1.0, u, 0.0);
            }
        }
        simulation.set_far_field(&kinematics, start_time);
        simulation.build_refinement()?;
        if simulation.grid.cell_count() > MAX_CELLS {
            return Err(SettingsError::OutOfRange {
                name: "refinement_levels",
                value: simulation.settings.refinement_levels as f64,
                unit: String::new(),
                reason: format!(
                    "the refined grid needs {} cells, more than {MAX_CELLS}",
                    simulation.grid.cell_count()
                ),
            });
        }
        for index in 0..simulation.settings.geometry.parts.len() {
            let block = simulation.home_block(index, &kinematics).ok_or_else(|| {
                SettingsError::PartOutside {
                    part: simulation.settings.geometry.parts[index].name.clone(),
                    heave: kinematics.heave,
                    pitch: kinematics.pitch,
                }
            })?;
            let body = simulation.lattice_body(index, block, &kinematics);
            let number = simulation.grid.lattice_mut(block).add_body(body);
            simulation.part_bodies.push((block, number));
        }
        Ok(simulation)
    }

    /// Runs the flow for `duration` (s) with the parts held at the pose of `k` (rates and
    /// frame acceleration zero), without advancing the reported time: develops the flow
    /// before the coupled run starts. The loads become the mean over the last tenth of it.
    pub fn warm_up(&mut self, k: &Kinematics, duration: f64) -> Result<(), FlowError> {
        let held = Kinematics {
            accel: 0.0,
            heave_rate: 0.0,
            pitch_rate: 0.0,
            wing_rate: 0.0,
            ..*k
        };
        let steps = (duration / self.scaling.dt).round().max(0.0) as u64;
        self.check_speed(&held)?;
        self.place_parts(&held)?;
        let averaged = (steps / 10).max(1);
        let mut sum = PartLoads::default();
        on_worker_thread(|| {
            for n in 0..steps {
                // The warm-up's own clock ends at the start time.
                let time = self.start_time - (steps - n) as f64 * self.scaling.dt;
                self.set_far_field(&held, time);
                self.grid.step();
                if n + averaged >= steps {
                    sum.add(self.part_loads(&held));
                }
            }
        });
        if steps > 0 {
            self.loads = sum.scaled(1.0 / averaged.min(steps) as f64);
        }
        self.check_finite()
    }

    /// Advances from the communication point `time` (s) to `time + step` with the
    /// kinematics `k` given at `time`, extrapolated with their rates inside the step.
    ///
    /// The speed and the parts' reach are checked at both ends of the step before any lattice
    /// step, so a refused step leaves the flow as it was. A step shorter than half a lattice
    /// step may take no lattice step at all; the loads then stay those of the last step that
    /// took one.
    pub fn advance(&mut self, k: &Kinematics, time: f64, step: f64) -> Result<(), FlowError> {
        for end in [k.after(self.time() - time), k.after(step)] {
            self.check_speed(&end)?;
            self.check_reach(&end)?;
        }
        let target = ((time + step - self.start_time) / self.scaling.dt)
            .round()
            .max(0.0) as u64;
        let mut sum = PartLoads::default();
        let mut taken = 0u64;
        let stepped = on_worker_thread(|| {
            while self.steps < target {
                let elapsed = self.time() - time;
                let now = k.after(elapsed);
                self.check_speed(&now)?;
                self.place_parts(&now)?;
                self.set_far_field(&now, self.time());
                self.grid.step();
                self.steps += 1;
                taken += 1;
                sum.add(self.part_loads(&now));
            }
            Ok(())
        });
        if taken > 0 {
            self.loads = sum.scaled(1.0 / taken as f64);
        }
        stepped?;
        self.check_finite()
    }

    /// Fails when the free stream of `k` runs backward or exceeds [`MAX_MACH`] on this
    /// lattice.
    fn check_speed(&self, k: &Kinematics) -> Result<(), FlowError> {
        if k.speed < 0.0 {
            return Err(FlowError::Backward {
                speed: k.speed,
                time: self.time(),
            });
        }
        let mach = self.scaling.speed(k.speed).abs() / crate::units::LATTICE_SOUND_SPEED;
        if mach > MAX_MACH || !mach.is_finite() {
            return Err(FlowError::TooFast {
                speed: k.speed,
                mach,
                time: self.time(),
            });
        }
        Ok(())
    }

    /// Fails when any fluid density on any block is not finite or far outside the weakly
    /// compressible range, or the loads are not finite.
    fn check_finite(&self) -> Result<(), FlowError> {
        for block in self.grid.blocks() {
            let lattice = &block.lattice;
            let nx = lattice.nx();
            let bad = (0..lattice.rho.len()).find(|&cell| {
                let rho = lattice.rho[cell];
                !(0.5..2.0).contains(&rho) && lattice.cell(cell % nx, cell / nx) == Cell::Fluid
            });
            if let Some(cell) = bad {
                return Err(FlowError::Diverged {
                    time: self.time(),
                    density: lattice.rho[cell] as f64,
                    x: cell % nx,
                    y: cell / nx,
                    depth: block.depth,
                });
            }
        }
        if !self.loads.total().is_finite() {
            return Err(FlowError::NonFiniteLoads { time: self.time() });
        }
        Ok(())
    }

    /// The lattice's time (s).
    pub fn time(&self) -> f64 {
        self.start_time + self.steps as f64 * self.scaling.dt
    }

    /// Mean loads over the last communication step.
    pub fn loads(&self) -> PartLoads {
        self.loads
    }

    /// The root grid's unit scaling (grid spacing, time step, density).
    pub fn scaling(&self) -> Scaling {
        self.scaling
    }

    /// The root lattice (the whole domain at the base spacing).
    pub fn lattice(&self) -> &Lattice {
        self.grid.root()
    }

    /// The root lattice and the refined blocks.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The block and body number that hold part `index`.
    pub fn part_body(&self, index: usize) -> (usize, usize) {
        self.part_bodies[index]
    }

    /// The settings it runs with.
    pub fn settings(&self) -> &FlowSettings {
        &self.settings
    }

    /// The geometry with its domain.
    pub fn geometry(&self) -> &Geometry {
        &self.settings.geometry
    }
}

/// Runs `work` on a thread of rayon's pool and waits for it.
///
/// Each lattice step splits its rows over the pool. Asked from outside the pool, every
/// split is a hand-over to sleeping threads and back, which costs more than a small refined
/// block's step; from inside, the calling thread works the rows itself and the other thread
/// steals the rest while it is still awake (a refined car warm-up ran 1.4x faster).
fn on_worker_thread<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| work())
}
