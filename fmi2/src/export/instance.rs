//! One FMU instance: the slave plus everything the glue keeps around it (state machine,
//! clock, logger, value-reference lookup). The methods here work on Rust values; the C side
//! ([`super::entry`]) turns pointers into slices and calls them.

use std::cell::{Cell, UnsafeCell};
use std::collections::HashSet;
use std::ffi::{CString, c_char};
use std::mem::MaybeUninit;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use super::logging::{LogCategory, Logger};
use super::state_machine::Phase;
use crate::ffi::fmi2Status;
use crate::model_description::{BaseType, Causality, Initial, Variability, real_text};
use crate::slave::{InstantiateContext, Slave, StepOutcome};
use crate::variables::{
    BooleanValue, EnumerationValue, IntegerValue, RealValue, StringValue, Value, Variable,
};

/// Why a call failed.
pub(crate) enum CallError {
    /// Bad arguments: the call had no effect and the instance stays in its state.
    Usage(String),
    /// The model could not do what was asked: the instance enters the error state.
    Model(String),
}

/// The status of a call that did not fail (OK, Warning or Discard), or why it failed.
pub(crate) type CallResult = Result<fmi2Status, CallError>;

fn usage<T>(message: impl Into<String>) -> Result<T, CallError> {
    Err(CallError::Usage(message.into()))
}

/// The glue's part of an instance's state, saved with every FMU state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct RunState {
    pub phase: Phase,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// The current communication point (s).
    pub time: f64,
    /// The model asked to end the run (`fmi2Terminated`).
    pub terminated: bool,
}

impl RunState {
    fn new() -> Self {
        Self {
            phase: Phase::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            terminated: false,
        }
    }
}

/// What `fmi2Instantiate` was told, kept for `fmi2Reset`.
pub(crate) struct OwnedContext {
    pub instance_name: String,
    pub resource_dir: Option<PathBuf>,
    pub visible: bool,
}

impl OwnedContext {
    fn borrow(&self) -> InstantiateContext<'_> {
        InstantiateContext {
            instance_name: &self.instance_name,
            resource_dir: self.resource_dir.as_deref(),
            visible: self.visible,
        }
    }
}

/// Value reference -> index into `S::VARIABLES`, one dense table per getter family.
struct VariableLookup {
    families: [Vec<u32>; 4],
}

const NOT_A_VARIABLE: u32 = u32::MAX;

fn family(base_type: BaseType) -> usize {
    match base_type {
        BaseType::Real => 0,
        BaseType::Integer | BaseType::Enumeration => 1,
        BaseType::Boolean => 2,
        BaseType::String => 3,
    }
}

impl VariableLookup {
    fn new<S>(variables: &[Variable<S>]) -> Self {
        let mut families: [Vec<u32>; 4] = Default::default();
        for (index, variable) in variables.iter().enumerate() {
            let table = &mut families[family(variable.base_type())];
            let vr = variable.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, NOT_A_VARIABLE);
            }
            table[vr] = index as u32;
        }
        Self { families }
    }

    fn find(&self, base_type: BaseType, vr: u32) -> Option<usize> {
        let index = *self.families[family(base_type)].get(vr as usize)?;
        (index != NOT_A_VARIABLE).then_some(index as usize)
    }
}

/// What an `fmi2Component` points to: a type-specific marker and a re-entrancy guard
/// outside, the instance's data inside an `UnsafeCell`. A call holds `&mut` to the inside
/// only while `busy` is set, so a call that re-enters from the host's logger callback is
/// refused before it can alias that `&mut`.
#[repr(C)]
pub struct Instance<S: Slave> {
    /// First field (repr(C)), so it can be read before any reference is formed.
    magic: u64,
    busy: Cell<bool>,
    free_requested: Cell<bool>,
    core: UnsafeCell<Core<S>>,
}

/// The FNV-1a hash of a GUID: the marker of that model's instances and states, so pointers
/// of another model built on this glue are refused too.
pub(crate) const fn marker(guid: &str) -> u64 {
    let bytes = guid.as_bytes();
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        hash ^= bytes[i] as u64;
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    hash
}

