//! An FMI 2.0 host inside the test process for the Flow FMU: its C functions called
//! directly (no packaged FMU, no dlopen), with a logger that records every message, so a
//! test sees the statuses and the log a host sees.

// Each test file compiles this module and uses part of it.
#![allow(dead_code)]

use std::ffi::CString;
use std::sync::{Arc, Mutex};

use fmi2::Slave;
use fmi2::ffi::*;
use fmi2::import::{LogMessage, LogSink, Logger};
use fmu_flow::Flow;
use fmu_flow::fmi2_exports as api;

/// One message the FMU logged.
#[derive(Clone, Debug)]
pub struct Record {
    /// The status it came with.
    pub status: fmi2Status,
    /// Its category.
    pub category: String,
    /// The text.
    pub message: String,
}

#[derive(Default)]
struct Book(Mutex<Vec<Record>>);

struct BookSink(Arc<Book>);

impl LogSink for BookSink {
    fn log(&self, message: LogMessage<'_>) {
        if let Ok(mut records) = self.0.0.lock() {
            records.push(Record {
                status: message.status,
                category: message.category.unwrap_or("(NULL)").to_owned(),
                message: message.message.to_owned(),
            });
        }
    }
}

/// One Flow instance with every log category on, freed on drop.
pub struct FlowInstance {
    component: fmi2Component,
    book: Arc<Book>,
    _logger: Box<Logger>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// FMI lets a host call an instance from any thread, one call at a time; [`within`] moves one
// to a watchdog's thread.
unsafe impl Send for FlowInstance {}

impl FlowInstance {
    /// A new instance (the crate's own resources, since no location is given).
    pub fn new(name: &str) -> Self {
        let book = Arc::<Book>::default();
        let logger = Logger::new(BookSink(book.clone()));
        let callbacks = Box::new(logger.callbacks());
        let name = CString::new(name).expect("no NUL");
        let guid = CString::new(Flow::MODEL.guid).expect("no NUL");
        // SAFETY: valid strings, and callbacks and logger that outlive the instance.
        let component = unsafe {
            api::fmi2Instantiate(
                name.as_ptr(),
                fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                fmi2False,
                fmi2True,
            )
        };
        assert!(!component.is_null(), "fmi2Instantiate returned NULL");
        Self {
            component,
            book,
            _logger: logger,
            _callbacks: callbacks,
        }
    }

    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, vr: u32, value: f64) -> fmi2Status {
        // SAFETY: a live component and arrays of length 1.
        unsafe { api::fmi2SetReal(self.component, &vr, 1, &value) }
    }

    /// `fmi2SetString` of one variable.
    pub fn set_string(&self, vr: u32, value: &str) -> fmi2Status {
        let text = CString::new(value).expect("no NUL");
        let pointer = text.as_ptr();
        // SAFETY: a live component and arrays of length 1.
        unsafe { api::fmi2SetString(self.component, &vr, 1, &pointer) }
    }

    /// `fmi2GetReal` of one variable.
    pub fn get_real(&self, vr: u32) -> (fmi2Status, f64) {
        let mut value = f64::NAN;
        // SAFETY: a live component and arrays of length 1.
        let status = unsafe { api::fmi2GetReal(self.component, &vr, 1, &mut value) };
        (status, value)
    }

    /// `fmi2SetupExperiment` from `start` (s) without a stop time, then
    /// `fmi2EnterInitializationMode`; both must succeed.
    pub fn enter_initialization(&self, start: f64) {
        // SAFETY: a live component.
        let statuses = unsafe {
            [
                api::fmi2SetupExperiment(self.component, fmi2False, 0.0, start, fmi2False, 0.0),
                api::fmi2EnterInitializationMode(self.component),
            ]
        };
        assert_eq!(statuses, [fmi2Status::OK; 2], "{:#?}", self.records());
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&self) -> fmi2Status {
        // SAFETY: a live component.
        unsafe { api::fmi2ExitInitializationMode(self.component) }
    }

    /// `fmi2DoStep` from `time` by `step` (s).
    pub fn do_step(&self, time: f64, step: f64) -> fmi2Status {
        // SAFETY: a live component.
        unsafe { api::fmi2DoStep(self.component, time, step, fmi2True) }
    }

    /// Every message so far.
    pub fn records(&self) -> Vec<Record> {
        self.book.0.lock().map(|r| r.clone()).unwrap_or_default()
    }

    /// The messages so far that contain `text`.
    pub fn logged(&self, text: &str) -> Vec<Record> {
        let mut records = self.records();
        records.retain(|r| r.message.contains(text));
        records
    }
}

impl Drop for FlowInstance {
    fn drop(&mut self) {
        // SAFETY: the component is live and not used again.
        unsafe { api::fmi2FreeInstance(self.component) }
    }
}

/// Runs `work` on its own thread and returns its result, or fails the test when it has not
/// returned within `seconds` (the thread is left running until the test process ends), so a
/// call that would never finish fails instead of hanging the suite.
pub fn within<R: Send + 'static>(
    seconds: u64,
    what: &str,
    work: impl FnOnce() -> R + Send + 'static,
) -> R {
    let (done, result) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = done.send(work());
    });
    result
        .recv_timeout(std::time::Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("{what} did not return within {seconds} s"))
}
