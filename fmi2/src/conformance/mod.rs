//! Does a slave's variable table tell the truth about the slave? One check for every FMU
//! crate, called from a test:
//!
//! ```text
//! #[test]
//! fn variable_table_matches_the_model() {
//!     fmi2::conformance::assert_conforms::<Oscillator>();
//! }
//! ```
//!
//! The modelDescription a host reads is generated from the table ([`crate::generate`]), so
//! the table's start values and ranges are what every host relies on. They are written
//! once; the model's own code (its default state, its validation at initialization) must
//! agree with them. [`findings`] checks, on instances made the way `fmi2Instantiate` makes
//! them and driven through the same code as `fmi2Set*` and `fmi2ExitInitializationMode`:
//!
//! - **start values**: for every variable with a start, the model's default state (what
//!   [`Slave::instantiate`] returns, before the glue writes any start) reads exactly the
//!   start (all 64 bits of a Real), and so does an instance after the glue wrote the starts
//!   through the setters. So the default state and the declaration are one fact, and
//!   writing a start changes nothing else.
//! - **ranges**: for every declared `min`/`max` of a Real or Integer variable the host can set
//!   after instantiation, the nearest value outside (the next `f64`, or the next integer) is
//!   refused, by the set call or by initialization, with a message that names the variable;
//!   and the bound itself is accepted by the set call and is not refused by initialization
//!   in a message naming the variable. FMI's `min` and `max` are inclusive: a quantity that
//!   must be strictly positive declares `min` as the smallest `f64` above zero
//!   ([`crate::Variable::greater_than`]), not `min = 0`.
//!
//! Initialization may still fail at a bound for another variable's sake (a wheelbase at
//! its minimum no longer holds the centre of gravity at its start value between the
//! axles); a refusal at initialization counts against the range of the variable it names
//! first, the one a message about a relation between variables puts at fault.
//! Each declared bound costs one initialization of the model.
//!
//! Not behind a feature: everything here is generic over the slave type, so none of it
//! reaches an FMU binary unless a test instantiates it, and it needs no dependency.

mod probe;

use std::fmt;

use crate::slave::{InstantiateContext, Slave};
use crate::variables::{Value, Variable};
use probe::{Outcome, Probe, Scalar};

/// The instance name the checks give their instances.
const INSTANCE_NAME: &str = "conformance";

/// Which bound of a declared range a finding is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The declared `min`.
    Min,
    /// The declared `max`.
    Max,
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Bound::Min => "min",
            Bound::Max => "max",
        })
    }
}

/// One way a slave's variable table disagrees with the slave. Values are written as Rust
/// writes them (`{:?}`), which tells apart any two different `f64`s but the sign of NaN.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Finding {
    /// `Slave::instantiate` failed, so nothing else could be checked.
    #[error("instantiation failed: {message}")]
    Instantiate {
        /// Why, as the slave said.
        message: String,
    },
    /// The model's default state reads another value than the declared start: the two
    /// sources of the start disagree (the host sees the start; `fmi2Reset` and any code
    /// that uses the default state before the starts are written see the other).
    #[error(
        "variable \"{name}\": the model's default state reads {default}, but the declared start is {start}"
    )]
    DefaultIsNotStart {
        /// The variable.
        name: &'static str,
        /// The declared start.
        start: String,
        /// What the getter reads from `Slave::instantiate`'s result.
        default: String,
    },
    /// After the glue wrote the start through the setter, the getter reads something else.
    #[error("variable \"{name}\": after the start {start} is written, the getter reads {read}")]
    StartNotReadBack {
        /// The variable.
        name: &'static str,
        /// The declared start.
        start: String,
        /// What the getter reads.
        read: String,
    },
    /// A value just outside the declared range was accepted by the set call and by
    /// initialization.
    #[error(
        "variable \"{name}\": {value}, just outside the declared {bound}, was accepted by the set call and by initialization"
    )]
    OutsideAccepted {
        /// The variable.
        name: &'static str,
        /// The bound it lies beyond.
        bound: Bound,
        /// The value tried.
        value: String,
    },
    /// A value just outside the declared range was refused, but the message does not name
    /// the variable, so a user cannot tell what to change.
    #[error(
        "variable \"{name}\": {value}, just outside the declared {bound}, was refused by a message that does not name the variable: {message}"
    )]
    RefusalUnnamed {
        /// The variable.
        name: &'static str,
        /// The bound it lies beyond.
        bound: Bound,
        /// The value tried.
        value: String,
        /// What the refusal said.
        message: String,
    },
    /// The declared bound itself was refused: the model enforces a stricter limit than it
    /// declares (or the set call refused a value in range).
    #[error("variable \"{name}\": its declared {bound} {value} is refused: {message}")]
    BoundRefused {
        /// The variable.
        name: &'static str,
        /// The bound.
        bound: Bound,
        /// The bound's value.
        value: String,
        /// What the refusal said.
        message: String,
    },
}

