//! The master's error type: every variant names the file, unit, variable and simulated time
//! involved.

use crate::fmu::FmuError;
use crate::scene::SceneError;
use std::path::PathBuf;

/// Why a run could not start or had to stop.
#[derive(Debug, thiserror::Error)]
pub enum MasterError {
    /// The scene file is wrong.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An FMU could not be imported, or a call failed outside the time loop.
    #[error(transparent)]
    Fmu(#[from] FmuError),
    /// An FMU call failed during the time loop.
    #[error("at t = {time} s (macro step {step}, iteration {iteration}): {source}")]
    Step {
        /// Simulated time at the start of the macro step, s.
        time: f64,
        /// Macro step number (1-based).
        step: u64,
        /// Iteration within the step (1-based).
        iteration: usize,
        /// The failing call.
        source: FmuError,
    },
    /// The coupling failed: no convergence, or a non-finite exchanged value.
    #[error(
        "coupling failed at t = {time} s (macro step {step}, step size {h} s, iteration {iteration}): \
         {reason}; unit '{unit}', variable '{variable}'\nresidual history of this step \
         (iteration: max |x~ - x| over the tear variables, worst measure ratio):\n{history}"
    )]
    Coupling {
        /// Simulated time at the start of the macro step, s.
        time: f64,
        /// Macro step number (1-based).
        step: u64,
        /// Step size tried, s.
        h: f64,
        /// Iterations done.
        iteration: usize,
        /// What went wrong.
        reason: String,
        /// Instance involved.
        unit: String,
        /// Variable involved.
        variable: String,
        /// One line per iteration.
        history: String,
    },
    /// Output or checkpoint files.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl MasterError {
    pub(crate) fn io(path: &std::path::Path, e: impl std::fmt::Display) -> MasterError {
        MasterError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}
