//! # dem — the single-crosstie ballast DEM unit (modelIdentifier "dem"; the engine is the `dem-engine` crate)
//!
//! The seed paper's "Single-Crosstie DEM Simulation Model" (Figures 2 and 3) as an FMI 2.0
//! Co-Simulation FMU (modelIdentifier `dem`) that replaces the mass blocks of one crosstie.
//!
//! Physics (no FMI): [`gradation`] (AREMA No. 24 sizes), [`shapes`] (polyhedra and their
//! angularity index), [`assembly`] (box, preparation, subgrade option, checks, file), [`sim`]
//! (loads in, crosstie motion out, rollback), [`probes`] (particle accelerations, contact fabric,
//! VTK), [`conditioning`] (load cycles before use), [`calibration`] (support stiffness vs contact
//! stiffness), [`response`] (a box's response to the pulse). FMI glue: [`fmi`](mod@fmi).
//! The DEM engine itself is the `dem-engine` crate.

pub mod assembly;
pub mod calibration;
pub mod conditioning;
pub mod fmi;
pub mod gradation;
pub mod probes;
pub mod response;
pub mod shapes;
pub mod sim;

pub use fmi::DemUnit;
