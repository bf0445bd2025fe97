//! Measurements of the solver's speed and memory, for the report's
//! performance section: the pair loops against their vectorised ceiling
//! (`pair_ceiling`), `study bench` runs in processes of their own (memory,
//! threads, individual against global steps) and the studies' own runs'
//! throughput.

pub mod pair_ceiling;
pub mod processes;

use crate::scene::Scene;
use crate::simulation::{self, RunError, CODE_HASH};
use crate::solver::Pass;
use crate::study::{StudyOutcome, Tier};
use pair_ceiling::{interacting_pairs, PairProblem, Rates};
use processes::ProcessesRun;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// Why a measurement could not be made.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A run of the measurements broke down.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A `study bench` process could not be started or failed.
    #[error("study bench {scene}: {reason}")]
    Process {
        /// The scene it benched.
        scene: String,
        /// What went wrong.
        reason: String,
    },
}

/// The studies whose runs the throughput table lists.
const THROUGHPUT_STUDIES: [&str; 3] = ["sedov", "sedov3d", "tnt"];

/// Timed repetitions of each loop; the fastest is kept (the least disturbed).
pub const REPEATS: usize = 15;

/// One `study bench` run, as the report lists it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BenchRun {
    pub scene: String,
    pub dim: usize,
    pub particles: usize,
    pub threads: usize,
    pub steps: u64,
    pub seconds: f64,
    pub particle_steps_per_second: f64,
    pub peak_memory_bytes: Option<u64>,
    pub bytes_per_particle: Option<f64>,
}

/// Nanoseconds per interacting pair (pairs counted from both sides) of
/// each loop on one state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PairTimings {
    pub scene: String,
    pub particles: usize,
    pub pairs_per_particle: f64,
    pub bare_scalar: f64,
    pub bare_vectorised: f64,
    pub force_pass: f64,
    pub density_pass: f64,
}

/// What the performance section shows, with the tier and revision of the
/// main job that measured it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Performance {
    /// The tier of the main job that measured it.
    pub tier: Tier,
    /// The revision it measured.
    pub revision: String,
    /// `simulation::CODE_HASH` of the build it measured.
    pub code_hash: String,
    pub pairs: PairTimings,
    pub memory: Vec<BenchRun>,
    pub threads: Vec<BenchRun>,
    /// The same scene run to its end on a global step and on individual steps.
    pub step_modes: Vec<(BenchRun, BenchRun)>,
    /// The studies' own runs (the first variant of each listed study).
    pub throughput: Vec<ThroughputRow>,
    /// The 3D box's bench on 1, 2 and 4 processes (a build with MPI; none
    /// without).
    #[serde(default)]
    pub processes: Vec<ProcessesRun>,
}

