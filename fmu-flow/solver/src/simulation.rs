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

use serde::{Deserialize, Serialize};

use crate::body::{Body, Shape};
use crate::collision::Relaxation;
use crate::geometry::{Domain, Floor, Geometry, PartKind, RefinedBox};
use crate::kinematics::{Kinematics, part_pose, turn_nose_down};
use crate::lattice::{Cell, Lattice};
use crate::refinement::{Grid, RefinementError, Region};
use crate::sponge::Sponge;
use crate::turbulence::InflowTurbulence;
use crate::units::Scaling;
use crate::wall_function::Road;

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
    /// Span the 2D loads per metre are multiplied by (m).
    pub span: f64,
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
}

impl FlowSettings {
    /// Air at sea level (1.225 kg/m^3, 1.5e-5 m^2/s) around `geometry` on a grid of
    /// `resolution` m, with the Flow FMU's numerical defaults (Mach limit 0.1 on
    /// `fastest_speed` m/s, Smagorinsky 0.1, steady inflow, the geometry's default refinement)
    /// and loads over `span` m.
    pub fn in_air(geometry: Geometry, resolution: f64, span: f64, fastest_speed: f64) -> Self {
        Self {
            refinement_levels: geometry.default_refinement_levels,
            geometry,
            resolution,
            density: 1.225,
            viscosity: 1.5e-5,
            span,
            mach_limit: 0.1,
            fastest_speed,
            smagorinsky: 0.1,
            turbulence: (0.0, 0.1),
        }
    }
}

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

/// Forces and moment on a group of parts (N, N, N m; ISO 8855, moment about the actual
/// reference point, nose-down positive), over the whole span.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Loads {
    /// Longitudinal force (drag is negative).
    pub fx: f64,
    /// Vertical force (downforce is negative).
    pub fz: f64,
    /// Pitching moment.
    pub my: f64,
}

impl Loads {
    /// Adds `other` component by component.
    pub fn add(&mut self, other: Loads) {
        self.fx += other.fx;
        self.fz += other.fz;
        self.my += other.my;
    }

    /// Every component times `factor`.
    pub fn scaled(self, factor: f64) -> Loads {
        Loads {
            fx: self.fx * factor,
            fz: self.fz * factor,
            my: self.my * factor,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.fx.is_finite() && self.fz.is_finite() && self.my.is_finite()
    }
}

/// The loads of one communication step, per part kind and in total.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PartLoads {
    /// On the body parts.
    pub body: Loads,
    /// On the wing.
    pub wing: Loads,
}

impl PartLoads {
    /// Adds `other` part by part.
    pub fn add(&mut self, other: PartLoads) {
        self.body.add(other.body);
        self.wing.add(other.wing);
    }

    /// Every part's loads times `factor`.
    pub fn scaled(self, factor: f64) -> PartLoads {
        PartLoads {
            body: self.body.scaled(factor),
            wing: self.wing.scaled(factor),
        }
    }

    /// On all parts.
    pub fn total(&self) -> Loads {
        let mut total = self.body;
        total.add(self.wing);
        total
    }
}

/// Why the flow could not advance.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlowError {
    /// The solution blew up (non-finite or far from the reference density).
    #[error(
        "the flow solution diverged at t = {time} s (density {density} at cell ({x}, {y}) of a grid {depth} levels below the base); refine the grid (resolution) or lower mach_limit"
    )]
    Diverged {
        /// Time (s).
        time: f64,
        /// The offending lattice density.
        density: f64,
        /// Cell column.
        x: usize,
        /// Cell row.
        y: usize,
        /// Refinement levels below the base grid (0: the base grid).
        depth: u32,
    },
    /// The loads are not finite.
    #[error(
        "the loads are not finite at t = {time} s; refine the grid (resolution) or lower mach_limit"
    )]
    NonFiniteLoads {
        /// Time (s).
        time: f64,
    },
    /// The free stream runs backward, which the velocity inlet ahead cannot carry.
    #[error("speed = {speed} m/s at t = {time} s is negative: the flow must come from ahead")]
    Backward {
        /// The speed (m/s).
        speed: f64,
        /// Time (s).
        time: f64,
    },
    /// The free stream is too fast for the time step chosen at initialization.
    #[error(
        "speed = {speed} m/s at t = {time} s is too fast for the time step (lattice Mach {mach:.2} > {MAX_MACH}); set max_speed to the fastest speed of the run"
    )]
    TooFast {
        /// The speed (m/s).
        speed: f64,
        /// Its lattice Mach number.
        mach: f64,
        /// Time (s).
        time: f64,
    },
    /// A part left the lattice.
    #[error("part \"{part}\" left the flow domain at t = {time} s (heave or pitch too large)")]
    LeftDomain {
        /// The part.
        part: String,
        /// Time (s).
        time: f64,
    },
}

