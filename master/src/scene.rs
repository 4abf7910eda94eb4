//! The scene file (TOML, written by people): units, connections, experiment, coupling, output.
//!
//! Unknown keys are refused (`deny_unknown_fields`); every error names the file, line and key.
//! Semantic checks against the FMUs (variable names, causalities, types) live in
//! [`crate::system`], which reports them with the same file/line positions through [`Pos`].

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// A scene error: file, line, and what is wrong.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file cannot be read.
    #[error("scene {path}: cannot read: {source}")]
    Read {
        /// Scene path.
        path: PathBuf,
        /// I/O error.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key, a missing key or a wrong value type.
    #[error("scene {path}:{line}: {message}")]
    Parse {
        /// Scene path.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// toml's message (names the key).
        message: String,
    },
    /// A value that parses but makes no sense (unknown variable, bad connection, ...).
    #[error("scene {path}:{line}: {message}")]
    Invalid {
        /// Scene path.
        path: PathBuf,
        /// 1-based line (0 when unknown).
        line: usize,
        /// What is wrong, naming the key and both ends of a connection.
        message: String,
    },
}

/// The parsed scene.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// `[experiment]`: start, stop, macro step.
    pub experiment: Experiment,
    /// `[coupling]`: scheme, tolerances, relaxation.
    #[serde(default)]
    pub coupling: Coupling,
    /// `[[unit]]`: the FMU instances.
    #[serde(rename = "unit")]
    pub units: Vec<Unit>,
    /// `[[connection]]`: one output to one or more inputs.
    #[serde(rename = "connection", default)]
    pub connections: Vec<Connection>,
    /// `[output]`: recorded variables and paths.
    #[serde(default)]
    pub output: Output,
    /// Where the scene was read from (not in the file).
    #[serde(skip)]
    pub path: PathBuf,
    /// The scene text, for line numbers (not in the file).
    #[serde(skip)]
    pub text: String,
    /// Output folder set by the caller (the CLI's `--out`), in place of `[output] dir`.
    #[serde(skip)]
    pub out_override: Option<PathBuf>,
}

/// `[experiment]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Experiment {
    /// Start time, s.
    #[serde(default)]
    pub start: f64,
    /// Stop time, s.
    pub stop: f64,
    /// Macro (communication) step, s.
    pub step: f64,
}

/// `[[unit]]`: one FMU instance.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unit {
    /// Instance name, unique in the scene.
    pub name: Spanned<String>,
    /// Path of the `.fmu`; relative paths are relative to the scene file; a leading
    /// `{fmu_dir}` is replaced by `$TRACK_COSIM_FMU_DIR` (default `<scene dir>/../target/fmu`).
    pub fmu: Spanned<String>,
    /// Parameter (or start) values by variable name. In a string value, `{out_dir}` stands for
    /// the run's output folder ([`Scene::out_dir`]), so a unit's own files land beside the CSV.
    #[serde(default)]
    pub parameters: BTreeMap<Spanned<String>, Spanned<toml::Value>>,
    /// Treat as a direct-feedthrough unit evaluated after the stepped units (default: from
    /// ModelStructure, true when every output depends directly on inputs).
    #[serde(default)]
    pub feedthrough: Option<bool>,
}

/// `[[connection]]`: `from = "unit.output"`, `to = "unit.input"` or a list of them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Connection {
    /// The source, `instance.variable` (an output).
    pub from: Spanned<String>,
    /// The destinations, `instance.variable` (inputs).
    pub to: Spanned<OneOrMany>,
}

/// One string or a list of strings.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum OneOrMany {
    /// A single destination.
    One(String),
    /// Several destinations.
    Many(Vec<String>),
}

impl Connection {
    /// The destinations, each with the span of the `to` value.
    pub fn destinations(&self) -> Vec<Spanned<String>> {
        let span = self.to.span();
        match self.to.get_ref() {
            OneOrMany::One(s) => vec![Spanned::new(span, s.clone())],
            OneOrMany::Many(v) => v
                .iter()
                .map(|s| Spanned::new(span.clone(), s.clone()))
                .collect(),
        }
    }
}

/// The sweep order of a coupling scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SchemeKind {
    /// All units step from the same iterate (concurrently).
    #[default]
    Jacobi,
    /// Units step one after another, each using the outputs of those before it.
    GaussSeidel,
}

