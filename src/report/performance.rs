//! The report's performance section: particle-steps per second of the
//! studies' own runs against N with the phases' shares, the memory per
//! particle and the thread scaling of `study bench` runs, and the force
//! pass's cost per pair against the bare pair loop (`pair_ceiling`).

use super::pair_ceiling::{interacting_pairs, PairProblem, Rates};
use crate::scene::Scene;
use crate::simulation::{self, RunError};
use crate::solver::Pass;
use crate::study::{significant, StudyOutcome};
use serde::{Deserialize, Serialize};
use std::fmt::Write;
use std::time::Instant;

/// The studies whose runs the throughput table lists.
const THROUGHPUT_STUDIES: [&str; 3] = ["sedov", "sedov3d", "tnt"];

/// Timed repetitions of each loop; the fastest is kept (the least disturbed).
const REPEATS: usize = 15;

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

/// What the section shows beyond the studies' own runs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Performance {
    pub pairs: PairTimings,
    pub memory: Vec<BenchRun>,
    pub threads: Vec<BenchRun>,
    /// The same scene run to its end on a global step and on individual steps.
    pub step_modes: Vec<(BenchRun, BenchRun)>,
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

/// The section, after the studies'.
pub fn section(page: &mut String, outcomes: &[StudyOutcome], performance: &Performance) {
    let _ = writeln!(
        page,
        "# Performance\n\nMeasured by the main job on this machine, in one run (the machines are \
         noisy: compare within a table, not across runs). The studies step all particles on one \
         global time step; the last table sets individual time steps against it.\n"
    );
    throughput_table(page, outcomes);
    pair_table(page, &performance.pairs);
    bench_table(
        page,
        "Memory: `study bench SCENE --particles N --steps 3`; bytes per particle are the \
         process's peak resident memory while stepping less what it held before the set-up, \
         over N.",
        &performance.memory,
    );
    bench_table(
        page,
        "Threads: `study bench SCENE --particles N --steps 20 --threads T`.",
        &performance.threads,
    );
    step_mode_table(page, &performance.step_modes);
}

/// Individual time steps against the global step on the same scene: the
/// solve's seconds and the particles stepped.
fn step_mode_table(page: &mut String, runs: &[(BenchRun, BenchRun)]) {
    let _ = writeln!(
        page,
        "Individual time steps: `study bench SCENE --particles N --step-mode MODE`, the whole \
         run to the end time.\n\n| scene | N | global: steps, s | individual: steps, s | \
         particle-steps, individual / global | speed-up |\n|---|---:|---:|---:|---:|---:|"
    );
    for (global, individual) in runs {
        let particle_steps = |run: &BenchRun| run.particle_steps_per_second * run.seconds;
        let _ = writeln!(
            page,
            "| {} | {} | {}, {:.2} | {}, {:.2} | {:.3} | ×{:.2} |",
            global.scene,
            global.particles,
            global.steps,
            global.seconds,
            individual.steps,
            individual.seconds,
            particle_steps(individual) / particle_steps(global),
            global.seconds / individual.seconds,
        );
    }
    page.push('\n');
}

/// The studies' own runs: particle-steps per second against N and where
/// the time went, from each case's summary (the first variant of each study).
fn throughput_table(page: &mut String, outcomes: &[StudyOutcome]) {
    let _ = writeln!(
        page,
        "Throughput of the studies' own runs (first variant; solve time, set-up excluded):\n\n\
         | study | dim | N | steps | list builds | solve s | particle-steps/s | neighbours | density | forces | other |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for outcome in outcomes
        .iter()
        .filter(|o| THROUGHPUT_STUDIES.contains(&o.spec.name.as_str()))
    {
        let Some(first) = outcome.cases.first().map(|c| c.variant.clone()) else {
            continue;
        };
        let mut rates = Vec::new();
        for case in outcome.cases.iter().filter(|c| c.variant == first) {
            let s = &case.summary;
            let phases = &s.phase_seconds;
            let total = phases.total().max(f64::MIN_POSITIVE);
            let share = |seconds: f64| format!("{:.0} %", 100.0 * seconds / total);
            let rate = (s.particles as u64 * s.steps) as f64 / s.solve_seconds;
            rates.push(rate);
            let _ = writeln!(
                page,
                "| {} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} | {} |",
                outcome.spec.name,
                s.dim,
                s.particles,
                s.steps,
                s.neighbor_list_builds,
                s.solve_seconds,
                significant(rate, 3),
                share(phases.neighbors),
                share(phases.density),
                share(phases.forces),
                share(phases.effects + phases.integration),
            );
        }
        if let (Some(low), Some(high)) = (
            rates.iter().cloned().reduce(f64::min),
            rates.iter().cloned().reduce(f64::max),
        ) {
            let _ = writeln!(
                page,
                "| {} | | | | | | spread {:.2} | | | | |",
                outcome.spec.name,
                high / low
            );
        }
    }
    page.push('\n');
}

fn pair_table(page: &mut String, pairs: &PairTimings) {
    let ns = |value: f64| format!("{value:.1}");
    let _ = writeln!(
        page,
        "Cost per interacting pair (r < 2 max(h_i, h_j), each pair counted from both sides; \
         fastest of {REPEATS} passes): the solver's passes on `{}` at {} particles halfway to \
         its end time ({:.1} pairs per particle), and the bare pair loop of pressure forces and \
         viscosity (2D cubic spline, a precomputed list of the same particles' pairs: \
         `src/report/pair_ceiling.rs`) as a scalar loop and laid out for the vector units, the \
         ceiling. `cargo bench --bench pairs` times the same loops.\n\n\
         | loop | ns per pair | × the ceiling |\n|---|---:|---:|\n\
         | bare, vectorised (the ceiling) | {} | 1.00 |\n\
         | bare, scalar | {} | {:.2} |\n\
         | solver's force pass (every effect of the scene) | {} | {:.2} |\n\
         | solver's density pass (h iterations included) | {} | {:.2} |\n",
        pairs.scene,
        pairs.particles,
        pairs.pairs_per_particle,
        ns(pairs.bare_vectorised),
        ns(pairs.bare_scalar),
        pairs.bare_scalar / pairs.bare_vectorised,
        ns(pairs.force_pass),
        pairs.force_pass / pairs.bare_vectorised,
        ns(pairs.density_pass),
        pairs.density_pass / pairs.bare_vectorised,
    );
}

fn bench_table(page: &mut String, title: &str, runs: &[BenchRun]) {
    let _ = writeln!(
        page,
        "{title}\n\n| scene | dim | N | threads | steps | particle-steps/s | peak MB | bytes per particle |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for run in runs {
        // the speed-up over the same run on one thread, where there is one
        let base = runs
            .iter()
            .find(|r| r.threads == 1 && r.scene == run.scene && r.particles == run.particles)
            .map(|r| r.particle_steps_per_second);
        let _ = writeln!(
            page,
            "| {} | {} | {} | {} | {} | {}{} | {} | {} |",
            run.scene,
            run.dim,
            run.particles,
            run.threads,
            run.steps,
            significant(run.particle_steps_per_second, 3),
            base.filter(|_| run.threads > 1)
                .map(|base| format!(" (×{:.2})", run.particle_steps_per_second / base))
                .unwrap_or_default(),
            run.peak_memory_bytes
                .map_or("–".into(), |b| format!("{:.0}", b as f64 / 1e6)),
            run.bytes_per_particle
                .map_or("–".into(), |b| format!("{b:.0}")),
        );
    }
    page.push('\n');
}
