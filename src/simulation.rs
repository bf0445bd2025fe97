//! One run of a scene: build the particles, step the solver through the
//! output times, measure the result against the scene's exact solution.

pub mod case_store;
pub mod estimate;
pub mod glass_cache;
mod refined;

use crate::domain::Domain;
use crate::effects::{Context, Effect};
use crate::exact::{self, ExactError, Reference};
use crate::gauges::{self, GaugeSummary};
use crate::init::{self, InitError};
use crate::kernel::Kernel;
use crate::memory;
use crate::metrics::{self, L1Errors};
use crate::ranks::{Alone, Ranks};
use crate::scene::{Scene, SceneError};
use crate::snapshot::Snapshot;
use crate::solver::{Breakdown, DecompositionReport, PhaseTimings, Solver, SolverConfig};
use crate::space::Vector;
use glass_cache::GlassCache;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("scene `{scene}`: {breakdown}")]
    Breakdown { scene: String, breakdown: Breakdown },
    #[error("scene `{scene}`: exact solution: {reason}")]
    Exact { scene: String, reason: ExactError },
    #[error("scene `{scene}`: {error}")]
    Init { scene: String, error: InitError },
    /// The run broke down after it started: `outcome` is what it passed
    /// through up to the stop (`summary.stopped` says why) and the
    /// snapshots it took before.
    #[error("scene `{scene}`: {breakdown}")]
    Stopped {
        scene: String,
        breakdown: Breakdown,
        outcome: Box<RunOutcome>,
    },
    #[error(
        "scene `{scene}`: {quantity} = {value} against the exact solution: no particle \
         in the analysis region, or a state without a finite value"
    )]
    NonFinite {
        scene: String,
        quantity: String,
        value: f64,
    },
}

/// The solver's particles, effect fields, material (where the scene has
/// several) and temperature (where the materials define it) at `time`, with
/// the dimension erased.
fn snapshot_of<const D: usize, E: Effect>(time: f64, solver: &Solver<D, E>) -> Snapshot {
    let p = solver.particles();
    let axis = |field: &[Vector<D>], k: usize| field.iter().map(|x| x[k]).collect();
    let mut extra = solver.effect_fields();
    if solver.config().materials.len() > 1 {
        // the material's index in the scene's list
        extra.push((
            "material".into(),
            p.material.iter().map(|&m| m as f64).collect(),
        ));
    }
    if let Some(temperature) = solver.temperatures() {
        extra.push(("temperature".into(), temperature));
    }
    Snapshot {
        time,
        dim: D,
        x: (0..D).map(|k| axis(&p.x, k)).collect(),
        v: (0..D).map(|k| axis(&p.v, k)).collect(),
        m: p.m.clone(),
        rho: p.rho.clone(),
        p: p.p.clone(),
        e: p.e.clone(),
        h: p.h.clone(),
        extra,
    }
}

/// A fingerprint of the sources that compute a run (src/ except the report
/// and the driver), made at build time.
pub const CODE_HASH: &str = env!("BLASTSPH_CODE_HASH");