/// How an input is held over a macro step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Hold {
    /// Constant over the step.
    #[default]
    Zero,
    /// Linear over the step through `fmi2SetRealInputDerivatives` where the unit can interpolate.
    First,
}

/// The first iterate (or the explicit guess) of the end-of-step inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Predictor {
    /// The value at the start of the step.
    #[default]
    Previous,
    /// Linear extrapolation through the last two step ends.
    Linear,
    /// Quadratic extrapolation through the last three step ends.
    Quadratic,
}

/// `[coupling]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// `"jacobi"` or `"gauss-seidel"`.
    #[serde(default)]
    pub scheme: SchemeKind,
    /// Iterate each macro step to convergence (strong coupling, needs FMU state get/set).
    #[serde(default)]
    pub iterative: bool,
    /// Unit order of the sweeps (default: from the dependency graph — repeatedly the unit with
    /// the fewest inputs fed by units not yet placed, scene order on ties).
    #[serde(default)]
    pub order: Option<Vec<Spanned<String>>>,
    /// Step the units of a Jacobi sweep concurrently (rayon; results are bit-identical to
    /// serial). Absent: decided after 10 macro steps, concurrent when at least two stepped
    /// units take more than 20 µs per doStep (thread hand-off costs a few µs).
    #[serde(default)]
    pub parallel: Option<bool>,
    /// Input hold.
    #[serde(default)]
    pub hold: Hold,
    /// First iterate.
    #[serde(default)]
    pub predictor: Predictor,
    /// Fewest iterations per macro step.
    #[serde(default = "one")]
    pub min_iterations: usize,
    /// Most iterations per macro step; reaching it without convergence stops the run.
    #[serde(default = "fifty")]
    pub max_iterations: usize,
    /// Relaxation / acceleration of the iterates.
    #[serde(default)]
    pub acceleration: AccelerationConfig,
    /// Convergence measures on the tear variables.
    #[serde(default, rename = "tolerance")]
    pub tolerances: Vec<Tolerance>,
    /// On failure to converge, a non-finite value or `fmi2Discard`, halve the macro step and retry, at most
    /// this many times in a row (0: stop at once).
    #[serde(default)]
    pub max_halvings: u32,
    /// Divergence guard: the run stops (like a non-finite value) as soon as a connected output
    /// or a recorded value exceeds this magnitude, in the variable's SI unit. The default 1e12 is
    /// far outside any physics of these scenes (m, m/s, m/s², N); an unstable coupling grows
    /// past it within a few macro steps instead of writing 1e40 to the CSV. `inf` turns it off.
    #[serde(default = "divergence_bound")]
    pub divergence_bound: f64,
    /// Tighter bounds on single variables (`[[coupling.bound]]`).
    #[serde(default, rename = "bound")]
    pub bounds: Vec<Bound>,
}

/// `[[coupling.bound]]`: a divergence bound on one connected output or recorded variable.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    /// `instance.variable` (a connected output or a recorded variable).
    pub variable: Spanned<String>,
    /// The run stops when |value| > max_abs (the variable's unit).
    pub max_abs: f64,
}

/// Default of [`Coupling::divergence_bound`].
pub const DIVERGENCE_BOUND: f64 = 1e12;

fn divergence_bound() -> f64 {
    DIVERGENCE_BOUND
}

fn one() -> usize {
    1
}
fn fifty() -> usize {
    50
}

impl Default for Coupling {
    fn default() -> Self {
        Coupling {
            scheme: SchemeKind::Jacobi,
            iterative: false,
            order: None,
            parallel: None,
            hold: Hold::Zero,
            predictor: Predictor::Previous,
            min_iterations: 1,
            max_iterations: 50,
            acceleration: AccelerationConfig::default(),
            tolerances: Vec::new(),
            max_halvings: 0,
            divergence_bound: DIVERGENCE_BOUND,
            bounds: Vec::new(),
        }
    }
}

/// `[coupling.acceleration]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, tag = "method", rename_all = "kebab-case")]
pub enum AccelerationConfig {
    /// x ← x + ω (x̃ − x).
    Constant {
        /// Relaxation factor ω (the seed paper: 0.35).
        omega: f64,
    },
    /// Aitken's dynamic relaxation.
    Aitken {
        /// ω of the first iteration of each macro step.
        #[serde(default = "half")]
        initial_omega: f64,
    },
    /// Interface quasi-Newton, inverse least squares.
    IqnIls {
        /// ω of the first iteration when no columns are known yet.
        #[serde(default = "half")]
        initial_omega: f64,
        /// Macro steps whose columns are reused.
        #[serde(default = "eight")]
        reuse: usize,
        /// QR1 filter: columns with |R_ii| < filter · ‖v_i‖ are dropped.
        #[serde(default = "filter")]
        filter: f64,
    },
}

