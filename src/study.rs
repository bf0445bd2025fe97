//! Studies: sweeps of one scene over particle counts (and variants), the
//! fitted convergence orders, what accuracy costs in time, and the gate that
//! fails when convergence gets worse. A study of the kinetics sweeps its
//! substep tolerance instead, at the scene's particle count: the errors'
//! slope against the tolerance, the substeps it took and the chemistry's
//! time. Finished cases are kept on disk and reused, so an interrupted
//! sweep resumes where it stopped.

use crate::exact::reference::Level;
use crate::exact::{ExactError, Reference};
use crate::io::{self, WriteError};
use crate::metrics::{fit_power_law, FitError, L1Errors, PowerLawFit};
use crate::output::SnapshotError;
use crate::scene::{check_name, Scene, SceneError};
use crate::simulation::case_store;
use crate::simulation::{self, RunError, Summary, ThreadsError};
use crate::snapshot::Snapshot;
use crate::solver::PhaseTimings;
use crate::vtk::{self, VtkError};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why a study could not be loaded, run or written; each names the file,
/// key, case or reason.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    #[error("{}: cannot read the study file: {cause}", path.display())]
    Unreadable {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{}: key `{key}`: {reason}", path.display())]
    Key {
        path: PathBuf,
        key: String,
        reason: String,
    },
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Threads(#[from] ThreadsError),
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error(transparent)]
    Snapshot(#[from] SnapshotError),
    #[error("{scene}: exact solution: {reason}")]
    Exact { scene: String, reason: ExactError },
    #[error("scene `{scene}` names no exact solution to study against")]
    NoExact { scene: String },
    #[error("{study} {variant} N={particles}: the case has no L1 errors")]
    NoErrors {
        study: String,
        variant: String,
        particles: usize,
    },
    #[error("{study} {variant} {quantity}: {cause}")]
    Fit {
        study: String,
        variant: String,
        quantity: &'static str,
        cause: FitError,
    },
    #[error("{}: cannot encode the table: {cause}", path.display())]
    Csv { path: PathBuf, cause: csv::Error },
    #[error(transparent)]
    Vtk(#[from] VtkError),
    #[error("study `{study}` has no case `{id}`; its cases: {}", known.join(", "))]
    UnknownCase {
        study: String,
        id: String,
        known: Vec<String>,
    },
    #[error(
        "study `{study}`: {} case(s) not finished: {}; run them first (study sweep {} --case ID)",
        missing.len(),
        missing.join(", "),
        file.display()
    )]
    Unfinished {
        study: String,
        file: PathBuf,
        missing: Vec<String>,
    },
    #[error("study `{study}` fails its gate:\n  {}", failures.join("\n  "))]
    Gate {
        study: String,
        failures: Vec<String>,
    },
}

/// An error quantity of the studies: density, flow velocity, pressure, or
/// the mass fractions of a reference that gives a composition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    Rho,
    V,
    P,
    Y,
}

impl Quantity {
    pub const ALL: [Quantity; 4] = [Quantity::Rho, Quantity::V, Quantity::P, Quantity::Y];

    pub fn name(self) -> &'static str {
        match self {
            Quantity::Rho => "rho",
            Quantity::V => "v",
            Quantity::P => "p",
            Quantity::Y => "y",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|q| q.name() == name)
    }

    pub fn of(self, l1: &L1Errors) -> f64 {
        match self {
            Quantity::Rho => l1.rho,
            Quantity::V => l1.v,
            Quantity::P => l1.p,
            Quantity::Y => l1.y.unwrap_or(f64::NAN),
        }
    }
}

/// The study file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySpec {
    pub name: String,
    pub title: String,
    /// The scene file, relative to the study file.
    pub scene: PathBuf,
    /// Particle counts of the full sweep (a sweep of the particle count).
    #[serde(default)]
    pub counts: Vec<usize>,
    /// Particle counts of the quick sweep (CI's gate).
    #[serde(default)]
    pub quick_counts: Vec<usize>,
    /// Tolerances of the kinetics (`effects.kinetics.tolerance`) of the full
    /// sweep, instead of counts: a sweep of the tolerance at the scene's
    /// particle count.
    #[serde(default)]
    pub tolerances: Vec<f64>,
    /// Tolerances of the quick sweep.
    #[serde(default)]
    pub quick_tolerances: Vec<f64>,
    /// The main job runs the quick sweep of a long study unless asked for the full one.
    #[serde(default)]
    pub long: bool,
    /// Scene settings varied on top of the scene file; none means the scene as it is.
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    /// The quantities whose errors are fitted and gated.
    pub quantities: Vec<Quantity>,
    pub gate: Gate,
    /// The accuracy whose cost is read off the work-precision fit, per quantity name.
    #[serde(default)]
    pub cost_target: BTreeMap<String, f64>,
    /// Whether the study belongs to the hard-case suite (`studies/hard/`):
    /// the report lists how each of its cases held up in "Hard cases".
    #[serde(default)]
    pub hard_case: bool,
    /// Figures of merit of the reference (such as `d_error`) that the
    /// golden table and the report's table record per case, beside the L1 errors.
    #[serde(default)]
    pub golden_figures: Vec<String>,
    /// A scene key every variant is run at several values of (η per
    /// kernel): variant `v` becomes `v-<key's last part><value>` for each.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scan: Option<Scan>,
    /// What the study shows and why, printed under its title in the report.
    #[serde(default)]
    pub about: String,
    /// L1 errors another code measured on the same problem, drawn as a
    /// reference line beside the variants' in the L1 against N plot.
    #[serde(default)]
    pub peer_errors: Vec<PeerErrors>,
}

/// `[scan]`: a dotted scene key and the values each variant runs it at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scan {
    pub key: String,
    pub values: Vec<f64>,
}

impl Scan {
    /// The name of variant `base` at `value`, e.g. `cubic-eta1.2`.
    pub fn variant_name(&self, base: &str, value: f64) -> String {
        let last = self.key.rsplit('.').next().unwrap_or(&self.key);
        format!("{base}-{last}{value}")
    }

    /// Each variant once per value, with the key set to it.
    fn expand(&self, variants: &[VariantSpec]) -> Vec<VariantSpec> {
        variants
            .iter()
            .flat_map(|variant| {
                self.values.iter().map(move |&value| {
                    let mut at_value = variant.clone();
                    at_value.name = self.variant_name(&variant.name, value);
                    at_value.set.insert(self.key.clone(), value.into());
                    at_value
                })
            })
            .collect()
    }
}

/// `[[peer_errors]]`: one code's L1 error of one quantity at some particle counts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PeerErrors {
    /// The line's name in the plot's key: which code, and where it was measured.
    pub name: String,
    pub quantity: Quantity,
    pub particles: Vec<usize>,
    pub l1: Vec<f64>,
}