/// What `summary.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub scene: String,
    pub scene_hash: String,
    /// `CODE_HASH` of the build that ran it.
    #[serde(default)]
    pub code_hash: String,
    pub dim: usize,
    pub particles: usize,
    pub time: f64,
    pub steps: u64,
    /// Σ over the steps of the particles each one stepped: `particles ×
    /// steps` with a global step, fewer with individual ones.
    #[serde(default)]
    pub particle_steps: u64,
    /// `setup_seconds + solve_seconds`.
    pub wall_seconds: f64,
    /// Building the solver at t = 0: particles, glass (relaxed or read from
    /// its cache), the trial solver that scales the masses, the blast.
    #[serde(default)]
    pub setup_seconds: f64,
    /// Stepping from t = 0 to the end time, snapshots included.
    #[serde(default)]
    pub solve_seconds: f64,
    /// |E(t_end) − E(0) − E_source| / E(0), kinetic plus internal, net of
    /// what external sources added (E_source, zero without them).
    pub energy_error: f64,
    /// (E(t) − E(0) − E_source) / E(0) after steps 1, 2, 4, 8, … and at
    /// every output time: when the energy error was made.
    #[serde(default)]
    pub energy_history: Vec<EnergySample>,
    /// |P(t_end) − P(0) − J_wall − J_source| / Σ m|v| at the end (per
    /// component, largest): momentum not accounted for by the walls' and
    /// the external sources' impulses.
    pub momentum_error: f64,
    /// P(t_end) − P(0), per component.
    #[serde(default)]
    pub momentum_change: Vec<f64>,
    /// J_wall = ∫ F_wall dt, what the wall mirrors pushed (zero without walls).
    #[serde(default)]
    pub wall_impulse: Vec<f64>,
    /// |L(t_end) − L(0) − ∫ τ_wall dt| / Σ m |(x − c) × v| at the end, about
    /// the domain's centre c; none in 1D.
    #[serde(default)]
    pub angular_momentum_error: Option<f64>,
    /// What each of the scene's gauges recorded of the blast (the samples
    /// are `gauges.csv`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<GaugeSummary>,
    /// The lowest density and specific energy any particle had at any step.
    #[serde(default)]
    pub min_rho: f64,
    #[serde(default)]
    pub min_e: f64,
    /// Why the run stopped before its end time (the solver's diagnostic:
    /// step, time, particle, quantity), if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped: Option<String>,
    /// Mean particle spacing (V/N)^(1/D) of the initial state.
    pub spacing: f64,
    pub mean_h: f64,
    pub l1: Option<L1Errors>,
    /// The reference's figures of merit (peaks, shock positions), by name.
    #[serde(default)]
    pub figures: BTreeMap<String, f64>,
    /// How often each switched-on effect's code ran: pair interactions for
    /// pair terms, Newton iterations for h, particle updates for a reaction.
    pub effects: BTreeMap<String, u64>,
    pub phase_seconds: PhaseTimings,
    /// How often the neighbour list was built (it is kept across steps otherwise).
    #[serde(default)]
    pub neighbor_list_builds: u64,
    /// How the pair passes were shared among processes (a run on one has
    /// none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decomposition: Option<DecompositionReport>,
    /// What the set-up warns of (a glass that did not relax, a run that
    /// takes most of the machine's memory), one line each.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// The relative energy error after a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EnergySample {
    pub step: u64,
    pub time: f64,
    pub error: f64,
}

impl<const D: usize> Invariants<D> {
    fn energy_sample(&self, solver: &Solver<D>) -> EnergySample {
        EnergySample {
            step: solver.steps(),
            time: solver.time(),
            error: self.energy_change(solver) / self.energy.abs(),
        }
    }

    /// E(t) − E(0) net of what the external sources added.
    fn energy_change(&self, solver: &Solver<D>) -> f64 {
        let p = solver.particles();
        p.total_energy(p.len()) - self.energy - solver.ledger().source_energy
    }
}

#[derive(Debug)]
pub struct RunOutcome {
    pub summary: Summary,
    /// One per output time, the last at the end time.
    pub snapshots: Vec<Snapshot>,
    /// Every gauge's samples, one per step (and one before the first).
    pub gauges: Vec<gauges::Record>,
}

/// Runs `scene` on the current rayon pool; `progress(t, steps)` follows the
/// run (a trait object, so that the solver is compiled once, here).
pub fn run(scene: &Scene, progress: &mut dyn FnMut(f64, u64)) -> Result<RunOutcome, RunError> {
    run_shared(scene, Arc::new(Alone), progress)
}

/// Runs `scene` with its pair passes shared among the processes `ranks`,
/// each of which calls this alike (`crate::ranks`): every process returns
/// the same outcome, the one `run` gives.
pub fn run_shared(
    scene: &Scene,
    ranks: Arc<dyn Ranks>,
    progress: &mut dyn FnMut(f64, u64),
) -> Result<RunOutcome, RunError> {
    match scene.dim {
        1 => run_in::<1>(scene, ranks, progress),
        2 => run_in::<2>(scene, ranks, progress),
        3 => run_in::<3>(scene, ranks, progress),
        d => unreachable!("validated scenes have dim 1..=3, got {d}"),
    }
}

/// The most worker threads a run may ask for. A step's passes gain nothing
/// from threads beyond the cores, and every thread reserves its own stack:
/// 1024 is above the core count of any machine these studies run on, and
/// low enough that a mistyped count fails at once instead of starting
/// thousands of threads (or panicking when the system refuses them).
pub const MAX_THREADS: usize = 1024;

