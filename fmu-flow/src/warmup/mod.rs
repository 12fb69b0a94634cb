//! The developed flow a CFD run starts from: read from the warm-up cache ([`cache`]) when an
//! entry for the same settings and initial inputs exists, else built, warmed up for
//! `warmup_time` and stored for the next run.

pub mod cache;

use flow_solver::kinematics::Kinematics;
use flow_solver::simulation::{FlowSettings, FlowSimulation};
use fmi2::{Logger, SlaveError};

use crate::parameters::FlowParameters;
use crate::step_budget;
use cache::WarmupCache;

/// The warm-up cache the `cache_dir` parameter selects, if any.
fn selected_cache(params: &FlowParameters) -> Option<WarmupCache> {
    match params.cache_dir.trim() {
        "off" => None,
        "" => WarmupCache::default_dir().map(WarmupCache::new),
        dir => Some(WarmupCache::new(dir)),
    }
}

/// The flow at `start_time` (s) for `settings` and the initial `inputs`, developed for the
/// `warmup_time` of `params`: from the cache, or built and warmed up (then cached; a failure to
/// store only warns; a warm-up of more lattice steps than [`step_budget::MAX_LATTICE_STEPS`]
/// fails before it starts). `describe` sees the flow once it exists, before any warm-up step.
pub fn developed_flow(
    params: &FlowParameters,
    settings: &FlowSettings,
    inputs: &Kinematics,
    start_time: f64,
    log: &Logger,
    describe: impl FnOnce(&FlowSimulation),
) -> Result<FlowSimulation, SlaveError> {
    let warmup_time = params.warmup_time;
    let cache = selected_cache(params).filter(|_| warmup_time > 0.0);
    let cached = (cache.as_ref()).and_then(|c| c.load(settings, inputs, start_time, warmup_time));
    if let (Some(simulation), Some(cache)) = (cached, &cache) {
        describe(&simulation);
        log.event(&format!(
            "warm-up of {warmup_time} s read from the cache in {}",
            cache.dir().display()
        ));
        return Ok(simulation);
    }
    let mut simulation = FlowSimulation::new(settings.clone(), *inputs, start_time)
        .map_err(|e| SlaveError::new(e.to_string()))?;
    describe(&simulation);
    step_budget::check(
        &simulation,
        params,
        warmup_time,
        &format!("the warm-up of warmup_time = {warmup_time} s"),
    )?;
    simulation
        .warm_up(inputs, warmup_time)
        .map_err(|e| SlaveError::new(e.to_string()))?;
    if let Some(cache) = &cache {
        match cache.store(settings, inputs, start_time, warmup_time, &simulation) {
            Ok(file) => log.event(&format!("warm-up cached in {}", file.display())),
            Err(error) => log.warning(&format!("{error}; the warm-up is not cached")),
        }
    }
    Ok(simulation)
}
