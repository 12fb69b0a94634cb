//! The body of every exported `fmi2*` function, generic over the slave type. The
//! [`crate::export_fmi2`] macro emits the `#[no_mangle] extern "C"` shells that call these.
//!
//! Every entry point here: refuses NULL and foreign instance pointers, traces the call under
//! `logCalls`, enforces the state machine, turns C arrays into slices only after checking
//! the pointers (NULL is fine when the count is 0), and runs the rest inside
//! `catch_unwind`, so a panic becomes `fmi2Fatal` with a logged message.
#![allow(clippy::missing_safety_doc, non_snake_case)]

use std::any::Any;
use std::cell::{Cell, RefCell};
use std::ffi::{CStr, CString, c_char};
use std::mem::MaybeUninit;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;

use super::fmu_state::SavedState;
use super::instance::{Access, CallError, CallResult, Core, Instance, OwnedContext};
use super::logging::{LogCategory, Logger};
use super::state_machine::Call;
use crate::ffi::*;
use crate::slave::Slave;
use crate::uri::file_uri_to_path;

thread_local! {
    /// Depth of glue calls on this thread; panics inside them are reported to the host's
    /// logger, not printed to stderr.
    static CALL_DEPTH: Cell<u32> = const { Cell::new(0) };
    /// The message and location of the last panic inside a glue call on this thread.
    static PANIC_REPORT: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Installs, once per loaded library, a panic hook that records panics raised inside glue
/// calls (message and source location) for the fmi2Fatal log message instead of printing
/// them; panics elsewhere go to the previous hook. The hook belongs to this library's own
/// copy of std, so the host's panic handling is untouched.
fn install_panic_hook() {
    static INSTALL: Once = Once::new();
    INSTALL.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if CALL_DEPTH.with(Cell::get) > 0 {
                let location = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                let report = format!("{}{location}", panic_message(info.payload()));
                PANIC_REPORT.with(|r| *r.borrow_mut() = Some(report));
            } else {
                previous(info);
            }
        }));
    });
}

/// Runs `body` with panics reported through [`PANIC_REPORT`]; `Err` carries the report.
fn catch_panic<T>(body: impl FnOnce() -> T) -> Result<T, String> {
    CALL_DEPTH.with(|d| d.set(d.get() + 1));
    let outcome = catch_unwind(AssertUnwindSafe(body));
    CALL_DEPTH.with(|d| d.set(d.get() - 1));
    outcome.map_err(|payload| {
        PANIC_REPORT
            .with(|r| r.borrow_mut().take())
            .unwrap_or_else(|| panic_message(&*payload))
    })
}

/// The text of a panic's payload (a `&str` or `String`, as `panic!` makes them).
pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".to_owned())
}

/// Runs `body` on the instance behind `component` with every guard of this module.
unsafe fn guarded<S: Slave>(
    component: fmi2Component,
    function: &str,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Core<S>) -> CallResult,
) -> fmi2Status {
    // SAFETY: the host passes what fmi2Instantiate returned (or NULL, refused here).
    let Some(instance) = (unsafe { Instance::<S>::from_component(component) }) else {
        return fmi2Status::ERROR;
    };
    // SAFETY: `leave` is called below, after the last use of `core`.
    let core = match unsafe { instance.enter() } {
        Access::Exclusive(core) => core,
        // A call from inside one of this instance's callbacks (the host's logger): refused
        // without touching the instance, which the outer call is using.
        Access::Busy => return fmi2Status::ERROR,
    };
    let status = guarded_core(core, function, call, describe, body);
    if instance.leave() {
        // The host freed the instance from a callback during this call.
        // SAFETY: the call is over and the host no longer uses the pointer.
        unsafe { instance.free(component) };
    }
    status
}

fn guarded_core<S: Slave>(
    core: &mut Core<S>,
    function: &str,
    call: Call,
    describe: impl FnOnce() -> String,
    body: impl FnOnce(&mut Core<S>) -> CallResult,
) -> fmi2Status {
    let outcome = catch_panic(|| {
        if core.logger.enabled(LogCategory::Calls) {
            core.logger
                .log(fmi2Status::OK, LogCategory::Calls, &describe());
        }
        let phase = core.phase();
        if !call.allowed_in(phase) {
            return Err(CallError::Usage(format!("not allowed in state {phase:?}")));
        }
        body(&mut *core)
    });
    match outcome {
        Ok(Ok(status)) => status,
        Ok(Err(CallError::Usage(message))) => {
            core.logger.error(&format!("{function}: {message}"));
            fmi2Status::ERROR
        }
        Ok(Err(CallError::Model(message))) => {
            core.enter_error();
            core.logger.error(&format!("{function}: {message}"));
            fmi2Status::ERROR
        }
        Err(report) => {
            core.enter_fatal();
            let message = format!("{function}: panic in the model: {report}");
            // Keep the promise that nothing unwinds across the boundary, even from here.
            let _ = catch_panic(|| {
                core.logger
                    .log(fmi2Status::FATAL, LogCategory::Fatal, &message)
            });
            fmi2Status::FATAL
        }
    }
}

