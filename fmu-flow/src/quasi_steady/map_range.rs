//! Inputs beyond a quasi-steady map. A map holds its edge values beyond its grid (the
//! coefficients are clamped); the log says so once per variable, with the value and the
//! map's range. The inputs are checked as the host sets them, at initialization and at the
//! start of each step.

use flow_solver::kinematics::Kinematics;
use flow_solver::quasi_steady::CoefficientMap;
use flow_solver::quasi_steady::section::{SectionMap, angle_of_attack};
use fmi2::Logger;
use fmi2::variables::Value;
use serde::{Deserialize, Serialize};

use super::MapModel;
use crate::variables::VARIABLES;

/// The variables already warned about, so that each is named once per run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct RangeWarnings {
    warned: Vec<String>,
}

impl RangeWarnings {
    /// Warns through `log` about each input of `k` beyond the map of `model` that has not
    /// been warned about before.
    pub(super) fn check(&mut self, model: &MapModel, k: &Kinematics, log: &Logger) {
        let excursions = match model {
            MapModel::Car(model) => car_excursions(&model.map, k),
            MapModel::Section(model) => section_excursion(&model.map, k).into_iter().collect(),
        };
        for excursion in excursions {
            let variable = excursion.variable();
            if !self.warned.iter().any(|w| w == variable) {
                log.warning(&format!(
                    "{}; no further warning for {variable}",
                    excursion.message()
                ));
                self.warned.push(variable.to_owned());
            }
        }
    }
}

/// One input beyond its map.
enum Excursion {
    /// An input outside one axis of the car's map.
    Axis {
        /// The input.
        variable: &'static str,
        /// Its value.
        value: f64,
        /// The first and last value of the map's axis of it.
        range: (f64, f64),
    },
    /// A beam whose relative wind is turned further than its map reaches.
    Wind {
        /// The kinematics.
        k: Kinematics,
        /// The angle of attack (rad).
        alpha: f64,
        /// The map's largest angle (rad).
        largest: f64,
    },
}

impl Excursion {
    /// The input the warning is about.
    fn variable(&self) -> &'static str {
        match self {
            Excursion::Axis { variable, .. } => variable,
            Excursion::Wind { .. } => "heave_rate",
        }
    }

    /// What is wrong, for the log.
    fn message(&self) -> String {
        match self {
            Excursion::Axis {
                variable,
                value,
                range: (low, high),
            } => {
                let unit = unit_of(variable);
                let (value_degrees, range_degrees) = if unit == "rad" {
                    (
                        format!(" ({:.1} degrees)", value.to_degrees()),
                        format!(
                            " ({:.1} to {:.1} degrees)",
                            low.to_degrees(),
                            high.to_degrees()
                        ),
                    )
                } else {
                    (String::new(), String::new())
                };
                format!(
                    "{variable} = {value} {unit}{value_degrees} is beyond the quasi-steady map's range [{low}, {high}] {unit}{range_degrees}: the coefficients are held at its edge"
                )
            }
            Excursion::Wind { k, alpha, largest } => format!(
                "heave_rate = {} {} at speed = {} {} turns the relative wind by atan(heave_rate / speed) = {:.1} degrees, beyond the quasi-steady map's {:.1} degrees either way: the coefficients are held at {:.1} degrees",
                k.heave_rate,
                unit_of("heave_rate"),
                k.speed,
                unit_of("speed"),
                alpha.to_degrees(),
                largest.to_degrees(),
                largest.to_degrees().copysign(*alpha),
            ),
        }
    }
}

/// The inputs of `k` outside the car map's axes.
fn car_excursions(map: &CoefficientMap, k: &Kinematics) -> Vec<Excursion> {
    [
        ("wing_angle", k.wing_angle, &map.wing_angle),
        ("pitch", k.pitch, &map.pitch),
        ("heave", k.heave, &map.heave),
    ]
    .into_iter()
    .filter_map(|(variable, value, axis)| {
        let range = (*axis.first()?, *axis.last()?);
        (value < range.0 || value > range.1).then_some(Excursion::Axis {
            variable,
            value,
            range,
        })
    })
    .collect()
}

/// The beam's relative wind, if it is turned further than the section map reaches (the map
/// is symmetric: its angles hold for either sign).
fn section_excursion(map: &SectionMap, k: &Kinematics) -> Option<Excursion> {
    let alpha = angle_of_attack(k)?;
    let largest = *map.angle.last()?;
    (alpha.abs() > largest).then_some(Excursion::Wind {
        k: *k,
        alpha,
        largest,
    })
}

/// The unit the variable table gives the Real variable `name` (empty if it has none).
fn unit_of(name: &str) -> &'static str {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .and_then(|v| match &v.value {
            Value::Real(real) => real.unit,
            _ => None,
        })
        .unwrap_or("")
}
