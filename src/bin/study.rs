//! The command-line driver: runs scenes and studies, prints exact solutions.

// `!(x > 0.0)` on purpose: NaN arguments must be refused too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use anyhow::{bail, Context, Result};
use blastsph::exact::cj::{plateau_summary, TaylorWave};
use blastsph::exact::riemann::Primitive;
use blastsph::exact::riemann_eos::{EosRiemannProblem, Fluid};
use blastsph::exact::sedov::{Geometry, SedovSolution};
use blastsph::exact::znd::{ZndProblem, ZndSolution};
use blastsph::io;
use blastsph::materials::{IdealGas, Jwl};
use blastsph::output;
use blastsph::report::markdown;
use blastsph::report::performance::{self, BenchRun, Performance};
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunError};
use blastsph::solver::StepMode;
use blastsph::study::{
    self, GateVerdict, Selection, Study, StudyError, StudyOutcome, SweepOptions,
};
use blastsph::vtk;
use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(
    version,
    about = "blastsph: SPH for explosions, verified against exact solutions"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Without a command: run every study's full sweep, not only the quick one of long studies.
    #[arg(long)]
    full: bool,
    /// Write no VTK snapshots (series.pvd and one .vtu per output time) beside the CSV files.
    #[arg(long, global = true)]
    no_vtk: bool,
}