/// Borrows a C array of `n` elements as a slice; NULL is allowed only when `n` is 0.
unsafe fn slice<'a, T>(pointer: *const T, n: usize, what: &str) -> Result<&'a [T], CallError> {
    if n == 0 {
        return Ok(&[]);
    }
    if pointer.is_null() {
        return Err(CallError::Usage(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    // SAFETY: the host promises `n` readable elements behind a non-NULL pointer.
    Ok(unsafe { std::slice::from_raw_parts(pointer, n) })
}

/// An output array of `n` elements the host passed, possibly uninitialised; NULL is
/// allowed only when `n` is 0.
unsafe fn slice_out<'a, T>(
    pointer: *mut T,
    n: usize,
    what: &str,
) -> Result<&'a mut [MaybeUninit<T>], CallError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if pointer.is_null() {
        return Err(CallError::Usage(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    // SAFETY: the host promises `n` writable elements behind a non-NULL pointer;
    // MaybeUninit makes no claim about their contents.
    Ok(unsafe { std::slice::from_raw_parts_mut(pointer.cast::<MaybeUninit<T>>(), n) })
}

/// Reads a C string the host passed, `None` for NULL.
unsafe fn c_str<'a>(pointer: *const c_char) -> Option<&'a CStr> {
    // SAFETY: a non-NULL fmi2String is NUL-terminated by contract.
    (!pointer.is_null()).then(|| unsafe { CStr::from_ptr(pointer) })
}

/// A single output value the host passed, possibly uninitialised.
fn out_pointer<'a, T>(pointer: *mut T, what: &str) -> Result<&'a mut MaybeUninit<T>, CallError> {
    // SAFETY: non-NULL out-parameters point to writable storage by contract.
    unsafe { pointer.cast::<MaybeUninit<T>>().as_mut() }
        .ok_or_else(|| CallError::Usage(format!("{what} is NULL")))
}

/// An in/out FMU-state slot: NULL, or a state this instance handed out (anything else is
/// treated as "no state yet").
fn state_slot<'a>(pointer: *mut fmi2FMUstate) -> Result<&'a mut fmi2FMUstate, CallError> {
    // SAFETY: a non-NULL slot points to a writable fmi2FMUstate by contract; the value in it
    // is only compared with the instance's registry, never dereferenced unchecked.
    unsafe { pointer.as_mut() }.ok_or_else(|| CallError::Usage("FMUstate is NULL".into()))
}

// ----- functions without an instance -------------------------------------------------------

/// `fmi2GetTypesPlatform`: always `"default"`.
pub fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: always `"2.0"`.
pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
pub unsafe fn fmi2Instantiate<S: Slave>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: a non-NULL callback struct is readable by contract.
    let Some(functions) = (unsafe { functions.as_ref() }) else {
        return std::ptr::null_mut();
    };
    let Some(callback) = functions.logger else {
        return std::ptr::null_mut();
    };
    install_panic_hook();
    let result = catch_panic(|| {
        // SAFETY: fmi2Strings from the host are NUL-terminated.
        let name = unsafe { c_str(instance_name) }.map(CStr::to_owned);
        let logger_name = name.clone().unwrap_or_else(|| CString::from(c"(unnamed)"));
        let logger = Logger::new(
            callback,
            functions.componentEnvironment,
            logger_name,
            logging_on != 0,
        );
        let fail = |message: String| {
            logger.error(&format!("fmi2Instantiate: {message}"));
            None
        };
        let name = match name.as_ref().map(|n| n.to_str()) {
            None => return fail("instanceName is NULL".into()),
            Some(Err(_)) => return fail("instanceName is not UTF-8".into()),
            Some(Ok(name)) if name.trim().is_empty() => {
                return fail("instanceName is empty or only whitespace".into());
            }
            Some(Ok(name)) => name.to_owned(),
        };
        if fmu_type != fmi2Type::CO_SIMULATION {
            return fail(format!(
                "fmuType {} requested, but {} is a Co-Simulation FMU only",
                fmu_type.0,
                S::MODEL.model_name
            ));
        }
        // SAFETY: as above.
        let given_guid = unsafe { c_str(guid) }.map(|g| g.to_string_lossy().into_owned());
        if given_guid.as_deref() != Some(S::MODEL.guid) {
            return fail(format!(
                "GUID {:?} does not match this FMU's {}",
                given_guid.as_deref().unwrap_or("NULL"),
                S::MODEL.guid
            ));
        }
        // SAFETY: as above.
        let resource_dir = match unsafe { c_str(resource_location) } {
            None => None,
            Some(location) => {
                let location = location.to_string_lossy();
                if location.starts_with('/') {
                    logger.warning(&format!(
                        "fmuResourceLocation \"{location}\" is a plain path, not a file URI; using it as a path"
                    ));
                    Some(location.as_ref().into())
                } else {
                    match file_uri_to_path(&location) {
                        Ok(path) => Some(path),
                        // Not fatal: a model that needs its resources says so itself.
                        Err(e) => {
                            logger.warning(&format!(
                                "fmuResourceLocation: {e}; continuing without a resource directory"
                            ));
                            None
                        }
                    }
                }
            }
        };
        let context = OwnedContext {
            instance_name: name,
            resource_dir,
            visible: visible != 0,
        };
        match Core::<S>::create(context, logger) {
            Ok(core) => {
                core.logger
                    .event(&format!("instantiated {}", S::MODEL.model_name));
                Some(Instance::into_component(core))
            }
            Err((message, logger)) => {
                logger.error(&format!("fmi2Instantiate: {message}"));
                None
            }
        }
    });
    match result {
        Ok(Some(component)) => component,
        _ => std::ptr::null_mut(),
    }
}

/// `fmi2FreeInstance`.
pub unsafe fn fmi2FreeInstance<S: Slave>(component: fmi2Component) {
    // SAFETY: see `guarded`.
    let Some(instance) = (unsafe { Instance::<S>::from_component(component) }) else {
        return;
    };
    // Freed now, or (when called from one of the instance's own callbacks) as soon as the
    // call in progress returns.
    // SAFETY: the host hands the pointer back for good.
    let _ = catch_panic(|| unsafe { instance.free(component) });
}

// ----- lifecycle -----------------------------------------------------------------------------

/// `fmi2SetDebugLogging`.
pub unsafe fn fmi2SetDebugLogging<S: Slave>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let describe =
        || format!("fmi2SetDebugLogging(loggingOn={logging_on}, nCategories={n_categories})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2SetDebugLogging",
            Call::SetDebugLogging,
            describe,
            |instance| {
                let pointers = slice(categories, n_categories, "categories")?;
                let mut names = Vec::with_capacity(pointers.len());
                for &pointer in pointers {
                    let name = c_str(pointer)
                        .ok_or_else(|| CallError::Usage("a category name is NULL".into()))?;
                    names
                        .push(name.to_str().map_err(|_| {
                            CallError::Usage("a category name is not UTF-8".into())
                        })?);
                }
                instance.set_debug_logging(logging_on != 0, &names)
            },
        )
    }
}