/// What a guarded call may do with the instance.
pub(crate) enum Access<'a, S: Slave> {
    /// The call may proceed with exclusive access.
    Exclusive(&'a mut Core<S>),
    /// Another call on this instance is in progress (a re-entrant call from a callback).
    Busy,
}

impl<S: Slave> Instance<S> {
    const MAGIC: u64 = marker(S::MODEL.guid);

    /// Boxes a new instance and returns its component pointer.
    pub(crate) fn into_component(core: Core<S>) -> *mut std::ffi::c_void {
        let instance = Box::new(Self {
            magic: Self::MAGIC,
            busy: Cell::new(false),
            free_requested: Cell::new(false),
            core: UnsafeCell::new(core),
        });
        Box::into_raw(instance).cast()
    }

    /// Turns a component pointer back into the instance, refusing NULL and foreign pointers
    /// (best effort: a pointer to freed or unrelated memory is the host's error).
    ///
    /// # Safety
    /// `component` must be NULL or a pointer this glue returned from `fmi2Instantiate` and
    /// not yet freed.
    pub(crate) unsafe fn from_component<'a>(component: *mut std::ffi::c_void) -> Option<&'a Self> {
        let instance = component.cast::<Self>();
        if instance.is_null() {
            return None;
        }
        // SAFETY: read the marker before forming a reference to the whole instance.
        let magic = unsafe { std::ptr::read(instance.cast::<u64>()) };
        // SAFETY: the marker matches, so (per the contract) this is one of our instances.
        (magic == Self::MAGIC).then(|| unsafe { &*instance })
    }

    /// Enters a call: exclusive access unless a call is already in progress.
    ///
    /// # Safety
    /// The caller must call [`Self::leave`] when done with the returned access, and must not
    /// keep it past that.
    pub(crate) unsafe fn enter(&self) -> Access<'_, S> {
        if self.busy.replace(true) {
            return Access::Busy;
        }
        // SAFETY: `busy` was false, so no other reference to the core exists.
        Access::Exclusive(unsafe { &mut *self.core.get() })
    }

    /// Leaves a call; returns whether the host asked to free the instance meanwhile.
    pub(crate) fn leave(&self) -> bool {
        self.busy.set(false);
        self.free_requested.get()
    }

    /// Frees the instance now, or once the call in progress returns.
    ///
    /// # Safety
    /// `component` is the pointer `self` came from, and the host does not use it again.
    pub(crate) unsafe fn free(&self, component: *mut std::ffi::c_void) {
        if self.busy.get() {
            self.free_requested.set(true);
        } else {
            // SAFETY: no call is in progress, and the pointer came from `into_component`.
            drop(unsafe { Box::from_raw(component.cast::<Self>()) });
        }
    }
}

impl<S: Slave> Drop for Instance<S> {
    fn drop(&mut self) {
        // A freed instance must not pass the marker check if the host uses it again.
        self.magic = 0;
    }
}

/// The instance's data: the slave and everything the glue keeps around it.
pub(crate) struct Core<S: Slave> {
    pub(crate) logger: Logger,
    context: OwnedContext,
    pub(crate) run: RunState,
    pub(crate) slave: S,
    lookup: VariableLookup,
    /// Keeps the strings handed out by `fmi2GetString` alive until the next call.
    returned_strings: Vec<CString>,
    /// The FMU states this instance handed out and has not freed (addresses of
    /// `SavedState<S>` boxes); freed with the instance.
    pub(crate) states: HashSet<usize>,
}

impl<S: Slave> Core<S> {
    /// Creates the slave and writes every start value into it.
    /// On failure the logger comes back so the caller can report why.
    pub(crate) fn create(context: OwnedContext, logger: Logger) -> Result<Self, (String, Logger)> {
        let slave = match Self::fresh_slave(&context) {
            Ok(slave) => slave,
            Err(message) => return Err((message, logger)),
        };
        Ok(Self {
            logger,
            context,
            run: RunState::new(),
            slave,
            lookup: VariableLookup::new(S::VARIABLES),
            returned_strings: Vec::new(),
            states: HashSet::new(),
        })
    }