impl PeerErrors {
    /// The first rule broken, as (key inside the table, reason).
    fn validate(&self, quantities: &[Quantity]) -> Result<(), (&'static str, String)> {
        if !quantities.contains(&self.quantity) {
            return Err((
                "quantity",
                format!(
                    "`{}` is not among the study's quantities",
                    self.quantity.name()
                ),
            ));
        }
        if self.particles.is_empty() || self.particles.len() != self.l1.len() {
            return Err((
                "l1",
                format!(
                    "needs one error per particle count ({} counts, {} errors)",
                    self.particles.len(),
                    self.l1.len()
                ),
            ));
        }
        if self.particles.contains(&0) {
            return Err(("particles", "a particle count must be at least 1".into()));
        }
        match self.l1.iter().find(|e| !(e.is_finite() && **e > 0.0)) {
            Some(e) => Err((
                "l1",
                format!("an error must be positive and finite (got {e})"),
            )),
            None => Ok(()),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    pub name: String,
    /// The variant's scene file (relative to the study file) when not the study's.
    #[serde(default)]
    pub scene: Option<PathBuf>,
    /// Whether the gate applies; a variant kept to show a known weakness says `gated = false`.
    #[serde(default = "gated_by_default")]
    pub gated: bool,
    /// The full sweep's counts for this variant, when not the study's
    /// (e.g. a costly variant kept to the quick counts).
    #[serde(default)]
    pub counts: Option<Vec<usize>>,
    /// Whether its L1 errors converge to the reference: a variant whose
    /// limit is not the reference (a finite reaction zone, with its
    /// von Neumann spike, against the CJ front) says `converges = false`,
    /// and the gate then checks its figures and energy error, not that its
    /// L1 errors fall with N nor their orders (still fitted and reported).
    #[serde(default = "gated_by_default")]
    pub converges: bool,
    /// Dotted scene keys and their values, e.g. `"kernel.kind" = "spiky"`,
    /// set on top of the variant's scene; a variant naming its own `scene`
    /// may leave it out.
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
}

fn gated_by_default() -> bool {
    true
}

/// What the convergence gate demands of every variant's sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gate {
    /// Lowest acceptable fitted order per quantity name.
    #[serde(default)]
    pub min_order: BTreeMap<String, f64>,
    /// Largest acceptable L1 error per quantity name, at every particle count.
    #[serde(default)]
    pub max_error: BTreeMap<String, f64>,
    /// Largest acceptable |figure| per figure of merit of the reference
    /// (such as `peak_p_error_t10us`), at the sweep's largest particle count.
    #[serde(default)]
    pub max_figure: BTreeMap<String, f64>,
    /// Largest acceptable L1 error per quantity name as a multiple of the
    /// tolerance, at every tolerance of a tolerance sweep.
    #[serde(default)]
    pub max_error_over_tolerance: BTreeMap<String, f64>,
    /// Bounds on a variant's substeps (taken + rejected) by another's, at
    /// every tolerance of a tolerance sweep.
    #[serde(default)]
    pub max_substeps: Vec<SubstepBound>,
    /// Largest acceptable relative energy error.
    pub max_energy_error: f64,
}

/// At every tolerance, `variant`'s substeps (taken + rejected) are at most
/// `factor` times `relative_to`'s (a stiff mechanism against a mild twin).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubstepBound {
    pub variant: String,
    pub relative_to: String,
    pub factor: f64,
}

/// What a study sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The particle count (`counts`): errors against the particle spacing.
    Particles,
    /// The kinetics' tolerance (`tolerances`) at the scene's particle count.
    Tolerance,
}

/// One case of a sweep: its particle count or kinetics tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Point {
    Particles(usize),
    Tolerance(f64),
}

impl Point {
    /// How cases are named in folders, labels and gate messages: `N=800`, `tol=1e-6`.
    pub fn label(self) -> String {
        match self {
            Point::Particles(n) => format!("N={n}"),
            Point::Tolerance(t) => format!("tol={t:e}"),
        }
    }
}

impl StudySpec {
    pub fn axis(&self) -> Axis {
        if self.tolerances.is_empty() && self.quick_tolerances.is_empty() {
            Axis::Particles
        } else {
            Axis::Tolerance
        }
    }
}

/// A loaded study: its spec and every case's scene, all validated.
#[derive(Clone, Debug)]
pub struct Study {
    pub spec: StudySpec,
    pub file: PathBuf,
    /// The variants in the study's order, with their scenes.
    pub variants: Vec<Variant>,
}

/// A variant's name, scene and whether the gate applies to it.
#[derive(Clone, Debug)]
pub struct Variant {
    pub name: String,
    pub scene: Scene,
    pub gated: bool,
    /// The full sweep's counts when not the study's.
    pub counts: Option<Vec<usize>>,
}

/// One finished case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    pub variant: String,
    pub kernel: String,
    /// The kinetics' tolerance of a tolerance sweep's case.
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// What its errors are measured against (`ExactSpec::describe`).
    #[serde(default)]
    pub exact: String,
    pub summary: Summary,
}

impl CaseResult {
    /// The case's L1 error of `quantity`; NaN without an exact solution, so
    /// that every gate comparison with it fails.
    pub fn error(&self, quantity: Quantity) -> f64 {
        self.summary.l1.map_or(f64::NAN, |l1| quantity.of(&l1))
    }

    /// The case's figure of merit `name`; NaN where its reference has none.
    pub fn figure(&self, name: &str) -> f64 {
        self.summary.figures.get(name).copied().unwrap_or(f64::NAN)
    }

    /// The case's place in its sweep.
    pub fn point(&self) -> Point {
        match self.tolerance {
            Some(t) => Point::Tolerance(t),
            None => Point::Particles(self.summary.particles),
        }
    }

    /// The kinetics' substeps (taken, rejected), summed over the particles
    /// and the steps; zero without kinetics.
    pub fn substeps(&self) -> (u64, u64) {
        let count = |name: &str| self.summary.effects.get(name).copied().unwrap_or(0);
        (count("kinetics_substeps"), count("kinetics_rejected"))
    }

    /// Seconds in the effects' own passes: the chemistry, in a scene whose
    /// only such effect is the kinetics.
    pub fn chemistry_seconds(&self) -> f64 {
        self.summary.phase_seconds.effects
    }

    /// The abscissa of the error fits: the particle spacing, or the tolerance.
    fn resolution(&self) -> f64 {
        self.tolerance.unwrap_or(self.summary.spacing)
    }

    /// The cost of the work-precision fits: the solve, or the chemistry
    /// alone in a tolerance sweep (the hydrodynamics do not change with it).
    pub fn cost_seconds(&self) -> f64 {
        match self.tolerance {
            Some(_) => self.chemistry_seconds(),
            None => self.summary.solve_seconds,
        }
    }
}

/// A fitted order of one quantity in one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrderRow {
    pub variant: String,
    pub quantity: Quantity,
    /// log L1 = a + p log(spacing).
    pub fit: PowerLawFit,
}

/// How a tolerance sweep's substeps grow as the tolerance falls, in one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubstepRow {
    pub variant: String,
    /// log(substeps taken) = a + q log(tolerance).
    pub fit: PowerLawFit,
}

/// Error against solve time (the stepping, without the set-up) of one
/// quantity in one variant; against the chemistry's time in a tolerance sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostRow {
    pub variant: String,
    pub quantity: Quantity,
    /// log L1 = a + p log(seconds).
    pub fit: PowerLawFit,
    pub target: Option<f64>,
    /// Seconds to reach `target`, read off the fit.
    pub seconds_to_target: Option<f64>,
}

