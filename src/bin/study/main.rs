//! The command-line driver: parses the command and dispatches it to the
//! library (`jobs` for the main job and reports, `study` for one sweep,
//! `simulation` for one run, `exact::print` for the exact solutions),
//! showing progress on a terminal.

// `!(x > 0.0)` on purpose: NaN arguments must be refused too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod processes;
mod progress;
mod scaling;

use anyhow::{bail, Context, Result};
use blastsph::exact::cj::TaylorWave;
use blastsph::exact::kingery_bulmash::FreeAirBlast;
use blastsph::exact::lagrangian::Zoning;
use blastsph::exact::print;
use blastsph::exact::riemann::Primitive;
use blastsph::exact::riemann_eos::{EosRiemannProblem, Fluid};
use blastsph::exact::sedov::{Geometry, SedovSolution};
use blastsph::exact::znd::{ZndProblem, ZndSolution};
use blastsph::gauges::{figures_json, SameModelFigures};
use blastsph::io;
use blastsph::jobs::{self, JobOptions};
use blastsph::materials::{IdealGas, Jwl};
use blastsph::output;
use blastsph::ranks::Ranks;
use blastsph::report::page;
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunError};
use blastsph::solver::StepMode;
use blastsph::study::{self, Selection, Study, SweepOptions, Tier};
use blastsph::vtk;
use clap::{Args, Parser, Subcommand};
use progress::{CaseProgress, RunProgress};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Parser)]
#[command(
    version,
    about = "blastsph: SPH for explosions, verified against exact solutions"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a command: the main job's tier (default: the smoke sweep).
    #[command(flatten)]
    tier: TierFlags,
    /// Write no VTK snapshots (series.pvd and one .vtu per output time) beside the CSV files.
    #[arg(long, global = true)]
    no_vtk: bool,
}

/// How far a sweep goes: at most one of `--smoke`, `--quick`, `--full`.
#[derive(Args)]
struct TierFlags {
    /// The smoke sweep: each study's smallest counts that still fit an order.
    #[arg(long, conflicts_with_all = ["quick", "full"])]
    smoke: bool,
    /// The quick sweep (CI's gate).
    #[arg(long, conflicts_with = "full")]
    quick: bool,
    /// The full sweep: every count.
    #[arg(long)]
    full: bool,
}

impl TierFlags {
    /// The tier the flags name, or `default` without one.
    fn tier(&self, default: Tier) -> Tier {
        match (self.smoke, self.quick, self.full) {
            (true, _, _) => Tier::Smoke,
            (_, true, _) => Tier::Quick,
            (_, _, true) => Tier::Full,
            _ => default,
        }
    }
}

