//! The settings of a preparation ([`PrepSpec`]), the stone library it draws its shapes from
//! ([`StoneLibrary`]) and the particle count they lead to.

use super::Geometry;
use crate::gradation::{mean_cube, Gradation};
use dem_engine::ContactParams;
use serde::{Deserialize, Serialize};

/// The shape library a preparation draws its stones from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum StoneLibrary {
    /// Hulls of 4–8 points on an ellipsoid or 5–8 plane cuts of it, matched on the outline AI at
    /// `SEED_TO_CONVEX` × the seed's classes and scaled to unit intermediate extent
    /// ([`crate::shapes::generate_library`]). The presets' library, and the only one of
    /// assembly formats 1 to 3.
    #[default]
    Hull,
    /// Crushed stones: ellipsoids cut by 10–30 fracture planes, matched on the angle-change AI
    /// at `CRUSHED_AI_SCALE` × the seed's classes and scaled to unit sieve passing size
    /// ([`crate::shapes::crushed::generate_crushed_library`], `docs/stones.md`).
    Crushed,
}

impl StoneLibrary {
    /// The name used on the command line and in reports: `hull` or `crushed`.
    pub fn name(self) -> &'static str {
        match self {
            StoneLibrary::Hull => "hull",
            StoneLibrary::Crushed => "crushed",
        }
    }

    /// Mean volume of a library stone at unit size (m³ per m³ of size cubed), assumed before the
    /// library is generated ([`estimated_count`]; the preparation itself uses the generated
    /// library's mean). Hull: 0.30. Crushed: 0.624, the mean V/d³ of the library of seed 1 with
    /// 20 stones per class in `docs/stones.md` (`ballast stones --seed 1`).
    pub fn assumed_mean_volume(self) -> f64 {
        match self {
            StoneLibrary::Hull => 0.30,
            StoneLibrary::Crushed => 0.624,
        }
    }
}

impl std::fmt::Display for StoneLibrary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Settings of the preparation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrepSpec {
    /// Geometry.
    pub geometry: Geometry,
    /// Random seed (shapes, sizes, placement).
    pub seed: u64,
    /// Factor on all particle sizes (1 = AREMA No. 24); > 1 gives fewer particles for quick runs.
    pub size_scale: f64,
    /// Library shapes per class.
    pub shapes_per_class: usize,
    /// The library the shapes are drawn from.
    pub stones: StoneLibrary,
    /// Particle density (kg/m³): 2650 (granite, parameters.md §5).
    pub density: f64,
    /// Contact law of the dynamic phase (k_n, k_s = k_n/2, μ, ζ).
    pub contact: ContactParams,
    /// Friction coefficient during deposition (low friction densifies: the compaction method).
    pub deposition_friction: f64,
    /// Contact damping ratio during preparation (−).
    pub preparation_damping: f64,
    /// Cundall local damping while settling (−).
    pub local_damping: f64,
    /// Porosity assumed to size the particle count (−).
    pub target_porosity: f64,
    /// Extra particles for shoulder trimming (fraction of the estimate).
    pub overfill: f64,
    /// Height of the loose column placed per deposition lift (m).
    pub lift_height: f64,
    /// Downward launch speed of a lift (m/s).
    pub launch_speed: f64,
    /// Seating load on the crosstie, total (N), applied while seating and removed before the
    /// final settling.
    pub seating_load: f64,
    /// Settled when the kinetic energy per particle is below this (J) …
    pub kinetic_energy_per_particle: f64,
    /// … and Σ|unbalanced force| / Σ|contact force| over the particles is below this (−).
    pub unbalanced_ratio: f64,
    /// Longest settling phase (s of simulated time).
    pub max_settle_time: f64,
    /// Time step as a fraction of the engine's critical step (≤ its safety factor 0.5).
    pub time_step_fraction: f64,
}

/// Most particles a preparation takes, 100 × the seed model's: a larger count comes from a
/// mistaken size scale or particle count, not from a model that could be prepared.
pub const MAX_PARTICLES: usize = 1_000_000;

impl PrepSpec {
    /// The settings in which this spec (a checkpoint's) differs from `asked`, one entry each
    /// with both values, named by the `ballast prepare` flags that set them.
    pub(super) fn differences(&self, asked: &PrepSpec) -> Vec<String> {
        let text = |v: &dyn std::fmt::Display| v.to_string();
        let plan = |g: &Geometry| format!("{} m × {} m", g.box_length, g.box_width);
        let named = [
            ("--stones", text(&self.stones), text(&asked.stones)),
            ("--seed", text(&self.seed), text(&asked.seed)),
            (
                "--size-scale (or --particles)",
                text(&self.size_scale),
                text(&asked.size_scale),
            ),
            (
                "--lift-height (m)",
                text(&self.lift_height),
                text(&asked.lift_height),
            ),
            (
                "--deposition-friction",
                text(&self.deposition_friction),
                text(&asked.deposition_friction),
            ),
        ];
        let mut out: Vec<String> = named
            .iter()
            .filter(|(_, held, want)| held != want)
            .map(|(name, held, want)| format!("{name}: {held} in the checkpoint, {want} asked"))
            .collect();
        if self.geometry != asked.geometry {
            out.push(format!(
                "--preset: box {} in the checkpoint, {} asked",
                plan(&self.geometry),
                plan(&asked.geometry)
            ));
        }
        let same_named = PrepSpec {
            stones: asked.stones,
            seed: asked.seed,
            size_scale: asked.size_scale,
            lift_height: asked.lift_height,
            deposition_friction: asked.deposition_friction,
            geometry: asked.geometry,
            ..self.clone()
        };
        if same_named != *asked || out.is_empty() {
            out.push("other settings differ".into());
        }
        out
    }

