//! The most lattice steps one call may run, and the error when a call would run more.
//!
//! The lattice time step is fixed at initialization: it keeps the fastest speed of the run
//! at the lattice Mach number `mach_limit` on the grid (`Scaling::from_mach_limit`), so it
//! shrinks as that speed grows. An absurd speed there (1e6 m/s on the beam's grid: a time
//! step of 6e-10 s) makes every communication step millions of lattice steps, which would
//! not end in hours; the call fails at once instead, naming the speed and the Mach limit.
//! A speed above what the time step allows later in the run is the solver's to refuse
//! (`FlowError::TooFast`, the lattice Mach number above `MAX_MACH`).

use flow_solver::simulation::FlowSimulation;
use flow_solver::simulation::settings::MAX_MACH_LIMIT;
use fmi2::SlaveError;

use crate::parameters::FlowParameters;

/// The most lattice steps of the base grid one call may run (a communication step, or the
/// warm-up at initialization). Ten times the 93,000 of a 1 s communication step of the car
/// at its fastest speed (40.31 m/s) on a grid ten times finer than its default (0.0075 m);
/// at the solver's 10 to 40 million cell updates per second, as many steps take minutes
/// even on a coarse grid.
pub const MAX_LATTICE_STEPS: f64 = 1e6;

/// Fails when running `simulation` for `duration` s would take more than
/// [`MAX_LATTICE_STEPS`] lattice steps; `what` names the call's span for the message
/// ("this 0.005 s step").
pub fn check(
    simulation: &FlowSimulation,
    params: &FlowParameters,
    duration: f64,
    what: &str,
) -> Result<(), SlaveError> {
    let scaling = simulation.scaling();
    let steps = duration / scaling.dt;
    if steps <= MAX_LATTICE_STEPS {
        return Ok(());
    }
    let settings = simulation.settings();
    let (variable, fastest) = params.fastest_speed(settings.fastest_speed);
    let initialized = if variable == "speed" {
        " at initialization (max_speed = 0)"
    } else {
        ""
    };
    // The step count grows with the fastest speed (the time step shrinks as 1/speed).
    let fits = fastest * MAX_LATTICE_STEPS / steps;
    Err(SlaveError::new(format!(
        "{variable} = {fastest} m/s{initialized} is the fastest speed of the run: keeping it at the lattice Mach number mach_limit = {} on the {} m grid takes a lattice time step of {:.3e} s, so {what} would take {steps:.3e} lattice steps, more than the {MAX_LATTICE_STEPS:.0e} one call may run; it fits with {variable} up to {fits:.3e} m/s, a coarser resolution or a larger mach_limit (at most {MAX_MACH_LIMIT})",
        settings.mach_limit, scaling.dx, scaling.dt,
    )))
}
