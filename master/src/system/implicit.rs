//! The settings of implicit coupling: how each communication step is iterated to a fixed
//! point of the coupled inputs, and how that iteration is accelerated. Their defaults are
//! named here once; the TOML loader, the SSP writer and `cosim info` read them from here.

use serde::Serialize;

/// How each FMU's inputs are formed inside one iteration of an implicit step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum InnerScheme {
    /// Every FMU steps with the previous iterate of all its inputs.
    Jacobi,
    /// FMUs step in the system's order; an input whose source stepped earlier in the same
    /// iteration takes that fresh value, the others take the previous iterate.
    GaussSeidel,
}

/// How the next iterate of the coupled inputs is formed from the last one and the
/// fixed-point map's answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Acceleration {
    /// `x <- x + omega (H(x) - x)` with a fixed `omega` (1 is plain fixed-point iteration).
    Constant {
        /// The relaxation factor omega, in (0, 1] usually.
        relaxation: f64,
    },
    /// Aitken's dynamic relaxation (Irons and Tuck 1969; Küttler and Wall 2008): omega
    /// follows the last two residuals, starting each step from the previous step's last
    /// omega (the first step from `initial_relaxation`).
    Aitken {
        /// Omega of the first iteration of the run.
        initial_relaxation: f64,
    },
    /// Interface quasi-Newton with an inverse Jacobian from a least-squares model (IQN-ILS,
    /// Degroote, Bathe and Vierendeels 2009), with the differences of the last `reuse`
    /// steps kept and nearly dependent ones removed by a QR filter.
    IqnIls {
        /// Relaxation of the first iteration, taken while no differences are known.
        initial_relaxation: f64,
        /// Earlier communication steps whose differences stay in the model.
        reuse: usize,
        /// QR2 filter: a difference whose part orthogonal to the newer ones is below this
        /// fraction of its norm is dropped.
        filter: f64,
    },
}

impl Acceleration {
    /// Constant under-relaxation's default factor.
    pub const CONSTANT_RELAXATION: f64 = 0.5;
    /// Aitken's default first factor.
    pub const AITKEN_INITIAL_RELAXATION: f64 = 0.5;
    /// IQN-ILS's default first relaxation, preCICE's (`DefaultValuesIQN` in preCICE's
    /// `AccelerationConfiguration.hpp`).
    pub const IQN_INITIAL_RELAXATION: f64 = 0.1;
    /// IQN-ILS's default number of reused steps, preCICE's `time-windows-reused` default.
    pub const IQN_REUSE: usize = 10;
    /// IQN-ILS's default QR2 filter limit, preCICE's.
    pub const IQN_FILTER: f64 = 1e-2;

    /// The scheme called `name` (`constant`, `aitken` or `iqn-ils`) with `relaxation` as its
    /// (first) factor and `reuse` / `filter` for IQN-ILS, each defaulted when absent.
    pub fn from_parts(
        name: &str,
        relaxation: Option<f64>,
        reuse: Option<usize>,
        filter: Option<f64>,
    ) -> Result<Self, String> {
        let acceleration = match name {
            "constant" => Acceleration::Constant {
                relaxation: relaxation.unwrap_or(Self::CONSTANT_RELAXATION),
            },
            "aitken" => Acceleration::Aitken {
                initial_relaxation: relaxation.unwrap_or(Self::AITKEN_INITIAL_RELAXATION),
            },
            "iqn-ils" => Acceleration::IqnIls {
                initial_relaxation: relaxation.unwrap_or(Self::IQN_INITIAL_RELAXATION),
                reuse: reuse.unwrap_or(Self::IQN_REUSE),
                filter: filter.unwrap_or(Self::IQN_FILTER),
            },
            other => {
                return Err(format!(
                    "unknown acceleration \"{other}\" (use constant, aitken or iqn-ils)"
                ));
            }
        };
        if !matches!(acceleration, Acceleration::IqnIls { .. }) {
            if reuse.is_some() {
                return Err(format!(
                    "reuse applies to acceleration = \"iqn-ils\", not \"{name}\""
                ));
            }
            if filter.is_some() {
                return Err(format!(
                    "filter applies to acceleration = \"iqn-ils\", not \"{name}\""
                ));
            }
        }
        let relaxation = acceleration.relaxation();
        if !(relaxation.is_finite() && relaxation > 0.0 && relaxation <= 2.0) {
            return Err(format!("relaxation = {relaxation} must be in (0, 2]"));
        }
        if let Acceleration::IqnIls { filter, .. } = acceleration {
            if !(filter.is_finite() && (0.0..1.0).contains(&filter)) {
                return Err(format!("filter = {filter} must be in [0, 1)"));
            }
        }
        Ok(acceleration)
    }