/// The loops' costs on `scene` (2D, a unit square) halfway to its end time,
/// on the threads of the calling pool.
pub fn pair_timings(scene: &Scene) -> Result<PairTimings, RunError> {
    let mut solver = simulation::set_up::<2>(scene)?;
    solver
        .advance_to(0.5 * scene.end_time, |_| {})
        .map_err(|breakdown| RunError::Breakdown {
            scene: scene.name.clone(),
            breakdown,
        })?;
    let particles = solver.particles().len();
    let pairs = interacting_pairs(solver.particles(), &solver.config().domain) as f64;
    let fastest = |run: &mut dyn FnMut()| {
        (0..REPEATS)
            .map(|_| {
                let started = Instant::now();
                run();
                started.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let mut pass = |pass: Pass| fastest(&mut || solver.rerun(pass).expect("a state that stepped"));
    let (force_pass, density_pass) = (pass(Pass::Forces), pass(Pass::Density));
    let problem = PairProblem::from_scene(scene)?;
    let mut rates = vec![Rates::default(); problem.len()];
    let bare_pairs = problem.pairs() as f64;
    let bare_scalar = fastest(&mut || problem.scalar(&mut rates));
    let bare_vectorised = fastest(&mut || problem.vectorised(&mut rates));
    Ok(PairTimings {
        scene: scene.name.clone(),
        particles,
        pairs_per_particle: pairs / particles as f64,
        bare_scalar: 1e9 * bare_scalar / bare_pairs,
        bare_vectorised: 1e9 * bare_vectorised / bare_pairs,
        force_pass: 1e9 * force_pass / pairs,
        density_pass: 1e9 * density_pass / pairs,
    })
}

/// One study run's throughput, as the report lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThroughputRow {
    /// The study.
    pub study: String,
    /// The case's dimension, particles, steps and list builds.
    pub dim: usize,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Neighbour-list builds.
    pub neighbor_list_builds: u64,
    /// The solve's seconds (set-up excluded).
    pub solve_seconds: f64,
    /// Particle-steps per second of the solve.
    pub particle_steps_per_second: f64,
    /// The shares of the neighbour search, the density pass, the force
    /// pass and the rest.
    pub shares: [f64; 4],
}

/// The first variant's cases of the studies the throughput table lists.
pub fn throughput(outcomes: &[StudyOutcome]) -> Vec<ThroughputRow> {
    let mut rows = Vec::new();
    for outcome in outcomes
        .iter()
        .filter(|o| THROUGHPUT_STUDIES.contains(&o.spec.name.as_str()))
    {
        let Some(first) = outcome.cases.first().map(|c| c.variant.clone()) else {
            continue;
        };
        for case in outcome.cases.iter().filter(|c| c.variant == first) {
            let s = &case.summary;
            let phases = &s.phase_seconds;
            let total = phases.total().max(f64::MIN_POSITIVE);
            rows.push(ThroughputRow {
                study: outcome.spec.name.clone(),
                dim: s.dim,
                particles: s.particles,
                steps: s.steps,
                neighbor_list_builds: s.neighbor_list_builds,
                solve_seconds: s.solve_seconds,
                particle_steps_per_second: (s.particles as u64 * s.steps) as f64 / s.solve_seconds,
                shares: [
                    phases.neighbors,
                    phases.density,
                    phases.forces,
                    phases.effects + phases.integration,
                ]
                .map(|seconds| seconds / total),
            });
        }
    }
    rows
}

/// The performance section's measurements: the pair loops in this process,
/// memory and thread scaling from `study bench` runs of `exe` (each in a
/// fresh process, so that its peak memory is its own), in a build with MPI
/// the 3D box on 1, 2 and 4 processes, and the throughput of the studies'
/// `outcomes`; labelled with the main job's `tier` and `revision`.
pub fn measure(
    exe: &Path,
    outcomes: &[StudyOutcome],
    tier: Tier,
    revision: &str,
) -> Result<Performance, BenchError> {
    let sedov = Path::new("studies/sedov.toml");
    let mut scene = simulation::load_scene(sedov).map_err(|e| process_error(sedov, e))?;
    scene.set_particle_count(18_000);
    let pairs = pair_timings(&scene)?;
    let box2d = Path::new("studies/bench_box2d.toml");
    let box3d = Path::new("studies/bench_box3d.toml");
    let mut memory = Vec::new();
    for (scene, dim, counts) in [
        (box2d, 2, [16_000, 64_000, 256_000]),
        (box3d, 3, [32_768, 110_592, 262_144]),
    ] {
        for particles in counts {
            let run = BenchProcess::new(exe, scene, dim, particles).steps(3);
            memory.push(run.run()?);
        }
    }
    let mut threads = Vec::new();
    for (scene, particles, steps) in [(box2d, 64_000, Some(20)), (sedov, 8000, None)] {
        for count in [1, 2] {
            let mut run = BenchProcess::new(exe, scene, 2, particles).threads(count);
            run.steps = steps;
            threads.push(run.run()?);
        }
    }
    let individual = Path::new("studies/sedov_individual.toml");
    let tnt = Path::new("studies/tnt.toml");
    let mut step_modes = Vec::new();
    for (scene, dim, particles) in [(individual, 2, 32_000), (tnt, 1, 8000)] {
        let run = |mode| {
            BenchProcess::new(exe, scene, dim, particles)
                .step_mode(mode)
                .run()
        };
        step_modes.push((run("global")?, run("individual")?));
    }
    let processes = if cfg!(feature = "mpi") {
        let particles = if tier == Tier::Full {
            1_000_000
        } else {
            262_144
        };
        let args = ["--particles", &particles.to_string(), "--steps", "3"].map(String::from);
        processes::over_processes(exe, box3d, &args, &[1, 2, 4])?
    } else {
        Vec::new()
    };
    Ok(Performance {
        tier,
        revision: revision.to_string(),
        code_hash: CODE_HASH.to_string(),
        pairs,
        memory,
        threads,
        step_modes,
        throughput: throughput(outcomes),
        processes,
    })
}

fn process_error(scene: &Path, reason: impl std::fmt::Display) -> BenchError {
    BenchError::Process {
        scene: scene.display().to_string(),
        reason: reason.to_string(),
    }
}

/// `study bench` of one scene, in a process of its own.
struct BenchProcess<'a> {
    exe: &'a Path,
    scene: &'a Path,
    dim: usize,
    particles: usize,
    steps: Option<u64>,
    threads: Option<usize>,
    step_mode: Option<&'a str>,
}

impl<'a> BenchProcess<'a> {
    fn new(exe: &'a Path, scene: &'a Path, dim: usize, particles: usize) -> Self {
        Self {
            exe,
            scene,
            dim,
            particles,
            steps: None,
            threads: None,
            step_mode: None,
        }
    }

    fn steps(mut self, steps: u64) -> Self {
        self.steps = Some(steps);
        self
    }

    fn threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads);
        self
    }

    fn step_mode(mut self, mode: &'a str) -> Self {
        self.step_mode = Some(mode);
        self
    }

    /// Runs it and reads its JSON back.
    fn run(&self) -> Result<BenchRun, BenchError> {
        let mut command = std::process::Command::new(self.exe);
        command
            .arg("bench")
            .arg(self.scene)
            .args(["--particles", &self.particles.to_string()]);
        if let Some(steps) = self.steps {
            command.args(["--steps", &steps.to_string()]);
        }
        if let Some(threads) = self.threads {
            command.args(["--threads", &threads.to_string()]);
        }
        if let Some(mode) = self.step_mode {
            command.args(["--step-mode", mode]);
        }
        let fail = |reason: String| process_error(self.scene, reason);
        let output = command.output().map_err(|e| fail(e.to_string()))?;
        if !output.status.success() {
            return Err(fail(
                String::from_utf8_lossy(&output.stderr).trim().to_string(),
            ));
        }
        let rate: serde_json::Value = serde_json::from_slice(&output.stdout)
            .map_err(|e| fail(format!("its output is not JSON: {e}")))?;
        let number = |key: &str| rate[key].as_f64();
        Ok(BenchRun {
            scene: self.scene.display().to_string(),
            dim: self.dim,
            particles: number("particles").unwrap_or(0.0) as usize,
            threads: self.threads.unwrap_or_else(rayon::current_num_threads),
            steps: number("steps").unwrap_or(0.0) as u64,
            seconds: number("seconds").unwrap_or(f64::NAN),
            particle_steps_per_second: number("particle_steps_per_second").unwrap_or(f64::NAN),
            peak_memory_bytes: rate["peak_memory_bytes"].as_u64(),
            bytes_per_particle: number("bytes_per_particle"),
        })
    }
}
