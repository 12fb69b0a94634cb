//! The export glue: turns a [`crate::Slave`] into the `fmi2*` C functions of an FMI 2.0
//! Co-Simulation FMU. One line per FMU crate: `fmi2::export_fmi2!(MySlave);`.

pub mod entry;
mod fmu_state;
pub(crate) mod instance;
mod logging;
mod state_machine;

pub use instance::Instance;
pub use logging::{LogCategory, Logger};
pub use state_machine::{Call, Phase};

/// Emits every FMI 2.0 Co-Simulation function of `fmi2Functions.h` with its exact C name
/// and signature for the given [`crate::Slave`] type. Use it once, at the root of a cdylib.
/// Each signature is checked at compile time against the typedefs in [`crate::ffi`].
#[macro_export]
macro_rules! export_fmi2 {
    ($slave:ty) => {
        // Panics become fmi2Fatal through catch_unwind, which needs unwinding panics.
        #[cfg(panic = "abort")]
        compile_error!("FMUs built with fmi2 need panic = \"unwind\" in the build profile");

        #[doc(hidden)]
        type Fmi2ExportedSlave = $slave;

        /// The FMI 2.0 Co-Simulation C functions of this FMU.
        #[doc(hidden)]
        pub mod fmi2_exports {
        use $crate::ffi::*;
        use super::Fmi2ExportedSlave;

        $crate::__export_functions! {
            fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = () -> *const ::std::ffi::c_char;
            fmi2GetVersion: fmi2GetVersionTYPE = () -> *const ::std::ffi::c_char;
        }
        $crate::__export_instance_functions! {
            fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE =
                (c: fmi2Component, on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status;
            fmi2Instantiate: fmi2InstantiateTYPE =
                (name: fmi2String, kind: fmi2Type, guid: fmi2String, resources: fmi2String,
                 functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean)
                -> fmi2Component;
            fmi2FreeInstance: fmi2FreeInstanceTYPE = (c: fmi2Component) -> ();
            fmi2SetupExperiment: fmi2SetupExperimentTYPE =
                (c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real,
                 start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status;
            fmi2EnterInitializationMode: fmi2ComponentFunctionTYPE = (c: fmi2Component) -> fmi2Status;
            fmi2ExitInitializationMode: fmi2ComponentFunctionTYPE = (c: fmi2Component) -> fmi2Status;
            fmi2Terminate: fmi2ComponentFunctionTYPE = (c: fmi2Component) -> fmi2Status;
            fmi2Reset: fmi2ComponentFunctionTYPE = (c: fmi2Component) -> fmi2Status;
            fmi2GetReal: fmi2GetRealTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Real) -> fmi2Status;
            fmi2GetInteger: fmi2GetIntegerTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBoolean: fmi2GetBooleanTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetString: fmi2GetStringTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *mut fmi2String) -> fmi2Status;
            fmi2SetReal: fmi2SetRealTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Real) -> fmi2Status;
            fmi2SetInteger: fmi2SetIntegerTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Integer) -> fmi2Status;
            fmi2SetBoolean: fmi2SetBooleanTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2Boolean) -> fmi2Status;
            fmi2SetString: fmi2SetStringTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, v: *const fmi2String) -> fmi2Status;
            fmi2GetFMUstate: fmi2GetFMUstateTYPE = (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SetFMUstate: fmi2SetFMUstateTYPE = (c: fmi2Component, s: fmi2FMUstate) -> fmi2Status;
            fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = (c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE =
                (c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status;
            fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE =
                (c: fmi2Component, s: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status;
            fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE =
                (c: fmi2Component, bytes: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status;
            fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE =
                (c: fmi2Component, unknowns: *const fmi2ValueReference, n_unknown: usize,
                 knowns: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real,
                 dv_unknown: *mut fmi2Real) -> fmi2Status;
            fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer,
                 v: *const fmi2Real) -> fmi2Status;
            fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE =
                (c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer,
                 v: *mut fmi2Real) -> fmi2Status;
            fmi2DoStep: fmi2DoStepTYPE =
                (c: fmi2Component, t: fmi2Real, h: fmi2Real, no_set_prior: fmi2Boolean) -> fmi2Status;
            fmi2CancelStep: fmi2ComponentFunctionTYPE = (c: fmi2Component) -> fmi2Status;
            fmi2GetStatus: fmi2GetStatusTYPE =
                (c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status;
            fmi2GetRealStatus: fmi2GetRealStatusTYPE =
                (c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status;
            fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE =
                (c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE =
                (c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetStringStatus: fmi2GetStringStatusTYPE =
                (c: fmi2Component, s: fmi2StatusKind, v: *mut fmi2String) -> fmi2Status;
        }
        }
    };
}

/// Emits functions that take no slave type parameter.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_functions {
    ($($name:ident : $typedef:ident = ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {$(
        #[doc = concat!("FMI 2.0 `", stringify!($name), "`.")]
        #[unsafe(no_mangle)]
        pub extern "C" fn $name($($arg: $ty),*) -> $ret {
            $crate::export::entry::$name($($arg),*)
        }
        const _: $crate::ffi::$typedef = $name;
    )*};
}

/// Emits functions that dispatch to the generic entry points for the exported slave.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_instance_functions {
    ($($name:ident : $typedef:ident = ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {$(
        #[doc = concat!("FMI 2.0 `", stringify!($name), "`.")]
        ///
        /// # Safety
        /// The host follows the FMI 2.0 calling conventions for this function.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            unsafe { $crate::export::entry::$name::<Fmi2ExportedSlave>($($arg),*) }
        }
        const _: $crate::ffi::$typedef = $name;
    )*};
}