/// `fmi2SetupExperiment`.
pub unsafe fn fmi2SetupExperiment<S: Slave>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let describe = || {
        format!(
            "fmi2SetupExperiment(toleranceDefined={tolerance_defined}, tolerance={tolerance}, startTime={start_time}, stopTimeDefined={stop_time_defined}, stopTime={stop_time})"
        )
    };
    unsafe {
        guarded::<S>(
            c,
            "fmi2SetupExperiment",
            Call::SetupExperiment,
            describe,
            |instance| {
                instance.setup_experiment(
                    (tolerance_defined != 0).then_some(tolerance),
                    start_time,
                    (stop_time_defined != 0).then_some(stop_time),
                )
            },
        )
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn fmi2EnterInitializationMode<S: Slave>(c: fmi2Component) -> fmi2Status {
    let describe = || "fmi2EnterInitializationMode()".to_owned();
    unsafe {
        guarded::<S>(
            c,
            "fmi2EnterInitializationMode",
            Call::EnterInitializationMode,
            describe,
            |i| i.enter_initialization_mode(),
        )
    }
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn fmi2ExitInitializationMode<S: Slave>(c: fmi2Component) -> fmi2Status {
    let describe = || "fmi2ExitInitializationMode()".to_owned();
    unsafe {
        guarded::<S>(
            c,
            "fmi2ExitInitializationMode",
            Call::ExitInitializationMode,
            describe,
            |i| i.exit_initialization_mode(),
        )
    }
}

/// `fmi2Terminate`.
pub unsafe fn fmi2Terminate<S: Slave>(c: fmi2Component) -> fmi2Status {
    let describe = || "fmi2Terminate()".to_owned();
    unsafe {
        guarded::<S>(c, "fmi2Terminate", Call::Terminate, describe, |i| {
            i.terminate()
        })
    }
}

/// `fmi2Reset`.
pub unsafe fn fmi2Reset<S: Slave>(c: fmi2Component) -> fmi2Status {
    let describe = || "fmi2Reset()".to_owned();
    unsafe { guarded::<S>(c, "fmi2Reset", Call::Reset, describe, |i| i.reset()) }
}

// ----- values --------------------------------------------------------------------------------

macro_rules! getter {
    ($name:ident, $ty:ty, $method:ident) => {
        #[doc = concat!("`", stringify!($name), "`.")]
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $ty,
        ) -> fmi2Status {
            let describe = || format!("{}(nvr={nvr})", stringify!($name));
            unsafe {
                guarded::<S>(
                    c,
                    stringify!($name),
                    Call::GetValues,
                    describe,
                    |instance| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice_out(value, nvr, "value")?;
                        instance.$method(vrs, values)
                    },
                )
            }
        }
    };
}

