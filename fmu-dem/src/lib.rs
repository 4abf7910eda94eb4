//! Single-crosstie ballast DEM unit (seed paper, "Single-Crosstie DEM Simulation Model").
pub mod gradation;
pub mod shapes;
