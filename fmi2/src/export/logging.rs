//! Logging through the host's `fmi2CallbackLogger`, filtered by log category.

use std::ffi::{CStr, CString, c_char};

use crate::ffi::{fmi2ComponentEnvironment, fmi2Status};

/// The log categories every FMU built with this crate declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogCategory {
    /// Initialization, reset, termination and other events of a run.
    Events,
    /// Messages that come with `fmi2Warning`.
    Warning,
    /// Why a step was discarded or the model asked to terminate.
    Discard,
    /// Why a call failed with `fmi2Error`; always delivered.
    Error,
    /// Why a call failed with `fmi2Fatal` (panics included); always delivered.
    Fatal,
    /// Every FMI function call with its arguments (verbose).
    Calls,
}

impl LogCategory {
    /// Every category, in declaration order.
    pub const ALL: [LogCategory; 6] = [
        LogCategory::Events,
        LogCategory::Warning,
        LogCategory::Discard,
        LogCategory::Error,
        LogCategory::Fatal,
        LogCategory::Calls,
    ];
    /// The pseudo-category that `fmi2SetDebugLogging` accepts to switch every category.
    pub const ALL_NAME: &'static str = "logAll";

    /// The name used in the XML, in `fmi2SetDebugLogging` and in log calls.
    pub const fn name(self) -> &'static str {
        match self {
            LogCategory::Events => "logEvents",
            LogCategory::Warning => "logStatusWarning",
            LogCategory::Discard => "logStatusDiscard",
            LogCategory::Error => "logStatusError",
            LogCategory::Fatal => "logStatusFatal",
            LogCategory::Calls => "logCalls",
        }
    }

    /// What the category holds, for the XML.
    pub const fn description(self) -> &'static str {
        match self {
            LogCategory::Events => "Initialization, reset, termination and other events of a run",
            LogCategory::Warning => "Messages returned with fmi2Warning",
            LogCategory::Discard => "Why a step was discarded or the model asked to terminate",
            LogCategory::Error => "Why a call failed with fmi2Error (always logged)",
            LogCategory::Fatal => {
                "Why a call failed with fmi2Fatal, panics included (always logged)"
            }
            LogCategory::Calls => "Every FMI function call with its arguments (verbose)",
        }
    }

    fn c_name(self) -> &'static CStr {
        match self {
            LogCategory::Events => c"logEvents",
            LogCategory::Warning => c"logStatusWarning",
            LogCategory::Discard => c"logStatusDiscard",
            LogCategory::Error => c"logStatusError",
            LogCategory::Fatal => c"logStatusFatal",
            LogCategory::Calls => c"logCalls",
        }
    }

    /// Errors and fatal errors reach the host whatever the debug-logging settings.
    fn always_on(self) -> bool {
        matches!(self, LogCategory::Error | LogCategory::Fatal)
    }

    fn index(self) -> usize {
        self as usize
    }

    /// The category with this name.
    pub fn from_name(name: &str) -> Option<LogCategory> {
        LogCategory::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The non-NULL host logger function.
pub(crate) type LoggerFunction = unsafe extern "C-unwind" fn(
    fmi2ComponentEnvironment,
    *const c_char,
    fmi2Status,
    *const c_char,
    *const c_char,
    ...
);

/// Sends messages to the host's logger under this instance's name.
pub struct Logger {
    /// `None` for an instance driven from Rust without a host ([`Logger::detached`]).
    callback: Option<LoggerFunction>,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; LogCategory::ALL.len()],
}

impl Logger {
    /// `logging_on` enables every category but `logCalls`, which floods the log and costs
    /// time on every call; it is on only when named in `fmi2SetDebugLogging`.
    pub(crate) fn new(
        callback: LoggerFunction,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut enabled = [logging_on; LogCategory::ALL.len()];
        enabled[LogCategory::Calls.index()] = false;
        Self {
            callback: Some(callback),
            environment,
            instance_name,
            enabled,
        }
    }

    /// A logger without a host, for instances the crate drives from Rust
    /// ([`crate::conformance`]): every message is dropped, and what a call refused comes
    /// back in its result instead.
    pub(crate) fn detached(instance_name: CString) -> Self {
        Self {
            callback: None,
            environment: std::ptr::null_mut(),
            instance_name,
            enabled: [false; LogCategory::ALL.len()],
        }
    }

    /// The instance name the host gave (our own copy).
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Whether a message in this category would reach the host.
    pub fn enabled(&self, category: LogCategory) -> bool {
        category.always_on() || self.enabled[category.index()]
    }

    /// Switches one category on or off (errors stay on).
    pub(crate) fn set_enabled(&mut self, category: LogCategory, on: bool) {
        self.enabled[category.index()] = on;
    }

    /// Logs a message with a status in a category, if that category is enabled.
    pub fn log(&self, status: fmi2Status, category: LogCategory, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        if !self.enabled(category) {
            return;
        }
        // FMI 2.0 (2.1.5) reserves "#<type><vr>#" for variable references; a literal '#'
        // is written "##".
        let message = CString::new(message.replace('\0', "\u{FFFD}").replace('#', "##"))
            .unwrap_or_else(|_| CString::from(c"(unprintable message)"));
        // SAFETY: the host gave us this callback; we pass the "%s" format with exactly one
        // NUL-terminated string argument, so a printf-style logger reads nothing else.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.c_name().as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Logs a model event (category `logEvents`, status OK).
    pub fn event(&self, message: &str) {
        self.log(fmi2Status::OK, LogCategory::Events, message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(fmi2Status::WARNING, LogCategory::Warning, message);
    }

    /// Logs an error (category `logStatusError`, always delivered).
    pub fn error(&self, message: &str) {
        self.log(fmi2Status::ERROR, LogCategory::Error, message);
    }
}