/// Particles and the exact solution along the profile coordinate at one time.
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    pub time: f64,
    /// "x" in 1D, "r" for radial profiles.
    pub coordinate: &'static str,
    /// Per particle: (coordinate, ρ, flow velocity, p).
    pub particles: Vec<[f64; 4]>,
    /// The exact solution sampled along the coordinate: (coordinate, ρ, v, p).
    pub exact: Vec<[f64; 4]>,
    /// Horizontal reference lines per panel (ρ, v, p), e.g. the CJ state; may be empty.
    pub levels: Vec<Level>,
    /// Per particle (coordinate, λ) and the exact λ along the coordinate,
    /// where the solution is of a reacting flow and the particles carry
    /// its `reacted_column`; else both empty.
    pub reacted: Vec<[f64; 2]>,
    pub reacted_exact: Vec<[f64; 2]>,
}

/// The largest ρ, |v| and p over the particles at each output time of one
/// case: how the peaks settle in time (a detonation's towards its CJ state).
#[derive(Clone, Debug, PartialEq)]
pub struct PeakHistory {
    pub particles: usize,
    /// Per output time: (t, max ρ, max |v|, max p).
    pub rows: Vec<[f64; 4]>,
}

impl PeakHistory {
    fn of(particles: usize, snapshots: &[Snapshot]) -> Self {
        let largest = |values: &mut dyn Iterator<Item = f64>| values.fold(f64::NAN, f64::max);
        let rows = snapshots
            .iter()
            .map(|s| {
                let speed = |i: usize| s.v.iter().map(|axis| axis[i] * axis[i]).sum::<f64>().sqrt();
                [
                    s.time,
                    largest(&mut s.rho.iter().copied()),
                    largest(&mut (0..s.len()).map(speed)),
                    largest(&mut s.p.iter().copied()),
                ]
            })
            .collect();
        Self { particles, rows }
    }
}

/// Output times from which a case's peaks are followed in time.
const PEAK_HISTORY_TIMES: usize = 3;

/// Everything a sweep found.
#[derive(Clone, Debug)]
pub struct StudyOutcome {
    pub spec: StudySpec,
    pub scene_name: String,
    pub quick: bool,
    pub cases: Vec<CaseResult>,
    /// Error against spacing, or against the tolerance in a tolerance sweep.
    pub orders: Vec<OrderRow>,
    pub costs: Vec<CostRow>,
    /// Substeps against the tolerance (tolerance sweeps only).
    pub substeps: Vec<SubstepRow>,
    /// The largest case of the first variant (the tightest tolerance in a
    /// tolerance sweep), with its profiles at every output time (none in a
    /// tolerance sweep: its state is uniform).
    pub largest: CaseResult,
    pub profiles: Vec<Profile>,
    /// With several variants: each variant's profile at the end time, of
    /// its case at the largest count of the first variant (if it ran it).
    pub variant_profiles: Vec<(String, Profile)>,
    /// The first variant's scene's units (the plots' axes).
    pub units: Option<crate::scene::Units>,
    /// The largest case's particles at its last output time (the pictures
    /// of a 2D or 3D blast); none if it stopped before its first.
    pub largest_final: Option<Snapshot>,
    /// The first variant's cases' peaks at every output time, where the
    /// scene has several (`PEAK_HISTORY_TIMES`); else empty.
    pub peaks: Vec<PeakHistory>,
}