/// Why the pool of worker threads could not be started.
#[derive(Debug, thiserror::Error)]
pub enum ThreadsError {
    #[error("{threads} threads: the count must be in 1..={MAX_THREADS}")]
    OutOfRange { threads: usize },
    #[error("cannot start a pool of {threads} threads: {cause}")]
    Build {
        threads: String,
        cause: rayon::ThreadPoolBuildError,
    },
}

/// Runs `f` on a worker of a pool of `threads` threads (when `None`,
/// RAYON_NUM_THREADS or one per core). The caller waits once for `f`: a
/// step's loops are short, and a caller outside the pool would sleep and be
/// woken at every one of them.
pub fn with_threads<T: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> T + Send,
) -> Result<T, ThreadsError> {
    if let Some(n) = threads.filter(|n| !(1..=MAX_THREADS).contains(n)) {
        return Err(ThreadsError::OutOfRange { threads: n });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|cause| ThreadsError::Build {
            threads: threads.map_or("the default number of".into(), |n| n.to_string()),
            cause,
        })?;
    Ok(pool.install(f))
}

fn run_in<const D: usize>(
    scene: &Scene,
    ranks: Arc<dyn Ranks>,
    progress: &mut dyn FnMut(f64, u64),
) -> Result<RunOutcome, RunError> {
    let reference = reference_for(scene).map_err(|reason| RunError::Exact {
        scene: scene.name.clone(),
        reason,
    })?;
    let started = Instant::now();
    let (mut solver, spacing, mut warnings) = solver_for::<D>(scene, ranks)?;
    warnings.extend(estimate::check(scene).ok().flatten());
    let setup_seconds = started.elapsed().as_secs_f64();
    let stepping = Instant::now();
    let start = Invariants::of(&solver);
    let mut snapshots = Vec::new();
    let mut history = Vec::new();
    let mut gauges = gauges::Recorder::new(&scene.gauges);
    let sample = |gauges: &mut gauges::Recorder<D>, s: &Solver<D>| {
        let config = s.config();
        let space = (&config.kernel, &config.domain);
        let list = s.neighbor_list();
        gauges.record(s.time(), s.particles(), space, list, |j| {
            s.density_and_pressure(j)
        });
    };
    sample(&mut gauges, &solver);
    for t in scene.snapshot_times() {
        let advanced = solver.advance_to(t, |s| {
            progress(s.time(), s.steps());
            sample(&mut gauges, s);
            if s.steps().is_power_of_two() {
                history.push(start.energy_sample(s));
            }
        });
        if let Err(breakdown) = advanced {
            // what the run passed through up to the stop, for the report
            let mut summary = Summary::of(scene, &solver, &start, spacing, warnings, None, &[]);
            let gauges = gauges.records();
            summary.gauges = gauges.iter().map(GaugeSummary::of).collect();
            summary.energy_history = history;
            summary.setup_seconds = setup_seconds;
            summary.solve_seconds = stepping.elapsed().as_secs_f64();
            summary.wall_seconds = setup_seconds + summary.solve_seconds;
            summary.stopped = Some(breakdown.to_string());
            return Err(RunError::Stopped {
                scene: scene.name.clone(),
                breakdown,
                outcome: Box::new(RunOutcome {
                    summary,
                    snapshots,
                    gauges,
                }),
            });
        }
        snapshots.push(snapshot_of(t, &solver));
        if history
            .last()
            .is_none_or(|last| last.step != solver.steps())
        {
            history.push(start.energy_sample(&solver));
        }
    }
    let solve_seconds = stepping.elapsed().as_secs_f64();
    let mut summary = Summary::of(
        scene,
        &solver,
        &start,
        spacing,
        warnings,
        reference.as_deref(),
        &snapshots,
    );
    summary.setup_seconds = setup_seconds;
    summary.solve_seconds = solve_seconds;
    summary.wall_seconds = setup_seconds + solve_seconds;
    summary.energy_history = history;
    let gauges = gauges.records();
    summary.gauges = gauges.iter().map(GaugeSummary::of).collect();
    if let Some(charge) = &scene.kingery_bulmash {
        summary
            .figures
            .extend(gauges::fit_errors(charge, &summary.gauges));
    }
    if let Some((quantity, value)) = non_finite_measure(&summary) {
        return Err(RunError::NonFinite {
            scene: scene.name.clone(),
            quantity,
            value,
        });
    }
    Ok(RunOutcome {
        summary,
        snapshots,
        gauges,
    })
}