// Every command takes a negative number as a value (`allow_negative_numbers`):
// `--time -1` is then refused as out of range, not as an unexpected argument.
#[derive(Subcommand)]
enum Command {
    /// Sweep a study (the full sweep unless a tier is given); writes
    /// reports/STUDY/ (results.csv, figures, section.json).
    #[command(allow_negative_numbers = true)]
    Sweep {
        study: PathBuf,
        #[command(flatten)]
        tier: TierFlags,
        /// Print the sweep's case ids, one per line, and run nothing.
        #[arg(long, conflicts_with_all = ["case", "shard"])]
        list: bool,
        /// Run only the case of this id (see --list); `study report` then
        /// assembles the sweep from the finished cases.
        #[arg(long, conflicts_with = "shard")]
        case: Option<String>,
        /// I/N: run every N-th case from the I-th (I from 0), one of N
        /// processes that share reports/STUDY/cases/; then `study report`.
        #[arg(long, value_parser = parse_shard, allow_hyphen_values = true)]
        shard: Option<Selection>,
        #[command(flatten)]
        threads: Threads,
    },
    /// Rebuild each study's results.csv, figures and section from its
    /// finished cases, running none (a study's same model, a reference,
    /// runs), and with no study named
    /// reports/REPORT.md; names the cases that are not finished. Named
    /// studies take the full sweep unless a tier is given (as `sweep`),
    /// the main job's studies the smoke sweep (as the main job).
    Report {
        /// Study files (default: every study the main job runs).
        studies: Vec<PathBuf>,
        #[command(flatten)]
        tier: TierFlags,
    },
    /// Run one scene; writes DIR/final.csv, DIR/summary.json and the VTK
    /// snapshots DIR/series.pvd, DIR/snapshot-KK.vtu.
    #[command(allow_negative_numbers = true)]
    Run {
        scene: PathBuf,
        /// Override the scene's particle count.
        #[arg(long)]
        particles: Option<usize>,
        /// Output folder (default: reports/runs/SCENE_NAME).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        threads: Threads,
    },
    /// Print an exact solution as CSV.
    #[command(subcommand)]
    Exact(ExactCommand),
    /// Measure solver throughput (particle-steps per second, the phases'
    /// shares) and peak memory on a scene's run (the 2D Sedov blast by default).
    #[command(allow_negative_numbers = true)]
    Bench {
        #[arg(default_value = "studies/sedov.toml")]
        scene: PathBuf,
        #[arg(long)]
        particles: Option<usize>,
        /// Steps to time after set-up, at least 1 (default: the whole run to the end time).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        steps: Option<u64>,
        /// `global` or `individual`: the scene's `time_step.mode` replaced.
        #[arg(long, value_parser = parse_step_mode)]
        step_mode: Option<StepMode>,
        #[command(flatten)]
        threads: Threads,
        /// Process counts, e.g. 1,2,4: the bench run under `mpirun -np P`
        /// for each (one thread each; a build with `--features mpi`), and
        /// what each measured printed side by side.
        #[arg(long, value_delimiter = ',')]
        ranks: Vec<usize>,
    },
}

/// `I/N` with 0 ≤ I < N.
fn parse_shard(text: &str) -> Result<Selection> {
    let (index, count) = text
        .split_once('/')
        .with_context(|| format!("`{text}` is not a shard: give I/N, e.g. 0/4"))?;
    let number = |part: &str, what: &str| -> Result<usize> {
        part.trim()
            .parse()
            .with_context(|| format!("`{text}`: {what} `{part}` is not a whole number"))
    };
    let (index, count) = (number(index, "I")?, number(count, "N")?);
    if count == 0 || index >= count {
        bail!("`{text}`: the shard I/N needs N ≥ 1 and 0 ≤ I < N");
    }
    Ok(Selection::Shard { index, count })
}

/// What `parse_step_mode` reads as `mode`.
fn step_mode_name(mode: StepMode) -> &'static str {
    match mode {
        StepMode::Global => "global",
        StepMode::Individual => "individual",
    }
}

fn parse_step_mode(text: &str) -> Result<StepMode> {
    match text {
        "global" => Ok(StepMode::Global),
        "individual" => Ok(StepMode::Individual),
        _ => bail!("`{text}` is not a step mode: `global` or `individual`"),
    }
}

#[derive(Args)]
struct Threads {
    /// Worker threads, 1 to 1024 (default: one per core).
    #[arg(long, value_parser = parse_threads)]
    threads: Option<usize>,
}

/// A thread count in 1..=MAX_THREADS (see there why it is bounded).
fn parse_threads(text: &str) -> Result<usize> {
    let max = simulation::MAX_THREADS;
    let n: usize = text
        .parse()
        .with_context(|| format!("`{text}` is not a whole number of threads"))?;
    if !(1..=max).contains(&n) {
        bail!("{n} threads: give 1 to {max}");
    }
    Ok(n)
}