/// Every way the variable table of `S` disagrees with `S` (see the module documentation);
/// empty when they agree. Instances are made without a resource directory, as by a host
/// that passes none.
pub fn findings<S: Slave>() -> Vec<Finding> {
    let context = InstantiateContext {
        instance_name: INSTANCE_NAME,
        resource_dir: None,
        visible: false,
    };
    let default = match S::instantiate(&context) {
        Ok(slave) => slave,
        Err(e) => {
            return vec![Finding::Instantiate {
                message: e.to_string(),
            }];
        }
    };
    let started = match Probe::<S>::new() {
        Ok(probe) => probe,
        Err(message) => return vec![Finding::Instantiate { message }],
    };
    let mut found = Vec::new();
    for variable in S::VARIABLES {
        start_findings(variable, &default, started.slave(), &mut found);
        range_findings(variable, &mut found);
    }
    found
}

/// Panics with every finding of [`findings`], one a line, unless there is none. For the
/// one test each FMU crate has.
#[track_caller]
pub fn assert_conforms<S: Slave>() {
    let found = findings::<S>();
    if !found.is_empty() {
        let lines: Vec<String> = found.iter().map(|f| format!("  - {f}")).collect();
        let count = match found.len() {
            1 => "1 finding".to_owned(),
            n => format!("{n} findings"),
        };
        panic!(
            "the variable table of {} disagrees with the model ({count}):\n{}",
            S::MODEL.model_name,
            lines.join("\n")
        );
    }
}

fn start_findings<S>(variable: &Variable<S>, default: &S, started: &S, found: &mut Vec<Finding>) {
    let Some(start) = Scalar::start_of(variable) else {
        return;
    };
    let default_value = Scalar::read(variable, default);
    if !default_value.same(&start) {
        found.push(Finding::DefaultIsNotStart {
            name: variable.name,
            start: start.to_string(),
            default: default_value.to_string(),
        });
    }
    let read = Scalar::read(variable, started);
    if !read.same(&start) {
        found.push(Finding::StartNotReadBack {
            name: variable.name,
            start: start.to_string(),
            read: read.to_string(),
        });
    }
}

/// The declared bounds of a Real or Integer variable the host can write, each with the
/// nearest value beyond it (`None` where nothing lies beyond, e.g. `i32::MIN`).
fn declared_bounds<S>(variable: &Variable<S>) -> Vec<(Bound, Scalar, Option<Scalar>)> {
    let mut bounds = Vec::new();
    match variable.value {
        Value::Real(real) if real.set.is_some() => {
            if let Some(min) = real.min {
                bounds.push((
                    Bound::Min,
                    Scalar::Real(min),
                    Some(Scalar::Real(min.next_down())),
                ));
            }
            if let Some(max) = real.max {
                bounds.push((
                    Bound::Max,
                    Scalar::Real(max),
                    Some(Scalar::Real(max.next_up())),
                ));
            }
        }
        Value::Integer(integer) if integer.set.is_some() => {
            if let Some(min) = integer.min {
                let beyond = min.checked_sub(1).map(Scalar::Integer);
                bounds.push((Bound::Min, Scalar::Integer(min), beyond));
            }
            if let Some(max) = integer.max {
                let beyond = max.checked_add(1).map(Scalar::Integer);
                bounds.push((Bound::Max, Scalar::Integer(max), beyond));
            }
        }
        _ => {}
    }
    bounds
}