impl Study {
    /// Reads the study file and checks every variant's scene before anything runs.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let text = std::fs::read_to_string(path).map_err(|cause| StudyError::Unreadable {
            path: path.to_path_buf(),
            cause,
        })?;
        let fail = |key: &str, reason: String| StudyError::Key {
            path: path.to_path_buf(),
            key: key.to_string(),
            reason,
        };
        let spec: StudySpec = serde_path_to_error::deserialize(toml::Deserializer::new(&text))
            .map_err(|e| {
                let key = e.path().to_string();
                fail(&key, e.into_inner().to_string().trim_end().to_string())
            })?;
        check_name(&spec.name).map_err(|reason| fail("name", reason))?;
        let axis = spec.axis();
        match axis {
            Axis::Particles => {
                let variant_counts = spec.variants.iter().enumerate().filter_map(|(k, v)| {
                    Some((format!("variants[{k}].counts"), v.counts.as_ref()?))
                });
                let lists = [
                    ("counts".to_string(), &spec.counts),
                    ("quick_counts".to_string(), &spec.quick_counts),
                ];
                for (key, list) in lists.into_iter().chain(variant_counts) {
                    check_counts(list).map_err(|reason| fail(&key, reason))?;
                }
            }
            Axis::Tolerance => {
                if !(spec.counts.is_empty() && spec.quick_counts.is_empty()) {
                    return Err(fail(
                        "tolerances",
                        "a study sweeps either the particle count (counts) or the kinetics' tolerance (tolerances), not both".into(),
                    ));
                }
                for (key, list) in [
                    ("tolerances", &spec.tolerances),
                    ("quick_tolerances", &spec.quick_tolerances),
                ] {
                    if list.is_empty() {
                        return Err(fail(key, "the tolerance list is empty".into()));
                    }
                    if let Some(t) = list.iter().find(|&&t| !(t > 0.0 && t < 0.1)) {
                        return Err(fail(
                            key,
                            format!("a kinetics tolerance must lie in (0, 0.1) (got {t})"),
                        ));
                    }
                }
            }
        }
        if spec.quantities.is_empty() {
            return Err(fail(
                "quantities",
                "name at least one of rho, v, p, y".into(),
            ));
        }
        for (k, peer) in spec.peer_errors.iter().enumerate() {
            peer.validate(&spec.quantities)
                .map_err(|(key, reason)| fail(&format!("peer_errors[{k}].{key}"), reason))?;
        }
        let thresholds = [
            ("gate.min_order", &spec.gate.min_order),
            ("gate.max_error", &spec.gate.max_error),
            (
                "gate.max_error_over_tolerance",
                &spec.gate.max_error_over_tolerance,
            ),
            ("cost_target", &spec.cost_target),
        ];
        for (name, value) in &spec.gate.max_figure {
            if !(value.is_finite() && *value >= 0.0) {
                return Err(fail(
                    &format!("gate.max_figure.{name}"),
                    format!("the bound must be a finite number ≥ 0 (got {value})"),
                ));
            }
        }
        for (table, entries) in thresholds {
            for (name, value) in entries {
                let key = format!("{table}.{name}");
                if Quantity::from_name(name).is_none() {
                    return Err(fail(&key, "not a quantity: use rho, v, p or y".into()));
                }
                if !(value.is_finite() && *value >= 0.0) {
                    return Err(fail(
                        &key,
                        format!("the threshold must be a finite number ≥ 0 (got {value})"),
                    ));
                }
            }
        }
        let energy = spec.gate.max_energy_error;
        if !(energy.is_finite() && energy >= 0.0) {
            return Err(fail(
                "gate.max_energy_error",
                format!("the threshold must be a finite number ≥ 0 (got {energy})"),
            ));
        }
        if let Some(scan) = &spec.scan {
            if spec.variants.is_empty() {
                return Err(fail("scan", "scans the variants: name at least one".into()));
            }
            if scan.values.is_empty() || scan.values.iter().any(|v| !v.is_finite()) {
                return Err(fail(
                    "scan.values",
                    "needs one or more finite values".into(),
                ));
            }
        }
        for (k, variant) in spec.variants.iter().enumerate() {
            let key = format!("variants[{k}].name");
            check_name(&variant.name).map_err(|reason| fail(&key, reason))?;
            if spec.variants[..k].iter().any(|v| v.name == variant.name) {
                return Err(fail(
                    &key,
                    format!(
                        "`{}` is named twice (their cases would overwrite each other)",
                        variant.name
                    ),
                ));
            }
        }
        let tolerance_only = [
            (
                "gate.max_error_over_tolerance",
                !spec.gate.max_error_over_tolerance.is_empty(),
            ),
            ("gate.max_substeps", !spec.gate.max_substeps.is_empty()),
        ];
        for (key, given) in tolerance_only {
            if given && axis != Axis::Tolerance {
                return Err(fail(
                    key,
                    "bounds a sweep of the tolerance (tolerances)".into(),
                ));
            }
        }
        let folder = path.parent().unwrap_or(Path::new("."));
        let read_scene = |key: &str, file: &Path| -> Result<(Scene, PathBuf), StudyError> {
            let scene_file = folder.join(file);
            let scene_text = std::fs::read_to_string(&scene_file).map_err(|e| {
                fail(
                    key,
                    format!("cannot read the scene file {}: {e}", scene_file.display()),
                )
            })?;
            let scene = simulation::parse_scene(&scene_text, &scene_file)
                .map_err(|e| fail(key, e.to_string()))?;
            Ok((scene, scene_file))
        };
        let (base, scene_file) = read_scene("scene", &spec.scene)?;
        let variants = if spec.variants.is_empty() {
            vec![Variant {
                name: base.kernel.kind.name().to_string(),
                scene: base,
                gated: true,
                counts: None,
            }]
        } else {
            let variant_specs = match &spec.scan {
                Some(scan) => scan.expand(&spec.variants),
                None => spec.variants.clone(),
            };
            let scanned = spec.scan.as_ref().map_or(1, |scan| scan.values.len());
            variant_specs
                .iter()
                .enumerate()
                .map(|(k, variant)| {
                    // a scanned variant's errors are those of the study file's entry
                    let k = k / scanned;
                    let (own, own_file) = match &variant.scene {
                        Some(file) => read_scene(&format!("variants[{k}].scene"), file)?,
                        None => (base.clone(), scene_file.clone()),
                    };
                    let scene = apply_variant(&own, variant, &own_file)
                        .map_err(|reason| fail(&format!("variants[{k}].set"), reason))?;
                    let counts = match &variant.counts {
                        Some(counts) => [("quick_counts", &spec.quick_counts), ("counts", counts)],
                        None => [
                            ("quick_counts", &spec.quick_counts),
                            ("counts", &spec.counts),
                        ],
                    };
                    for (list, counts) in counts {
                        check_scene_at_counts(&scene, &own_file, counts).map_err(|reason| {
                            fail(list, format!("variant `{}`: {reason}", variant.name))
                        })?;
                    }
                    if axis == Axis::Tolerance && variant.counts.is_some() {
                        return Err(fail(
                            &format!("variants[{k}].counts"),
                            "a sweep of the tolerance runs at the scene's particle count".into(),
                        ));
                    }
                    Ok(Variant {
                        name: variant.name.clone(),
                        scene,
                        gated: variant.gated,
                        counts: variant.counts.clone(),
                    })
                })
                .collect::<Result<_, StudyError>>()?
        };
        if axis == Axis::Tolerance {
            if let Some(v) = variants.iter().find(|v| v.scene.effects.kinetics.is_none()) {
                return Err(fail(
                    "tolerances",
                    format!(
                        "variant `{}`: its scene has no [effects.kinetics] whose tolerance to sweep",
                        v.name
                    ),
                ));
            }
        }
        for (k, bound) in spec.gate.max_substeps.iter().enumerate() {
            let key = format!("gate.max_substeps[{k}]");
            for name in [&bound.variant, &bound.relative_to] {
                if !variants.iter().any(|v| &v.name == name) {
                    return Err(fail(&key, format!("no variant named `{name}`")));
                }
            }
            if !(bound.factor > 0.0 && bound.factor.is_finite()) {
                return Err(fail(
                    &format!("{key}.factor"),
                    format!("must be positive and finite (got {})", bound.factor),
                ));
            }
        }
        if spec.variants.is_empty() {
            for (list, counts) in [
                ("quick_counts", &spec.quick_counts),
                ("counts", &spec.counts),
            ] {
                check_scene_at_counts(&variants[0].scene, &scene_file, counts)
                    .map_err(|reason| fail(list, reason))?;
            }
        }
        Ok(Self {
            spec,
            file: path.to_path_buf(),
            variants,
        })
    }

    /// The cases a variant runs in the quick or the full sweep, in the study file's order.
    pub fn points(&self, variant: &Variant, quick: bool) -> Vec<Point> {
        match self.spec.axis() {
            Axis::Particles => {
                let counts = match (quick, &variant.counts) {
                    (true, _) => &self.spec.quick_counts,
                    (false, Some(counts)) => counts,
                    (false, None) => &self.spec.counts,
                };
                counts.iter().map(|&n| Point::Particles(n)).collect()
            }
            Axis::Tolerance => {
                let list = if quick {
                    &self.spec.quick_tolerances
                } else {
                    &self.spec.tolerances
                };
                list.iter().map(|&t| Point::Tolerance(t)).collect()
            }
        }
    }
}

/// The fewest particles a case of a sweep may have.
const MIN_COUNT: usize = 2;

/// A list of particle counts is non-empty, each at least `MIN_COUNT`,
/// and each given once.
fn check_counts(counts: &[usize]) -> Result<(), String> {
    if counts.is_empty() {
        return Err("the particle list is empty".into());
    }
    if let Some(n) = counts.iter().find(|&&n| n < MIN_COUNT) {
        return Err(format!(
            "particle counts must be at least {MIN_COUNT} (got {n})"
        ));
    }
    if let Some((k, n)) = counts
        .iter()
        .enumerate()
        .find(|(k, n)| counts[..*k].contains(n))
    {
        return Err(format!("the count {n} is given twice (entry {k})"));
    }
    Ok(())
}

/// The scene is valid at every count of the list (a deposit or an analysis
/// window may cover too few particles at one, memory not suffice at another).
fn check_scene_at_counts(scene: &Scene, file: &Path, counts: &[usize]) -> Result<(), String> {
    for &count in counts {
        let mut scene = scene.clone();
        scene.set_particle_count(count);
        simulation::check_scene(&scene, file).map_err(|e| format!("N={count}: {e}"))?;
    }
    Ok(())
}

/// The scene with the variant's keys set, validated like a scene file.
fn apply_variant(base: &Scene, variant: &VariantSpec, scene_file: &Path) -> Result<Scene, String> {
    let mut value = toml::Value::try_from(base).map_err(|e| e.to_string())?;
    for (key, new) in &variant.set {
        let mut slot = &mut value;
        // an array's entries by index: `materials.0.eos.gamma`
        for part in key.split('.') {
            let entry = match (part.parse::<usize>(), slot.is_array()) {
                (Ok(index), true) => slot.get_mut(index),
                _ => slot.get_mut(part),
            };
            slot = entry.ok_or_else(|| {
                format!("variant `{}`: the scene has no key `{key}`", variant.name)
            })?;
        }
        *slot = new.clone();
    }
    // from the value, not a rewritten text: its line numbers would be of the rewrite
    Scene::from_value(value, scene_file).map_err(|e| format!("variant `{}`: {e}", variant.name))
}

