//! The study file's types: what it sweeps, its variants, its gate.

use super::Quantity;
use crate::exact::lagrangian::Zoning;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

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
    /// Particle counts of the smoke sweep (the main job's default): the
    /// fewest and smallest that still fit an order; the quick sweep's
    /// where the study gives none.
    #[serde(default)]
    pub smoke_counts: Vec<usize>,
    /// Tolerances of the kinetics (`effects.kinetics.tolerance`) of the full
    /// sweep, instead of counts: a sweep of the tolerance at the scene's
    /// particle count.
    #[serde(default)]
    pub tolerances: Vec<f64>,
    /// Tolerances of the quick sweep.
    #[serde(default)]
    pub quick_tolerances: Vec<f64>,
    /// Tolerances of the smoke sweep; the quick sweep's where none are given.
    #[serde(default)]
    pub smoke_tolerances: Vec<f64>,
    /// Dotted scene keys set in every variant's scene at the smoke tier
    /// alone, as a variant's `set` (e.g. a refined reference's particles,
    /// kept in proportion to the smoke counts).
    #[serde(default)]
    pub smoke_set: BTreeMap<String, toml::Value>,
    /// Scene settings varied on top of the scene file; none means the scene as it is.
    #[serde(default)]
    pub variants: Vec<VariantSpec>,
    /// The quantities whose errors are fitted and gated.
    pub quantities: Vec<Quantity>,
    pub gate: Gate,
    /// The accuracy whose cost is read off the work-precision fit, per quantity name.
    #[serde(default)]
    pub cost_target: BTreeMap<String, f64>,
    /// The part of the report the study belongs to (the hard-case suite,
    /// `studies/hard/`, is `hard`: the report lists how each of its cases
    /// held up in "Hard cases").
    #[serde(default)]
    pub part: Part,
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
    /// The same model on a Lagrangian line beside the particles, in a study
    /// of gauges: its figures and their errors in the report's section.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub same_model: Option<Zoning>,
    /// The large cases run as MPI jobs, where the build has MPI.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub processes: Option<SharedCases>,
}

/// `[processes]`: the cases of at least `from_particles` particles run as
/// MPI jobs of `count` processes (`mpirun -np count study sweep STUDY
/// --case ID`) where the build has MPI, else on one process: a run shared
/// among processes gives the bits of the run on one, sooner.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SharedCases {
    pub from_particles: usize,
    pub count: usize,
}

impl SharedCases {
    /// The processes a case of `particles` particles runs on.
    pub fn for_particles(&self, particles: usize) -> usize {
        if particles >= self.from_particles {
            self.count
        } else {
            1
        }
    }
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
    pub(super) fn expand(&self, variants: &[VariantSpec]) -> Vec<VariantSpec> {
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
    pub(super) fn validate(&self, quantities: &[Quantity]) -> Result<(), (&'static str, String)> {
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

pub(super) fn gated_by_default() -> bool {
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

/// The parts of the report, in their order of interest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// The reference paper's cases: its Sedov blast and TNT slab.
    Paper,
    /// Blasts beyond the paper's (3D, spherical, a charge in air).
    Blast,
    /// What each method and effect buys, on textbook problems.
    #[default]
    Verification,
    /// Chemical kinetics: reactors, ZND, a kinetics-driven detonation.
    Kinetics,
    /// Scenes chosen to break a solver.
    Hard,
}

impl Part {
    /// Every part, in the report's order.
    pub const ALL: [Part; 5] = [
        Part::Paper,
        Part::Blast,
        Part::Verification,
        Part::Kinetics,
        Part::Hard,
    ];

    /// The part's heading in the report.
    pub fn title(self) -> &'static str {
        match self {
            Part::Paper => "The paper's cases",
            Part::Blast => "Blasts beyond the paper",
            Part::Verification => "Methods and effects",
            Part::Kinetics => "Kinetics",
            Part::Hard => "Hard cases",
        }
    }
}

/// How far a sweep goes: the smoke sweep (the main job's default, minutes),
/// the quick sweep (CI's gate) or the full sweep (every count).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tier {
    /// The smallest counts that still fit an order.
    Smoke,
    /// CI's gate.
    Quick,
    /// Every count.
    Full,
}

impl Tier {
    /// "smoke", "quick" or "full".
    pub fn name(self) -> &'static str {
        match self {
            Tier::Smoke => "smoke",
            Tier::Quick => "quick",
            Tier::Full => "full",
        }
    }
}

impl StudySpec {
    /// The counts of a sweep of the particle count at `tier` (of the study
    /// file, before a variant's own full counts).
    pub fn counts(&self, tier: Tier) -> &[usize] {
        match tier {
            Tier::Smoke if !self.smoke_counts.is_empty() => &self.smoke_counts,
            Tier::Smoke | Tier::Quick => &self.quick_counts,
            Tier::Full => &self.counts,
        }
    }

    /// The tolerances of a sweep of the kinetics' tolerance at `tier`.
    pub fn tolerances(&self, tier: Tier) -> &[f64] {
        match tier {
            Tier::Smoke if !self.smoke_tolerances.is_empty() => &self.smoke_tolerances,
            Tier::Smoke | Tier::Quick => &self.quick_tolerances,
            Tier::Full => &self.tolerances,
        }
    }

    /// What the study sweeps.
    pub fn axis(&self) -> Axis {
        if self.tolerances.is_empty() && self.quick_tolerances.is_empty() {
            Axis::Particles
        } else {
            Axis::Tolerance
        }
    }
}