/// The first L1 error that is not finite, by name: no NaN is written as
/// if it were a result.
fn non_finite_measure(summary: &Summary) -> Option<(String, f64)> {
    let l1 = summary.l1?;
    [("l1_rho", l1.rho), ("l1_v", l1.v), ("l1_p", l1.p)]
        .into_iter()
        .chain(l1.y.map(|y| ("l1_y", y)))
        .find(|(_, value)| !value.is_finite())
        .map(|(name, value)| (name.to_string(), value))
}

/// The reference the scene names, if any; a reference that is itself a
/// run of a scene (a refined run) has it made here, by the harness that
/// runs scenes, and kept.
pub fn reference_for(scene: &Scene) -> Result<Option<Box<dyn Reference>>, ExactError> {
    exact::for_scene(scene, &refined::KeptRuns)
}

/// A scene file loaded as the harness runs it: what `Scene::load` checks,
/// then its `[exact]` table against the scene.
pub fn load_scene(path: &std::path::Path) -> Result<Scene, SceneError> {
    let scene = Scene::load(path)?;
    harness_checks(&scene, path)?;
    Ok(scene)
}

/// Scene text parsed as the harness runs it (see [`load_scene`]); `file`
/// names it in errors.
pub fn parse_scene(text: &str, file: &std::path::Path) -> Result<Scene, SceneError> {
    let scene = Scene::parse(text, file)?;
    harness_checks(&scene, file)?;
    Ok(scene)
}

/// The checks a scene passes beyond its own (`Scene::revalidate`, which
/// this runs first, after a change such as its particle count): its
/// `[exact]` table read by its kind and checked against the scene, and its
/// memory estimate against this machine's.
pub fn check_scene(scene: &Scene, file: &std::path::Path) -> Result<(), SceneError> {
    scene.revalidate(file)?;
    harness_checks(scene, file)
}

/// The harness's own checks of a valid scene: its `[exact]` table read by
/// its kind and checked against the scene, its gauges inside the
/// Kingery–Bulmash fits it compares them with, and its memory estimate
/// against this machine's.
fn harness_checks(scene: &Scene, file: &std::path::Path) -> Result<(), SceneError> {
    estimate::check(scene)
        .and_then(|_| exact::check(scene))
        .and_then(|_| gauges::check_fits(scene))
        .map_err(|(key, reason)| SceneError::Invalid {
            file: file.to_path_buf(),
            key,
            reason,
        })
}

/// The conserved totals at the start of a run.
struct Invariants<const D: usize> {
    energy: f64,
    momentum: Vector<D>,
    /// About the domain's centre.
    angular_momentum: [f64; 3],
}

impl<const D: usize> Invariants<D> {
    fn of(solver: &Solver<D>) -> Self {
        let (p, n) = (solver.particles(), solver.particles().len());
        Self {
            energy: p.total_energy(n),
            momentum: p.total_momentum(n),
            angular_momentum: p.total_angular_momentum(n, solver.config().domain.centre()),
        }
    }
}