fn half() -> f64 {
    0.5
}
fn eight() -> usize {
    8
}
fn filter() -> f64 {
    1e-8
}

impl Default for AccelerationConfig {
    fn default() -> Self {
        AccelerationConfig::Constant { omega: 1.0 }
    }
}

/// `[[coupling.tolerance]]`: the measures one tear variable (or `"*"`, every one) must satisfy.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// `instance.input` of a tear variable, or `"*"`.
    pub variable: Spanned<String>,
    /// |x̃ − x| ≤ absolute (in the variable's unit).
    #[serde(default)]
    pub absolute: Option<f64>,
    /// |x̃ − x| ≤ relative · |x̃|.
    #[serde(default)]
    pub relative: Option<f64>,
    /// `"all"`: every given measure must hold; `"any"`: one suffices.
    #[serde(default)]
    pub combine: Combine,
}

/// How the measures of one variable combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// Every measure must hold.
    #[default]
    All,
    /// One measure suffices.
    Any,
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// Output folder, relative to the scene file (the CLI's `--out` overrides it).
    #[serde(default = "out_dir")]
    pub dir: String,
    /// CSV file name in the folder.
    #[serde(default = "csv_name")]
    pub csv: String,
    /// Per-macro-step coupling log in the folder.
    #[serde(default = "log_name")]
    pub coupling_log: String,
    /// Write a coupling-log line every n-th macro step (1: every step; failures, halvings and
    /// checkpoints are always logged).
    #[serde(default = "one")]
    pub log_every: usize,
    /// Recorded variables.
    #[serde(default, rename = "record")]
    pub records: Vec<Record>,
}

fn out_dir() -> String {
    "out".into()
}
fn csv_name() -> String {
    "results.csv".into()
}
fn log_name() -> String {
    "coupling.log".into()
}

impl Default for Output {
    fn default() -> Self {
        Output {
            dir: out_dir(),
            csv: csv_name(),
            coupling_log: log_name(),
            log_every: 1,
            records: Vec::new(),
        }
    }
}

/// `[[output.record]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// `instance.variable`.
    pub variable: Spanned<String>,
    /// Record every n-th macro step (1: every step).
    #[serde(default = "one")]
    pub every: usize,
}

/// A position in the scene text, for messages.
#[derive(Debug, Clone, Copy, Default)]
pub struct Pos(pub usize);