#[derive(Subcommand)]
enum ExactCommand {
    /// Exact Riemann problem (Toro), an ideal gas or JWL products on each
    /// side: CSV x,rho,v,p.
    #[command(allow_negative_numbers = true)]
    Riemann {
        /// Left state RHO,U,P.
        #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
        left: Primitive,
        /// Right state RHO,U,P.
        #[arg(long, value_parser = parse_state, allow_hyphen_values = true)]
        right: Primitive,
        /// γ of a side that names no EOS.
        #[arg(long)]
        gamma: Option<f64>,
        /// The left side's EOS: ideal:GAMMA or jwl:tnt.
        #[arg(long, value_parser = Fluid::parse)]
        left_eos: Option<Fluid>,
        /// The right side's EOS: ideal:GAMMA or jwl:tnt.
        #[arg(long, value_parser = Fluid::parse)]
        right_eos: Option<Fluid>,
        #[arg(long)]
        time: f64,
        /// Position of the initial discontinuity.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        x0: f64,
        #[arg(long, default_value_t = -0.5, allow_hyphen_values = true)]
        xmin: f64,
        #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
        xmax: f64,
        #[arg(long, default_value_t = 201)]
        points: usize,
    },
    /// Sedov–Taylor similarity solution: CSV r,rho,v,p from the centre to the
    /// shock (the last row is the post-shock state). Planar convention (Kamm &
    /// Timmes 2007): E is the energy of one half space x ≥ 0, so a slab that
    /// blasts both ways carries 2E.
    #[command(allow_negative_numbers = true)]
    Sedov {
        #[arg(long)]
        gamma: f64,
        #[arg(long, value_parser = parse_geometry)]
        geometry: Geometry,
        #[arg(long)]
        energy: f64,
        #[arg(long)]
        rho0: f64,
        #[arg(long)]
        time: f64,
        #[arg(long, default_value_t = 201)]
        points: usize,
        /// Print JSON {alpha, r_shock, rho2, v2, p2} instead of the profile.
        #[arg(long)]
        summary: bool,
    },
    /// A 1D scene's gauges as the same model records them on a Lagrangian
    /// line (von Neumann–Richtmyer, each explosive detonated at once at
    /// constant volume): each gauge's arrival, peak, impulses and durations,
    /// and their errors against Kingery–Bulmash where the scene compares
    /// with it, and the line's energy error |ΔE| / E₀, as JSON. It tells
    /// the model's own error from the particles'.
    SameModel {
        /// The scene file.
        scene: PathBuf,
        /// Equal zones across the innermost region (the charge).
        #[arg(long, default_value_t = 20)]
        charge_zones: usize,
        /// Each zone outside it this factor wider than the one inside.
        #[arg(long, default_value_t = 1.003)]
        grading: f64,
    },
    /// The Kingery–Bulmash fits (ARBRL-TR-02555, 1984) of a spherical
    /// free-air burst of TNT: the peak incident overpressure, the
    /// positive-phase impulse, the arrival time and the positive-phase
    /// duration at a distance, in SI units; a scaled distance outside the
    /// fits' range is refused.
    #[command(allow_negative_numbers = true)]
    KingeryBulmash {
        /// The charge's TNT mass, kg.
        #[arg(long)]
        mass: f64,
        /// The distance from the charge's centre, m.
        #[arg(long)]
        distance: f64,
        /// Print JSON {scaled_distance, overpressure, impulse, arrival, duration}.
        #[arg(long)]
        summary: bool,
    },
    /// Chapman–Jouguet state of a JWL explosive (defaults: TNT, the paper's
    /// Table 1, SI units): JSON {D, p, rho, u} and the plateau behind the Taylor wave.
    #[command(allow_negative_numbers = true)]
    Cj {
        #[command(flatten)]
        explosive: Explosive,
    },
    /// The exact detonation profile started at x = 0 (CJ front, Taylor wave,
    /// products at rest): CSV x,rho,v,p for x from 0 to the end of the slab.
    #[command(allow_negative_numbers = true)]
    Taylor {
        #[arg(long)]
        time: f64,
        /// Length of the slab beyond the detonation plane.
        #[arg(long, default_value_t = 0.1)]
        length: f64,
        #[arg(long, default_value_t = 201)]
        points: usize,
        #[command(flatten)]
        explosive: Explosive,
    },
    /// The steady ZND detonation of a polytropic gas with one-step
    /// Arrhenius heat release, r = k (1 − λ)^ν exp(−E_a ρ/p): CSV
    /// x,lambda,rho,u,p (x behind the shock, u in the lab frame, the shock
    /// running into gas at rest), from the shock to the reaction's end (ten
    /// half-reaction lengths when it never ends).
    #[command(allow_negative_numbers = true)]
    Znd {
        #[arg(long)]
        gamma: f64,
        /// Heat of reaction per unit mass.
        #[arg(long)]
        q: f64,
        #[arg(long)]
        rho0: f64,
        /// Pressure ahead of the shock (0: the strong-detonation limit).
        #[arg(long)]
        p0: f64,
        /// Rate constant.
        #[arg(long)]
        k: f64,
        /// Reaction order ν.
        #[arg(long)]
        order: f64,
        /// Activation energy E_a, in units of p/ρ.
        #[arg(long)]
        activation: f64,
        /// (D / D_CJ)².
        #[arg(long, default_value_t = 1.0)]
        overdrive: f64,
        #[arg(long, default_value_t = 201)]
        points: usize,
        /// Print JSON {d_cj, d, rho_vn, u_vn, p_vn, rho_cj, u_cj, p_cj,
        /// half_reaction_length, reaction_length} instead of the profile.
        #[arg(long)]
        summary: bool,
    },
}