impl Summary {
    /// The summary of `solver`'s run so far (timings left at zero), the
    /// norms and figures from `reference` at the last of `snapshots`.
    fn of<const D: usize>(
        scene: &Scene,
        solver: &Solver<D>,
        start: &Invariants<D>,
        spacing: f64,
        mut warnings: Vec<String>,
        reference: Option<&dyn Reference>,
        snapshots: &[Snapshot],
    ) -> Self {
        let (p, n) = (solver.particles(), solver.particles().len());
        let centre = solver.config().domain.centre();
        let ledger = solver.ledger();
        let momentum_scale: f64 = (0..n).map(|i| p.m[i] * p.v[i].norm()).sum();
        let momentum_change = p.total_momentum(n) - start.momentum;
        let unexplained_momentum = momentum_change - ledger.wall_impulse - ledger.source_impulse;
        let angular_momentum_error = (D > 1).then(|| {
            let end = p.total_angular_momentum(n, centre);
            let unexplained: f64 = (0..3)
                .map(|k| {
                    (end[k] - start.angular_momentum[k] - ledger.wall_angular_impulse[k]).powi(2)
                })
                .sum();
            let scale: f64 = (0..n)
                .map(|i| {
                    let l = (p.x[i] - centre).cross(&p.v[i]);
                    p.m[i] * l.iter().map(|c| c * c).sum::<f64>().sqrt()
                })
                .sum();
            unexplained.sqrt() / scale
        });
        let measured = reference.zip(snapshots.last());
        // a figure the particles do not define (no front found yet) is left out, with a warning
        let (figures, undefined): (BTreeMap<String, f64>, BTreeMap<String, f64>) = reference
            .map(|r| r.figures(snapshots))
            .unwrap_or_default()
            .into_iter()
            .partition(|(_, value)| value.is_finite());
        warnings.extend(undefined.iter().map(|(name, value)| {
            format!("figure {name} is undefined (the particles give {value}): left out")
        }));
        Summary {
            scene: scene.name.clone(),
            scene_hash: scene.hash(),
            code_hash: CODE_HASH.to_string(),
            dim: D,
            particles: n,
            time: solver.time(),
            steps: solver.steps(),
            particle_steps: solver.particle_steps(),
            wall_seconds: 0.0,
            setup_seconds: 0.0,
            solve_seconds: 0.0,
            energy_error: start.energy_change(solver).abs() / start.energy.abs(),
            energy_history: Vec::new(),
            momentum_error: unexplained_momentum
                .0
                .iter()
                .fold(0.0, |acc: f64, c| acc.max(c.abs()))
                / momentum_scale,
            momentum_change: momentum_change.0.to_vec(),
            wall_impulse: ledger.wall_impulse.0.to_vec(),
            angular_momentum_error,
            gauges: Vec::new(),
            min_rho: ledger.min_rho,
            min_e: ledger.min_e,
            stopped: None,
            spacing,
            mean_h: p.h.iter().sum::<f64>() / n as f64,
            l1: measured.map(|(r, last)| metrics::l1_errors(last, r)),
            figures,
            effects: solver.counters(),
            phase_seconds: solver.timings(),
            neighbor_list_builds: solver.neighbor_list_builds(),
            decomposition: solver.decomposition(),
            warnings,
        }
    }
}

/// The solver of `scene`, set up at t = 0 (what a benchmark steps).
pub fn set_up<const D: usize>(scene: &Scene) -> Result<Solver<D>, RunError> {
    solver_for(scene, Arc::new(Alone)).map(|(solver, ..)| solver)
}

/// The solver at t = 0 for `scene`, the mean initial particle spacing, and
/// what the set-up warns of.
fn solver_for<const D: usize>(
    scene: &Scene,
    ranks: Arc<dyn Ranks>,
) -> Result<(Solver<D>, f64, Vec<String>), RunError> {
    let breakdown = |breakdown| RunError::Breakdown {
        scene: scene.name.clone(),
        breakdown,
    };
    let init_error = |error| RunError::Init {
        scene: scene.name.clone(),
        error,
    };
    let config = SolverConfig::<D> {
        domain: Domain {
            lower: Vector::from_slice(&scene.domain.lower),
            upper: Vector::from_slice(&scene.domain.upper),
            boundary: std::array::from_fn(|k| scene.domain.boundary[k]),
        },
        kernel: Kernel::new(scene.kernel.kind),
        eta: scene.kernel.eta,
        materials: scene.materials(),
        time_step: scene.time_step,
        geometry: scene.geometry,
        density: scene.density,
        ranks,
    };
    let init::Initial {
        mut particles,
        owner,
        glass,
    } = init::initial_particles::<D>(scene, &config.materials, &GlassCache::default_place())
        .map_err(init_error)?;
    let warnings = glass
        .into_iter()
        .filter(|(_, report)| !report.converged)
        .map(|(r, report)| {
            format!(
                "regions[{r}]: the glass did not relax below the density noise {} in {} sweeps (rms noise {:.3e})",
                init::glass::NOISE_TARGET,
                report.iterations,
                report.noise
            )
        })
        .collect();
    let spacing = (config.domain.volume() / particles.len() as f64).powf(1.0 / D as f64);
    // Summation density on a lattice is off by a factor set by η and the
    // kernel alone (it does not shrink as N grows), so the masses are scaled
    // until the median particle of each region has the region's density.
    // Sums are linear in the masses, so h is unchanged and one pass is exact.
    // each solver gets effects of its own: they own per-particle state
    let effects = || {
        scene.effects.build(&Context {
            dim: D,
            geometry: config.geometry,
            materials: &config.materials,
        })
    };
    let trial = Solver::new(config.clone(), effects(), particles.clone()).map_err(breakdown)?;
    for (r, region) in scene.regions.iter().enumerate() {
        let mut ratios: Vec<f64> = (0..owner.len())
            .filter(|&i| owner[i] == r)
            .map(|i| region.rho / trial.particles().rho[i])
            .collect();
        let middle = ratios.len() / 2;
        let (_, &mut factor, _) = ratios.select_nth_unstable_by(middle, f64::total_cmp);
        for i in (0..owner.len()).filter(|&i| owner[i] == r) {
            particles.m[i] *= factor;
        }
    }
    if let Some(blast) = &scene.blast {
        let ambient_h = scene.kernel.eta * spacing;
        init::deposit_blast(&mut particles, blast, ambient_h, &config.domain)
            .map_err(init_error)?;
    }
    let effects = effects();
    let solver = Solver::new(config, effects, particles).map_err(breakdown)?;
    Ok((solver, spacing, warnings))
}

