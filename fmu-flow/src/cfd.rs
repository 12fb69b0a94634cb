//! The `cfd` model: the flow solved around the configuration's parts, with flow-field output.

use std::path::{Path, PathBuf};

use flow_solver::kinematics::Kinematics;
use flow_solver::output::FieldWriter;
use flow_solver::simulation::FlowSimulation;
use fmi2::{Logger, SlaveError};
use serde::{Deserialize, Serialize};

use crate::parameters::FlowParameters;
use crate::step_budget;
use crate::warmup::developed_flow;

/// The running flow and its flow-field output.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CfdFlow {
    /// The flow.
    pub simulation: FlowSimulation,
    /// Flow-field output, when `output_dir` is set (dropped after a write fails).
    pub writer: Option<FieldWriter>,
}

impl CfdFlow {
    /// The developed flow at `start_time` (s) for the parameters and the initial `inputs`,
    /// with the car's outlines read from `resources`; writes the first flow field.
    pub fn initialize(
        params: &FlowParameters,
        inputs: &Kinematics,
        resources: &Path,
        start_time: f64,
        log: &Logger,
    ) -> Result<Self, SlaveError> {
        let settings = params.settings(inputs, resources)?;
        let writer = field_writer(params, start_time)?;
        let simulation = developed_flow(params, &settings, inputs, start_time, log, |s| {
            describe(params, s, log)
        })?;
        let mut flow = Self { simulation, writer };
        flow.write_fields(start_time, inputs.speed, log);
        Ok(flow)
    }

    /// Advances from `time` to `time + step` (s) with the inputs given at `time`; fails
    /// before any lattice step when the step would take more lattice steps than
    /// [`step_budget::MAX_LATTICE_STEPS`].
    pub fn step(
        &mut self,
        params: &FlowParameters,
        inputs: &Kinematics,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), SlaveError> {
        step_budget::check(
            &self.simulation,
            params,
            step,
            &format!("this {step} s step"),
        )?;
        self.simulation
            .advance(inputs, time, step)
            .map_err(|e| SlaveError::new(e.to_string()))?;
        self.write_fields(time + step, inputs.speed, log);
        Ok(())
    }

    /// Writes the flow field if the output interval has come; a failure stops the output
    /// (with a warning) rather than the run.
    fn write_fields(&mut self, time: f64, speed: f64, log: &Logger) {
        let Some(writer) = self.writer.as_mut() else {
            return;
        };
        let simulation = &self.simulation;
        let result = writer.maybe_write(
            time,
            simulation.grid(),
            &simulation.scaling(),
            speed,
            simulation.geometry().reference_length,
        );
        if let Err(error) = result {
            log.warning(&format!("{error}; no more flow-field output in this run"));
            self.writer = None;
        }
    }
}

/// The flow-field writer `output_dir` asks for, if any.
fn field_writer(
    params: &FlowParameters,
    start_time: f64,
) -> Result<Option<FieldWriter>, SlaveError> {
    if params.output_dir.is_empty() {
        return Ok(None);
    }
    if params.output_interval <= 0.0 {
        return Err(SlaveError::new(format!(
            "output_interval = {} s is invalid: must be positive when output_dir is set",
            params.output_interval
        )));
    }
    let directory = PathBuf::from(&params.output_dir);
    let writer = FieldWriter::new(&directory, params.output_interval, start_time)
        .map_err(|e| SlaveError::new(format!("output_dir: {e}")))?;
    Ok(Some(writer))
}

/// Logs the grid a new (or cached) flow runs on, and warns when it may not stay stable.
fn describe(params: &FlowParameters, simulation: &FlowSimulation, log: &Logger) {
    let scaling = simulation.scaling();
    let lattice = simulation.lattice();
    let tau = lattice.relaxation.tau;
    log.event(&format!(
        "{} configuration: {} x {} cells of {} m, lattice time step {:.3e} s, tau {tau:.6}",
        params.configuration,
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
    if tau - 0.5 < 1e-3 && params.smagorinsky == 0.0 {
        log.warning(&format!(
            "tau - 1/2 = {:.1e} without a subgrid model (smagorinsky = 0): an under-resolved flow this close to zero viscosity may not stay stable",
            tau - 0.5
        ));
    }
}