/// JWL parameters and detonation energy; the defaults are TNT (the paper's Table 1).
#[derive(Args)]
struct Explosive {
    #[arg(long, default_value_t = Jwl::TNT.a)]
    a: f64,
    #[arg(long, default_value_t = Jwl::TNT.b)]
    b: f64,
    #[arg(long, default_value_t = Jwl::TNT.r1)]
    r1: f64,
    #[arg(long, default_value_t = Jwl::TNT.r2)]
    r2: f64,
    #[arg(long, default_value_t = Jwl::TNT.omega)]
    omega: f64,
    #[arg(long, default_value_t = Jwl::TNT.rho0)]
    rho0: f64,
    /// Detonation energy per unit mass.
    #[arg(long, default_value_t = 4.29e6)]
    e0: f64,
}

impl Explosive {
    fn jwl(&self) -> Jwl {
        Jwl {
            a: self.a,
            b: self.b,
            r1: self.r1,
            r2: self.r2,
            omega: self.omega,
            rho0: self.rho0,
            cv: None,
        }
    }
}

fn parse_geometry(text: &str) -> Result<Geometry, String> {
    match text {
        "planar" => Ok(Geometry::Planar),
        "cylindrical" => Ok(Geometry::Cylindrical),
        "spherical" => Ok(Geometry::Spherical),
        _ => Err(format!(
            "`{text}`: expected planar, cylindrical or spherical"
        )),
    }
}

fn parse_state(text: &str) -> Result<Primitive, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>().map_err(|e| format!("`{v}`: {e}")))
        .collect::<Result<_, _>>()?;
    match values[..] {
        [rho, v, p] => Ok(Primitive { rho, v, p }),
        _ => Err(format!("expected RHO,U,P (three numbers), got `{text}`")),
    }
}