fn range_findings<S: Slave>(variable: &'static Variable<S>, found: &mut Vec<Finding>) {
    let name = variable.name;
    for (bound, at, beyond) in declared_bounds(variable) {
        if let Some(beyond) = beyond {
            match Probe::<S>::try_value(variable, &beyond) {
                Outcome::Accepted => found.push(Finding::OutsideAccepted {
                    name,
                    bound,
                    value: beyond.to_string(),
                }),
                Outcome::RefusedBySet(message) | Outcome::RefusedAtInitialization(message)
                    if !names(&message, name) =>
                {
                    found.push(Finding::RefusalUnnamed {
                        name,
                        bound,
                        value: beyond.to_string(),
                        message,
                    })
                }
                _ => {}
            }
        }
        let refusal = match Probe::<S>::try_value(variable, &at) {
            Outcome::RefusedBySet(message) => Some(message),
            Outcome::RefusedAtInitialization(message) if blames::<S>(&message, name) => {
                Some(message)
            }
            _ => None,
        };
        if let Some(message) = refusal {
            found.push(Finding::BoundRefused {
                name,
                bound,
                value: at.to_string(),
                message,
            });
        }
    }
}

/// Whether the first variable of `S` that `message` names is `name`: a message about a
/// relation between variables names the one at fault first ("max_speed = 0 is invalid: ...
/// set max_speed or a positive initial speed" is about `max_speed`, not `speed`).
fn blames<S: Slave>(message: &str, name: &str) -> bool {
    first_named(message, S::VARIABLES.iter().map(|v| v.name)) == Some(name)
}

/// Of `names`, the one `message` names first as a whole word (the longest where two start
/// at the same place).
fn first_named<'n>(message: &str, names: impl Iterator<Item = &'n str>) -> Option<&'n str> {
    names
        .filter_map(|name| Some((whole_word_positions(message, name).next()?, name)))
        .min_by_key(|&(at, name)| (at, std::cmp::Reverse(name.len())))
        .map(|(_, name)| name)
}

/// Where `name` stands in `message` as a whole word (not inside another name).
fn whole_word_positions<'m>(message: &'m str, name: &'m str) -> impl Iterator<Item = usize> + 'm {
    let is_name_char = |c: char| c.is_alphanumeric() || c == '_';
    message.match_indices(name).filter_map(move |(at, _)| {
        let before = message[..at].chars().next_back();
        let after = message[at + name.len()..].chars().next();
        (!before.is_some_and(is_name_char) && !after.is_some_and(is_name_char)).then_some(at)
    })
}

/// Whether `message` names the variable `name` as a whole word (not inside another name).
fn names(message: &str, name: &str) -> bool {
    whole_word_positions(message, name).next().is_some()
}

#[cfg(test)]
mod tests {
    use super::{first_named, names};

    #[test]
    fn a_refusal_blames_the_variable_it_names_first() {
        let names = ["speed", "max_speed", "density"];
        let relation = "max_speed = 0 m/s is invalid: set max_speed or a positive initial speed";
        assert_eq!(first_named(relation, names.into_iter()), Some("max_speed"));
        assert_eq!(
            first_named("density = 0 kg/m3 is invalid", names.into_iter()),
            Some("density")
        );
        assert_eq!(
            first_named("the grid is too small", names.into_iter()),
            None
        );
    }

    #[test]
    fn a_name_counts_only_as_a_whole_word() {
        assert!(names("variable \"m\": value -0 is outside", "m"));
        assert!(names("mass m = 0 kg must be > 0", "m"));
        assert!(!names("mass = 0 kg must be > 0", "m"));
        assert!(names(
            "damper_front_knee = 0 must be > 0",
            "damper_front_knee"
        ));
        assert!(!names("damper_front_knee = 0 must be > 0", "damper_front"));
    }
}
