//! The box: its dimensions, the target ballast surface (crib and shoulders), the crosstie's
//! shape and the box walls.

use dem_engine::{ConvexPolyhedron, DemError, Vec3, Wall};
use serde::{Deserialize, Serialize};

/// Box, shoulder and crosstie dimensions (m) and the crosstie mass (kg).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    /// Box length along the crosstie (m). Seed: 5.4.
    pub box_length: f64,
    /// Box width along the track, between the rigid frictional walls (m). Seed: 0.6.
    pub box_width: f64,
    /// Ballast depth below the crosstie (m). Seed: 0.305.
    pub depth_below_tie: f64,
    /// Ballast depth in the crib and on the shoulder crest (m). Seed: 0.4.
    pub crib_depth: f64,
    /// Shoulder slope, horizontal per vertical (−). Seed: 1:1.75.
    pub shoulder_slope: f64,
    /// Crosstie length (m). Seed: 2.6.
    pub tie_length: f64,
    /// Crosstie width (m). Seed: 0.29.
    pub tie_width: f64,
    /// Crosstie height (m). Seed: 0.2.
    pub tie_height: f64,
    /// Crosstie mass (kg): 300 kg, middle of the 270–360 kg of a US concrete tie
    /// (parameters.md §3, "typical, unverified").
    pub tie_mass: f64,
    /// Rail-seat distance from the crosstie centre (m): 0.75 (half of the 1.5 m between rail
    /// centres of standard gauge 1435 mm + 65 mm head width).
    pub rail_seat: f64,
}

impl Geometry {
    /// The seed paper's model (Figure 2a).
    pub fn seed() -> Self {
        Geometry {
            box_length: 5.4,
            box_width: 0.6,
            depth_below_tie: 0.305,
            crib_depth: 0.4,
            shoulder_slope: 1.75,
            tie_length: 2.6,
            tie_width: 0.29,
            tie_height: 0.2,
            tie_mass: 300.0,
            rail_seat: 0.75,
        }
    }

    /// A small box for tests and quick runs: same depths ratio, 1.2 m × 0.3 m, a 0.5 m tie stub of
    /// proportional mass, rail seats at ±0.15 m.
    pub fn small() -> Self {
        Geometry {
            box_length: 1.2,
            box_width: 0.3,
            depth_below_tie: 0.12,
            crib_depth: 0.16,
            shoulder_slope: 1.75,
            tie_length: 0.5,
            tie_width: 0.145,
            tie_height: 0.1,
            tie_mass: 300.0 * 0.5 * 0.145 * 0.1 / (2.6 * 0.29 * 0.2),
            rail_seat: 0.15,
        }
    }

    /// A 1.0 m slice of the seed box across one rail seat, for the size study: the seed's depths,
    /// crib level and width along the track, cut by rigid walls 0.1 m beyond the ends of a 0.8 m
    /// tie stub of proportional mass; the crib level runs to the walls (no shoulder).
    pub fn slice() -> Self {
        let seed = Geometry::seed();
        Geometry {
            box_length: 1.0,
            shoulder_slope: 1e-3,
            tie_length: 0.8,
            tie_mass: seed.tie_mass * 0.8 / seed.tie_length,
            rail_seat: 0.2,
            ..seed
        }
    }

    /// Share of a full crosstie's rail-seat force this box carries: its tie's footprint over the
    /// seed tie's (2.6 × 0.29 m), 1 for the seed geometry. A stub box loaded with this share
    /// sees a full tie's bearing pressure; the DEM unit scales its seat input by it and its
    /// force outputs back by 1 / share.
    pub fn load_share(&self) -> f64 {
        let seed = Geometry::seed();
        (self.tie_length * self.tie_width) / (seed.tie_length * seed.tie_width)
    }

    /// Crest half-width |x| where the shoulder slope starts (m).
    pub fn crest(&self) -> f64 {
        0.5 * self.box_length - self.crib_depth * self.shoulder_slope
    }