fn main() {
    if let Err(error) = run(Cli::parse()) {
        // of several processes a launcher started, the first speaks for all
        if processes::launched_as() == 0 {
            eprintln!("error: {error:#}");
        }
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    let vtk = !cli.no_vtk;
    // what may be shared among the processes of an MPI job: a run, its
    // benchmark, and the cases of a sweep (which its report assembles)
    let shared = match &cli.command {
        Some(Command::Run { .. } | Command::Bench { .. }) => true,
        Some(Command::Sweep {
            case, shard, list, ..
        }) => (case.is_some() || shard.is_some()) && !list,
        _ => false,
    };
    if !shared {
        processes::refuse_many()?;
    }
    match cli.command {
        None => main_job(cli.tier.tier(Tier::Smoke), vtk),
        Some(Command::Sweep {
            study,
            tier,
            list,
            case,
            shard,
            threads,
        }) => {
            let study = Study::load(&study)?;
            let tier = tier.tier(Tier::Full);
            if list {
                for case in study.cases(tier) {
                    println!("{}", case.id);
                }
                return Ok(());
            }
            let progress = CaseProgress::new();
            let exe = std::env::current_exe()?;
            let options = JobOptions {
                exe: &exe,
                tier,
                threads: threads.threads,
                vtk,
                revision: &git_revision(),
                progress: &|event| progress.show(event),
            };
            match case.map(Selection::Case).or(shard) {
                Some(selection) => {
                    let sweep = SweepOptions {
                        tier,
                        out: jobs::study_folder(&study),
                        threads: threads.threads,
                        vtk,
                        progress: options.progress,
                    };
                    let ranks = processes::start()?;
                    let ran = study::run_cases(&study, &sweep, &selection, &ranks);
                    progress.finish();
                    processes::end(ran.map_err(anyhow::Error::from), &*ranks)?;
                }
                None => {
                    let (outcome, _) = jobs::sweep(&study, &options)?;
                    progress.finish();
                    println!("{}", outcome.golden_table());
                    study::enforce_gate(&outcome)?;
                }
            }
            Ok(())
        }
        Some(Command::Report { studies, tier }) => rebuild_reports(&studies, &tier),
        Some(Command::Run {
            scene,
            particles,
            out,
            threads,
        }) => {
            let ranks = processes::start()?;
            let result = run_scene(&scene, (particles, out, threads.threads, vtk), &ranks);
            processes::end(result, &*ranks)
        }
        Some(Command::Exact(exact)) => print_exact(exact),
        Some(Command::Bench {
            scene: path,
            particles,
            steps,
            step_mode,
            ranks: counts,
            ..
        }) if !counts.is_empty() => {
            processes::refuse_many()?;
            let mut args = Vec::new();
            let mut option = |name: &str, value: Option<String>| {
                if let Some(value) = value {
                    args.extend([format!("--{name}"), value]);
                }
            };
            option("particles", particles.map(|n| n.to_string()));
            option("steps", steps.map(|n| n.to_string()));
            option(
                "step-mode",
                step_mode.map(|mode| step_mode_name(mode).to_string()),
            );
            scaling::bench_over(&counts, &path, &args)
        }
        Some(Command::Bench {
            scene: path,
            particles,
            steps,
            step_mode,
            threads,
            ..
        }) => {
            let ranks = processes::start()?;
            let result = bench_scene(
                &path,
                (particles, steps, step_mode, threads.threads),
                &ranks,
            );
            processes::end(result, &*ranks)
        }
    }
}

/// The main job at `tier`: every study, the performance section, REPORT.md,
/// then the summary table and every study's gate.
fn main_job(tier: Tier, vtk: bool) -> Result<()> {
    let revision = git_revision();
    let exe = std::env::current_exe()?;
    let progress = CaseProgress::new();
    let options = JobOptions {
        exe: &exe,
        tier,
        threads: None,
        vtk,
        revision: &revision,
        progress: &|event| progress.show(event),
    };
    let job = jobs::main_job(&options)?;
    progress.finish();
    let kept: Vec<String> = job
        .published
        .iter()
        .filter_map(|published| match published {
            page::Published::Kept(section) => Some(format!(
                "{} ({} at {})",
                section.summary.study,
                section.summary.tier.name(),
                section.summary.revision
            )),
            page::Published::Written(_) => None,
        })
        .collect();
    println!("\n{}", page::summary_table(&job.rows(&revision)));
    if !kept.is_empty() {
        println!(
            "the report keeps the sections of higher tiers made by this code: {}",
            kept.join(", ")
        );
    }
    println!(
        "report: {}, the figures under reports/<study>/",
        jobs::REPORT_FILE
    );
    Ok(jobs::enforce_gates(&job.outcomes)?)
}

/// `study report`: the named studies (or the main job's, then REPORT.md
/// with the performance section the main job measured last) assembled
/// from their finished cases.
fn rebuild_reports(files: &[PathBuf], tier: &TierFlags) -> Result<()> {
    let revision = git_revision();
    let (studies, tier) = if files.is_empty() {
        (jobs::main_job_studies()?, tier.tier(Tier::Smoke))
    } else {
        let studies = files
            .iter()
            .map(|path| Study::load(path))
            .collect::<Result<Vec<_>, _>>()?;
        (studies, tier.tier(Tier::Full))
    };
    let outcomes = jobs::rebuild(&studies, tier, &revision)?;
    for outcome in &outcomes {
        println!("{}", outcome.golden_table());
    }
    if files.is_empty() {
        let performance = jobs::read_performance();
        if performance.is_none() {
            eprintln!(
                "{} not found or unreadable: the report's performance section says how to measure it",
                jobs::PERFORMANCE_FILE
            );
        }
        jobs::write_report(&studies, performance.as_ref())?;
    }
    let rows: Vec<page::SummaryRow> = outcomes
        .iter()
        .map(|o| page::SummaryRow::of(o, &revision))
        .collect();
    println!("\n{}", page::summary_table(&rows));
    Ok(jobs::enforce_gates(&outcomes)?)
}

/// The git revision plots are labelled with ("unknown" outside a checkout).
fn git_revision() -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .args(args)
            .output()
            .ok()
            .filter(|out| out.status.success())
            .map(|out| String::from_utf8_lossy(&out.stdout).trim().to_string())
    };
    match git(&["rev-parse", "--short", "HEAD"]) {
        Some(hash)
            if git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty()) =>
        {
            format!("{hash}-dirty")
        }
        Some(hash) => hash,
        None => "unknown".to_string(),
    }
}