/// One case of a sweep: a variant at one point of its axis.
#[derive(Clone, Debug)]
pub struct Case<'a> {
    /// Its folder under `cases/`, unique in its study: `cubic-8000`.
    pub id: String,
    pub variant: &'a Variant,
    pub point: Point,
    /// The variant's scene at the point.
    pub scene: Scene,
}

impl Study {
    /// Every case of the quick or the full sweep, in the study file's order.
    pub fn cases(&self, quick: bool) -> Vec<Case<'_>> {
        let mut cases = Vec::new();
        for variant in &self.variants {
            for point in self.points(variant, quick) {
                let mut scene = variant.scene.clone();
                let id = match point {
                    Point::Particles(count) => {
                        scene.set_particle_count(count);
                        format!("{}-{count}", variant.name)
                    }
                    Point::Tolerance(tolerance) => {
                        let kinetics = scene.effects.kinetics.as_mut().expect("validated on load");
                        kinetics.tolerance = tolerance;
                        format!("{}-tol{tolerance:e}", variant.name)
                    }
                };
                cases.push(Case {
                    id,
                    variant,
                    point,
                    scene,
                });
            }
        }
        cases
    }
}

/// Which of a sweep's cases a process runs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Selection {
    All,
    /// The case of this id (`Case::id`).
    Case(String),
    /// The cases k with k mod `count` = `index`: this process's share when
    /// `count` processes split the sweep.
    Shard {
        index: usize,
        count: usize,
    },
}

/// How a sweep runs.
pub struct SweepOptions<'a> {
    pub quick: bool,
    /// Where results, cases and plots go: `reports/<study>`.
    pub out: PathBuf,
    pub threads: Option<usize>,
    /// Whether each case also writes its snapshots as VTK files (`vtk`).
    pub vtk: bool,
    /// Called while a case runs and when it is done.
    pub progress: &'a (dyn Fn(Progress) + Sync),
}

/// What a sweep reports of its cases as they run; `case` counts from 1 to
/// `cases`, the cases this process runs.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    Running {
        case: usize,
        cases: usize,
        label: &'a str,
        time: f64,
        end: f64,
        steps: u64,
    },
    /// Finished now, or `reused` from the cases' folder.
    Finished {
        case: usize,
        cases: usize,
        label: &'a str,
        summary: &'a Summary,
        reused: bool,
    },
}

/// The selected cases of the sweep, in its order.
pub fn select<'a>(
    study: &'a Study,
    quick: bool,
    selection: &Selection,
) -> Result<Vec<Case<'a>>, StudyError> {
    let cases = study.cases(quick);
    match selection {
        Selection::All => Ok(cases),
        Selection::Shard { index, count } => Ok(cases
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % count == *index)
            .map(|(_, case)| case)
            .collect()),
        Selection::Case(id) => match cases.iter().position(|case| &case.id == id) {
            Some(k) => Ok(vec![cases[k].clone()]),
            None => Err(StudyError::UnknownCase {
                study: study.spec.name.clone(),
                id: id.clone(),
                known: cases.into_iter().map(|case| case.id).collect(),
            }),
        },
    }
}

/// Runs (or reuses) the selected cases, keeping each in the cases' folder;
/// `report` then assembles the sweep once every case is there.
pub fn run_cases(
    study: &Study,
    options: &SweepOptions,
    selection: &Selection,
) -> Result<(), StudyError> {
    let cases = select(study, options.quick, selection)?;
    for (k, case) in cases.iter().enumerate() {
        run_or_reuse(study, case, (k + 1, cases.len()), options)?;
    }
    Ok(())
}

/// Runs (or reuses) every case of the sweep and fits what they show.
pub fn sweep(study: &Study, options: &SweepOptions) -> Result<StudyOutcome, StudyError> {
    let total = study.cases(options.quick).len();
    assemble(study, options, |k, case| {
        run_or_reuse(study, case, (k + 1, total), options)
    })
}

/// The sweep assembled from its finished cases, running none; names the
/// cases that are not finished, if any.
pub fn report(study: &Study, options: &SweepOptions) -> Result<StudyOutcome, StudyError> {
    let folder = |case: &Case| options.out.join("cases").join(&case.id);
    let missing: Vec<String> = study
        .cases(options.quick)
        .iter()
        .filter(|case| case_store::read_summary(&folder(case), &case.scene).is_none())
        .map(|case| case.id.clone())
        .collect();
    let unfinished = |missing| StudyError::Unfinished {
        study: study.spec.name.clone(),
        file: study.file.clone(),
        missing,
    };
    if !missing.is_empty() {
        return Err(unfinished(missing));
    }
    assemble(study, options, |_, case| {
        let kept = case_store::read(&folder(case), &case.scene)
            .ok_or_else(|| unfinished(vec![case.id.clone()]))?;
        Ok((kept.summary, kept.snapshots))
    })
}

/// Fits the sweep from its cases, each obtained by `obtain(k, case)` in
/// the sweep's order.
fn assemble(
    study: &Study,
    options: &SweepOptions,
    mut obtain: impl FnMut(usize, &Case) -> Result<(Summary, Vec<Snapshot>), StudyError>,
) -> Result<StudyOutcome, StudyError> {
    let axis = study.spec.axis();
    let first = &study.variants[0];
    // the first variant's finest case: the largest count, the tightest tolerance
    let finest = study
        .points(first, options.quick)
        .into_iter()
        .max_by(|a, b| refinement(*a).total_cmp(&refinement(*b)))
        .expect("validated non-empty");
    let mut cases = Vec::new();
    let mut largest = None;
    // each variant's last snapshot at the first variant's finest count
    let mut finest_by_variant = Vec::new();
    let mut peaks = Vec::new();
    for (k, this) in study.cases(options.quick).iter().enumerate() {
        let (summary, snapshots) = obtain(k, this)?;
        if std::ptr::eq(this.variant, first) && snapshots.len() >= PEAK_HISTORY_TIMES {
            peaks.push(PeakHistory::of(summary.particles, &snapshots));
        }
        let (variant, scene, point) = (&this.variant.name, &this.scene, this.point);
        let case = CaseResult {
            variant: variant.clone(),
            kernel: scene.kernel.kind.name().to_string(),
            tolerance: match point {
                Point::Tolerance(tolerance) => Some(tolerance),
                Point::Particles(_) => None,
            },
            exact: crate::exact::describe(scene).to_string(),
            summary,
        };
        // a case that stopped before its first output time has nothing to show
        let last = snapshots.last();
        if let Some(last) =
            last.filter(|_| point == finest && study.variants.len() > 1 && axis == Axis::Particles)
        {
            finest_by_variant.push((variant.clone(), this.variant.scene.clone(), last.clone()));
        }
        if largest.is_none() && point == finest {
            largest = Some((case.clone(), snapshots));
        }
        cases.push(case);
    }
    let (largest, largest_snapshots) = largest.expect("the first variant ran its finest case");
    let largest_final = largest_snapshots.last().cloned();
    let reference_scene = &study.variants[0].scene;
    let profiles = match axis {
        // a reactor's state is uniform: there is no profile to show
        Axis::Tolerance => Vec::new(),
        Axis::Particles => {
            let reference = reference_of(reference_scene)?;
            largest_snapshots
                .iter()
                .map(|s| profile(s, reference.as_ref()))
                .collect()
        }
    };
    let variant_profiles = finest_by_variant
        .iter()
        .map(|(variant, scene, last)| {
            let reference = reference_of(scene)?;
            Ok((variant.clone(), profile(last, reference.as_ref())))
        })
        .collect::<Result<Vec<_>, StudyError>>()?;
    let (orders, costs, substeps) = fits(study, &cases)?;
    let mut scene_names: Vec<&str> = Vec::new();
    for v in &study.variants {
        if !scene_names.contains(&v.scene.name.as_str()) {
            scene_names.push(&v.scene.name);
        }
    }
    let outcome = StudyOutcome {
        spec: study.spec.clone(),
        scene_name: scene_names.join(", "),
        quick: options.quick,
        cases,
        orders,
        costs,
        substeps,
        largest,
        profiles,
        variant_profiles,
        units: reference_scene.units,
        largest_final,
        peaks,
    };
    write_results(&options.out.join("results.csv"), &outcome)?;
    Ok(outcome)
}

