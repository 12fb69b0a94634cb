//! A minimal FMI 2.0 host for tests: instances with a recording logger and typed wrappers
//! around the C calls that return the raw status, so tests can assert on every outcome.

// The state pointers are handed to the FMU under test, which must validate them; some tests
// pass bad ones on purpose.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{CStr, CString, c_char};
use std::sync::{Arc, Mutex};

use fmi2::ffi::*;
use fmi2::import::{LogMessage, LogSink, Logger};

use crate::fmu::LoadedFmu;

/// One message the FMU sent to the logger.
#[derive(Clone, Debug)]
pub struct LogRecord {
    /// The instance name the FMU passed.
    pub instance: String,
    /// The status the FMU passed.
    pub status: fmi2Status,
    /// The category, `None` if the FMU passed NULL (never acceptable).
    pub category: Option<String>,
    /// The formatted message.
    pub message: String,
}

/// The messages of one instance. The logger routes by componentEnvironment, so a message
/// lands in the right book only if the FMU passed the environment back unchanged.
#[derive(Default)]
pub struct LogBook {
    records: Mutex<Vec<LogRecord>>,
}

impl LogBook {
    /// Every message so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// Whether any message contains `text`.
    pub fn contains(&self, text: &str) -> bool {
        self.records().iter().any(|r| r.message.contains(text))
    }

    /// Forgets every message so far.
    pub fn clear(&self) {
        if let Ok(mut records) = self.records.lock() {
            records.clear();
        }
    }
}

fn owned(text: *const c_char) -> Option<String> {
    // SAFETY: the FMU returns NUL-terminated strings or NULL.
    (!text.is_null()).then(|| {
        unsafe { CStr::from_ptr(text) }
            .to_string_lossy()
            .into_owned()
    })
}

/// Records into a shared [`LogBook`].
struct BookSink(Arc<LogBook>);

impl LogSink for BookSink {
    fn log(&self, message: LogMessage<'_>) {
        if let Ok(mut records) = self.0.records.lock() {
            records.push(LogRecord {
                instance: message.instance.unwrap_or("(NULL)").to_owned(),
                status: message.status,
                category: message.category.map(str::to_owned),
                message: message.message.to_owned(),
            });
        }
    }
}

/// Arguments of `fmi2Instantiate`, defaulting to a correct call.
pub struct InstantiateArgs {
    /// Instance name (`None` passes NULL).
    pub name: Option<CString>,
    /// fmuType.
    pub fmu_type: fmi2Type,
    /// GUID (`None` passes NULL).
    pub guid: Option<CString>,
    /// Resource location (`None` passes NULL).
    pub resource_location: Option<CString>,
    /// Pass a NULL logger.
    pub null_logger: bool,
    /// loggingOn.
    pub logging_on: bool,
}

impl InstantiateArgs {
    /// A correct call for this FMU.
    pub fn new(fmu: &LoadedFmu, name: &str) -> Self {
        Self {
            name: Some(CString::new(name).expect("no NUL")),
            fmu_type: fmi2Type::CO_SIMULATION,
            guid: Some(CString::new(fmu.guid()).expect("no NUL")),
            resource_location: Some(CString::new(fmu.resource_uri()).expect("no NUL")),
            null_logger: false,
            logging_on: false,
        }
    }
}

fn pointer(text: &Option<CString>) -> fmi2String {
    text.as_ref().map_or(std::ptr::null(), |t| t.as_ptr())
}

/// One instance of a loaded FMU, freed on drop.
pub struct Instance<'a> {
    /// The FMU it belongs to.
    pub fmu: &'a LoadedFmu,
    /// The component pointer.
    pub component: fmi2Component,
    /// Its messages.
    pub log: Arc<LogBook>,
    _logger: Box<Logger>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// The tests move instances to other threads; FMI allows that as long as one thread at a time
// calls an instance.
unsafe impl Send for Instance<'_> {}

/// Instantiates with `args`; `Err` carries the log when the FMU returned NULL.
pub fn try_instantiate<'a>(
    fmu: &'a LoadedFmu,
    args: &InstantiateArgs,
) -> Result<Instance<'a>, Vec<LogRecord>> {
    let log = Arc::<LogBook>::default();
    let logger = Logger::new(BookSink(log.clone()));
    let mut callbacks = Box::new(logger.callbacks());
    if args.null_logger {
        callbacks.logger = None;
    }
    // SAFETY: every pointer is NULL or points to live data for the duration of the call.
    let component = unsafe {
        (fmu.api.fmi2Instantiate)(
            pointer(&args.name),
            args.fmu_type,
            pointer(&args.guid),
            pointer(&args.resource_location),
            &*callbacks,
            fmi2False,
            args.logging_on as fmi2Boolean,
        )
    };
    if component.is_null() {
        return Err(log.records());
    }
    Ok(Instance {
        fmu,
        component,
        log,
        _logger: logger,
        _callbacks: callbacks,
    })
}

/// Instantiates correctly; panics if the FMU refuses.
pub fn instantiate<'a>(fmu: &'a LoadedFmu, name: &str) -> Instance<'a> {
    try_instantiate(fmu, &InstantiateArgs::new(fmu, name))
        .unwrap_or_else(|log| panic!("fmi2Instantiate returned NULL: {log:#?}"))
}