fn load_scene(path: &Path, particles: Option<usize>) -> Result<Scene> {
    let mut scene = simulation::load_scene(path)?;
    if let Some(n) = particles {
        if n == 0 {
            bail!("--particles: must be at least 1");
        }
        scene.set_particle_count(n);
        simulation::check_scene(&scene, path).context("--particles")?;
    }
    Ok(scene)
}

/// `study run`: the scene run (with `--particles`) on `threads`, its
/// pair passes shared among the processes `ranks`, of which the first
/// writes the outputs to `out`.
fn run_scene(
    path: &Path,
    (particles, out, threads, vtk): (Option<usize>, Option<PathBuf>, Option<usize>, bool),
    ranks: &Arc<dyn Ranks>,
) -> Result<()> {
    let scene = load_scene(path, particles)?;
    let out = out.unwrap_or_else(|| Path::new("reports/runs").join(&scene.name));
    let first = ranks.rank() == 0;
    let progress = first.then(|| RunProgress::new(&scene.name, scene.end_time));
    let show = |time, steps| progress.iter().for_each(|bar| bar.show(time, steps));
    let result = simulation::with_threads(threads, || {
        simulation::run_shared(&scene, Arc::clone(ranks), &mut |time, steps| {
            show(time, steps)
        })
    })?;
    progress.iter().for_each(RunProgress::finish);
    if !first {
        return result.map(|_| ()).map_err(anyhow::Error::from);
    }
    // a run that stopped keeps what it passed through beside the diagnostic
    if let Err(RunError::Stopped { outcome, .. }) = &result {
        io::write_json(&out.join("summary.json"), &outcome.summary)?;
    }
    let outcome = result.with_context(|| path.display().to_string())?;
    let last = outcome.snapshots.last().context("no snapshot")?;
    output::write_snapshot_csv(&out.join("final.csv"), last)?;
    simulation::case_store::write_gauges(&out, &outcome)?;
    if vtk {
        vtk::write_series(&out, &outcome.snapshots)?;
    }
    io::write_json(&out.join("summary.json"), &outcome.summary)?;
    println!("{}", serde_json::to_string_pretty(&outcome.summary)?);
    for warning in &outcome.summary.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(())
}

