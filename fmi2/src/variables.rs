//! The Rust side of a model's variables: one table per slave that is the single source of
//! truth for names, value references, causality, start values and how each value is read and
//! written. The glue dispatches `fmi2Get*`/`fmi2Set*` through it and the modelDescription is
//! generated from it ([`crate::generate`]).
//!
//! Tables are `const`/`static` data built with `const fn`s, so a mistake such as giving a
//! Real start value to a Boolean is a compile-time error:
//!
//! ```text
//! type V = fmi2::Variable<Oscillator>;
//! const VARIABLES: &[V] = &[
//!     V::real_parameter("m", 0, |s| s.mass, |s, v| s.mass = v).unit("kg").start(1.0),
//!     V::real_input("force", 1, |s| s.force, |s, v| s.force = v).unit("N").start(0.0),
//!     V::real_output("x", 2, |s| s.position).unit("m").depends_on(&[]),
//! ];
//! ```

use crate::model_description::{Causality, Initial, Variability};

/// One exposed variable of slave type `S`.
pub struct Variable<S> {
    /// Unique name.
    pub name: &'static str,
    /// Value reference, unique within the variable's getter family.
    pub value_reference: u32,
    /// What the variable is (shown by every FMI tool).
    pub description: &'static str,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, when it is written out explicitly.
    pub initial: Option<Initial>,
    /// For outputs: the names of the inputs it depends on directly (within a step);
    /// `None` means "depends on every input", the standard's default.
    pub dependencies: Option<&'static [&'static str]>,
    /// Type, attributes and accessors.
    pub value: Value<S>,
}

/// A variable's type, attributes and accessors.
pub enum Value<S> {
    /// `fmi2Real`.
    Real(RealValue<S>),
    /// `fmi2Integer`.
    Integer(IntegerValue<S>),
    /// `fmi2Boolean`.
    Boolean(BooleanValue<S>),
    /// `fmi2String`.
    String(StringValue<S>),
    /// An enumeration, accessed as `fmi2Integer`.
    Enumeration(EnumerationValue<S>),
}

/// A Real variable's attributes and accessors.
pub struct RealValue<S> {
    /// Reads the value.
    pub get: fn(&S) -> f64,
    /// Writes the value; `None` for variables the environment cannot set.
    pub set: Option<fn(&mut S, f64)>,
    /// Unit name, one of [`crate::units::SI_UNITS`].
    pub unit: Option<&'static str>,
    /// Start value.
    pub start: Option<f64>,
    /// Smallest allowed value (checked on every set).
    pub min: Option<f64>,
    /// Largest allowed value (checked on every set).
    pub max: Option<f64>,
}

/// An Integer variable's attributes and accessors.
pub struct IntegerValue<S> {
    /// Reads the value.
    pub get: fn(&S) -> i32,
    /// Writes the value.
    pub set: Option<fn(&mut S, i32)>,
    /// Start value.
    pub start: Option<i32>,
    /// Smallest allowed value.
    pub min: Option<i32>,
    /// Largest allowed value.
    pub max: Option<i32>,
}

/// A Boolean variable's attributes and accessors.
pub struct BooleanValue<S> {
    /// Reads the value.
    pub get: fn(&S) -> bool,
    /// Writes the value.
    pub set: Option<fn(&mut S, bool)>,
    /// Start value.
    pub start: Option<bool>,
}

/// A String variable's attributes and accessors.
pub struct StringValue<S> {
    /// Reads the value.
    pub get: fn(&S) -> &str,
    /// Writes the value.
    pub set: Option<fn(&mut S, &str)>,
    /// Start value.
    pub start: Option<&'static str>,
}

/// An Enumeration variable's attributes and accessors.
pub struct EnumerationValue<S> {
    /// Name of the enumeration type in [`crate::ModelInfo::enumeration_types`].
    pub type_name: &'static str,
    /// Reads the value.
    pub get: fn(&S) -> i32,
    /// Writes the value (checked against the type's items).
    pub set: Option<fn(&mut S, i32)>,
    /// Start value.
    pub start: Option<i32>,
}