// Every command takes a negative number as a value (`allow_negative_numbers`):
// `--time -1` is then refused as out of range, not as an unexpected argument.
#[derive(Subcommand)]
enum Command {
    /// Sweep a study's particle counts; writes reports/STUDY/ (results.csv, plots).
    #[command(allow_negative_numbers = true)]
    Sweep {
        study: PathBuf,
        /// The quick sweep (CI's gate) instead of the full one.
        #[arg(long)]
        quick: bool,
        /// Print the sweep's case ids, one per line, and run nothing.
        #[arg(long, conflicts_with_all = ["case", "shard"])]
        list: bool,
        /// Run only the case of this id (see --list); `study report` then
        /// assembles the sweep from the finished cases.
        #[arg(long, conflicts_with = "shard")]
        case: Option<String>,
        /// I/N: run every N-th case from the I-th (I from 0), one of N
        /// processes that share reports/STUDY/cases/; then `study report`.
        #[arg(long, value_parser = parse_shard)]
        shard: Option<Selection>,
        #[command(flatten)]
        threads: Threads,
    },
    /// Rebuild results.csv and the plots of each study, and with no study
    /// named reports/REPORT.md, from the finished cases, running nothing;
    /// names the cases that are not finished.
    Report {
        /// Study files (default: every study the main job runs).
        studies: Vec<PathBuf>,
        /// The full sweep of every study (default: the quick one of long studies, as the main job).
        #[arg(long)]
        full: bool,
        /// The quick sweep of every study.
        #[arg(long, conflicts_with = "full")]
        quick: bool,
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
        eprintln!("error: {error:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    let vtk = !cli.no_vtk;
    match cli.command {
        None => main_job(cli.full, vtk),
        Some(Command::Sweep {
            study,
            quick,
            list,
            case,
            shard,
            threads,
        }) => {
            let study = Study::load(&study)?;
            if list {
                for case in study.cases(quick) {
                    println!("{}", case.id);
                }
                return Ok(());
            }
            match case.map(Selection::Case).or(shard) {
                Some(selection) => run_selected(&study, quick, threads.threads, vtk, &selection),
                None => {
                    let outcome =
                        sweep_study(&study, quick, threads.threads, vtk, &git_revision())?;
                    Ok(study::enforce_gate(&outcome)?)
                }
            }
        }
        Some(Command::Report {
            studies,
            full,
            quick,
        }) => rebuild_reports(&studies, full, quick),
        Some(Command::Run {
            scene,
            particles,
            out,
            threads,
        }) => run_scene(&scene, particles, out, threads.threads, vtk),
        Some(Command::Exact(exact)) => print_exact(exact),
        Some(Command::Bench {
            scene: path,
            particles,
            steps,
            step_mode,
            threads,
        }) => {
            let mut scene = load_scene(&path, particles)?;
            if let Some(mode) = step_mode {
                scene.time_step.mode = mode;
                simulation::check_scene(&scene, &path).context("--step-mode")?;
            }
            let rate = simulation::with_threads(threads.threads, || {
                simulation::step_rate(&scene, steps)
            })??;
            println!("{}", serde_json::to_string_pretty(&rate)?);
            Ok(())
        }
    }
}

/// Where the main job keeps the performance section's measurements, for
/// `study report` to show them again.
const PERFORMANCE_FILE: &str = "reports/performance.json";

/// Every study in studies/ and the hard-case suite in studies/hard/, in order.
fn main_job_studies() -> Result<Vec<Study>> {
    let mut files = Vec::new();
    for folder in ["studies", "studies/hard"] {
        let mut found: Vec<PathBuf> = std::fs::read_dir(folder)
            .with_context(|| format!("{folder}/: cannot list the study files"))?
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

/// The main job: every study (quick where the full one is long, unless
/// `full`), the performance measurements, then reports/REPORT.md.
fn main_job(full: bool, vtk: bool) -> Result<()> {
    let studies = main_job_studies()?;
    let revision = git_revision();
    let mut outcomes = Vec::new();
    for study in &studies {
        let quick = study.spec.long && !full;
        outcomes.push(sweep_study(study, quick, None, vtk, &revision)?);
    }
    let performance = measure_performance()?;
    io::write_json(Path::new(PERFORMANCE_FILE), &performance)?;
    finish(&outcomes, Some(Some(&performance)), &revision)
}

/// `study report`: the named studies (or the main job's, then REPORT.md
/// with the performance section the main job measured last) assembled
/// from their finished cases.
fn rebuild_reports(files: &[PathBuf], full: bool, quick: bool) -> Result<()> {
    let studies = if files.is_empty() {
        main_job_studies()?
    } else {
        files
            .iter()
            .map(|path| Study::load(path))
            .collect::<Result<Vec<_>, _>>()?
    };
    let revision = git_revision();
    let (mut outcomes, mut unfinished) = (Vec::new(), Vec::new());
    for study in &studies {
        let quick = quick || (study.spec.long && !full);
        let options = SweepOptions {
            quick,
            out: study_folder(study),
            threads: None,
            vtk: false,
            progress: &|_| {},
        };
        match study::report(study, &options) {
            Ok(outcome) => {
                markdown::study_plots(&options.out, &outcome, &revision)?;
                println!("{}", outcome.golden_table());
                outcomes.push(outcome);
            }
            Err(error @ StudyError::Unfinished { .. }) => unfinished.push(error.to_string()),
            Err(error) => return Err(error.into()),
        }
    }
    if !unfinished.is_empty() {
        bail!("{}", unfinished.join("\n"));
    }
    if !files.is_empty() {
        return finish(&outcomes, None, &revision);
    }
    let performance = match std::fs::read_to_string(PERFORMANCE_FILE) {
        Ok(text) => Some(
            serde_json::from_str::<Performance>(&text)
                .with_context(|| format!("{PERFORMANCE_FILE}: not the main job's measurements"))?,
        ),
        Err(_) => {
            eprintln!("{PERFORMANCE_FILE} not found: the report has no performance section (the main job measures it)");
            None
        }
    };
    finish(&outcomes, Some(performance.as_ref()), &revision)
}

/// Writes REPORT.md when `report` says with which performance section,
/// prints the summary table, then enforces every study's gate.
fn finish(
    outcomes: &[StudyOutcome],
    report: Option<Option<&Performance>>,
    revision: &str,
) -> Result<()> {
    let written = "reports/REPORT.md";
    if let Some(performance) = report {
        let page = markdown::report(outcomes, performance, revision);
        io::write_atomic(Path::new(written), page.as_bytes())?;
    }
    println!("\n{:<18} {:<6} {:>5}  gate", "study", "sweep", "cases");
    for outcome in outcomes {
        let verdict = match outcome.gate() {
            GateVerdict::Passes => "passes".to_string(),
            GateVerdict::NotGated => "not gated".to_string(),
            GateVerdict::Fails(failures) => format!("FAILS ({} checks)", failures.len()),
        };
        let sweep = if outcome.quick { "quick" } else { "full" };
        println!(
            "{:<18} {sweep:<6} {:>5}  {verdict}",
            outcome.spec.name,
            outcome.cases.len()
        );
    }
    if report.is_some() {
        println!("report: {written}, the plots under reports/<study>/");
    }
    for outcome in outcomes {
        study::enforce_gate(outcome)?;
    }
    Ok(())
}

/// The performance section's measurements: the pair loops in this process,
/// memory and thread scaling from `study bench` runs of their own (each in
/// a fresh process, so that its peak memory is its own).
fn measure_performance() -> Result<Performance> {
    println!("performance: the pair loops, memory and threads");
    let sedov = Path::new("studies/sedov.toml");
    let pairs = performance::pair_timings(&load_scene(sedov, Some(18_000))?)?;
    let box2d = Path::new("studies/bench_box2d.toml");
    let box3d = Path::new("studies/bench_box3d.toml");
    let mut memory = Vec::new();
    for (scene, dim, counts) in [
        (box2d, 2, [16_000, 64_000, 256_000]),
        (box3d, 3, [32_768, 110_592, 262_144]),
    ] {
        for particles in counts {
            memory.push(bench_process(scene, dim, particles, Some(3), None, None)?);
        }
    }
    let mut threads = Vec::new();
    for (scene, particles, steps) in [(box2d, 64_000, Some(20)), (sedov, 8000, None)] {
        for count in [1, 2] {
            threads.push(bench_process(
                scene,
                2,
                particles,
                steps,
                Some(count),
                None,
            )?);
        }
    }
    let individual = Path::new("studies/sedov_individual.toml");
    let tnt = Path::new("studies/tnt.toml");
    let mut step_modes = Vec::new();
    for (scene, dim, particles) in [(individual, 2, 32_000), (tnt, 1, 8000)] {
        let run = |mode| bench_process(scene, dim, particles, None, None, Some(mode));
        step_modes.push((run("global")?, run("individual")?));
    }
    Ok(Performance {
        pairs,
        memory,
        threads,
        step_modes,
    })
}

/// `study bench` in a process of its own, its JSON read back.
fn bench_process(
    scene: &Path,
    dim: usize,
    particles: usize,
    steps: Option<u64>,
    threads: Option<usize>,
    step_mode: Option<&str>,
) -> Result<BenchRun> {
    let mut command = std::process::Command::new(std::env::current_exe()?);
    command
        .arg("bench")
        .arg(scene)
        .args(["--particles", &particles.to_string()]);
    if let Some(steps) = steps {
        command.args(["--steps", &steps.to_string()]);
    }
    if let Some(threads) = threads {
        command.args(["--threads", &threads.to_string()]);
    }
    if let Some(mode) = step_mode {
        command.args(["--step-mode", mode]);
    }
    let output = command.output()?;
    if !output.status.success() {
        bail!(
            "study bench {}: {}",
            scene.display(),
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    let rate: serde_json::Value = serde_json::from_slice(&output.stdout)
        .with_context(|| format!("study bench {}: its output is not JSON", scene.display()))?;
    let number = |key: &str| rate[key].as_f64();
    Ok(BenchRun {
        scene: scene.display().to_string(),
        dim,
        particles: number("particles").unwrap_or(0.0) as usize,
        threads: threads.unwrap_or_else(rayon::current_num_threads),
        steps: number("steps").unwrap_or(0.0) as u64,
        seconds: number("seconds").unwrap_or(f64::NAN),
        particle_steps_per_second: number("particle_steps_per_second").unwrap_or(f64::NAN),
        peak_memory_bytes: rate["peak_memory_bytes"].as_u64(),
        bytes_per_particle: number("bytes_per_particle"),
    })
}

/// `reports/<study>`: its results, plots and cases.
fn study_folder(study: &Study) -> PathBuf {
    Path::new("reports").join(&study.spec.name)
}

/// Follows a sweep's cases: on a terminal a bar (case i of n, its simulated
/// time and steps, the time left), and a line per finished case.
struct CaseProgress {
    bar: ProgressBar,
}

impl CaseProgress {
    fn new() -> Self {
        let bar = if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() {
            ProgressBar::new(0)
        } else {
            ProgressBar::hidden()
        };
        bar.set_style(
            ProgressStyle::with_template("{prefix:>28} [{bar:30}] {msg}, {eta} left")
                .expect("valid template")
                .progress_chars("=> "),
        );
        Self { bar }
    }

    fn show(&self, event: study::Progress) {
        const PER_CASE: u64 = 1000;
        match event {
            study::Progress::Running {
                case,
                cases,
                label,
                time,
                end,
                steps,
            } => {
                self.bar.set_length(cases as u64 * PER_CASE);
                self.bar.set_prefix(label.to_string());
                self.bar.set_position(
                    (case as u64 - 1) * PER_CASE + (PER_CASE as f64 * time / end) as u64,
                );
                self.bar.set_message(format!(
                    "case {case}/{cases}: t = {time:.3e} / {end:.3e}, {steps} steps"
                ));
            }
            study::Progress::Finished {
                case,
                cases,
                label,
                summary,
                reused,
            } => {
                let how = if reused {
                    "kept from an earlier run".to_string()
                } else {
                    format!("{:.1} s", summary.wall_seconds)
                };
                let error = summary
                    .l1
                    .map(|l1| format!(", L1(rho) {:.4e}", l1.rho))
                    .unwrap_or_default();
                let stopped = if summary.stopped.is_some() {
                    ", stopped"
                } else {
                    ""
                };
                self.bar.set_position(case as u64 * PER_CASE);
                let line = format!(
                    "[{case}/{cases}] {label}: {} steps, {how}{error}{stopped}",
                    summary.steps
                );
                // a hidden bar prints nothing: the line goes to stdout then
                if self.bar.is_hidden() {
                    println!("{line}");
                } else {
                    self.bar.println(line);
                }
            }
        }
    }
}

/// The options of a sweep of `study` into `reports/<study>`.
fn sweep_options<'a>(
    study: &Study,
    quick: bool,
    threads: Option<usize>,
    vtk: bool,
    progress: &'a (dyn Fn(study::Progress) + Sync),
) -> SweepOptions<'a> {
    SweepOptions {
        quick,
        out: study_folder(study),
        threads,
        vtk,
        progress,
    }
}

/// The cases `selection` names, run (or kept) with progress shown.
fn run_selected(
    study: &Study,
    quick: bool,
    threads: Option<usize>,
    vtk: bool,
    selection: &Selection,
) -> Result<()> {
    let progress = CaseProgress::new();
    let show: &(dyn Fn(study::Progress) + Sync) = &|event| progress.show(event);
    study::run_cases(
        study,
        &sweep_options(study, quick, threads, vtk, show),
        selection,
    )?;
    progress.bar.finish_and_clear();
    Ok(())
}

/// One study's sweep with its progress shown, then its plots.
fn sweep_study(
    study: &Study,
    quick: bool,
    threads: Option<usize>,
    vtk: bool,
    revision: &str,
) -> Result<StudyOutcome> {
    let progress = CaseProgress::new();
    let show: &(dyn Fn(study::Progress) + Sync) = &|event| progress.show(event);
    let options = sweep_options(study, quick, threads, vtk, show);
    let outcome = study::sweep(study, &options)?;
    progress.bar.finish_and_clear();
    markdown::study_plots(&options.out, &outcome, revision)?;
    println!("{}", outcome.golden_table());
    Ok(outcome)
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

fn run_scene(
    path: &Path,
    particles: Option<usize>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    vtk: bool,
) -> Result<()> {
    let scene = load_scene(path, particles)?;
    let out = out.unwrap_or_else(|| Path::new("reports/runs").join(&scene.name));
    let result = simulation::with_threads(threads, || simulation::run(&scene, |_, _| {}))?;
    // a run that stopped keeps what it passed through beside the diagnostic
    if let Err(RunError::Stopped { outcome, .. }) = &result {
        io::write_json(&out.join("summary.json"), &outcome.summary)?;
    }
    let outcome = result.with_context(|| path.display().to_string())?;
    let last = outcome.snapshots.last().context("no snapshot")?;
    output::write_snapshot_csv(&out.join("final.csv"), last)?;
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

fn print_exact(command: ExactCommand) -> Result<()> {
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
            check_profile_arguments(time, points)?;
            if !(xmin < xmax) {
                bail!("--xmin must be below --xmax");
            }
            let ideal = gamma.map(|gamma| Fluid::IdealGas(IdealGas { gamma, cv: None }));
            let (Some(left_eos), Some(right_eos)) = (left_eos.or(ideal), right_eos.or(ideal))
            else {
                bail!("give --gamma, or --left-eos and --right-eos");
            };
            let problem = EosRiemannProblem::new((left_eos, left), (right_eos, right), x0)?;
            print_profile("x", xmin, xmax, points, |x| {
                let s = problem.sample(x, time);
                (s.rho, s.v, s.p)
            })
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
            check_profile_arguments(time, points)?;
            let solution = SedovSolution::new(gamma, geometry, energy, rho0)?;
            let r_shock = solution.shock_radius(time);
            let (rho2, v2, p2) = solution.post_shock(time);
            if summary {
                let json = serde_json::json!({
                    "alpha": solution.alpha(), "r_shock": r_shock, "rho2": rho2, "v2": v2, "p2": p2
                });
                println!("{}", serde_json::to_string_pretty(&json)?);
                return Ok(());
            }
            // the last row is the post-shock state, not the ambient one at r_shock
            print_profile("r", 0.0, r_shock, points, |r| {
                if r < r_shock {
                    solution.state(r, time)
                } else {
                    (rho2, v2, p2)
                }
            })
        }
        ExactCommand::Cj { explosive } => {
            let wave = TaylorWave::new(&explosive.jwl(), explosive.e0)?;
            let cj = wave.cj();
            let mut json = serde_json::json!({ "D": cj.detonation_speed, "p": cj.p, "rho": cj.rho, "u": cj.u });
            if let (Some(fields), serde_json::Value::Object(plateau)) =
                (json.as_object_mut(), plateau_summary(&wave))
            {
                fields.extend(plateau);
            }
            println!("{}", serde_json::to_string_pretty(&json)?);
            Ok(())
        }
        ExactCommand::Taylor {
            time,
            length,
            points,
            explosive,
        } => {
            check_profile_arguments(time, points)?;
            if !(length > 0.0) {
                bail!("--length must be positive");
            }
            let wave = TaylorWave::new(&explosive.jwl(), explosive.e0)?;
            print_profile("x", 0.0, length, points, |x| wave.state(x, time))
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
            if summary {
                println!("{}", serde_json::to_string_pretty(&solution.summary())?);
                return Ok(());
            }
            if points < 2 {
                bail!("--points must be at least 2");
            }
            let mut writer = csv::Writer::from_writer(std::io::stdout());
            writer.write_record(["x", "lambda", "rho", "u", "p"])?;
            for (x, state) in solution.profile(points, None) {
                let row = [x, state.lambda, state.rho, state.u, state.p];
                writer.write_record(row.map(|v| v.to_string()))?;
            }
            writer.flush()?;
            Ok(())
        }
    }
}

fn check_profile_arguments(time: f64, points: usize) -> Result<()> {
    if !(time > 0.0) || points < 2 {
        bail!("--time must be positive and --points at least 2");
    }
    Ok(())
}

/// CSV `coordinate,rho,v,p` at `points` evenly spaced coordinates in [from, to].
fn print_profile(
    coordinate: &str,
    from: f64,
    to: f64,
    points: usize,
    state: impl Fn(f64) -> (f64, f64, f64),
) -> Result<()> {
    let mut writer = csv::Writer::from_writer(std::io::stdout());
    writer.write_record([coordinate, "rho", "v", "p"])?;
    for k in 0..points {
        let s = from + (to - from) * k as f64 / (points - 1) as f64;
        let (rho, v, p) = state(s);
        writer.write_record([s, rho, v, p].map(|v| v.to_string()))?;
    }
    writer.flush()?;
    Ok(())
}

// Particle steps allocate many short neighbour lists; mimalloc makes that cheap.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;
