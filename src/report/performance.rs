//! The report's performance section, from what `bench::measure` measured:
//! particle-steps per second of the studies' own runs against N with the
//! phases' shares, the memory per particle and the thread scaling of
//! `study bench` runs, the force pass's cost per pair against the bare pair
//! loop, individual against global time steps, and the runs on several
//! processes with the model of many that they give.

use crate::bench::processes::{
    Form, ProcessesRun, ScalingModel, MODEL_PROCESSES, NETWORK_BYTES_PER_SECOND, NETWORK_LATENCY,
};
use crate::bench::{BenchRun, PairTimings, Performance, ThroughputRow, REPEATS};
use crate::study::significant;
use std::fmt::Write;

/// How fast the code is, in two lines under the summary table: the 2D
/// Sedov blast's largest throughput run and the force pass against its
/// ceiling.
pub fn headline(page: &mut String, performance: &Performance) {
    let pairs = &performance.pairs;
    let _ = write!(
        page,
        "**Speed** ({} main job at `{}`, details under Performance): ",
        performance.tier.name(),
        performance.revision
    );
    let sedov = performance
        .throughput
        .iter()
        .filter(|row| row.study == "sedov")
        .max_by_key(|row| row.particles);
    if let Some(row) = sedov {
        let _ = write!(
            page,
            "the 2D Sedov blast at {} particles solves in {:.1} s ({} particle-steps/s); ",
            row.particles,
            row.solve_seconds,
            significant(row.particle_steps_per_second, 3)
        );
    }
    let _ = writeln!(
        page,
        "the force pass costs {:.1} ns per pair, {:.1} × its vectorised ceiling.\n",
        pairs.force_pass,
        pairs.force_pass / pairs.bare_vectorised
    );
}

/// The section, after the studies'.
pub fn section(page: &mut String, performance: &Performance) {
    let _ = writeln!(
        page,
        "# Performance\n\nMeasured by the {} main job at `{}` on this machine, in one run (the \
         machines are noisy: compare within a table, not across runs). The studies timed here \
         step all particles on one global time step (of the others, the free-air study steps \
         individually); the last table sets individual time steps against it.\n",
        performance.tier.name(),
        performance.revision
    );
    throughput_table(page, &performance.throughput);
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
    let _ = writeln!(
        page,
        "Processes: `study bench studies/bench_box3d.toml --particles N --steps 3 --ranks 1,2,4` \
         (one thread each, under `mpirun --oversubscribe` on this machine).\n"
    );
    if performance.processes.is_empty() {
        page.push_str(
            "Not measured: this build has no MPI (`cargo run --release --features mpi --bin \
             study -- --quick` measures it).\n\n",
        );
    } else {
        processes_section(page, &performance.processes);
    }
}

/// The runs on several processes, then the model of a step on up to 1024
/// that they give (`ScalingModel`), where the runs include one and two.
pub fn processes_section(page: &mut String, runs: &[ProcessesRun]) {
    let base = runs.first().map_or(f64::NAN, |run| run.seconds_per_step);
    page.push_str(
        "| processes | N | s per step | speed-up | exchanges | received per step | halo | imbalance |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for run in runs {
        let _ = writeln!(
            page,
            "| {} | {} | {:.4} | {:.2} | {:.1} % | {:.1} MB | {} | {:.4} |",
            run.processes,
            run.particles,
            run.seconds_per_step,
            base / run.seconds_per_step,
            100.0 * run.exchange_share,
            run.received_per_step / 1e6,
            run.halo,
            run.imbalance,
        );
    }
    page.push('\n');
    let Some(model) = ScalingModel::of(runs) else {
        return;
    };
    let _ = writeln!(
        page,
        "A model of a step on P processes fitted to the runs on one and two: T(P) = T_pairs / P \
         + T_replicated + T_exchange, with T_pairs = {:.3} s and T_replicated = {:.3} s (every \
         process's work on every particle) per step at {} particles, {:.0} B received per step \
         per particle of the others' segments in {:.1} exchanges, over an interconnect of {} GB/s \
         and {} µs a message (100 Gb/s InfiniBand EDR), a latency per level of each exchange's \
         tree. The halo form, which the code does not do yet: each process holds a cube of its \
         own particles and does all their work, T(1) / P, and receives the results of the {:.1} \
         layers beyond each face its rows name, in 26 messages an exchange, with one reduction \
         (the time step) a step. Efficiency T(1) / (P T(P)) sharing N (strong), T(1) / T(P) at N per \
         process (weak):\n",
        model.pairs_seconds,
        model.replicated_seconds,
        model.particles,
        model.bytes_per_particle,
        model.exchanges_per_step,
        NETWORK_BYTES_PER_SECOND / 1e9,
        NETWORK_LATENCY * 1e6,
        model.halo_layers,
    );
    page.push_str(
        "| P | replicated, strong | replicated, weak | halo, strong | halo, weak |\n\
         |---:|---:|---:|---:|---:|\n",
    );
    let forms = [Form::Replicated, Form::Halo];
    for processes in MODEL_PROCESSES {
        let _ = write!(page, "| {processes} |");
        for form in forms {
            let _ = write!(
                page,
                " {:.0} % | {:.0} % |",
                100.0 * model.strong_efficiency(form, processes),
                100.0 * model.weak_efficiency(form, processes)
            );
        }
        page.push('\n');
    }
    let below_half = |form: Form, strong: bool| {
        let at = model.half_efficiency_at(|p| match strong {
            true => model.strong_efficiency(form, p),
            false => model.weak_efficiency(form, p),
        });
        at.map_or("stays above 50 % to 1024 processes".to_string(), |p| {
            format!("falls below 50 % at {p} processes")
        })
    };
    let _ = writeln!(
        page,
        "\nBy the model, the replicated form's efficiency {} sharing the particles and {} at \
         the same particles per process; the halo form's {} and {}.\n",
        below_half(Form::Replicated, true),
        below_half(Form::Replicated, false),
        below_half(Form::Halo, true),
        below_half(Form::Halo, false),
    );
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
fn throughput_table(page: &mut String, rows: &[ThroughputRow]) {
    let _ = writeln!(
        page,
        "Throughput of the studies' own runs (first variant; solve time, set-up excluded):\n\n\
         | study | dim | N | steps | list builds | solve s | particle-steps/s | neighbours | density | forces | other |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let mut studies: Vec<&str> = rows.iter().map(|row| row.study.as_str()).collect();
    studies.dedup();
    for study in studies {
        let of_study: Vec<&ThroughputRow> = rows.iter().filter(|row| row.study == study).collect();
        for row in &of_study {
            let share = |k: usize| format!("{:.0} %", 100.0 * row.shares[k]);
            let _ = writeln!(
                page,
                "| {} | {} | {} | {} | {} | {:.2} | {} | {} | {} | {} | {} |",
                row.study,
                row.dim,
                row.particles,
                row.steps,
                row.neighbor_list_builds,
                row.solve_seconds,
                significant(row.particle_steps_per_second, 3),
                share(0),
                share(1),
                share(2),
                share(3),
            );
        }
        let rates = of_study.iter().map(|row| row.particle_steps_per_second);
        let (low, high) = rates.fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
            (lo.min(r), hi.max(r))
        });
        if of_study.len() > 1 {
            let _ = writeln!(
                page,
                "| {study} | | | | | | spread {:.2} | | | | |",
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
         `src/bench/pair_ceiling.rs`) as a scalar loop and laid out for the vector units, the \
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