impl Scene {
    /// Reads and parses a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Scene::parse(&text, path)
    }

    /// Parses scene text; `path` is used for messages and relative FMU paths.
    pub fn parse(text: &str, path: &Path) -> Result<Scene, SceneError> {
        let mut scene: Scene = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of(text, s.start)).unwrap_or(0);
            SceneError::Parse {
                path: path.to_path_buf(),
                line,
                message: e.message().to_string(),
            }
        })?;
        scene.path = path.to_path_buf();
        scene.text = text.to_string();
        scene.check_values()?;
        Ok(scene)
    }

    /// The 1-based line of a byte offset.
    pub fn line(&self, offset: usize) -> usize {
        line_of(&self.text, offset)
    }

    /// An [`SceneError::Invalid`] at the line of `span`.
    pub fn invalid(&self, span: std::ops::Range<usize>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            path: self.path.clone(),
            line: self.line(span.start),
            message: message.into(),
        }
    }

    /// An [`SceneError::Invalid`] at the line of the `[section]` header (0 if absent).
    pub fn invalid_section(&self, section: &str, message: impl Into<String>) -> SceneError {
        let header = format!("[{section}]");
        let line = self
            .text
            .lines()
            .position(|l| l.trim_start().starts_with(&header))
            .map(|i| i + 1)
            .unwrap_or(0);
        SceneError::Invalid {
            path: self.path.clone(),
            line,
            message: message.into(),
        }
    }

    fn invalid_key(&self, key: &str, message: impl Into<String>) -> SceneError {
        let line = self
            .text
            .lines()
            .position(|l| {
                let l = l.trim_start();
                l.starts_with(key) && l[key.len()..].trim_start().starts_with('=')
            })
            .map(|i| i + 1)
            .unwrap_or(0);
        SceneError::Invalid {
            path: self.path.clone(),
            line,
            message: message.into(),
        }
    }

    fn check_values(&self) -> Result<(), SceneError> {
        let e = &self.experiment;
        if !(e.step.is_finite() && e.step > 0.0) {
            return Err(
                self.invalid_key("step", format!("experiment.step = {} must be > 0", e.step))
            );
        }
        if !(e.stop.is_finite() && e.start.is_finite() && e.stop > e.start) {
            return Err(self.invalid_key(
                "stop",
                format!(
                    "experiment.stop = {} must be after start = {}",
                    e.stop, e.start
                ),
            ));
        }
        let c = &self.coupling;
        if c.max_iterations == 0 || c.min_iterations > c.max_iterations {
            return Err(self.invalid_key(
                "max_iterations",
                format!(
                    "coupling: need 1 <= min_iterations ({}) <= max_iterations ({})",
                    c.min_iterations, c.max_iterations
                ),
            ));
        }
        match c.acceleration {
            AccelerationConfig::Constant { omega }
            | AccelerationConfig::Aitken {
                initial_omega: omega,
            }
            | AccelerationConfig::IqnIls {
                initial_omega: omega,
                ..
            } => {
                if !(omega.is_finite() && omega > 0.0 && omega <= 2.0) {
                    return Err(self.invalid_key(
                        "omega",
                        format!(
                            "coupling.acceleration: relaxation factor {omega} must be in (0, 2]"
                        ),
                    ));
                }
            }
        }
        for t in &self.coupling.tolerances {
            if t.absolute.is_none() && t.relative.is_none() {
                return Err(self.invalid(
                    t.variable.span(),
                    format!(
                        "coupling.tolerance for '{}' gives neither `absolute` nor `relative`",
                        t.variable.get_ref()
                    ),
                ));
            }
        }
        if c.divergence_bound.is_nan() || c.divergence_bound <= 0.0 {
            return Err(self.invalid_key(
                "divergence_bound",
                format!(
                    "coupling.divergence_bound = {} must be > 0 (inf turns the guard off)",
                    c.divergence_bound
                ),
            ));
        }
        for b in &c.bounds {
            if b.max_abs.is_nan() || b.max_abs <= 0.0 {
                return Err(self.invalid(
                    b.variable.span(),
                    format!(
                        "coupling.bound '{}': max_abs = {} must be > 0",
                        b.variable.get_ref(),
                        b.max_abs
                    ),
                ));
            }
        }
        if self.output.log_every == 0 {
            return Err(self.invalid_key("log_every", "output.log_every must be >= 1"));
        }
        for r in &self.output.records {
            if r.every == 0 {
                return Err(self.invalid(
                    r.variable.span(),
                    format!(
                        "output.record '{}': every must be >= 1",
                        r.variable.get_ref()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The folder of the scene file.
    pub fn dir(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }

    /// The run's output folder: the caller's override, else `[output] dir` relative to the scene
    /// file.
    pub fn out_dir(&self) -> PathBuf {
        self.out_override
            .clone()
            .unwrap_or_else(|| self.dir().join(&self.output.dir))
    }

    /// Sets the output folder (the CLI's `--out`; a relative path is taken from the current
    /// folder, as a command-line path is).
    pub fn set_out_dir(&mut self, dir: &Path) {
        let dir = if dir.is_absolute() {
            dir.to_path_buf()
        } else {
            std::env::current_dir()
                .map(|c| c.join(dir))
                .unwrap_or_else(|_| dir.to_path_buf())
        };
        self.out_override = Some(dir);
    }

    /// The FMU path of a unit, resolved (see [`Unit::fmu`]).
    pub fn fmu_path(&self, unit: &Unit) -> PathBuf {
        let raw = unit.fmu.get_ref();
        if let Some(rest) = raw.strip_prefix("{fmu_dir}") {
            let dir = std::env::var_os("TRACK_COSIM_FMU_DIR")
                .map(PathBuf::from)
                .unwrap_or_else(|| self.dir().join("..").join("target").join("fmu"));
            return dir.join(rest.trim_start_matches('/'));
        }
        let p = PathBuf::from(raw);
        if p.is_absolute() {
            p
        } else {
            self.dir().join(p)
        }
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Splits `instance.variable` at the first dot (variable names may contain dots).
pub fn split_name(full: &str) -> Option<(&str, &str)> {
    full.split_once('.')
}
