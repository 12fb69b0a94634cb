//! The solver's settings from the FMU's parameters: the configuration's geometry with the
//! domain overrides, and the defaults that 0 or -1 select.

use std::path::Path;

use flow_solver::geometry::{self, Configuration};
use flow_solver::kinematics::Kinematics;
use flow_solver::simulation::FlowSettings;
use flow_solver::simulation::settings::MAX_HYBRID_SHARE;
use fmi2::SlaveError;

use crate::parameters::{FlowParameters, MAX_REFINEMENT_LEVELS};

impl FlowParameters {
    /// The configuration these parameters name.
    pub fn configuration(&self) -> Result<Configuration, SlaveError> {
        self.configuration
            .parse()
            .map_err(|e: geometry::UnknownConfiguration| SlaveError::new(e.to_string()))
    }

    /// The fastest free-stream speed of the run (m/s), which sets the lattice time step, with
    /// the variable that gives it: `max_speed` when positive, else the initial `speed`
    /// (`initial_speed`, m/s).
    pub fn fastest_speed(&self, initial_speed: f64) -> (&'static str, f64) {
        if self.max_speed > 0.0 {
            ("max_speed", self.max_speed)
        } else {
            ("speed", initial_speed)
        }
    }

    /// The solver settings for the initial kinematics `k`, with the configuration's resource
    /// files (the car's outlines) read from `resources`.
    ///
    /// The ranges the variable table declares are enforced when the host sets a value; this
    /// checks what depends on several values or on the configuration.
    pub fn settings(&self, k: &Kinematics, resources: &Path) -> Result<FlowSettings, SlaveError> {
        let configuration = self.configuration()?;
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
        let (_, fastest_speed) = self.fastest_speed(k.speed);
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
        let spans = self.spans(geometry.span, geometry.wing)?;
        let hybrid_share = if self.hybrid_share == -1.0 {
            geometry.default_hybrid_share
        } else if (0.0..=MAX_HYBRID_SHARE).contains(&self.hybrid_share) {
            self.hybrid_share
        } else {
            return Err(SlaveError::new(format!(
                "hybrid_share = {} is invalid: must be -1 (the configuration's default) or 0 to {MAX_HYBRID_SHARE}",
                self.hybrid_share
            )));
        };
        Ok(FlowSettings {
            geometry,
            resolution,
            refinement_levels,
            density: self.density,
            viscosity: self.viscosity,
            spans,
            mach_limit: self.mach_limit,
            fastest_speed,
            smagorinsky: self.smagorinsky,
            hybrid_share,
            turbulence: (self.turbulence_intensity, self.turbulence_length),
        })
    }
}

#[cfg(test)]
mod tests {
    use flow_solver::geometry::car::{CarDesign, source_resources};
    use flow_solver::simulation::Spans;

    use super::*;

    #[test]
    fn each_part_takes_its_own_span_or_else_span_or_else_the_configurations() {
        let car = |span: f64, span_body: f64, span_wing: f64| {
            let params = FlowParameters {
                configuration: "car".into(),
                span,
                span_body,
                span_wing,
                ..FlowParameters::default()
            };
            let k = Kinematics {
                speed: 40.0,
                ..Kinematics::default()
            };
            params.settings(&k, &source_resources()).unwrap().spans
        };
        let design = CarDesign::load(&source_resources()).unwrap();
        let (width, wing_span) = (design.effective_width, design.wing_span);
        assert_eq!(car(0.0, 0.0, 0.0).body, width, "the body's effective width");
        assert_eq!(car(0.0, 0.0, 0.0).wing, wing_span, "the wing's span");
        assert_eq!(car(0.8, 0.0, 0.0).body, 0.8);
        assert_eq!(car(0.8, 0.0, 0.0).wing, 0.8);
        assert_eq!(car(0.0, 0.0, 1.1).body, width);
        assert_eq!(car(0.0, 0.0, 1.1).wing, 1.1);
        assert_eq!(car(0.8, 0.6, 1.1).body, 0.6);
        assert_eq!(car(0.8, 0.6, 1.1).wing, 1.1);
        // The correction takes the wing's own span, whichever gives it.
        let corrected = |spans: Spans| spans.finite_wing.map(|wing| wing.span);
        assert_eq!(corrected(car(0.0, 0.0, 0.0)), Some(wing_span));
        assert_eq!(corrected(car(0.8, 0.0, 0.0)), Some(0.8));
        assert_eq!(corrected(car(0.0, 0.0, 1.1)), Some(1.1));
    }

    #[test]
    fn the_hybrid_share_is_the_configurations_unless_given_and_out_of_range_is_refused() {
        let share = |configuration: &str, hybrid_share: f64| {
            let params = FlowParameters {
                configuration: configuration.into(),
                hybrid_share,
                ..FlowParameters::default()
            };
            let k = Kinematics {
                speed: 40.0,
                ..Kinematics::default()
            };
            params
                .settings(&k, &source_resources())
                .map(|settings| settings.hybrid_share)
        };
        assert_eq!(
            share("car", -1.0).unwrap(),
            flow_solver::geometry::car::HYBRID_SHARE
        );
        assert_eq!(share("beam", -1.0).unwrap(), 0.0);
        assert_eq!(share("car", 0.0).unwrap(), 0.0);
        assert_eq!(share("beam", 0.2).unwrap(), 0.2);
        for bad in [-0.5, 1.5] {
            let message = share("car", bad).unwrap_err().to_string();
            assert!(message.contains("hybrid_share"), "{message}");
        }
    }

    #[test]
    fn the_section_wing_model_turns_the_correction_off_and_others_are_refused() {
        let spans = |wing_model: &str| {
            let params = FlowParameters {
                configuration: "car".into(),
                wing_model: wing_model.into(),
                ..FlowParameters::default()
            };
            params.settings(&Kinematics::default(), &source_resources())
        };
        assert_eq!(spans("section").unwrap().spans.finite_wing, None);
        let error = spans("elliptic").unwrap_err().to_string();
        assert!(error.contains("wing_model = \"elliptic\""), "{error}");
    }
}
