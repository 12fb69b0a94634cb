//! The `quasi-steady` model: the loads from the configuration's coefficient map (steady CFD
//! over wing angle, pitch and heave) times the dynamic pressure, with no flow solved.

use std::path::Path;

use flow_solver::kinematics::Kinematics;
use flow_solver::quasi_steady::{self, CoefficientMap, QuasiSteady};
use fmi2::{Logger, SlaveError};

use crate::parameters::FlowParameters;

/// The quasi-steady model of the parameters' configuration at the initial `inputs`, its map
/// read from `resources/maps/`.
pub fn initialize(
    params: &FlowParameters,
    inputs: &Kinematics,
    resources: &Path,
    log: &Logger,
) -> Result<QuasiSteady, SlaveError> {
    let configuration = params.configuration()?;
    let file = quasi_steady::map_path(resources, &params.configuration);
    if !file.is_file() {
        return Err(SlaveError::new(format!(
            "model = quasi-steady: configuration {} has no coefficient map ({} is missing; cargo xtask flow-map builds the car's)",
            params.configuration,
            file.display()
        )));
    }
    let map = CoefficientMap::load(&file).map_err(|e| SlaveError::new(e.to_string()))?;
    if map.configuration != params.configuration {
        return Err(SlaveError::new(format!(
            "quasi-steady map {} is of configuration {}, not {}",
            file.display(),
            map.configuration,
            params.configuration
        )));
    }
    log.event(&format!(
        "quasi-steady {} configuration: {} map points (wing angle x pitch x heave), measured by CFD at {} m/s on a {} m grid refined {} times",
        params.configuration,
        map.len(),
        map.speed,
        map.resolution,
        map.refinement_levels
    ));
    if !params.output_dir.is_empty() {
        log.warning("model = quasi-steady solves no flow: output_dir gets no pictures");
    }
    let span = match map.effective_width {
        Some(width) if params.span == 0.0 => {
            log.event(&format!(
                "quasi-steady loads over the map's own effective width, {width} m"
            ));
            width
        }
        _ if params.span == 0.0 => configuration
            .default_span(resources)
            .map_err(|e| SlaveError::new(e.to_string()))?,
        _ => params.span,
    };
    Ok(QuasiSteady::new(map, params.density, span, inputs))
}