    fn fresh_slave(context: &OwnedContext) -> Result<S, String> {
        let mut slave = S::instantiate(&context.borrow()).map_err(|e| e.to_string())?;
        for variable in S::VARIABLES {
            apply_start(variable, &mut slave);
        }
        Ok(slave)
    }

    pub(crate) fn phase(&self) -> Phase {
        self.run.phase
    }

    pub(crate) fn enter_fatal(&mut self) {
        self.run.phase = Phase::Fatal;
    }

    pub(crate) fn enter_error(&mut self) {
        self.run.phase = Phase::Error;
    }

    // ----- lifecycle -------------------------------------------------------------------

    pub(crate) fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        let mut chosen = Vec::new();
        let mut unknown = Vec::new();
        for name in categories {
            if *name == LogCategory::ALL_NAME {
                chosen.extend(LogCategory::ALL);
            } else {
                match LogCategory::from_name(name) {
                    Some(category) => chosen.push(category),
                    None => unknown.push(*name),
                }
            }
        }
        if categories.is_empty() {
            chosen.extend(LogCategory::ALL);
        }
        for category in chosen {
            self.logger.set_enabled(category, on);
        }
        if unknown.is_empty() {
            return Ok(fmi2Status::OK);
        }
        // Tolerated (hosts pass their favourite categories to every FMU), but said.
        self.logger.warning(&format!(
            "fmi2SetDebugLogging: ignored unknown log categories {unknown:?}"
        ));
        Ok(fmi2Status::WARNING)
    }

    pub(crate) fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult {
        if !start_time.is_finite() {
            return usage(format!("startTime = {start_time} is not finite"));
        }
        if let Some(tolerance) = tolerance {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                self.logger.warning(&format!(
                    "fmi2SetupExperiment: tolerance = {tolerance} ignored (this FMU does not use a tolerance)"
                ));
            }
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return usage(format!(
                    "stopTime = {stop} must be finite and not before startTime = {start_time}"
                ));
            }
        }
        self.run.start_time = start_time;
        self.run.time = start_time;
        self.run.stop_time = stop_time;
        Ok(fmi2Status::OK)
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> CallResult {
        self.run.phase = Phase::InitializationMode;
        self.logger.event("entered initialization mode");
        Ok(fmi2Status::OK)
    }

    pub(crate) fn exit_initialization_mode(&mut self) -> CallResult {
        self.slave
            .initialize(self.run.start_time, &self.logger)
            .map_err(|e| CallError::Model(format!("initialization failed: {e}")))?;
        self.run.time = self.run.start_time;
        self.run.phase = Phase::StepComplete;
        self.logger.event("initialized");
        Ok(fmi2Status::OK)
    }

    pub(crate) fn terminate(&mut self) -> CallResult {
        self.run.phase = Phase::Terminated;
        self.logger
            .event(&format!("terminated at t = {} s", self.run.time));
        Ok(fmi2Status::OK)
    }

    pub(crate) fn reset(&mut self) -> CallResult {
        let slave = Self::fresh_slave(&self.context).map_err(CallError::Model)?;
        self.slave = slave;
        self.run = RunState::new();
        self.returned_strings.clear();
        self.logger.event("reset");
        Ok(fmi2Status::OK)
    }

    // ----- stepping --------------------------------------------------------------------

    pub(crate) fn do_step(&mut self, time: f64, step: f64) -> CallResult {
        if !(step.is_finite() && step > 0.0) {
            return usage(format!(
                "communicationStepSize = {step} must be finite and > 0"
            ));
        }
        let expected = self.run.time;
        let tolerance = 1e-9 * expected.abs().max(1.0);
        if !time.is_finite() || (time - expected).abs() > tolerance {
            return usage(format!(
                "currentCommunicationPoint = {time} s, but the last step ended at {expected} s"
            ));
        }
        if let Some(stop) = self.run.stop_time {
            if time + step > stop + 1e-9 * stop.abs().max(1.0) {
                return usage(format!(
                    "a step from {time} s by {step} s passes the stop time {stop} s"
                ));
            }
        }
        let outcome = self
            .slave
            .do_step(time, step, &self.logger)
            .map_err(|e| CallError::Model(format!("step from t = {time} s failed: {e}")))?;
        match outcome {
            StepOutcome::Complete => {
                self.run.time = time + step;
                Ok(fmi2Status::OK)
            }
            StepOutcome::Discard { reason } => {
                self.run.phase = Phase::StepFailed;
                self.logger.log(
                    fmi2Status::DISCARD,
                    LogCategory::Discard,
                    &format!("step from t = {time} s discarded: {reason}"),
                );
                Ok(fmi2Status::DISCARD)
            }
            StepOutcome::Terminate { time: end, reason } => {
                self.run.time = end;
                self.run.terminated = true;
                self.run.phase = Phase::StepFailed;
                self.logger.log(
                    fmi2Status::DISCARD,
                    LogCategory::Discard,
                    &format!("the model asks to end the run at t = {end} s: {reason}"),
                );
                Ok(fmi2Status::DISCARD)
            }
        }
    }

    pub(crate) fn last_successful_time(&self) -> f64 {
        self.run.time
    }

    pub(crate) fn terminated(&self) -> bool {
        self.run.terminated
    }

    // ----- variables -------------------------------------------------------------------

    fn variable(
        &self,
        base_types: &[BaseType],
        vr: u32,
    ) -> Result<&'static Variable<S>, CallError> {
        base_types
            .iter()
            .find_map(|&base_type| self.lookup.find(base_type, vr))
            .map(|index| &S::VARIABLES[index])
            .ok_or_else(|| {
                CallError::Usage(format!(
                    "value reference {vr} is not a {} variable of {}",
                    base_types[0].xml_name(),
                    S::MODEL.model_name
                ))
            })
    }

    /// Whether the environment may write this variable in the current state (FMI 2.0,
    /// section 4.2.4: before initialization anything with a start value; during it exact
    /// ones and inputs; between steps only inputs and tunable parameters).
    pub(crate) fn check_settable(&self, variable: &Variable<S>) -> Result<(), CallError> {
        let initial = variable.effective_initial();
        let is_input = variable.causality == Causality::Input;
        let non_constant = variable.variability != Variability::Constant;
        let allowed = match self.run.phase {
            Phase::Instantiated => {
                non_constant
                    && (is_input || matches!(initial, Some(Initial::Exact | Initial::Approx)))
            }
            Phase::InitializationMode => {
                non_constant && (is_input || initial == Some(Initial::Exact))
            }
            Phase::StepComplete => {
                is_input
                    || (variable.causality == Causality::Parameter
                        && variable.variability == Variability::Tunable)
            }
            _ => false,
        };
        if allowed {
            Ok(())
        } else {
            usage(format!(
                "variable \"{}\" ({:?}, {:?}) cannot be set in state {:?}",
                variable.name, variable.causality, variable.variability, self.run.phase
            ))
        }
    }

    pub(crate) fn get_real(&self, vrs: &[u32], values: &mut [MaybeUninit<f64>]) -> CallResult {
        for (vr, value) in vrs.iter().zip(values) {
            match self.variable(&[BaseType::Real], *vr)?.value {
                Value::Real(real) => {
                    value.write((real.get)(&self.slave));
                }
                _ => unreachable!("lookup is per base type"),
            }
        }
        Ok(fmi2Status::OK)
    }

    pub(crate) fn get_integer(&self, vrs: &[u32], values: &mut [MaybeUninit<i32>]) -> CallResult {
        for (vr, value) in vrs.iter().zip(values) {
            let got = match self
                .variable(&[BaseType::Integer, BaseType::Enumeration], *vr)?
                .value
            {
                Value::Integer(integer) => (integer.get)(&self.slave),
                Value::Enumeration(enumeration) => (enumeration.get)(&self.slave),
                _ => unreachable!("lookup is per base type"),
            };
            value.write(got);
        }
        Ok(fmi2Status::OK)
    }

    pub(crate) fn get_boolean(&self, vrs: &[u32], values: &mut [MaybeUninit<i32>]) -> CallResult {
        for (vr, value) in vrs.iter().zip(values) {
            match self.variable(&[BaseType::Boolean], *vr)?.value {
                Value::Boolean(boolean) => {
                    value.write((boolean.get)(&self.slave) as i32);
                }
                _ => unreachable!("lookup is per base type"),
            }
        }
        Ok(fmi2Status::OK)
    }

    pub(crate) fn get_string(
        &mut self,
        vrs: &[u32],
        values: &mut [MaybeUninit<*const c_char>],
    ) -> CallResult {
        let mut strings = Vec::with_capacity(vrs.len());
        for vr in vrs {
            match self.variable(&[BaseType::String], *vr)?.value {
                Value::String(string) => {
                    let text = (string.get)(&self.slave).replace('\0', "\u{FFFD}");
                    strings.push(CString::new(text).unwrap_or_default());
                }
                _ => unreachable!("lookup is per base type"),
            }
        }
        self.returned_strings = strings;
        for (value, string) in values.iter_mut().zip(&self.returned_strings) {
            value.write(string.as_ptr());
        }
        Ok(fmi2Status::OK)
    }

    /// Checks every value first and writes only when all are acceptable, so a rejected call
    /// changes nothing. No allocation: this runs every communication step.
    fn set_all<T: Copy>(
        &mut self,
        base_types: &[BaseType],
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&Variable<S>, T) -> Result<(), CallError>,
        apply: impl Fn(&Variable<S>, &mut S, T),
    ) -> CallResult {
        for (vr, &value) in vrs.iter().zip(values) {
            let variable = self.variable(base_types, *vr)?;
            self.check_settable(variable)?;
            check(variable, value)?;
        }
        for (vr, &value) in vrs.iter().zip(values) {
            let variable = self.variable(base_types, *vr)?;
            apply(variable, &mut self.slave, value);
        }
        Ok(fmi2Status::OK)
    }

    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let check = |variable: &Variable<S>, value: f64| {
            let Value::Real(real) = variable.value else {
                unreachable!("lookup is per base type")
            };
            if real.set.is_none() {
                return usage(format!("variable \"{}\" is read-only", variable.name));
            }
            if !value.is_finite() {
                return usage(format!(
                    "variable \"{}\": value {value} is not finite",
                    variable.name
                ));
            }
            let below = real.min.is_some_and(|min| value < min);
            let above = real.max.is_some_and(|max| value > max);
            if below || above {
                return usage(format!(
                    "variable \"{}\": value {} is outside [{}, {}]",
                    variable.name,
                    real_text(value),
                    real_text(real.min.unwrap_or(f64::NEG_INFINITY)),
                    real_text(real.max.unwrap_or(f64::INFINITY))
                ));
            }
            Ok(())
        };
        let apply = |variable: &Variable<S>, slave: &mut S, value: f64| {
            if let Value::Real(RealValue { set: Some(set), .. }) = variable.value {
                set(slave, value);
            }
        };
        self.set_all(&[BaseType::Real], vrs, values, check, apply)
    }

    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let check = |variable: &Variable<S>, value: i32| match variable.value {
            Value::Integer(integer) => {
                if integer.set.is_none() {
                    return usage(format!("variable \"{}\" is read-only", variable.name));
                }
                let below = integer.min.is_some_and(|min| value < min);
                let above = integer.max.is_some_and(|max| value > max);
                if below || above {
                    return usage(format!(
                        "variable \"{}\": value {value} is outside [{}, {}]",
                        variable.name,
                        integer.min.unwrap_or(i32::MIN),
                        integer.max.unwrap_or(i32::MAX)
                    ));
                }
                Ok(())
            }
            Value::Enumeration(enumeration) => {
                if enumeration.set.is_none() {
                    return usage(format!("variable \"{}\" is read-only", variable.name));
                }
                let items = S::MODEL
                    .enumeration_types
                    .iter()
                    .find(|t| t.name == enumeration.type_name)
                    .map(|t| t.items)
                    .unwrap_or_default();
                if !items.iter().any(|(_, item, _)| *item == value) {
                    return usage(format!(
                        "variable \"{}\": {value} is not an item of enumeration {}",
                        variable.name, enumeration.type_name
                    ));
                }
                Ok(())
            }
            _ => unreachable!("lookup is per base type"),
        };
        let apply = |variable: &Variable<S>, slave: &mut S, value: i32| match variable.value {
            Value::Integer(IntegerValue { set: Some(set), .. })
            | Value::Enumeration(EnumerationValue { set: Some(set), .. }) => set(slave, value),
            _ => {}
        };
        self.set_all(
            &[BaseType::Integer, BaseType::Enumeration],
            vrs,
            values,
            check,
            apply,
        )
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let check = |variable: &Variable<S>, _: i32| match variable.value {
            Value::Boolean(BooleanValue { set: Some(_), .. }) => Ok(()),
            _ => usage(format!("variable \"{}\" is read-only", variable.name)),
        };
        let apply = |variable: &Variable<S>, slave: &mut S, value: i32| {
            if let Value::Boolean(BooleanValue { set: Some(set), .. }) = variable.value {
                set(slave, value != 0);
            }
        };
        self.set_all(&[BaseType::Boolean], vrs, values, check, apply)
    }

    pub(crate) fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        let check = |variable: &Variable<S>, _: &str| match variable.value {
            Value::String(StringValue { set: Some(_), .. }) => Ok(()),
            _ => usage(format!("variable \"{}\" is read-only", variable.name)),
        };
        let apply = |variable: &Variable<S>, slave: &mut S, value: &str| {
            if let Value::String(StringValue { set: Some(set), .. }) = variable.value {
                set(slave, value);
            }
        };
        self.set_all(&[BaseType::String], vrs, values, check, apply)
    }

    // ----- derivatives -----------------------------------------------------------------

    pub(crate) fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult {
        if !S::MODEL.can_interpolate_inputs {
            return usage(format!(
                "{} cannot interpolate inputs (canInterpolateInputs = false)",
                S::MODEL.model_name
            ));
        }
        for ((vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let variable = self.variable(&[BaseType::Real], *vr)?;
            if variable.causality != Causality::Input {
                return usage(format!("variable \"{}\" is not an input", variable.name));
            }
            if order < 1 || !value.is_finite() {
                return usage(format!(
                    "variable \"{}\": derivative order {order} must be >= 1 and value {value} finite",
                    variable.name
                ));
            }
            self.slave
                .set_real_input_derivative(*vr, order, value)
                .map_err(|e| CallError::Usage(e.to_string()))?;
        }
        Ok(fmi2Status::OK)
    }

    pub(crate) fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [MaybeUninit<f64>],
    ) -> CallResult {
        let max_order = S::MODEL.max_output_derivative_order as i32;
        for ((vr, &order), value) in vrs.iter().zip(orders).zip(values) {
            let variable = self.variable(&[BaseType::Real], *vr)?;
            if variable.causality != Causality::Output {
                return usage(format!("variable \"{}\" is not an output", variable.name));
            }
            if order < 1 || order > max_order {
                return usage(format!(
                    "variable \"{}\": derivative order {order} is outside 1..={max_order} (maxOutputDerivativeOrder)",
                    variable.name
                ));
            }
            value.write(
                self.slave
                    .real_output_derivative(*vr, order)
                    .map_err(|e| CallError::Usage(e.to_string()))?,
            );
        }
        Ok(fmi2Status::OK)
    }
}

impl<S: Slave> Drop for Core<S> {
    fn drop(&mut self) {
        for &state in &self.states {
            // SAFETY: every address in `states` is a live box from `SavedState::register`, not yet
            // taken back by `SavedState::from_raw`.
            drop(unsafe { super::fmu_state::SavedState::<S>::from_raw(state) });
        }
    }
}

fn apply_start<S>(variable: &Variable<S>, slave: &mut S) {
    match variable.value {
        Value::Real(v) => {
            if let (Some(set), Some(start)) = (v.set, v.start) {
                set(slave, start);
            }
        }
        Value::Integer(v) => {
            if let (Some(set), Some(start)) = (v.set, v.start) {
                set(slave, start);
            }
        }
        Value::Boolean(v) => {
            if let (Some(set), Some(start)) = (v.set, v.start) {
                set(slave, start);
            }
        }
        Value::String(v) => {
            if let (Some(set), Some(start)) = (v.set, v.start) {
                set(slave, start);
            }
        }
        Value::Enumeration(v) => {
            if let (Some(set), Some(start)) = (v.set, v.start) {
                set(slave, start);
            }
        }
    }
}