/// The scene's reference, which a profile needs.
fn reference_of(scene: &Scene) -> Result<Box<dyn Reference>, StudyError> {
    simulation::reference_for(scene)
        .map_err(|reason| StudyError::Exact {
            scene: scene.name.clone(),
            reason,
        })?
        .ok_or_else(|| StudyError::NoExact {
            scene: scene.name.clone(),
        })
}

/// Larger is finer: the particle count, or the inverse tolerance.
fn refinement(point: Point) -> f64 {
    match point {
        Point::Particles(n) => n as f64,
        Point::Tolerance(t) => 1.0 / t,
    }
}

/// A finished case is reused when it is kept in its folder for this scene
/// and code (`case_store`); otherwise it runs and is kept there. The folder
/// is claimed first, so that a process sharing it waits for the run there
/// and then reuses it. `place` is (k, n): the k-th of the n cases run here.
fn run_or_reuse(
    study: &Study,
    case: &Case,
    place: (usize, usize),
    options: &SweepOptions,
) -> Result<(Summary, Vec<Snapshot>), StudyError> {
    let folder = options.out.join("cases").join(&case.id);
    let label = format!(
        "{} {} {}",
        study.spec.name,
        case.variant.name,
        case.point.label()
    );
    let (k, n) = place;
    let finished = |summary: &Summary, reused| {
        (options.progress)(Progress::Finished {
            case: k,
            cases: n,
            label: &label,
            summary,
            reused,
        })
    };
    let _claim = case_store::claim(&folder)?;
    if let Some(kept) = case_store::read(&folder, &case.scene) {
        finished(&kept.summary, true);
        return Ok((kept.summary, kept.snapshots));
    }
    let end = case.scene.end_time;
    let outcome = match simulation::with_threads(options.threads, || {
        simulation::run(&case.scene, |time, steps| {
            (options.progress)(Progress::Running {
                case: k,
                cases: n,
                label: &label,
                time,
                end,
                steps,
            })
        })
    })? {
        Ok(outcome) => outcome,
        // kept and reported as a case that stopped, never hidden
        Err(RunError::Stopped { outcome, .. }) => *outcome,
        Err(error) => return Err(error.into()),
    };
    // the VTK files before the case store, whose summary marks the case done
    if options.vtk {
        vtk::write_series(&folder, &outcome.snapshots)?;
    }
    case_store::write(&folder, &outcome)?;
    finished(&outcome.summary, false);
    Ok((outcome.summary, outcome.snapshots))
}

/// Particles and exact solution along the profile coordinate, inside the
/// analysis interval (of the reference as the snapshot places it).
pub fn profile(snapshot: &Snapshot, reference: &dyn Reference) -> Profile {
    const SAMPLES: usize = 500;
    let placed = reference.placed(snapshot);
    let reference = placed.as_deref().unwrap_or(reference);
    let (lower, upper) = reference.analysis(snapshot.time);
    let inside: Vec<(usize, Vec<f64>, f64)> = (0..snapshot.len())
        .filter_map(|i| {
            let x = snapshot.position(i);
            let s = reference.coordinate(&x);
            (lower..=upper).contains(&s).then_some((i, x, s))
        })
        .collect();
    let particles = inside
        .iter()
        .map(|(i, x, s)| {
            let v = reference.flow_velocity(x, &snapshot.velocity(*i));
            [*s, snapshot.rho[*i], v, snapshot.p[*i]]
        })
        .collect();
    let samples: Vec<f64> = (0..SAMPLES)
        .map(|k| lower + (upper - lower) * k as f64 / (SAMPLES - 1) as f64)
        .collect();
    let exact = samples
        .iter()
        .map(|&s| {
            let state = reference.state(s, snapshot.time);
            [s, state.rho, state.v, state.p]
        })
        .collect();
    let column = snapshot
        .extra
        .iter()
        .find(|(name, _)| Some(name.as_str()) == reference.reacted_column())
        .map(|(_, values)| values);
    let (reacted, reacted_exact) = match column {
        Some(lambda) if reference.reacted_fraction(lower, snapshot.time).is_some() => (
            inside.iter().map(|(i, _, s)| [*s, lambda[*i]]).collect(),
            samples
                .iter()
                .filter_map(|&s| Some([s, reference.reacted_fraction(s, snapshot.time)?]))
                .collect(),
        ),
        _ => (Vec::new(), Vec::new()),
    };
    Profile {
        time: snapshot.time,
        coordinate: reference.coordinate_name(),
        particles,
        exact,
        levels: reference.levels(),
        reacted,
        reacted_exact,
    }
}

/// What the fits found: orders, costs and (tolerance sweeps) substeps.
type Fits = (Vec<OrderRow>, Vec<CostRow>, Vec<SubstepRow>);

