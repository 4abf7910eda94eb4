//! The co-simulation master of the track co-simulation toolkit: an FMI 2.0 Co-Simulation
//! importer for any FMU ([`fmu`]), human-written TOML scenes ([`scene`]), and explicit or
//! iterative Jacobi / Gauss–Seidel coupling ([`run`]) with rollback, convergence measures
//! ([`convergence`]) and relaxation / acceleration ([`acceleration`]: constant, Aitken, IQN-ILS).
//!
//! ```no_run
//! let scene = master::scene::Scene::load(std::path::Path::new("scenes/track-pad-lumped.toml"))?;
//! let system = master::system::System::build(scene)?;
//! let mut run = master::run::Master::new(system, Default::default())?;
//! let summary = run.run()?;
//! println!("{summary}");
//! # Ok::<(), master::error::MasterError>(())
//! ```

#![warn(missing_docs)]

pub mod acceleration;
pub mod convergence;
pub mod error;
pub mod fmu;
pub mod output;
pub mod predictor;
pub mod run;
pub mod scene;
pub mod system;

pub use error::MasterError;

/// Parses, builds and runs a scene file in one call.
pub fn run_scene(
    path: &std::path::Path,
    options: run::RunOptions,
) -> Result<run::Summary, MasterError> {
    let scene = scene::Scene::load(path)?;
    let system = system::System::build(scene)?;
    run::Master::new(system, options)?.run()
}