/// `study bench`: the scene's step rate (with `--particles`, `--steps` and
/// `--step-mode`) on `threads`, its pair passes shared among `ranks`, of
/// which the first prints it.
fn bench_scene(
    path: &Path,
    (particles, steps, step_mode, threads): (
        Option<usize>,
        Option<u64>,
        Option<StepMode>,
        Option<usize>,
    ),
    ranks: &Arc<dyn Ranks>,
) -> Result<()> {
    let mut scene = load_scene(path, particles)?;
    if let Some(mode) = step_mode {
        scene.time_step.mode = mode;
        simulation::check_scene(&scene, path).context("--step-mode")?;
    }
    let rate = simulation::with_threads(threads, || {
        simulation::step_rate(&scene, Arc::clone(ranks), steps)
    })??;
    if ranks.rank() == 0 {
        println!("{}", serde_json::to_string_pretty(&rate)?);
    }
    Ok(())
}

/// An exact solution, built from the command's arguments and printed.
fn print_exact(command: ExactCommand) -> Result<()> {
    let out = &mut std::io::stdout();
    match command {
        ExactCommand::Riemann {
            left,
            right,
            gamma,
            left_eos,
            right_eos,
            time,
            x0,
            xmin,
            xmax,
            points,
        } => {
            let ideal = gamma.map(|gamma| Fluid::IdealGas(IdealGas { gamma, cv: None }));
            let (Some(left_eos), Some(right_eos)) = (left_eos.or(ideal), right_eos.or(ideal))
            else {
                bail!("give --gamma, or --left-eos and --right-eos");
            };
            let problem = EosRiemannProblem::new((left_eos, left), (right_eos, right), x0)?;
            print::riemann(out, &problem, time, (xmin, xmax), points)?;
        }
        ExactCommand::Sedov {
            gamma,
            geometry,
            energy,
            rho0,
            time,
            points,
            summary,
        } => {
            let solution = SedovSolution::new(gamma, geometry, energy, rho0)?;
            print::sedov(out, &solution, time, points, summary)?;
        }
        ExactCommand::KingeryBulmash {
            mass,
            distance,
            summary,
        } => {
            print::kingery_bulmash(out, &FreeAirBlast::new(mass, distance)?, summary)?;
        }
        ExactCommand::SameModel {
            scene,
            charge_zones,
            grading,
        } => {
            let loaded = simulation::load_scene(&scene)?;
            let zoning = Zoning {
                charge_zones,
                grading,
            };
            let figures = SameModelFigures::of(&loaded, zoning)
                .with_context(|| format!("{}: the same-model run", scene.display()))?;
            let json = figures_json(&figures.gauges, &figures.fit_errors, figures.energy_error);
            println!("{}", serde_json::to_string_pretty(&json)?);
        }
        ExactCommand::Cj { explosive } => {
            print::cj(out, &TaylorWave::new(&explosive.jwl(), explosive.e0)?)?;
        }
        ExactCommand::Taylor {
            time,
            length,
            points,
            explosive,
        } => {
            let wave = TaylorWave::new(&explosive.jwl(), explosive.e0)?;
            print::taylor(out, &wave, time, length, points)?;
        }
        ExactCommand::Znd {
            gamma,
            q,
            rho0,
            p0,
            k,
            order,
            activation,
            overdrive,
            points,
            summary,
        } => {
            let solution = ZndSolution::new(ZndProblem {
                gamma,
                q,
                rho0,
                p0,
                k,
                order,
                activation,
                overdrive,
            })?;
            print::znd(out, &solution, points, summary)?;
        }
    }
    Ok(())
}

// Particle steps allocate many short neighbour lists; mimalloc makes that cheap.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;
