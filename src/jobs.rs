//! The driver's jobs over many studies: the main job (every study's sweep
//! at a tier, each published into `reports/<study>/`, the performance
//! section, then `reports/REPORT.md`) and the report assembled from
//! finished cases. The command line (`bin/study.rs`) parses and shows
//! progress; what a job does is here.

use crate::bench::{self, BenchError, Performance};
use crate::exact::lagrangian::SameModelError;
use crate::gauges::SameModelFigures;
use crate::io::{self, WriteError};
use crate::report::page::{self, Published, Section, SummaryRow};
use crate::report::ReportError;
use crate::simulation::{case_store, CODE_HASH};
use crate::study::{self, Progress, Study, StudyError, StudyOutcome, SweepOptions, Tier};
use std::path::{Path, PathBuf};

/// Where the main job keeps the performance section's measurements, for
/// later reports to show them again.
pub const PERFORMANCE_FILE: &str = "reports/performance.json";

/// Where the report is written.
pub const REPORT_FILE: &str = "reports/REPORT.md";

/// The folders the main job's studies are found in, in the report's order.
const STUDY_FOLDERS: [&str; 2] = ["studies", "studies/hard"];

/// Why a job could not finish.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// A study could not be loaded, run or assembled.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A study's figures, results or section could not be written.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The performance could not be measured.
    #[error(transparent)]
    Bench(#[from] BenchError),
    /// A study's same model could not be run on its Lagrangian line.
    #[error("{}: key `same_model`: the Lagrangian line: {cause}", .file.display())]
    SameModel {
        /// The study file.
        file: PathBuf,
        /// Why.
        cause: SameModelError,
    },
    /// A folder of study files could not be listed.
    #[error("{folder}/: cannot list the study files: {cause}")]
    Folder {
        /// The folder.
        folder: String,
        /// Why.
        cause: std::io::Error,
    },
    /// Some studies' cases are not finished (`report` runs no case).
    #[error("{}", .0.join("\n"))]
    Unfinished(Vec<String>),
    /// A case the study shares among processes (`[processes]`) failed as
    /// an MPI job.
    #[error("{}: key `processes`: case `{case}` as an MPI job (`{command}`): {reason}", .file.display())]
    SharedCase {
        /// The study file.
        file: PathBuf,
        /// The case's id.
        case: String,
        /// The command that ran it.
        command: String,
        /// Why it failed.
        reason: String,
    },
}

/// How a job runs its studies.
pub struct JobOptions<'a> {
    /// This binary, which runs the benchmarks and the cases shared among
    /// processes.
    pub exe: &'a Path,
    /// How far each sweep goes.
    pub tier: Tier,
    /// Worker threads (`None`: one per core).
    pub threads: Option<usize>,
    /// Whether cases write VTK snapshots.
    pub vtk: bool,
    /// The revision the figures and sections are labelled with.
    pub revision: &'a str,
    /// Called while a case runs and when it is done.
    pub progress: &'a (dyn Fn(Progress) + Sync),
}

/// Every study the main job runs, in order: `studies/*.study.toml`, then
/// the hard-case suite in `studies/hard/`.
pub fn main_job_studies() -> Result<Vec<Study>, JobError> {
    let mut files = Vec::new();
    for folder in STUDY_FOLDERS {
        let listed = std::fs::read_dir(folder).map_err(|cause| JobError::Folder {
            folder: folder.to_string(),
            cause,
        })?;
        let mut found: Vec<PathBuf> = listed
            .filter_map(|entry| entry.ok().map(|e| e.path()))
            .filter(|path| path.to_string_lossy().ends_with(".study.toml"))
            .collect();
        found.sort();
        files.extend(found);
    }
    Ok(files
        .iter()
        .map(|path| Study::load(path))
        .collect::<Result<Vec<_>, _>>()?)
}

/// `reports/<study>`: its results, figures, section and cases.
pub fn study_folder(study: &Study) -> PathBuf {
    Path::new("reports").join(&study.spec.name)
}

/// A study's sweep into its folder, then published there (unless a higher
/// tier's section is kept).
pub fn sweep(study: &Study, options: &JobOptions) -> Result<(StudyOutcome, Published), JobError> {
    let sweep = SweepOptions {
        tier: options.tier,
        out: study_folder(study),
        threads: options.threads,
        vtk: options.vtk,
        progress: options.progress,
    };
    // the same model first: a run that fails stops before the sweep's cases
    let same_model = same_model(study, options.tier)?;
    run_shared_cases(study, options)?;
    let mut outcome = study::sweep(study, &sweep)?;
    outcome.same_model = same_model;
    let published = page::publish(&sweep.out, study, &outcome, options.revision)?;
    Ok((outcome, published))
}

