//! Loading an FMU's shared library and resolving every Co-Simulation function.
#![allow(non_snake_case)]

use std::path::{Path, PathBuf};

use crate::ffi::*;

/// Why a library could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// dlopen failed (missing file, wrong architecture, unresolved dependencies).
    #[error("cannot load {path}: {reason}")]
    Load {
        /// The library.
        path: PathBuf,
        /// What the dynamic loader said.
        reason: String,
    },
    /// A required FMI function is not exported.
    #[error("{path} does not export the required function {symbol}")]
    MissingSymbol {
        /// The library.
        path: PathBuf,
        /// The missing function.
        symbol: &'static str,
    },
}

/// `error` followed by its causes, each once: libloading's own message is only
/// "dlopen failed", and the dynamic loader's reason is its cause.
fn with_causes(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(error) = cause {
        let message = error.to_string();
        if !text.contains(&message) {
            text.push_str(": ");
            text.push_str(&message);
        }
        cause = error.source();
    }
    text
}

macro_rules! api {
    ($($name:ident : $ty:ty),* $(,)?) => {
        /// Every FMI 2.0 Co-Simulation function of one loaded library.
        #[derive(Clone, Copy)]
        pub struct Api { $(
            #[doc = concat!("`", stringify!($name), "`.")]
            pub $name: $ty,
        )* }

        impl Api {
            fn bind(library: &libloading::Library, path: &Path) -> Result<Self, ImportError> {
                // SAFETY: each symbol is declared with the standard's signature; a library
                // that exports the name with another signature breaks the FMI contract.
                unsafe {
                    Ok(Self { $(
                        $name: *library
                            .get::<$ty>(concat!(stringify!($name), "\0").as_bytes())
                            .map_err(|_| ImportError::MissingSymbol {
                                path: path.to_path_buf(),
                                symbol: stringify!($name),
                            })?,
                    )* })
                }
            }
        }
    };
}

api! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE,
    fmi2GetVersion: fmi2GetVersionTYPE,
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE,
    fmi2Instantiate: fmi2InstantiateTYPE,
    fmi2FreeInstance: fmi2FreeInstanceTYPE,
    fmi2SetupExperiment: fmi2SetupExperimentTYPE,
    fmi2EnterInitializationMode: fmi2ComponentFunctionTYPE,
    fmi2ExitInitializationMode: fmi2ComponentFunctionTYPE,
    fmi2Terminate: fmi2ComponentFunctionTYPE,
    fmi2Reset: fmi2ComponentFunctionTYPE,
    fmi2GetReal: fmi2GetRealTYPE,
    fmi2GetInteger: fmi2GetIntegerTYPE,
    fmi2GetBoolean: fmi2GetBooleanTYPE,
    fmi2GetString: fmi2GetStringTYPE,
    fmi2SetReal: fmi2SetRealTYPE,
    fmi2SetInteger: fmi2SetIntegerTYPE,
    fmi2SetBoolean: fmi2SetBooleanTYPE,
    fmi2SetString: fmi2SetStringTYPE,
    fmi2GetFMUstate: fmi2GetFMUstateTYPE,
    fmi2SetFMUstate: fmi2SetFMUstateTYPE,
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE,
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE,
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE,
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE,
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE,
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE,
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE,
    fmi2DoStep: fmi2DoStepTYPE,
    fmi2CancelStep: fmi2ComponentFunctionTYPE,
    fmi2GetStatus: fmi2GetStatusTYPE,
    fmi2GetRealStatus: fmi2GetRealStatusTYPE,
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE,
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE,
    fmi2GetStringStatus: fmi2GetStringStatusTYPE,
}

/// A loaded FMU library with its functions resolved. The function pointers in [`Api`] are
/// valid as long as this value lives.
pub struct Library {
    api: Api,
    path: PathBuf,
    // Last, so it is unloaded after everything else of this struct.
    _library: libloading::Library,
}

impl Library {
    /// Loads the library at `path` and resolves every FMI 2.0 Co-Simulation function; a
    /// missing one is an error naming it.
    ///
    /// # Safety
    /// Loading runs the library's initialisers; `path` must be an FMU binary the caller
    /// chose to trust.
    pub unsafe fn load(path: &Path) -> Result<Self, ImportError> {
        // SAFETY: per the contract above.
        let library = unsafe { libloading::Library::new(path) }.map_err(|e| ImportError::Load {
            path: path.to_path_buf(),
            reason: with_causes(&e),
        })?;
        let api = Api::bind(&library, path)?;
        Ok(Self {
            api,
            path: path.to_path_buf(),
            _library: library,
        })
    }

    /// The functions.
    pub fn api(&self) -> &Api {
        &self.api
    }

    /// Where the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
