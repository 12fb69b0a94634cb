//! `fmi2::conformance` finds each kind of disagreement between a variable table and its
//! model, and all of them at once, on a small slave built to disagree.

use fmi2::conformance::{Bound, Finding, findings};
use fmi2::{
    DefaultExperimentInfo, InstantiateContext, Logger, ModelInfo, Slave, SlaveError, StepOutcome,
    Variable,
};
use serde::{Deserialize, Serialize};

/// A slave whose table tells the truth about `honest` and lies about the rest.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Liar {
    honest: f64,
    /// Declared start 1.0, default 2.0.
    start: f64,
    /// Declared min 0, but initialization wants > 0.
    mass: f64,
    /// Declared range 1..=3, refused at 3 without a name.
    count: i32,
    /// The setter doubles what it is given.
    doubled: f64,
}

type V = Variable<Liar>;

impl Slave for Liar {
    const MODEL: ModelInfo = ModelInfo {
        model_name: "Liar",
        model_identifier: "Liar",
        guid: "{00000000-0000-4000-8000-00000000beef}",
        description: "A slave whose variable table disagrees with it",
        version: "0",
        default_experiment: DefaultExperimentInfo {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        enumeration_types: &[],
    };

    const VARIABLES: &'static [V] = &[
        V::real_parameter("honest", 0, |s| s.honest, |s, v| s.honest = v)
            .min(-1.0)
            .max(1.0)
            .start(0.0),
        V::real_parameter("start", 1, |s| s.start, |s, v| s.start = v).start(1.0),
        V::real_parameter("mass", 2, |s| s.mass, |s, v| s.mass = v)
            .min(0.0)
            .start(1.0),
        V::integer_parameter("count", 0, |s| s.count, |s, v| s.count = v)
            .range_integer(1, 3)
            .start_integer(1),
        V::real_parameter("doubled", 3, |s| s.doubled, |s, v| s.doubled = 2.0 * v).start(0.5),
    ];

    fn instantiate(_context: &InstantiateContext) -> Result<Self, SlaveError> {
        Ok(Liar {
            honest: 0.0,
            start: 2.0,
            mass: 1.0,
            count: 1,
            doubled: 0.5,
        })
    }

    fn initialize(&mut self, _start_time: f64, _log: &Logger) -> Result<(), SlaveError> {
        if self.mass <= 0.0 {
            return Err(SlaveError::new(format!("mass = {} must be > 0", self.mass)));
        }
        if self.count == 3 {
            return Err(SlaveError::new("three is too many"));
        }
        Ok(())
    }

    fn do_step(&mut self, _: f64, _: f64, _: &Logger) -> Result<StepOutcome, SlaveError> {
        Ok(StepOutcome::Complete)
    }
}

#[test]
fn every_disagreement_is_found_and_nothing_else() {
    let found = findings::<Liar>();
    let expected = [
        Finding::DefaultIsNotStart {
            name: "start",
            start: "1.0".into(),
            default: "2.0".into(),
        },
        Finding::BoundRefused {
            name: "mass",
            bound: Bound::Min,
            value: "0.0".into(),
            message: "initialization failed: mass = 0 must be > 0".into(),
        },
        Finding::StartNotReadBack {
            name: "doubled",
            start: "0.5".into(),
            read: "1.0".into(),
        },
    ];
    assert_eq!(found, expected, "{found:#?}");
}

#[test]
fn the_report_lists_every_finding() {
    let report = std::panic::catch_unwind(fmi2::conformance::assert_conforms::<Liar>)
        .expect_err("the liar does not conform");
    let text = report
        .downcast_ref::<String>()
        .expect("the panic carries the report");
    assert!(
        text.contains("disagrees with the model (3 findings)"),
        "{text}"
    );
    for name in ["\"start\"", "\"mass\"", "\"doubled\""] {
        assert!(text.contains(name), "{name} missing from {text}");
    }
}