/// Orders (error against spacing, or against the tolerance), costs (error
/// against seconds) per variant and quantity, and the substeps' growth as
/// the tolerance falls.
fn fits(study: &Study, cases: &[CaseResult]) -> Result<Fits, StudyError> {
    let mut orders = Vec::new();
    let mut costs = Vec::new();
    let mut substeps = Vec::new();
    for Variant { name: variant, .. } in &study.variants {
        // a case that stopped has no errors to fit (the gate fails it)
        let rows: Vec<&CaseResult> = cases
            .iter()
            .filter(|c| &c.variant == variant && c.summary.stopped.is_none())
            .collect();
        if rows.len() < 2 {
            continue;
        }
        let context = |quantity: &'static str| {
            move |cause| StudyError::Fit {
                study: study.spec.name.clone(),
                variant: variant.clone(),
                quantity,
                cause,
            }
        };
        let resolution: Vec<f64> = rows.iter().map(|c| c.resolution()).collect();
        for &quantity in &study.spec.quantities {
            let errors: Vec<f64> = rows
                .iter()
                .map(|c| error_of(&study.spec.name, c, quantity))
                .collect::<Result<_, _>>()?;
            // The cost is the stepping alone: the set-up (trial solver, glass
            // relaxation or its cache) would skew the fit; in a tolerance
            // sweep, the chemistry alone.
            let seconds: Vec<f64> = rows.iter().map(|c| c.cost_seconds()).collect();
            orders.push(OrderRow {
                variant: variant.clone(),
                quantity,
                fit: fit_power_law(&resolution, &errors).map_err(context(quantity.name()))?,
            });
            let fit = fit_power_law(&seconds, &errors).map_err(context(quantity.name()))?;
            let target = study.spec.cost_target.get(quantity.name()).copied();
            costs.push(CostRow {
                variant: variant.clone(),
                quantity,
                fit,
                target,
                // only a fit whose error falls with cost can be read off
                seconds_to_target: target
                    .filter(|_| fit.order < 0.0)
                    .and_then(|t| fit.solve_for(t)),
            });
        }
        if study.spec.axis() == Axis::Tolerance {
            let taken: Vec<f64> = rows.iter().map(|c| c.substeps().0 as f64).collect();
            substeps.push(SubstepRow {
                variant: variant.clone(),
                fit: fit_power_law(&resolution, &taken).map_err(context("substeps"))?,
            });
        }
    }
    Ok((orders, costs, substeps))
}

fn error_of(study: &str, case: &CaseResult, quantity: Quantity) -> Result<f64, StudyError> {
    let l1 = case
        .summary
        .l1
        .as_ref()
        .ok_or_else(|| StudyError::NoErrors {
            study: study.to_string(),
            variant: case.variant.clone(),
            particles: case.summary.particles,
        })?;
    Ok(quantity.of(l1))
}

/// results.csv: one row per case.
fn write_results(path: &Path, outcome: &StudyOutcome) -> Result<(), StudyError> {
    let csv_error = |cause| StudyError::Csv {
        path: path.to_path_buf(),
        cause,
    };
    if outcome.spec.axis() == Axis::Tolerance {
        let bytes = tolerance_results(outcome).map_err(csv_error)?;
        return Ok(io::write_atomic(path, &bytes)?);
    }
    let mut figures: Vec<&String> = outcome
        .cases
        .iter()
        .flat_map(|c| c.summary.figures.keys())
        .collect();
    figures.sort();
    figures.dedup();
    let mut header: Vec<String> = [
        "variant",
        "kernel",
        "particles",
        "spacing",
        "mean_h",
        "steps",
        "wall_seconds",
        "setup_seconds",
        "solve_seconds",
        "l1_rho",
        "l1_v",
        "l1_p",
        "energy_error",
    ]
    .map(String::from)
    .to_vec();
    header.extend(figures.iter().map(|name| name.to_string()));
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record(&header).map_err(csv_error)?;
    for case in &outcome.cases {
        let s = &case.summary;
        let l1 = s.l1.unwrap_or(L1Errors::MISSING);
        let mut record = vec![
            case.variant.clone(),
            case.kernel.clone(),
            s.particles.to_string(),
        ];
        let numbers = [
            s.spacing,
            s.mean_h,
            s.steps as f64,
            s.wall_seconds,
            s.setup_seconds,
            s.solve_seconds,
            l1.rho,
            l1.v,
            l1.p,
            s.energy_error,
        ];
        record.extend(numbers.map(|v| v.to_string()));
        record.extend(figures.iter().map(|name| {
            s.figures
                .get(*name)
                .map_or(String::new(), |v| v.to_string())
        }));
        writer.write_record(&record).map_err(csv_error)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| csv_error(e.into_error().into()))?;
    Ok(io::write_atomic(path, &bytes)?)
}

/// results.csv of a tolerance sweep: the substeps, the chemistry's time and
/// the errors, one row per case.
fn tolerance_results(outcome: &StudyOutcome) -> Result<Vec<u8>, csv::Error> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record([
        "variant",
        "exact",
        "particles",
        "tolerance",
        "steps",
        "substeps",
        "rejected",
        "wall_seconds",
        "setup_seconds",
        "solve_seconds",
        "chemistry_seconds",
        "l1_rho",
        "l1_v",
        "l1_p",
        "l1_y",
        "energy_error",
    ])?;
    for case in &outcome.cases {
        let s = &case.summary;
        let l1 = s.l1.unwrap_or(L1Errors::MISSING);
        let (taken, rejected) = case.substeps();
        let mut record = vec![
            case.variant.clone(),
            case.exact.clone(),
            s.particles.to_string(),
            case.tolerance.map_or(String::new(), |t| format!("{t:e}")),
        ];
        record.extend([s.steps, taken, rejected].map(|n| n.to_string()));
        let numbers = [
            s.wall_seconds,
            s.setup_seconds,
            s.solve_seconds,
            case.chemistry_seconds(),
            l1.rho,
            l1.v,
            l1.p,
            l1.y.unwrap_or(f64::NAN),
            s.energy_error,
        ];
        record.extend(numbers.map(|v| v.to_string()));
        writer.write_record(&record)?;
    }
    Ok(writer.into_inner().map_err(|e| e.into_error())?)
}

impl StudyOutcome {
    /// The variants the gate applies to: the study's scene when it has no
    /// variants, else those not marked `gated = false`.
    pub fn gated_variants(&self) -> Vec<&str> {
        if self.spec.variants.is_empty() {
            vec![self.largest.variant.as_str()]
        } else {
            self.spec
                .variants
                .iter()
                .filter(|v| v.gated)
                .map(|v| v.name.as_str())
                .collect()
        }
    }

    /// What the gate says of the sweep; a study none of whose variants is
    /// gated is neither passed nor failed.
    pub fn gate(&self) -> GateVerdict {
        if self.gated_variants().is_empty() {
            return GateVerdict::NotGated;
        }
        let failures = self.gate_failures();
        if failures.is_empty() {
            GateVerdict::Passes
        } else {
            GateVerdict::Fails(failures)
        }
    }