// SAFETY (all methods): `component` is live until drop, and every array passed has the
// length given.
impl Instance<'_> {
    /// `fmi2SetupExperiment` without tolerance.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            (self.fmu.api.fmi2SetupExperiment)(
                self.component,
                fmi2False,
                0.0,
                start,
                stop.is_some() as fmi2Boolean,
                stop.unwrap_or(0.0),
            )
        }
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&self) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2EnterInitializationMode)(self.component) }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&self) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2ExitInitializationMode)(self.component) }
    }

    /// Setup, enter and exit initialization, asserting OK each time.
    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        assert_eq!(
            self.setup(start, stop),
            fmi2Status::OK,
            "{:#?}",
            self.log.records()
        );
        assert_eq!(
            self.enter_initialization(),
            fmi2Status::OK,
            "{:#?}",
            self.log.records()
        );
        assert_eq!(
            self.exit_initialization(),
            fmi2Status::OK,
            "{:#?}",
            self.log.records()
        );
    }

    /// `fmi2DoStep`.
    pub fn do_step(&self, time: f64, step: f64) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2DoStep)(self.component, time, step, fmi2True) }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2Terminate)(self.component) }
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2Reset)(self.component) }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut values = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            (self.fmu.api.fmi2GetReal)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        (status, values)
    }

    /// `fmi2GetReal` of variables by name, asserting OK.
    pub fn reals(&self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| self.fmu.vr(n)).collect();
        let (status, values) = self.get_real(&vrs);
        assert_eq!(status, fmi2Status::OK, "{:#?}", self.log.records());
        values
    }

    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe {
            (self.fmu.api.fmi2SetReal)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    /// `fmi2SetReal` of variables by name, asserting OK.
    pub fn set_reals(&self, values: &[(&str, f64)]) {
        let vrs: Vec<u32> = values.iter().map(|(n, _)| self.fmu.vr(n)).collect();
        let numbers: Vec<f64> = values.iter().map(|(_, v)| *v).collect();
        assert_eq!(
            self.set_real(&vrs, &numbers),
            fmi2Status::OK,
            "{:#?}",
            self.log.records()
        );
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut values = vec![i32::MIN; vrs.len()];
        let status = unsafe {
            (self.fmu.api.fmi2GetInteger)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        (status, values)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        unsafe {
            (self.fmu.api.fmi2SetInteger)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut values = vec![-1; vrs.len()];
        let status = unsafe {
            (self.fmu.api.fmi2GetBoolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        (status, values)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        unsafe {
            (self.fmu.api.fmi2SetBoolean)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }

    /// `fmi2GetString`, copying the strings out.
    pub fn get_string(&self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut values: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        let status = unsafe {
            (self.fmu.api.fmi2GetString)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        };
        (status, values.into_iter().map(owned).collect())
    }

    /// `fmi2SetString`.
    pub fn set_string(&self, vrs: &[u32], values: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = values
            .iter()
            .map(|v| CString::new(*v).expect("no NUL"))
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|v| v.as_ptr()).collect();
        unsafe {
            (self.fmu.api.fmi2SetString)(self.component, vrs.as_ptr(), vrs.len(), pointers.as_ptr())
        }
    }

    /// `fmi2SetDebugLogging` with category names.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|v| CString::new(*v).expect("no NUL"))
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|v| v.as_ptr()).collect();
        unsafe {
            (self.fmu.api.fmi2SetDebugLogging)(
                self.component,
                on as fmi2Boolean,
                pointers.len(),
                if pointers.is_empty() {
                    std::ptr::null()
                } else {
                    pointers.as_ptr()
                },
            )
        }
    }

    /// `fmi2GetFMUstate` into a fresh (NULL) slot.
    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe { (self.fmu.api.fmi2GetFMUstate)(self.component, &mut state) };
        (status, state)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2SetFMUstate)(self.component, state) }
    }

    /// `fmi2FreeFMUstate`; the slot is set to NULL on success.
    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { (self.fmu.api.fmi2FreeFMUstate)(self.component, state) }
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_state(&self, state: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut size = 0usize;
        let status =
            unsafe { (self.fmu.api.fmi2SerializedFMUstateSize)(self.component, state, &mut size) };
        if status != fmi2Status::OK {
            return (status, Vec::new());
        }
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            (self.fmu.api.fmi2SerializeFMUstate)(
                self.component,
                state,
                bytes.as_mut_ptr().cast(),
                size,
            )
        };
        (status, bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a fresh (NULL) slot.
    pub fn deserialize_state(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let status = unsafe {
            (self.fmu.api.fmi2DeSerializeFMUstate)(
                self.component,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut state,
            )
        };
        (status, state)
    }

    /// `fmi2GetBooleanStatus`.
    pub fn boolean_status(&self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut value = -1;
        let status =
            unsafe { (self.fmu.api.fmi2GetBooleanStatus)(self.component, kind, &mut value) };
        (status, value)
    }

    /// `fmi2GetRealStatus`.
    pub fn real_status(&self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        let status = unsafe { (self.fmu.api.fmi2GetRealStatus)(self.component, kind, &mut value) };
        (status, value)
    }

    /// Whether any message of this instance contains `text`.
    pub fn logged(&self, text: &str) -> bool {
        self.log.contains(text)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { (self.fmu.api.fmi2FreeInstance)(self.component) }
    }
}

/// The Flow FMU's cheapest beam that still builds its lattice, for the C-ABI tests: 10 mm
/// cells (five across the 50 mm square) in a 0.75 m x 0.5 m domain, at the rig's 4 m/s. Set
/// with [`Instance::set_reals`] before initialization.
pub const COARSE_BEAM: [(&str, f64); 6] = [
    ("resolution", 0.01),
    ("domain_upstream", 0.25),
    ("domain_downstream", 0.5),
    ("domain_below", 0.25),
    ("domain_above", 0.25),
    ("speed", 4.0),
];
