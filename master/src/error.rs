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
    Fmu(Box<FmuError>),
    /// An FMU call failed during the time loop.
    #[error(
        "at t = {time} s (macro step {step}, iteration {iteration}): {source}\nwhat to do: {}",
        step_hint(source)
    )]
    Step {
        /// Simulated time at the start of the macro step, s.
        time: f64,
        /// Macro step number (1-based).
        step: u64,
        /// Iteration within the step (1-based).
        iteration: usize,
        /// The failing call.
        source: Box<FmuError>,
    },
    /// The coupling failed: no convergence, or a non-finite exchanged value.
    #[error(transparent)]
    Coupling(Box<CouplingFailure>),
    /// Output or checkpoint files.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

impl From<FmuError> for MasterError {
    fn from(e: FmuError) -> Self {
        MasterError::Fmu(Box::new(e))
    }
}

/// What a user can do about a failing FMU call, by its status.
fn step_hint(source: &FmuError) -> &'static str {
    use fmi::types::Status;
    match source {
        FmuError::Call {
            status: Status::Discard,
            ..
        } => {
            "the unit refused this step (its message above says why); a smaller macro step or \
              coupling.max_halvings = n may get past it; if the coupling is unstable at this step \
              (docs/stability.md) use an iterative scheme or a smaller step"
        }
        FmuError::Call { .. } => {
            "the unit itself failed (its message above says why): check its parameters and the \
             inputs it received; the master cannot retry an fmi2Error or fmi2Fatal"
        }
        _ => "the call is not supported by this unit; change the scene (scheme, hold, records)",
    }
}

impl MasterError {
    pub(crate) fn io(path: &std::path::Path, e: impl std::fmt::Display) -> MasterError {
        MasterError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Where and why the coupling failed (the payload of [`MasterError::Coupling`]).
#[derive(Debug, thiserror::Error)]
#[error(
    "coupling failed at t = {time} s (macro step {step}, step size {h} s, iteration {iteration}): \
         {reason}; unit '{unit}', variable '{variable}'\nwhat to do: {hint}\nresidual history of this step \
         (iteration: max |x~ - x| over the tear variables, worst measure ratio):\n{history}"
)]
pub struct CouplingFailure {
    /// Simulated time at the start of the macro step, s.
    pub time: f64,
    /// Macro step number (1-based).
    pub step: u64,
    /// Step size tried, s.
    pub h: f64,
    /// Iterations done.
    pub iteration: usize,
    /// What went wrong.
    pub reason: String,
    /// Instance involved.
    pub unit: String,
    /// Variable involved.
    pub variable: String,
    /// What a user can do about it.
    pub hint: String,
    /// One line per iteration.
    pub history: String,
}