    /// The scheme's name as the system file spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Acceleration::Constant { .. } => "constant",
            Acceleration::Aitken { .. } => "aitken",
            Acceleration::IqnIls { .. } => "iqn-ils",
        }
    }

    /// The (first) relaxation factor.
    pub fn relaxation(&self) -> f64 {
        match *self {
            Acceleration::Constant { relaxation } => relaxation,
            Acceleration::Aitken { initial_relaxation }
            | Acceleration::IqnIls {
                initial_relaxation, ..
            } => initial_relaxation,
        }
    }
}

/// What the coupled inputs do over a communication step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Waveform {
    /// Each input holds its end-of-step iterate over the whole step (first order).
    Hold,
    /// An FMU that can interpolate inputs (`canInterpolateInputs`) gets the start value and
    /// the slope to the end-of-step iterate (`fmi2SetRealInputDerivatives`, order 1), second
    /// order; the others hold the end-of-step iterate.
    Linear,
}

/// What an implicit step does when `max_iterations` pass without convergence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum OnMaxIterations {
    /// The run ends with an error naming the step and the residual.
    Error,
    /// The last iterate is accepted with a warning, and the step is counted in `run.json`.
    Warn,
}

/// The settings of `algorithm = "implicit"`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ImplicitSettings {
    /// How the FMUs are stepped inside an iteration.
    pub inner: InnerScheme,
    /// Converged when every coupled Real input's change is at most this fraction of its
    /// magnitude (the larger of its value now and the largest it had at an accepted step).
    pub tolerance: f64,
    /// Iterations per step at most.
    pub max_iterations: u32,
    /// What happens after `max_iterations` without convergence.
    pub on_max_iterations: OnMaxIterations,
    /// The acceleration of the iteration.
    pub acceleration: Acceleration,
    /// The inputs' form over the step.
    pub waveform: Waveform,
}

impl ImplicitSettings {
    /// The defaults: Gauss-Seidel inside, tolerance 1e-6, 50 iterations then an error,
    /// IQN-ILS with preCICE's defaults, linear inputs where an FMU takes them.
    pub const DEFAULT: Self = Self {
        inner: InnerScheme::GaussSeidel,
        tolerance: 1e-6,
        max_iterations: 50,
        on_max_iterations: OnMaxIterations::Error,
        acceleration: Acceleration::IqnIls {
            initial_relaxation: Acceleration::IQN_INITIAL_RELAXATION,
            reuse: Acceleration::IQN_REUSE,
            filter: Acceleration::IQN_FILTER,
        },
        waveform: Waveform::Linear,
    };
}

impl std::str::FromStr for InnerScheme {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "jacobi" => Ok(InnerScheme::Jacobi),
            "gauss-seidel" => Ok(InnerScheme::GaussSeidel),
            other => Err(format!(
                "unknown inner scheme \"{other}\" (use jacobi or gauss-seidel)"
            )),
        }
    }
}

impl std::str::FromStr for Waveform {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "hold" => Ok(Waveform::Hold),
            "linear" => Ok(Waveform::Linear),
            other => Err(format!("unknown waveform \"{other}\" (use hold or linear)")),
        }
    }
}

impl std::str::FromStr for OnMaxIterations {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "error" => Ok(OnMaxIterations::Error),
            "warn" => Ok(OnMaxIterations::Warn),
            other => Err(format!(
                "unknown on_max_iterations \"{other}\" (use error or warn)"
            )),
        }
    }
}

impl InnerScheme {
    /// The name as the system file spells it.
    pub fn name(self) -> &'static str {
        match self {
            InnerScheme::Jacobi => "jacobi",
            InnerScheme::GaussSeidel => "gauss-seidel",
        }
    }
}

impl Waveform {
    /// The name as the system file spells it.
    pub fn name(self) -> &'static str {
        match self {
            Waveform::Hold => "hold",
            Waveform::Linear => "linear",
        }
    }
}

impl OnMaxIterations {
    /// The name as the system file spells it.
    pub fn name(self) -> &'static str {
        match self {
            OnMaxIterations::Error => "error",
            OnMaxIterations::Warn => "warn",
        }
    }
}
