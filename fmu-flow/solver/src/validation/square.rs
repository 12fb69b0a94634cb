//! The square cylinder at Re 100 in uniform flow, through the Flow FMU's beam configuration.

use crate::geometry::{Domain, beam};
use crate::kinematics::Kinematics;
use crate::simulation::{FlowError, FlowSettings, FlowSimulation, SettingsError};

/// Sohankar et al. (1998) and Sharma & Eswaran (2004) for a square cylinder at Re 100 with
/// about 5 % blockage: Strouhal number and mean drag coefficient bands.
pub const SQUARE_RE100_BOUNDS: [(f64, f64); 2] = [(0.14, 0.155), (1.45, 1.55)];

/// What the square-cylinder case measures over whole shedding periods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SquareCylinderResult {
    /// Strouhal number f D / U from the lift's upward zero crossings.
    pub strouhal: f64,
    /// Mean drag coefficient over whole periods.
    pub cd_mean: f64,
    /// Lift coefficient amplitude (half the peak-to-peak).
    pub cl_amplitude: f64,
    /// Whole periods recorded.
    pub periods: usize,
}

/// Why a validation case could not run.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// The settings were refused.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// The flow failed.
    #[error(transparent)]
    Flow(#[from] FlowError),
}

/// The square cylinder at Re 100 through the Flow FMU's own beam configuration: the 50 mm
/// beam at 4 m/s with the viscosity set for Re 100, `cells` per edge on the base grid and
/// `refinement_levels` of the beam's refined boxes around it (each doubling the cells per
/// edge), lattice Mach number `mach`, in `domain` (`None`: the beam's default, 6 %
/// blockage). A heave pulse over the
/// first two convective times breaks the symmetry; shedding then develops for `settle`
/// convective times (D/U) and is measured over `record` more.
pub fn square_cylinder(
    cells: usize,
    refinement_levels: u32,
    mach: f64,
    domain: Option<Domain>,
    settle: f64,
    record: f64,
) -> Result<SquareCylinderResult, CaseError> {
    let (edge, speed) = (beam::EDGE, 4.0);
    let mut geometry = beam::geometry();
    if let Some(domain) = domain {
        geometry.domain = domain;
    }
    let settings = FlowSettings {
        geometry,
        resolution: edge / cells as f64,
        density: 1.225,
        viscosity: speed * edge / 100.0,
        spans: crate::simulation::Spans::uniform(1.0),
        mach_limit: mach,
        fastest_speed: speed,
        smagorinsky: 0.0,
        turbulence: (0.0, edge),
        refinement_levels,
        hybrid_share: 0.0,
    };
    let stream = Kinematics {
        speed,
        ..Default::default()
    };
    let mut flow = FlowSimulation::new(settings, stream, 0.0)?;
    let convective = edge / speed;
    let step = convective / 10.0;
    let kick = 2.0 * convective;
    let q = 0.5 * 1.225 * speed * speed * edge;
    let (settle_steps, record_steps) = (
        (settle / 0.1).round() as usize,
        (record / 0.1).round() as usize,
    );
    let mut history = Vec::with_capacity(record_steps);
    for n in 0..settle_steps + record_steps {
        let time = n as f64 * step;
        let phase = 2.0 * std::f64::consts::PI * time / kick;
        let k = if time < kick {
            let rate = 0.1 * speed;
            Kinematics {
                heave: rate * kick / (2.0 * std::f64::consts::PI) * (1.0 - phase.cos()),
                heave_rate: rate * phase.sin(),
                ..stream
            }
        } else {
            stream
        };
        flow.advance(&k, time, step)?;
        if n >= settle_steps {
            let loads = flow.loads().total();
            history.push((time + step, -loads.fx / q, loads.fz / q));
        }
    }
    let crossings: Vec<(usize, f64)> = history
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0].2 < 0.0 && w[1].2 >= 0.0)
        .map(|(n, w)| (n, w[0].0 + step * w[0].2 / (w[0].2 - w[1].2)))
        .collect();
    let (Some(&(first_index, first)), Some(&(last_index, last))) =
        (crossings.first(), crossings.last())
    else {
        return Ok(SquareCylinderResult {
            strouhal: 0.0,
            cd_mean: history.iter().map(|h| h.1).sum::<f64>() / history.len().max(1) as f64,
            cl_amplitude: 0.0,
            periods: 0,
        });
    };
    let periods = crossings.len() - 1;
    let whole = &history[first_index..=last_index.max(first_index)];
    let cd_mean = whole.iter().map(|h| h.1).sum::<f64>() / whole.len() as f64;
    let (cl_min, cl_max) = whole.iter().fold((f64::MAX, f64::MIN), |(lo, hi), h| {
        (lo.min(h.2), hi.max(h.2))
    });
    let strouhal = if periods > 0 {
        periods as f64 / (last - first) * convective
    } else {
        0.0
    };
    Ok(SquareCylinderResult {
        strouhal,
        cd_mean,
        cl_amplitude: 0.5 * (cl_max - cl_min),
        periods,
    })
}