/// Throughput of the solver on `scene`: its run to the end time, or
/// `steps` steps after set-up, and the memory it held.
#[derive(Clone, Debug, Serialize)]
pub struct StepRate {
    pub particles: usize,
    pub steps: u64,
    /// The simulated time reached.
    pub time: f64,
    /// Seconds of stepping (set-up excluded).
    pub seconds: f64,
    pub particle_steps_per_second: f64,
    pub phase_seconds: PhaseTimings,
    pub neighbor_list_builds: u64,
    /// Newton iterations of the smoothing lengths per particle-step (0
    /// without adaptive h).
    pub h_iterations_per_particle_step: f64,
    /// The process's peak resident memory while stepping, and that less
    /// what it held before the set-up, per particle (None off Linux): the
    /// whole process's, so a run's own only in a process of its own, as
    /// `study bench` is.
    pub peak_memory_bytes: Option<u64>,
    pub bytes_per_particle: Option<f64>,
    /// How the pair passes were shared among processes while stepping
    /// (none on one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub decomposition: Option<DecompositionReport>,
}

/// The step rate of `scene`, its pair passes shared among `ranks`.
pub fn step_rate(
    scene: &Scene,
    ranks: Arc<dyn Ranks>,
    steps: Option<u64>,
) -> Result<StepRate, RunError> {
    match scene.dim {
        1 => step_rate_in::<1>(scene, ranks, steps),
        2 => step_rate_in::<2>(scene, ranks, steps),
        3 => step_rate_in::<3>(scene, ranks, steps),
        d => unreachable!("validated scenes have dim 1..=3, got {d}"),
    }
}

fn step_rate_in<const D: usize>(
    scene: &Scene,
    ranks: Arc<dyn Ranks>,
    steps: Option<u64>,
) -> Result<StepRate, RunError> {
    let breakdown = |breakdown| RunError::Breakdown {
        scene: scene.name.clone(),
        breakdown,
    };
    let resident_before = memory::resident_bytes();
    let (mut solver, _, _) = solver_for::<D>(scene, ranks)?;
    // the glass relaxation's buffers are gone: the peak is the stepping's
    memory::reset_peak();
    let before = solver.timings();
    let builds_before = solver.neighbor_list_builds();
    let decomposition_before = solver.decomposition();
    let started = Instant::now();
    match steps {
        Some(steps) => {
            for _ in 0..steps {
                solver.step_toward(f64::INFINITY).map_err(breakdown)?;
            }
        }
        None => solver
            .advance_to(scene.end_time, |_| {})
            .map_err(breakdown)?,
    }
    let seconds = started.elapsed().as_secs_f64();
    let particles = solver.particles().len();
    let particle_steps = solver.particle_steps() as f64;
    let h_iterations = solver.counters().get("adaptive_h").copied().unwrap_or(0);
    let peak_memory_bytes = memory::peak_resident_bytes();
    Ok(StepRate {
        particles,
        steps: solver.steps(),
        time: solver.time(),
        seconds,
        particle_steps_per_second: particle_steps / seconds,
        phase_seconds: solver.timings().minus(&before),
        neighbor_list_builds: solver.neighbor_list_builds() - builds_before,
        h_iterations_per_particle_step: h_iterations as f64 / particle_steps,
        peak_memory_bytes,
        bytes_per_particle: peak_memory_bytes
            .zip(resident_before)
            .map(|(peak, before)| peak.saturating_sub(before) as f64 / particles as f64),
        decomposition: solver
            .decomposition()
            .zip(decomposition_before)
            .map(|(now, before)| now.since(&before)),
    })
}