    /// Why the gated variants fail the convergence gate; empty when they
    /// pass, and when nothing is gated (see `gate`).
    pub fn gate_failures(&self) -> Vec<String> {
        let gate = &self.spec.gate;
        let mut failures = Vec::new();
        let gated = self.gated_variants();
        for &variant in &gated {
            let mut rows: Vec<&CaseResult> =
                self.cases.iter().filter(|c| c.variant == variant).collect();
            // coarsest first
            rows.sort_by(|a, b| refinement(a.point()).total_cmp(&refinement(b.point())));
            for case in &rows {
                let s = &case.summary;
                let at = case.point().label();
                if let Some(reason) = &s.stopped {
                    failures.push(format!("{variant} {at}: stopped: {reason}"));
                }
                if !(s.energy_error <= gate.max_energy_error) {
                    failures.push(format!(
                        "{variant} {at}: energy error {:e} exceeds {:e}",
                        s.energy_error, gate.max_energy_error
                    ));
                }
                for (name, &bound) in &gate.max_error {
                    let quantity = Quantity::from_name(name).expect("validated on load");
                    let error = case.error(quantity);
                    if !(error <= bound) {
                        failures.push(format!(
                            "{variant} {at}: L1({}) = {error:e} exceeds {bound:e}",
                            quantity.name()
                        ));
                    }
                }
                for (name, &factor) in &gate.max_error_over_tolerance {
                    let quantity = Quantity::from_name(name).expect("validated on load");
                    let error = case.error(quantity);
                    let tolerance = case.tolerance.unwrap_or(f64::NAN);
                    if !(error <= factor * tolerance) {
                        failures.push(format!(
                            "{variant} {at}: L1({}) = {error:e} exceeds {factor} × the tolerance",
                            quantity.name()
                        ));
                    }
                }
            }
            if let Some(finest) = rows.last() {
                for (name, &bound) in &gate.max_figure {
                    let at = finest.point().label();
                    match finest.summary.figures.get(name) {
                        Some(value) if value.abs() <= bound => {}
                        Some(value) => failures.push(format!(
                            "{variant} {at}: |{name}| = {:e} exceeds {bound:e}",
                            value.abs()
                        )),
                        None => failures.push(format!("{variant} {at}: no figure {name}")),
                    }
                }
            }
            let converges = self
                .spec
                .variants
                .iter()
                .find(|v| v.name == variant)
                .is_none_or(|v| v.converges);
            if !converges {
                continue;
            }
            for &quantity in &self.spec.quantities {
                for pair in rows.windows(2) {
                    let (ea, eb) = (pair[0].error(quantity), pair[1].error(quantity));
                    if !(eb < ea) {
                        failures.push(format!(
                            "{variant}: L1({}) grows from {ea:e} at {} to {eb:e} at {}",
                            quantity.name(),
                            pair[0].point().label(),
                            pair[1].point().label()
                        ));
                    }
                }
            }
            for (name, &min) in &gate.min_order {
                let quantity = Quantity::from_name(name).expect("validated on load");
                match self
                    .orders
                    .iter()
                    .find(|o| o.variant == variant && o.quantity == quantity)
                {
                    Some(row) if row.fit.order >= min => {}
                    Some(row) => failures.push(format!(
                        "{variant}: fitted order of L1({}) is {:.3}, below {min}",
                        quantity.name(),
                        row.fit.order
                    )),
                    None => failures.push(format!(
                        "{variant}: no fitted order for L1({})",
                        quantity.name()
                    )),
                }
            }
        }
        for bound in &gate.max_substeps {
            if !gated.contains(&bound.variant.as_str()) {
                continue;
            }
            let (name, other) = (&bound.variant, &bound.relative_to);
            for case in self.cases.iter().filter(|c| &c.variant == name) {
                let at = case.point();
                let attempts = |c: &CaseResult| {
                    let (taken, rejected) = c.substeps();
                    taken + rejected
                };
                let Some(twin) = self
                    .cases
                    .iter()
                    .find(|c| &c.variant == other && c.point() == at)
                else {
                    failures.push(format!("{name} {}: {other} has no case there", at.label()));
                    continue;
                };
                let (mine, theirs) = (attempts(case), attempts(twin));
                if !(mine as f64 <= bound.factor * theirs as f64) {
                    failures.push(format!(
                        "{name} {}: {mine} substeps (taken + rejected) exceed {} × the {theirs} of {other}",
                        at.label(),
                        bound.factor
                    ));
                }
            }
        }
        failures
    }

    /// The golden table: N, L1 errors (4 significant figures), energy error,
    /// the study's golden figures (4 significant figures) and the fitted
    /// orders (3 significant figures).
    /// The golden table: N, L1 errors (4 significant figures), energy error
    /// and the fitted orders (3 significant figures); for a tolerance sweep,
    /// the tolerance, the study's L1 errors, the substeps taken and rejected,
    /// the energy error, the orders and the substeps' slope.
    pub fn golden_table(&self) -> String {
        if self.spec.axis() == Axis::Tolerance {
            return self.tolerance_golden_table();
        }
        let mut table = String::from("variant,particles,l1_rho,l1_v,l1_p,energy_error\n");
        for case in &self.cases {
            let s = &case.summary;
            let l1 = s.l1.unwrap_or(L1Errors::MISSING);
            table += &format!(
                "{},{},{:.3e},{:.3e},{:.3e},{:.3e}\n",
                case.variant, s.particles, l1.rho, l1.v, l1.p, s.energy_error
            );
        }
        if !self.spec.golden_figures.is_empty() {
            table += &format!(
                "\nvariant,particles,{}\n",
                self.spec.golden_figures.join(",")
            );
            for case in &self.cases {
                let s = &case.summary;
                table += &format!("{},{}", case.variant, s.particles);
                for name in &self.spec.golden_figures {
                    table += &format!(",{:.3e}", case.figure(name));
                }
                table += "\n";
            }
        }
        table += &self.order_lines();
        table
    }

    fn tolerance_golden_table(&self) -> String {
        let quantities = &self.spec.quantities;
        let mut table = String::from("variant,tolerance");
        for q in quantities {
            table += &format!(",l1_{}", q.name());
        }
        table += ",substeps,rejected,energy_error\n";
        for case in &self.cases {
            let (taken, rejected) = case.substeps();
            table += &format!("{},{:e}", case.variant, case.resolution());
            for &q in quantities {
                table += &format!(",{:.3e}", case.error(q));
            }
            table += &format!(",{taken},{rejected},{:.3e}\n", case.summary.energy_error);
        }
        table += &self.order_lines();
        table += "\nvariant,substeps_order\n";
        for row in &self.substeps {
            table += &format!("{},{}\n", row.variant, significant(row.fit.order, 3));
        }
        table
    }

    /// The fitted orders, 3 significant figures.
    fn order_lines(&self) -> String {
        let mut table = String::from("\nvariant,quantity,order\n");
        for row in &self.orders {
            table += &format!(
                "{},{},{}\n",
                row.variant,
                row.quantity.name(),
                significant(row.fit.order, 3)
            );
        }
        table
    }

    /// The phase breakdown of the largest case.
    pub fn largest_phases(&self) -> PhaseTimings {
        self.largest.summary.phase_seconds
    }

    /// Each variant's largest case, in the study's order (what each costs
    /// where the variants differ in their physics, not only in a setting).
    pub fn largest_per_variant(&self) -> Vec<&CaseResult> {
        let mut largest: Vec<&CaseResult> = Vec::new();
        for case in &self.cases {
            match largest.iter_mut().find(|c| c.variant == case.variant) {
                Some(slot) if slot.summary.particles < case.summary.particles => *slot = case,
                Some(_) => {}
                None => largest.push(case),
            }
        }
        largest
    }
}

/// `value` rounded to `digits` significant figures, in plain decimal notation.
pub fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return value.to_string();
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
}

/// What the convergence gate says of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GateVerdict {
    Passes,
    /// No variant is gated: shown, not checked.
    NotGated,
    Fails(Vec<String>),
}

/// Refuses a study whose outcome fails its gate (a study that is not gated
/// is not refused, nor said to pass).
pub fn enforce_gate(outcome: &StudyOutcome) -> Result<(), StudyError> {
    match outcome.gate() {
        GateVerdict::Passes | GateVerdict::NotGated => Ok(()),
        GateVerdict::Fails(failures) => Err(StudyError::Gate {
            study: outcome.spec.name.clone(),
            failures,
        }),
    }
}