getter!(fmi2GetReal, fmi2Real, get_real);
getter!(fmi2GetInteger, fmi2Integer, get_integer);
getter!(fmi2GetBoolean, fmi2Boolean, get_boolean);
getter!(fmi2GetString, fmi2String, get_string);

macro_rules! setter {
    ($name:ident, $ty:ty, $method:ident) => {
        #[doc = concat!("`", stringify!($name), "`.")]
        pub unsafe fn $name<S: Slave>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $ty,
        ) -> fmi2Status {
            let describe = || format!("{}(nvr={nvr})", stringify!($name));
            unsafe {
                guarded::<S>(
                    c,
                    stringify!($name),
                    Call::SetValues,
                    describe,
                    |instance| {
                        let vrs = slice(vr, nvr, "vr")?;
                        let values = slice(value, nvr, "value")?;
                        instance.$method(vrs, values)
                    },
                )
            }
        }
    };
}

setter!(fmi2SetReal, fmi2Real, set_real);
setter!(fmi2SetInteger, fmi2Integer, set_integer);
setter!(fmi2SetBoolean, fmi2Boolean, set_boolean);

/// `fmi2SetString`.
pub unsafe fn fmi2SetString<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let describe = || format!("fmi2SetString(nvr={nvr})");
    unsafe {
        guarded::<S>(c, "fmi2SetString", Call::SetValues, describe, |instance| {
            let vrs = slice(vr, nvr, "vr")?;
            let pointers = slice(value, nvr, "value")?;
            let mut values = Vec::with_capacity(nvr);
            for (&pointer, vr) in pointers.iter().zip(vrs) {
                let text = c_str(pointer).ok_or_else(|| {
                    CallError::Usage(format!("value for value reference {vr} is NULL"))
                })?;
                values.push(text.to_str().map_err(|_| {
                    CallError::Usage(format!("value for value reference {vr} is not UTF-8"))
                })?);
            }
            instance.set_string(vrs, &values)
        })
    }
}

// ----- FMU states ----------------------------------------------------------------------------

/// `fmi2GetFMUstate`: a new saved state, or an overwrite of the one `*state` points to.
pub unsafe fn fmi2GetFMUstate<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let describe = || "fmi2GetFMUstate()".to_owned();
    unsafe {
        guarded::<S>(c, "fmi2GetFMUstate", Call::FmuState, describe, |core| {
            let slot = state_slot(state)?;
            let captured = SavedState::capture(core);
            match SavedState::<S>::lookup(core, *slot) {
                Ok(existing) => *existing = captured,
                Err(_) => *slot = captured.register(core),
            }
            Ok(fmi2Status::OK)
        })
    }
}

