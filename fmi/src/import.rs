//! The importer side at its lowest level: a loaded FMI 2.0 Co-Simulation binary and its function
//! table. Safe instance handling on top of this lives in the master.

use crate::types::*;
use std::path::{Path, PathBuf};

/// Why a binary could not be used as an FMI 2.0 Co-Simulation FMU.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error("cannot load FMU binary {path}: {source}")]
    Load {
        path: PathBuf,
        source: libloading::Error,
    },
    #[error("FMU binary {path} does not export {symbol} (is it an FMI 2.0 Co-Simulation FMU?)")]
    MissingSymbol { path: PathBuf, symbol: &'static str },
}

macro_rules! function_table {
    ($($name:ident : $ty:ty),* $(,)?) => {
        /// The `fmi2*` functions of one loaded binary.
        #[allow(non_snake_case)]
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(pub $name: $ty,)*
        }

        impl Functions {
            /// # Safety
            /// The library must really export these symbols with the FMI 2.0 signatures.
            unsafe fn load(lib: &libloading::Library, path: &Path) -> Result<Self, ImportError> {
                Ok(Functions {
                    $($name: unsafe {
                        *lib.get::<$ty>(concat!(stringify!($name), "\0").as_bytes()).map_err(|_| {
                            ImportError::MissingSymbol { path: path.to_path_buf(), symbol: stringify!($name) }
                        })?
                    },)*
                })
            }
        }
    };
}

type Vr = *const fmi2ValueReference;

function_table! {
    fmi2GetTypesPlatform: unsafe extern "C" fn() -> fmi2String,
    fmi2GetVersion: unsafe extern "C" fn() -> fmi2String,
    fmi2SetDebugLogging: unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status,
    fmi2Instantiate: unsafe extern "C" fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component,
    fmi2FreeInstance: unsafe extern "C" fn(fmi2Component),
    fmi2SetupExperiment: unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    fmi2EnterInitializationMode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    fmi2ExitInitializationMode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    fmi2Terminate: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    fmi2Reset: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    fmi2GetReal: unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Real) -> fmi2Status,
    fmi2GetInteger: unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Integer) -> fmi2Status,
    fmi2GetBoolean: unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2Boolean) -> fmi2Status,
    fmi2GetString: unsafe extern "C" fn(fmi2Component, Vr, usize, *mut fmi2String) -> fmi2Status,
    fmi2SetReal: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Real) -> fmi2Status,
    fmi2SetInteger: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Integer) -> fmi2Status,
    fmi2SetBoolean: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Boolean) -> fmi2Status,
    fmi2SetString: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2String) -> fmi2Status,
    fmi2GetFMUstate: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    fmi2SetFMUstate: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status,
    fmi2FreeFMUstate: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status,
    fmi2SerializedFMUstateSize: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status,
    fmi2SerializeFMUstate: unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status,
    fmi2DeSerializeFMUstate: unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status,
    fmi2GetDirectionalDerivative: unsafe extern "C" fn(fmi2Component, Vr, usize, Vr, usize, *const fmi2Real, *mut fmi2Real) -> fmi2Status,
    fmi2SetRealInputDerivatives: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status,
    fmi2GetRealOutputDerivatives: unsafe extern "C" fn(fmi2Component, Vr, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2Status,
    fmi2DoStep: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
    fmi2CancelStep: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    fmi2GetStatus: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status,
    fmi2GetRealStatus: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status,
    fmi2GetIntegerStatus: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status,
    fmi2GetBooleanStatus: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status,
    fmi2GetStringStatus: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status,
}

/// A loaded FMU binary. The function pointers stay valid while this value lives.
pub struct Library {
    pub functions: Functions,
    pub path: PathBuf,
    _lib: libloading::Library,
}

impl Library {
    /// Loads a shared library and resolves every FMI 2.0 Co-Simulation function.
    ///
    /// # Safety
    /// Loading runs the library's initialisers; the binary must be an FMI 2.0 FMU.
    pub unsafe fn load(path: &Path) -> Result<Library, ImportError> {
        let lib =
            unsafe { libloading::Library::new(path) }.map_err(|source| ImportError::Load {
                path: path.to_path_buf(),
                source,
            })?;
        let functions = unsafe { Functions::load(&lib, path) }?;
        Ok(Library {
            functions,
            path: path.to_path_buf(),
            _lib: lib,
        })
    }
}