// Manual impls: every field is a pointer or plain data, whatever `S` is.
macro_rules! impl_copy {
    ($($t:ident),*) => {$(
        impl<S> Clone for $t<S> { fn clone(&self) -> Self { *self } }
        impl<S> Copy for $t<S> {}
    )*};
}
impl_copy!(
    Variable,
    Value,
    RealValue,
    IntegerValue,
    BooleanValue,
    StringValue,
    EnumerationValue
);

impl<S> Variable<S> {
    const fn new(
        name: &'static str,
        value_reference: u32,
        causality: Causality,
        variability: Variability,
        value: Value<S>,
    ) -> Self {
        Self {
            name,
            value_reference,
            description: "",
            causality,
            variability,
            initial: None,
            dependencies: None,
            value,
        }
    }

    const fn real(get: fn(&S) -> f64, set: Option<fn(&mut S, f64)>) -> Value<S> {
        Value::Real(RealValue {
            get,
            set,
            unit: None,
            start: None,
            min: None,
            max: None,
        })
    }

    /// A Real parameter, fixed after initialization (see [`Self::tunable`]).
    pub const fn real_parameter(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> f64,
        set: fn(&mut S, f64),
    ) -> Self {
        let value = Self::real(get, Some(set));
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// A continuous Real input.
    pub const fn real_input(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> f64,
        set: fn(&mut S, f64),
    ) -> Self {
        let value = Self::real(get, Some(set));
        Self::new(
            name,
            value_reference,
            Causality::Input,
            Variability::Continuous,
            value,
        )
    }

    /// A continuous Real output, computed by the slave.
    pub const fn real_output(name: &'static str, value_reference: u32, get: fn(&S) -> f64) -> Self {
        let value = Self::real(get, None);
        Self::new(
            name,
            value_reference,
            Causality::Output,
            Variability::Continuous,
            value,
        )
    }

    /// A continuous Real local, visible for inspection.
    pub const fn real_local(name: &'static str, value_reference: u32, get: fn(&S) -> f64) -> Self {
        let value = Self::real(get, None);
        Self::new(
            name,
            value_reference,
            Causality::Local,
            Variability::Continuous,
            value,
        )
    }

    /// An Integer parameter, fixed after initialization.
    pub const fn integer_parameter(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> i32,
        set: fn(&mut S, i32),
    ) -> Self {
        let value = Value::Integer(IntegerValue {
            get,
            set: Some(set),
            start: None,
            min: None,
            max: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// A discrete Integer output.
    pub const fn integer_output(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> i32,
    ) -> Self {
        let value = Value::Integer(IntegerValue {
            get,
            set: None,
            start: None,
            min: None,
            max: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Output,
            Variability::Discrete,
            value,
        )
    }

    /// A Boolean parameter, fixed after initialization.
    pub const fn boolean_parameter(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> bool,
        set: fn(&mut S, bool),
    ) -> Self {
        let value = Value::Boolean(BooleanValue {
            get,
            set: Some(set),
            start: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// A discrete Boolean output.
    pub const fn boolean_output(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> bool,
    ) -> Self {
        let value = Value::Boolean(BooleanValue {
            get,
            set: None,
            start: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Output,
            Variability::Discrete,
            value,
        )
    }

    /// A String parameter, fixed after initialization.
    pub const fn string_parameter(
        name: &'static str,
        value_reference: u32,
        get: fn(&S) -> &str,
        set: fn(&mut S, &str),
    ) -> Self {
        let value = Value::String(StringValue {
            get,
            set: Some(set),
            start: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// An enumeration parameter of the named type, fixed after initialization.
    pub const fn enumeration_parameter(
        name: &'static str,
        value_reference: u32,
        type_name: &'static str,
        get: fn(&S) -> i32,
        set: fn(&mut S, i32),
    ) -> Self {
        let value = Value::Enumeration(EnumerationValue {
            type_name,
            get,
            set: Some(set),
            start: None,
        });
        Self::new(
            name,
            value_reference,
            Causality::Parameter,
            Variability::Fixed,
            value,
        )
    }

    /// Sets the description.
    pub const fn describe(mut self, description: &'static str) -> Self {
        self.description = description;
        self
    }

    /// Makes a parameter tunable: settable between steps, not only before initialization.
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Writes `initial` explicitly.
    pub const fn initial(mut self, initial: Initial) -> Self {
        self.initial = Some(initial);
        self
    }

    /// Declares the inputs this output depends on directly (empty: none).
    pub const fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.dependencies = Some(inputs);
        self
    }

    /// Sets the unit of a Real variable.
    pub const fn unit(mut self, unit: &'static str) -> Self {
        match &mut self.value {
            Value::Real(real) => real.unit = Some(unit),
            _ => panic!("unit() applies to Real variables only"),
        }
        self
    }

    /// Sets the start value of a Real variable.
    pub const fn start(mut self, start: f64) -> Self {
        match &mut self.value {
            Value::Real(real) => real.start = Some(start),
            _ => panic!("start() applies to Real variables only"),
        }
        self
    }

    /// Sets the smallest allowed value of a Real variable.
    pub const fn min(mut self, min: f64) -> Self {
        match &mut self.value {
            Value::Real(real) => real.min = Some(min),
            _ => panic!("min() applies to Real variables only"),
        }
        self
    }

    /// Declares that a Real variable must be strictly greater than `bound` (a mass > 0 kg).
    /// FMI's `min` is inclusive, so this declares `min` as the smallest `f64` above
    /// `bound`: the values it admits are exactly those `> bound`, and a host reads the
    /// limit the model enforces (`min = 0` would claim that 0 is allowed).
    pub const fn greater_than(self, bound: f64) -> Self {
        self.min(bound.next_up())
    }

    /// Sets the largest allowed value of a Real variable.
    pub const fn max(mut self, max: f64) -> Self {
        match &mut self.value {
            Value::Real(real) => real.max = Some(max),
            _ => panic!("max() applies to Real variables only"),
        }
        self
    }

    /// Sets the start value of an Integer or Enumeration variable.
    pub const fn start_integer(mut self, start: i32) -> Self {
        match &mut self.value {
            Value::Integer(integer) => integer.start = Some(start),
            Value::Enumeration(enumeration) => enumeration.start = Some(start),
            _ => panic!("start_integer() applies to Integer and Enumeration variables only"),
        }
        self
    }

    /// Sets the range of an Integer variable.
    pub const fn range_integer(mut self, min: i32, max: i32) -> Self {
        match &mut self.value {
            Value::Integer(integer) => {
                integer.min = Some(min);
                integer.max = Some(max);
            }
            _ => panic!("range_integer() applies to Integer variables only"),
        }
        self
    }

    /// Sets the start value of a Boolean variable.
    pub const fn start_boolean(mut self, start: bool) -> Self {
        match &mut self.value {
            Value::Boolean(boolean) => boolean.start = Some(start),
            _ => panic!("start_boolean() applies to Boolean variables only"),
        }
        self
    }

    /// Sets the start value of a String variable.
    pub const fn start_string(mut self, start: &'static str) -> Self {
        match &mut self.value {
            Value::String(string) => string.start = Some(start),
            _ => panic!("start_string() applies to String variables only"),
        }
        self
    }

    /// The getter family this variable is read and written with.
    pub fn base_type(&self) -> crate::model_description::BaseType {
        use crate::model_description::BaseType;
        match self.value {
            Value::Real(_) => BaseType::Real,
            Value::Integer(_) => BaseType::Integer,
            Value::Boolean(_) => BaseType::Boolean,
            Value::String(_) => BaseType::String,
            Value::Enumeration(_) => BaseType::Enumeration,
        }
    }
}

impl<S> Variable<S> {
    /// `initial` as written, or the standard's default for the causality/variability.
    pub fn effective_initial(&self) -> Option<Initial> {
        self.initial.or_else(|| {
            crate::model_description::check::allowed_initials(self.causality, self.variability)
                .and_then(|(_, default)| default)
        })
    }
}