/// `fmi2SetFMUstate`: restores the slave, the clock and the state-machine state.
pub unsafe fn fmi2SetFMUstate<S: Slave>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    let describe = || "fmi2SetFMUstate()".to_owned();
    unsafe {
        guarded::<S>(c, "fmi2SetFMUstate", Call::FmuState, describe, |core| {
            let saved: &SavedState<S> = SavedState::lookup(core, state)?;
            saved.restore_into(core);
            Ok(fmi2Status::OK)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL is a no-op).
pub unsafe fn fmi2FreeFMUstate<S: Slave>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    let describe = || "fmi2FreeFMUstate()".to_owned();
    unsafe {
        guarded::<S>(c, "fmi2FreeFMUstate", Call::FmuState, describe, |core| {
            let slot = state_slot(state)?;
            if slot.is_null() {
                return Ok(fmi2Status::OK);
            }
            SavedState::<S>::lookup(core, *slot)?;
            core.states.remove(&(*slot as usize));
            drop(SavedState::<S>::from_raw(*slot as usize));
            *slot = std::ptr::null_mut();
            Ok(fmi2Status::OK)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn fmi2SerializedFMUstateSize<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    let describe = || "fmi2SerializedFMUstateSize()".to_owned();
    unsafe {
        guarded::<S>(
            c,
            "fmi2SerializedFMUstateSize",
            Call::FmuState,
            describe,
            |core| {
                let size = out_pointer(size, "size")?;
                size.write(SavedState::<S>::lookup(core, state)?.to_bytes()?.len());
                Ok(fmi2Status::OK)
            },
        )
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
pub unsafe fn fmi2SerializeFMUstate<S: Slave>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    let describe = || format!("fmi2SerializeFMUstate(size={size})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2SerializeFMUstate",
            Call::FmuState,
            describe,
            |core| {
                let bytes = SavedState::<S>::lookup(core, state)?.to_bytes()?;
                if size < bytes.len() {
                    return Err(CallError::Usage(format!(
                        "buffer of {size} bytes is smaller than the {} the state needs",
                        bytes.len()
                    )));
                }
                if serialized.is_null() {
                    return Err(CallError::Usage("serializedState is NULL".into()));
                }
                // SAFETY: the host provides `size` >= bytes.len() writable bytes.
                std::ptr::copy_nonoverlapping(bytes.as_ptr(), serialized.cast::<u8>(), bytes.len());
                Ok(fmi2Status::OK)
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`: a new saved state, or an overwrite of this instance's state
/// that `*state` points to.
pub unsafe fn fmi2DeSerializeFMUstate<S: Slave>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    let describe = || format!("fmi2DeSerializeFMUstate(size={size})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2DeSerializeFMUstate",
            Call::FmuState,
            describe,
            |core| {
                let bytes = slice(serialized.cast::<u8>(), size, "serializedState")?;
                let slot = state_slot(state)?;
                let restored = SavedState::<S>::from_bytes(bytes)?;
                match SavedState::<S>::lookup(core, *slot) {
                    Ok(existing) => *existing = restored,
                    Err(_) => *slot = restored.register(core),
                }
                Ok(fmi2Status::OK)
            },
        )
    }
}

// ----- derivatives ---------------------------------------------------------------------------

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative = false`).
pub unsafe fn fmi2GetDirectionalDerivative<S: Slave>(
    c: fmi2Component,
    _unknown_refs: *const fmi2ValueReference,
    n_unknown: usize,
    _known_refs: *const fmi2ValueReference,
    n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    let describe =
        || format!("fmi2GetDirectionalDerivative(nUnknown={n_unknown}, nKnown={n_known})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetDirectionalDerivative",
            Call::GetDirectionalDerivative,
            describe,
            |_| {
                Err(CallError::Usage(
                "directional derivatives are not provided (providesDirectionalDerivative = false)".into(),
            ))
            },
        )
    }
}

/// `fmi2SetRealInputDerivatives`.
pub unsafe fn fmi2SetRealInputDerivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let describe = || format!("fmi2SetRealInputDerivatives(nvr={nvr})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2SetRealInputDerivatives",
            Call::SetRealInputDerivatives,
            describe,
            |instance| {
                let vrs = slice(vr, nvr, "vr")?;
                let orders = slice(order, nvr, "order")?;
                let values = slice(value, nvr, "value")?;
                instance.set_real_input_derivatives(vrs, orders, values)
            },
        )
    }
}

/// `fmi2GetRealOutputDerivatives`.
pub unsafe fn fmi2GetRealOutputDerivatives<S: Slave>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let describe = || format!("fmi2GetRealOutputDerivatives(nvr={nvr})");
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetRealOutputDerivatives",
            Call::GetRealOutputDerivatives,
            describe,
            |instance| {
                let vrs = slice(vr, nvr, "vr")?;
                let orders = slice(order, nvr, "order")?;
                let values = slice_out(value, nvr, "value")?;
                instance.get_real_output_derivatives(vrs, orders, values)
            },
        )
    }
}

// ----- stepping ------------------------------------------------------------------------------

/// `fmi2DoStep`.
pub unsafe fn fmi2DoStep<S: Slave>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let describe = || {
        format!(
            "fmi2DoStep(currentCommunicationPoint={current_communication_point}, communicationStepSize={communication_step_size})"
        )
    };
    unsafe {
        guarded::<S>(c, "fmi2DoStep", Call::DoStep, describe, |instance| {
            instance.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// `fmi2CancelStep`: only legal while an asynchronous step runs, which never happens here.
pub unsafe fn fmi2CancelStep<S: Slave>(c: fmi2Component) -> fmi2Status {
    let describe = || "fmi2CancelStep()".to_owned();
    unsafe {
        guarded::<S>(c, "fmi2CancelStep", Call::CancelStep, describe, |_| {
            Err(CallError::Usage("no asynchronous step is running".into()))
        })
    }
}

fn check_kind(kind: fmi2StatusKind) -> Result<(), CallError> {
    if (0..=3).contains(&kind.0) {
        Ok(())
    } else {
        Err(CallError::Usage(format!(
            "{} is not an fmi2StatusKind",
            kind.0
        )))
    }
}

fn not_available(kind: fmi2StatusKind, getter: &str, logger: &Logger) -> CallResult {
    logger.log(
        fmi2Status::DISCARD,
        LogCategory::Discard,
        &format!(
            "{getter}: status kind {} is not available (steps are synchronous)",
            kind.0
        ),
    );
    Ok(fmi2Status::DISCARD)
}

/// `fmi2GetStatus`: there is never an asynchronous step, so every kind is `fmi2Discard`.
pub unsafe fn fmi2GetStatus<S: Slave>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let describe = || format!("fmi2GetStatus(s={})", kind.0);
    unsafe {
        guarded::<S>(c, "fmi2GetStatus", Call::GetStatus, describe, |instance| {
            check_kind(kind)?;
            out_pointer(value, "value")?;
            not_available(kind, "fmi2GetStatus", &instance.logger)
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` (s).
pub unsafe fn fmi2GetRealStatus<S: Slave>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let describe = || format!("fmi2GetRealStatus(s={})", kind.0);
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetRealStatus",
            Call::GetStatus,
            describe,
            |instance| {
                check_kind(kind)?;
                let value = out_pointer(value, "value")?;
                if kind == fmi2StatusKind::LAST_SUCCESSFUL_TIME {
                    value.write(instance.last_successful_time());
                    Ok(fmi2Status::OK)
                } else {
                    not_available(kind, "fmi2GetRealStatus", &instance.logger)
                }
            },
        )
    }
}

/// `fmi2GetIntegerStatus`: no integer status kind exists in FMI 2.0.
pub unsafe fn fmi2GetIntegerStatus<S: Slave>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let describe = || format!("fmi2GetIntegerStatus(s={})", kind.0);
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetIntegerStatus",
            Call::GetStatus,
            describe,
            |instance| {
                check_kind(kind)?;
                out_pointer(value, "value")?;
                not_available(kind, "fmi2GetIntegerStatus", &instance.logger)
            },
        )
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`, true once the model asked to end the run.
pub unsafe fn fmi2GetBooleanStatus<S: Slave>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let describe = || format!("fmi2GetBooleanStatus(s={})", kind.0);
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetBooleanStatus",
            Call::GetStatus,
            describe,
            |instance| {
                check_kind(kind)?;
                let value = out_pointer(value, "value")?;
                if kind == fmi2StatusKind::TERMINATED {
                    value.write(instance.terminated() as fmi2Boolean);
                    Ok(fmi2Status::OK)
                } else {
                    not_available(kind, "fmi2GetBooleanStatus", &instance.logger)
                }
            },
        )
    }
}

/// `fmi2GetStringStatus`: `fmi2PendingStatus` needs an asynchronous step; never available.
pub unsafe fn fmi2GetStringStatus<S: Slave>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let describe = || format!("fmi2GetStringStatus(s={})", kind.0);
    unsafe {
        guarded::<S>(
            c,
            "fmi2GetStringStatus",
            Call::GetStatus,
            describe,
            |instance| {
                check_kind(kind)?;
                out_pointer(value, "value")?;
                not_available(kind, "fmi2GetStringStatus", &instance.logger)
            },
        )
    }
}
