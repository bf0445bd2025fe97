//! Studies: sweeps of one scene over particle counts (and variants), the
//! fitted convergence orders, what accuracy costs in time, and the gate that
//! fails when convergence gets worse. A study of the kinetics sweeps its
//! substep tolerance instead, at the scene's particle count: the errors'
//! slope against the tolerance, the substeps it took and the chemistry's
//! time. Finished cases are kept on disk and reused, so an interrupted
//! sweep resumes where it stopped.
//!
//! One file per idea: `spec` the study file's types, `load` reading and
//! checking a study, `cases` its cases, which of them a process runs, and
//! the sweep assembled from them, `fits` the fitted orders and costs,
//! `gate` the convergence gate, `golden` the golden table and results.csv.

mod cases;
mod fits;
mod gate;
mod golden;
mod load;
mod spec;

pub use cases::{
    profile, report, run_cases, select, sweep, Case, PeakHistory, Profile, Progress, Selection,
    SweepOptions,
};
pub use fits::{CostRow, OrderRow, SubstepRow};
pub use gate::{enforce_gate, GateVerdict};
pub use golden::{significant, write_results};
pub use spec::{
    Axis, Gate, Part, PeerErrors, Point, Scan, StudySpec, SubstepBound, Tier, VariantSpec,
};

use crate::exact::ExactError;
use crate::io::WriteError;
use crate::metrics::{FitError, L1Errors};
use crate::output::SnapshotError;
use crate::scene::{Scene, SceneError};
use crate::simulation::{RunError, Summary, ThreadsError};
use crate::snapshot::Snapshot;
use crate::solver::PhaseTimings;
use crate::vtk::VtkError;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::PathBuf;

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
    #[error("{}: the first process of the run could not claim or read the case", case.display())]
    Unshared { case: PathBuf },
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
    /// The scene at the smoke tier: `scene` with the study's `smoke_set`.
    pub smoke_scene: Scene,
    pub gated: bool,
    /// The full sweep's counts when not the study's.
    pub counts: Option<Vec<usize>>,
}

impl Variant {
    /// The variant's scene in a sweep of `tier`.
    pub fn scene_at(&self, tier: Tier) -> &Scene {
        match tier {
            Tier::Smoke => &self.smoke_scene,
            Tier::Quick | Tier::Full => &self.scene,
        }
    }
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

/// Everything a sweep found.
#[derive(Clone, Debug)]
pub struct StudyOutcome {
    pub spec: StudySpec,
    pub scene_name: String,
    /// How far the sweep went.
    pub tier: Tier,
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
    /// The TNT charge whose Kingery–Bulmash figures the gauges are compared
    /// with, where the first variant's scene names one.
    pub charge: Option<crate::scene::KingeryBulmash>,
    /// The largest case's gauge records (empty without gauges).
    pub largest_gauges: Vec<crate::gauges::Record>,
    /// The same model's figures on a Lagrangian line, where the study asks
    /// for them (`same_model`): `study::sweep` leaves them out (the gate's
    /// sweep), `jobs::sweep` and `jobs::rebuild` fill them in.
    pub same_model: Option<crate::gauges::SameModelFigures>,
}

impl Study {
    /// A fingerprint of everything the study's numbers depend on besides
    /// the code: its file and every variant's scene.
    pub fn hash(&self) -> String {
        let spec = serde_json::to_string(&self.spec).expect("study files serialise");
        let scenes: Vec<String> = self.variants.iter().map(|v| v.scene.hash()).collect();
        let digest = Sha256::digest(format!("{spec}{}", scenes.join(",")).as_bytes());
        digest.iter().take(8).map(|b| format!("{b:02x}")).collect()
    }
}

impl StudyOutcome {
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