/// A part's pose and motion on the lattice of its block (cells, rad; per step of the block).
struct LatticePose {
    position: (f64, f64),
    angle: f64,
    velocity: (f64, f64),
    angular_velocity: f64,
}

/// Cells a part keeps from a refinement interface (its block's cells, from the ghost ring):
/// two of the parent's, so the two fine layers under the parent's coupled ring, whose
/// populations coalesce into it, stay fluid.
const INTERFACE_MARGIN: f64 = 4.0;

/// Cells a part keeps from the lattice's outer rows and columns.
const EDGE_MARGIN: f64 = 2.0;

/// How far (cells of the parent) a part keeps outside a block refined in its own block,
/// measured from the centres of the region's edge cells: one whole cell beyond the region,
/// the ring of parent cells that feeds the block's ghost cells, stays clear of the part.
const RING_CLEARANCE: f64 = 1.5;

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

    /// Refines the grid in the geometry's boxes up to `refinement_levels`, coarsest first,
    /// with the boxes moved to the initial pose by [`initial_box_shift`].
    fn build_refinement(&mut self) -> Result<(), SettingsError> {
        let levels = self.settings.refinement_levels;
        let mut boxes: Vec<(usize, RefinedBox)> = (self.settings.geometry.refinement.iter())
            .copied()
            .enumerate()
            .filter(|(_, refined)| refined.level >= 1 && refined.level <= levels)
            .collect();
        boxes.sort_by_key(|(_, refined)| refined.level);
        let shift = initial_box_shift(&boxes, &self.placed);
        let floor = -self.settings.geometry.domain.below;
        for (_, refined) in &mut boxes {
            refined.x = (refined.x.0 + shift.0, refined.x.1 + shift.0);
            // A box down to the floor stays down to it.
            let bottom = if refined.z.0 <= floor {
                refined.z.0
            } else {
                refined.z.0 + shift.1
            };
            refined.z = (bottom, refined.z.1 + shift.1);
        }
        for (index, refined) in boxes {
            let fail = |reason: String| SettingsError::Refinement {
                index,
                level: refined.level,
                x: refined.x,
                z: refined.z,
                reason,
            };
            // The corners on the root lattice (x forward is the lattice's -X).
            let low = self.to_lattice((refined.x.1, refined.z.0));
            let high = self.to_lattice((refined.x.0, refined.z.1));
            let parent = (0..self.grid.blocks().len())
                .filter(|&b| self.grid.block(b).depth + 1 == refined.level)
                .find(|&b| {
                    let (l, h) = (self.grid.to_block(b, low), self.grid.to_block(b, high));
                    let lattice = &self.grid.block(b).lattice;
                    let (nx, ny) = (lattice.nx() as f64, lattice.ny() as f64);
                    // Down to the floor: the parent must reach it too.
                    let floor = refined.z.0 <= -self.settings.geometry.domain.below
                        && lattice.cell(lattice.nx() / 2, 0) == Cell::SlipWall;
                    l.0 >= 1.0 && h.0 <= nx - 1.0 && (floor || l.1 >= 1.0) && h.1 <= ny - 1.0
                })
                .ok_or_else(|| {
                    fail(format!(
                        "it lies inside no refined box of level {} (and the domain)",
                        refined.level - 1
                    ))
                })?;
            let (l, h) = (
                self.grid.to_block(parent, low),
                self.grid.to_block(parent, high),
            );
            // The parent cells nearest the box's edges; down to the first row above the floor.
            let region = Region {
                x0: (l.0 + 0.5).round().max(1.0) as usize,
                x1: (h.0 + 0.5).round() as usize,
                y0: (l.1 + 0.5).round().max(1.0) as usize,
                y1: (h.1 + 0.5).round() as usize,
            };
            self.grid
                .refine(parent, region)
                .map_err(|error: RefinementError| fail(error.to_string()))?;
        }
        Ok(())
    }

    /// The finest block part `index` fits in at the pose of `k`, if any.
    fn home_block(&self, index: usize, k: &Kinematics) -> Option<usize> {
        (0..self.grid.blocks().len())
            .filter(|&block| {
                let body = self.lattice_body(index, block, k);
                self.fits(block, &body.shape, body.position, body.angle)
            })
            .max_by_key(|&block| self.grid.block(block).depth)
    }

    /// Whether `shape` placed at `position` and turned by `angle` (cells of `block`) keeps
    /// [`EDGE_MARGIN`] cells from the block's outer walls and [`INTERFACE_MARGIN`] from its
    /// refinement interfaces, and stays clear of the blocks refined inside it.
    fn fits(&self, block: usize, shape: &Shape, position: (f64, f64), angle: f64) -> bool {
        let (x0, x1, y0, y1) = shape.extent(position, angle);
        let lattice = &self.grid.block(block).lattice;
        let (nx, ny) = (lattice.nx(), lattice.ny());
        // A side is an interface where the block's ring is fed by its parent.
        let margin = |x: usize, y: usize| {
            if lattice.cell(x, y) == Cell::Coupled {
                INTERFACE_MARGIN
            } else {
                EDGE_MARGIN
            }
        };
        let (nxf, nyf) = (nx as f64, ny as f64);
        let inside = x0 >= margin(0, ny / 2)
            && x1 <= nxf - 1.0 - margin(nx - 1, ny / 2)
            && y0 >= margin(nx / 2, 0)
            && y1 <= nyf - 1.0 - margin(nx / 2, ny - 1);
        let clear = || {
            self.grid.children(block).iter().all(|&child| {
                // The child's region with its ring of parent cells and the margin.
                let r = self.grid.block(child).region;
                let m = RING_CLEARANCE;
                let rectangle = (
                    r.x0 as f64 - m,
                    r.x1 as f64 - 1.0 + m,
                    r.y0 as f64 - m,
                    r.y1 as f64 - 1.0 + m,
                );
                let apart =
                    x1 < rectangle.0 || x0 > rectangle.1 || y1 < rectangle.2 || y0 > rectangle.3;
                apart || !shape.meets_rectangle(position, angle, rectangle)
            })
        };
        inside && clear()
    }

    /// Inlet (left), outlet with its sponge (right), floor and ceiling of the root lattice.
    fn build_boundaries(&mut self) {
        let turbulent = self.turbulence.is_some();
        let length = self.settings.geometry.domain.outlet_sponge;
        let sponge_cells = (length > 0.0).then(|| (length / self.scaling.dx).round() as usize);
        let lattice = self.grid.lattice_mut(0);
        let (nx, ny) = (lattice.nx(), lattice.ny());
        for x in 0..nx {
            // The road is a slip floor with a wall model ([`crate::wall_function`]).
            lattice.set_slip_wall(x, 0);
            lattice.set_slip_wall(x, ny - 1);
        }
        for y in 1..ny - 1 {
            lattice.set_boundary(0, y, Cell::Inlet);
            lattice.set_boundary(nx - 1, y, Cell::Outlet);
        }
        lattice.sponge = Some(Sponge {
            // At most half the domain, and never thinner than 8 cells.
            width: sponge_cells.unwrap_or(nx / 8).min(nx / 2).max(8),
            strength: 0.2,
            // Behind a turbulent inlet the layer would damp the turbulence it lets in.
            inlet_width: if turbulent { 0 } else { (nx / 16).max(4) },
        });
    }

    /// Inflow (with its turbulence, if any), road and frame force for the kinematics `k` at
    /// time `time` (s), on the root lattice (refined blocks take them from it at each step).
    fn set_far_field(&mut self, k: &Kinematics, time: f64) {
        let u = self.scaling.speed(k.speed);
        let (s, dx) = (self.scaling, self.scaling.dx);
        let road = self.settings.geometry.domain.floor == Floor::Road;
        let lattice = self.grid.lattice_mut(0);
        match &self.turbulence {
            None => lattice.inlet_velocity.fill((u, 0.0)),
            Some(turbulence) => {
                for (y, velocity) in lattice.inlet_velocity.iter_mut().enumerate() {
                    let (along, across) = turbulence.velocity(y as f64 * dx, time, k.speed);
                    *velocity = (u + s.speed(along), s.speed(across));
                }
                lattice.sponge_velocity = Some((u, 0.0));
            }
        }
        if road {
            lattice.road = Some(Road {
                velocity: u,
                viscosity: lattice.relaxation.viscosity(),
            });
        }
        // The frame accelerates forward at accel: the air feels -accel forward, which is
        // +accel along the lattice's backward-pointing x axis.
        lattice.force = (s.acceleration(k.accel), 0.0);
    }

    /// The scaling of block `block`: the root's spacing and time step halved per level.
    fn block_scaling(&self, block: usize) -> Scaling {
        self.scaling.refined(self.grid.block(block).depth)
    }

    /// Part `index` as a body of block `block` for the kinematics `k` (builds its outline:
    /// for placing the parts at the start).
    fn lattice_body(&self, index: usize, block: usize, k: &Kinematics) -> Body {
        let s = self.block_scaling(block);
        let vertices = self.settings.geometry.parts[index]
            .outline
            .iter()
            .map(|&(x, z)| (-s.length(x), s.length(z)))
            .collect();
        let pose = self.lattice_pose(index, block, k);
        Body {
            shape: Shape::Polygon { vertices },
            position: pose.position,
            angle: pose.angle,
            velocity: pose.velocity,
            angular_velocity: pose.angular_velocity,
        }
    }

    /// Where part `index` is and how it moves on block `block`'s lattice for the kinematics
    /// `k`.
    fn lattice_pose(&self, index: usize, block: usize, k: &Kinematics) -> LatticePose {
        let pose = part_pose(&self.settings.geometry.parts[index], k);
        let s = self.block_scaling(block);
        LatticePose {
            position: self.grid.to_block(block, self.to_lattice(pose.pivot)),
            // Nose-down is counter-clockwise once x points backward.
            angle: pose.angle,
            velocity: (-s.speed(pose.velocity.0), s.speed(pose.velocity.1)),
            angular_velocity: s.angular_rate(pose.angular_rate),
        }
    }

    /// A body-frame point (m, from the reference point's design position) in root cells.
    fn to_lattice(&self, (x, z): (f64, f64)) -> (f64, f64) {
        (
            self.reference.0 - self.scaling.length(x),
            self.reference.1 + self.scaling.length(z),
        )
    }

    /// Moves every part to its pose for `k`, if it changed.
    fn place_parts(&mut self, k: &Kinematics) -> Result<(), FlowError> {
        let moved = k.heave != self.placed.heave
            || k.pitch != self.placed.pitch
            || k.wing_angle != self.placed.wing_angle
            || k.heave_rate != self.placed.heave_rate
            || k.pitch_rate != self.placed.pitch_rate
            || k.wing_rate != self.placed.wing_rate;
        if !moved {
            return Ok(());
        }
        self.check_reach(k)?;
        for index in 0..self.settings.geometry.parts.len() {
            let (block, number) = self.part_bodies[index];
            let pose = self.lattice_pose(index, block, k);
            let lattice = self.grid.lattice_mut(block);
            let body = &lattice.bodies[number];
            let unchanged = body.position == pose.position
                && body.angle == pose.angle
                && body.velocity == pose.velocity
                && body.angular_velocity == pose.angular_velocity;
            if unchanged {
                // The body holds still while only the wing turns.
                continue;
            }
            lattice.move_body(
                number,
                pose.position,
                pose.angle,
                pose.velocity,
                pose.angular_velocity,
            );
        }
        self.placed = *k;
        Ok(())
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

    /// Fails when a part would leave its block at the pose of `k`: the check every step
    /// makes before it moves the parts, for a caller that wants to know in advance whether a
    /// pose is within this grid's reach.
    pub fn check_reach(&self, k: &Kinematics) -> Result<(), FlowError> {
        for index in 0..self.settings.geometry.parts.len() {
            let (block, number) = self.part_bodies[index];
            let pose = self.lattice_pose(index, block, k);
            let shape = &self.grid.block(block).lattice.bodies[number].shape;
            if !self.fits(block, shape, pose.position, pose.angle) {
                return Err(FlowError::LeftDomain {
                    part: self.settings.geometry.parts[index].name.clone(),
                    time: self.time(),
                });
            }
        }
        Ok(())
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

    /// The loads of the last root step (SI, over the span; the mean over a refined block's
    /// steps) for the kinematics `k`.
    fn part_loads(&self, k: &Kinematics) -> PartLoads {
        let mut loads = PartLoads::default();
        for (index, part) in self.settings.geometry.parts.iter().enumerate() {
            let (block, number) = self.part_bodies[index];
            let s = self.block_scaling(block);
            let reference = self.grid.to_block(block, self.to_lattice((0.0, k.heave)));
            let block = self.grid.block(block);
            let (fx, fy, moment) = block.mean_body_load(number);
            let position = block.lattice.bodies[number].position;
            let (rx, ry) = (position.0 - reference.0, position.1 - reference.1);
            // The lattice's counter-clockwise moment about the reference point is the
            // nose-down pitching moment (x points backward, y up).
            let about_reference = moment + rx * fy - ry * fx;
            let part_loads = Loads {
                fx: -s.force_per_metre(fx) * self.settings.span,
                fz: s.force_per_metre(fy) * self.settings.span,
                my: s.moment_per_metre(about_reference) * self.settings.span,
            };
            match part.kind {
                PartKind::Body => loads.body.add(part_loads),
                PartKind::Wing => loads.wing.add(part_loads),
            }
        }
        loads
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

/// How far the refined boxes move (m, x forward and z up) for a simulation that starts at
/// the pose of `initial`: the displacement of the finest box's centre as the body heaves and
/// pitches about the reference point. All boxes move by it together, so they stay nested, and
/// without turning, so they stay aligned with the lattice. A run that starts at another pose
/// (a quasi-steady map point at full heave, say) then keeps the design pose's margins
/// between its parts and the boxes' interfaces; the boxes do not follow the body later.
fn initial_box_shift(boxes: &[(usize, RefinedBox)], initial: &Kinematics) -> (f64, f64) {
    let Some((_, finest)) = boxes.iter().max_by_key(|(_, refined)| refined.level) else {
        return (0.0, 0.0);
    };
    let centre = (
        0.5 * (finest.x.0 + finest.x.1),
        0.5 * (finest.z.0 + finest.z.1),
    );
    let moved = turn_nose_down(centre, initial.pitch);
    (moved.0 - centre.0, moved.1 + initial.heave - centre.1)
}

/// How far (root cells, along x) the reference point moves so that it sits on a node of the
/// finest refinement level in use, as it sits on a node of a uniform grid: a refined block's
/// nodes lie a quarter of its parent's spacing off the parent's nodes (cell-centred
/// refinement), so at depth `n` the nodes lie `1/2^(n+1)` root cells off. The inlet is many
/// cells upstream, so the shift changes nothing physical, but the results of a coarse grid
/// depend on where the nodes fall on a sharp-edged part (the beam's drag by 5 % at 20 cells
/// per edge), and the shift keeps a refined grid's results next to the uniform grid's of the
/// same fine spacing.
fn finest_node_shift(settings: &FlowSettings) -> f64 {
    let deepest = (settings.geometry.refinement.iter())
        .map(|refined| refined.level)
        .filter(|&level| level <= settings.refinement_levels)
        .max()
        .unwrap_or(0);
    if deepest == 0 {
        0.0
    } else {
        0.5 / (1u64 << deepest) as f64
    }
}

fn check_settings(s: &FlowSettings) -> Result<(), SettingsError> {
    require(s.resolution > 0.0, "resolution", s.resolution, "m", || {
        "the grid spacing must be positive".into()
    })?;
    require(s.density > 0.0, "density", s.density, "kg/m3", || {
        "must be positive".into()
    })?;
    require(s.viscosity > 0.0, "viscosity", s.viscosity, "m2/s", || {
        "must be positive".into()
    })?;
    require(s.span > 0.0, "span", s.span, "m", || {
        "must be positive".into()
    })?;
    require(
        s.mach_limit > 0.0 && s.mach_limit <= 0.3,
        "mach_limit",
        s.mach_limit,
        "",
        || "must be in (0, 0.3]: the lattice is only weakly compressible".into(),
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
        (0.0..=0.2).contains(&intensity),
        "turbulence_intensity",
        intensity,
        "",
        || "must be in [0, 0.2]".into(),
    )?;
    require(
        intensity == 0.0 || length > 0.0,
        "turbulence_length",
        length,
        "m",
        || "must be positive when turbulence_intensity is".into(),
    )?;
    require(
        (0.0..=0.5).contains(&s.smagorinsky),
        "smagorinsky",
        s.smagorinsky,
        "",
        || "must be in [0, 0.5]".into(),
    )
}

fn check_domain(d: &Domain) -> Result<(), SettingsError> {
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
fn lattice_size(domain: &Domain, dx: f64) -> Result<(usize, usize), SettingsError> {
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

/// Runs `work` on a thread of rayon's pool and waits for it.
///
/// Each lattice step splits its rows over the pool. Asked from outside the pool, every
/// split is a hand-over to sleeping threads and back, which costs more than a small refined
/// block's step; from inside, the calling thread works the rows itself and the other thread
/// steals the rest while it is still awake (a refined car warm-up ran 1.4x faster).
fn on_worker_thread<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| work())
}