    /// The seed paper's assembly (≥ 10,000 particles) with the given seed.
    pub fn seed_model(seed: u64) -> Self {
        PrepSpec {
            geometry: Geometry::seed(),
            seed,
            size_scale: 1.0,
            shapes_per_class: 20,
            stones: StoneLibrary::Hull,
            density: 2650.0,
            contact: ContactParams::ballast(),
            deposition_friction: 0.1,
            preparation_damping: 0.3,
            local_damping: 0.7,
            target_porosity: 0.42,
            overfill: 0.12,
            lift_height: 0.3,
            launch_speed: 1.5,
            seating_load: 40_000.0,
            kinetic_energy_per_particle: 1e-6,
            unbalanced_ratio: 0.02,
            max_settle_time: 1.0,
            time_step_fraction: 0.45,
        }
    }

    /// A small assembly (a few hundred particles, seconds to prepare) for tests.
    pub fn small(seed: u64) -> Self {
        PrepSpec {
            geometry: Geometry::small(),
            size_scale: 1.6,
            shapes_per_class: 4,
            seating_load: 2_000.0,
            lift_height: 0.15,
            max_settle_time: 0.3,
            ..PrepSpec::seed_model(seed)
        }
    }

    /// The size study's slice of the seed box ([`Geometry::slice`]): crushed stones at true
    /// AREMA No. 24 sizes, poured and compacted without friction as the shipped box, seated
    /// under the seed's load times the slice's load share.
    pub fn slice(seed: u64) -> Self {
        let geometry = Geometry::slice();
        PrepSpec {
            geometry,
            stones: StoneLibrary::Crushed,
            deposition_friction: 0.0,
            seating_load: 40_000.0 * geometry.load_share(),
            max_settle_time: 0.5,
            ..PrepSpec::seed_model(seed)
        }
    }
}

/// Particle count the preparation of `spec` will generate (before trimming), from the bulk volume,
/// the assumed porosity, the gradation and the chosen library's assumed mean stone volume
/// ([`StoneLibrary::assumed_mean_volume`]; the preparation itself uses the generated library's
/// mean).
pub fn estimated_count(spec: &PrepSpec) -> usize {
    let mean_volume = mean_cube(&Gradation::arema24())
        * spec.size_scale.powi(3)
        * spec.stones.assumed_mean_volume();
    let solid = spec.geometry.bulk_volume() * (1.0 - spec.target_porosity);
    ((solid / mean_volume) * (1.0 + spec.overfill)).ceil() as usize
}

/// [`PrepSpec`] as assembly formats 1 to 3 store it: the same fields in the same order without
/// `stones`, which is [`StoneLibrary::Hull`] for all of them.
#[derive(Clone, Serialize, Deserialize)]
pub(super) struct HullSpec {
    geometry: Geometry,
    seed: u64,
    size_scale: f64,
    shapes_per_class: usize,
    density: f64,
    contact: ContactParams,
    deposition_friction: f64,
    preparation_damping: f64,
    local_damping: f64,
    target_porosity: f64,
    overfill: f64,
    lift_height: f64,
    launch_speed: f64,
    seating_load: f64,
    kinetic_energy_per_particle: f64,
    unbalanced_ratio: f64,
    max_settle_time: f64,
    time_step_fraction: f64,
}

impl HullSpec {
    /// The stored form of `spec`; `None` unless it draws from the hull library.
    pub(super) fn of(spec: &PrepSpec) -> Option<HullSpec> {
        if spec.stones != StoneLibrary::Hull {
            return None;
        }
        Some(HullSpec {
            geometry: spec.geometry,
            seed: spec.seed,
            size_scale: spec.size_scale,
            shapes_per_class: spec.shapes_per_class,
            density: spec.density,
            contact: spec.contact,
            deposition_friction: spec.deposition_friction,
            preparation_damping: spec.preparation_damping,
            local_damping: spec.local_damping,
            target_porosity: spec.target_porosity,
            overfill: spec.overfill,
            lift_height: spec.lift_height,
            launch_speed: spec.launch_speed,
            seating_load: spec.seating_load,
            kinetic_energy_per_particle: spec.kinetic_energy_per_particle,
            unbalanced_ratio: spec.unbalanced_ratio,
            max_settle_time: spec.max_settle_time,
            time_step_fraction: spec.time_step_fraction,
        })
    }
}

impl From<HullSpec> for PrepSpec {
    fn from(s: HullSpec) -> PrepSpec {
        PrepSpec {
            geometry: s.geometry,
            seed: s.seed,
            size_scale: s.size_scale,
            shapes_per_class: s.shapes_per_class,
            stones: StoneLibrary::Hull,
            density: s.density,
            contact: s.contact,
            deposition_friction: s.deposition_friction,
            preparation_damping: s.preparation_damping,
            local_damping: s.local_damping,
            target_porosity: s.target_porosity,
            overfill: s.overfill,
            lift_height: s.lift_height,
            launch_speed: s.launch_speed,
            seating_load: s.seating_load,
            kinetic_energy_per_particle: s.kinetic_energy_per_particle,
            unbalanced_ratio: s.unbalanced_ratio,
            max_settle_time: s.max_settle_time,
            time_step_fraction: s.time_step_fraction,
        }
    }
}