    /// Height of the target ballast surface at x (m), ignoring the tie.
    pub fn surface(&self, x: f64) -> f64 {
        let c = self.crest();
        if x.abs() <= c {
            self.crib_depth
        } else {
            (self.crib_depth - (x.abs() - c) / self.shoulder_slope).max(0.0)
        }
    }

    /// Bulk volume of the ballast (m³): trapezoid section × width, minus the embedded tie.
    pub fn bulk_volume(&self) -> f64 {
        let top = 2.0 * self.crest();
        let section = 0.5 * (top + self.box_length) * self.crib_depth;
        let embedded =
            (self.crib_depth - self.depth_below_tie).max(0.0) * self.tie_length * self.tie_width;
        section * self.box_width - embedded
    }

    /// Refuses inconsistent dimensions with a message naming the quantity.
    pub fn validate(&self) -> Result<(), String> {
        let pos = [
            ("box_length", self.box_length),
            ("box_width", self.box_width),
            ("depth_below_tie", self.depth_below_tie),
            ("crib_depth", self.crib_depth),
            ("shoulder_slope", self.shoulder_slope),
            ("tie_length", self.tie_length),
            ("tie_width", self.tie_width),
            ("tie_height", self.tie_height),
            ("tie_mass", self.tie_mass),
        ];
        for (n, v) in pos {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("geometry: {n} = {v} must be finite and > 0"));
            }
        }
        if self.crest() < 0.5 * self.tie_length {
            return Err(format!(
                "geometry: shoulder crest |x| = {:.3} m lies inside the tie (half length {:.3} m)",
                self.crest(),
                0.5 * self.tie_length
            ));
        }
        if self.tie_width > self.box_width {
            return Err("geometry: tie_width exceeds box_width".into());
        }
        Ok(())
    }
}

/// The crosstie shape (cuboid) for a geometry.
pub(super) fn tie_shape(g: &Geometry) -> Result<ConvexPolyhedron, DemError> {
    ConvexPolyhedron::cuboid(Vec3::new(
        0.5 * g.tie_length,
        0.5 * g.tie_width,
        0.5 * g.tie_height,
    ))
}

/// Walls of the box: base (z = 0), ends (x = ±L/2), faces (y = ±W/2), all frictional.
pub(super) fn box_walls(g: &Geometry) -> Vec<Wall> {
    let (hl, hw) = (0.5 * g.box_length, 0.5 * g.box_width);
    vec![
        Wall::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0)),
        Wall::new(Vec3::new(-hl, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)),
        Wall::new(Vec3::new(hl, 0.0, 0.0), Vec3::new(-1.0, 0.0, 0.0)),
        Wall::new(Vec3::new(0.0, -hw, 0.0), Vec3::new(0.0, 1.0, 0.0)),
        Wall::new(Vec3::new(0.0, hw, 0.0), Vec3::new(0.0, -1.0, 0.0)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_slice_is_the_seed_box_across_one_rail_seat() {
        let (s, seed) = (Geometry::slice(), Geometry::seed());
        assert_eq!(s.validate(), Ok(()));
        for (a, b) in [
            (s.box_width, seed.box_width),
            (s.depth_below_tie, seed.depth_below_tie),
            (s.crib_depth, seed.crib_depth),
            (s.tie_width, seed.tie_width),
            (s.tie_height, seed.tie_height),
        ] {
            assert_eq!(a, b);
        }
        // the tie stub's share of the seed tie's footprint and mass: 0.8 / 2.6
        assert!((s.load_share() - 0.8 / 2.6).abs() < 1e-15);
        assert!((s.tie_mass - 300.0 * 0.8 / 2.6).abs() < 1e-12);
        // the crib level runs to within 0.4 mm of the cut walls: no shoulder
        assert_eq!(s.surface(0.499), s.crib_depth);
        assert!(0.5 * s.box_length - s.crest() < 4e-4 + 1e-12);
    }
}