/// Runs the cases the study shares among processes (`[processes]`) as MPI
/// jobs of this binary, `mpirun -np P study sweep STUDY --case ID`, the
/// machine's cores shared among the processes (or the job's threads each,
/// where given); each keeps its case in the study's folder, where the sweep
/// then finds it. A case kept there already is not run again, and a build
/// without MPI leaves them to the sweep, on one process.
fn run_shared_cases(study: &Study, options: &JobOptions) -> Result<(), JobError> {
    if !cfg!(feature = "mpi") {
        return Ok(());
    }
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let cases = study_folder(study).join("cases");
    for case in study.cases(options.tier) {
        let kept = || case_store::read_summary(&cases.join(&case.id), &case.scene).is_some();
        if case.processes < 2 || kept() {
            continue;
        }
        let threads = options.threads.unwrap_or((cores / case.processes).max(1));
        let mut command = std::process::Command::new("mpirun");
        command
            .args(["--oversubscribe", "-np", &case.processes.to_string()])
            .arg(options.exe)
            .arg("sweep")
            .arg(&study.file)
            .args(["--case", &case.id, &format!("--{}", options.tier.name())])
            .args(["--threads", &threads.to_string()]);
        if !options.vtk {
            command.arg("--no-vtk");
        }
        let shown = format!("{command:?}").replace('"', "");
        let fail = |reason: String| JobError::SharedCase {
            file: study.file.clone(),
            case: case.id.clone(),
            command: shown.clone(),
            reason,
        };
        let status = command
            .status()
            .map_err(|e| fail(format!("mpirun could not be started: {e}")))?;
        if !status.success() {
            return Err(fail(format!("it ended with {status}")));
        }
    }
    Ok(())
}

/// The same model's figures on a Lagrangian line, where the study asks for
/// them and its folder does not keep a higher tier's section: from its
/// first variant's scene at the tier (a reference for the report, seconds,
/// which the gate's sweep does not run).
fn same_model(study: &Study, tier: Tier) -> Result<Option<SameModelFigures>, JobError> {
    let (Some(zoning), Some(first)) = (study.spec.same_model, study.variants.first()) else {
        return Ok(None);
    };
    let kept = page::read_section(&study_folder(study)).is_some_and(|s| s.outranks(study, tier));
    if kept {
        return Ok(None);
    }
    SameModelFigures::of(first.scene_at(tier), zoning)
        .map(Some)
        .map_err(|cause| JobError::SameModel {
            file: study.file.clone(),
            cause,
        })
}

/// What the main job did: each study's outcome and how it was published.
pub struct MainJob {
    /// Each study's sweep, in order.
    pub outcomes: Vec<StudyOutcome>,
    /// Each study's folder after the sweep: written, or a higher tier's kept.
    pub published: Vec<Published>,
}

impl MainJob {
    /// The summary table's rows of the sweeps this job ran.
    pub fn rows(&self, revision: &str) -> Vec<SummaryRow> {
        self.outcomes
            .iter()
            .map(|outcome| SummaryRow::of(outcome, revision))
            .collect()
    }
}

/// The main job: every study's sweep at the tier, the performance section
/// (measured by `study bench` runs of `options.exe` at the quick and full tiers,
/// else the one measured last), then REPORT.md from every study's section.
pub fn main_job(options: &JobOptions) -> Result<MainJob, JobError> {
    let studies = main_job_studies()?;
    let (mut outcomes, mut published) = (Vec::new(), Vec::new());
    for study in &studies {
        let (outcome, kept) = sweep(study, options)?;
        outcomes.push(outcome);
        published.push(kept);
    }
    let kept = read_performance().filter(|p| p.tier > options.tier && p.code_hash == CODE_HASH);
    let performance = match (kept, options.tier) {
        (Some(kept), _) => Some(kept),
        (None, Tier::Smoke) => read_performance(),
        (None, tier) => {
            let measured = bench::measure(options.exe, &outcomes, tier, options.revision)?;
            io::write_json(Path::new(PERFORMANCE_FILE), &measured)?;
            Some(measured)
        }
    };
    write_report(&studies, performance.as_ref())?;
    Ok(MainJob {
        outcomes,
        published,
    })
}

/// The performance the main job measured last, if any.
pub fn read_performance() -> Option<Performance> {
    let text = std::fs::read_to_string(PERFORMANCE_FILE).ok()?;
    serde_json::from_str(&text).ok()
}

/// REPORT.md from the sections of `studies` (those that have one) and the
/// performance section.
pub fn write_report(studies: &[Study], performance: Option<&Performance>) -> Result<(), JobError> {
    let sections: Vec<Section> = studies
        .iter()
        .filter_map(|study| page::read_section(&study_folder(study)))
        .collect();
    let text = page::page(&sections, performance);
    io::write_atomic(Path::new(REPORT_FILE), text.as_bytes())?;
    Ok(())
}

/// Each study assembled from its finished cases at the tier (running none;
/// a study's same model, a reference, runs) and published; names every
/// case that is not finished.
pub fn rebuild(
    studies: &[Study],
    tier: Tier,
    revision: &str,
) -> Result<Vec<StudyOutcome>, JobError> {
    let (mut outcomes, mut unfinished) = (Vec::new(), Vec::new());
    for study in studies {
        let options = SweepOptions {
            tier,
            out: study_folder(study),
            threads: None,
            vtk: false,
            progress: &|_| {},
        };
        match study::report(study, &options) {
            Ok(mut outcome) => {
                outcome.same_model = same_model(study, tier)?;
                page::publish(&options.out, study, &outcome, revision)?;
                outcomes.push(outcome);
            }
            Err(error @ StudyError::Unfinished { .. }) => unfinished.push(error.to_string()),
            Err(error) => return Err(error.into()),
        }
    }
    if !unfinished.is_empty() {
        return Err(JobError::Unfinished(unfinished));
    }
    Ok(outcomes)
}

/// Refuses the first outcome whose gate fails.
pub fn enforce_gates(outcomes: &[StudyOutcome]) -> Result<(), StudyError> {
    outcomes.iter().try_for_each(study::enforce_gate)
}
