//! What the solver does to be fast, checked by what it computes rather
//! than by timing: particles stored along a space-filling curve, the h
//! solve's first guess from the continuity equation, and what `study
//! bench` reports.

use crate::common;
use std::process::Command;

use blastsph::bench;
use blastsph::bench::processes::ProcessesRun;
use blastsph::ranks::Alone;
use blastsph::report::performance;
use blastsph::simulation;
use std::sync::Arc;

/// Consecutive particles of a relaxed glass lie a few spacings apart (in
/// the random order of the relaxation they would lie ~0.5 box apart).
#[test]
fn particles_are_stored_near_their_neighbours() {
    let scene = common::scene("sedov.toml", 4000);
    let solver = simulation::set_up::<2>(&scene).unwrap();
    let x = &solver.particles().x;
    let domain = solver.config().domain;
    let steps: Vec<f64> = x
        .windows(2)
        .map(|pair| domain.separation(&pair[0], &pair[1]).norm())
        .collect();
    let spacing = (1.0 / x.len() as f64).sqrt();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    assert!(
        mean < 2.0 * spacing,
        "mean step {mean} at spacing {spacing}"
    );
}

/// On the Sedov blast the h iteration converges mostly in one Newton step
/// from h carried along by dρ/dt (from h itself it took 1.6 per step).
#[test]
fn the_h_solve_mostly_takes_one_iteration() {
    let scene = common::scene("sedov.toml", 2000);
    let rate = simulation::step_rate(&scene, Arc::new(Alone), None).unwrap();
    assert_eq!(rate.time, scene.end_time);
    assert!(
        rate.h_iterations_per_particle_step < 1.3,
        "{} Newton iterations per particle-step",
        rate.h_iterations_per_particle_step
    );
}

#[test]
fn a_bench_counts_its_steps() {
    let scene = common::scene("bench_box2d.toml", 4096);
    let rate = simulation::step_rate(&scene, Arc::new(Alone), Some(5)).unwrap();
    assert_eq!((rate.particles, rate.steps), (4096, 5));
    let expected = (4096 * 5) as f64 / rate.seconds;
    assert!((rate.particle_steps_per_second - expected).abs() <= 1e-9 * expected);
    assert!(rate.phase_seconds.total() <= rate.seconds * 1.01);
}

#[test]
fn a_bench_in_its_own_process_measures_its_own_memory() {
    // the peak resident memory is the process's: the tests share one, so
    // the figure is measured by the driver, as the report measures it
    let output = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["bench", "studies/bench_box2d.toml", "--particles", "4096"])
        .args(["--steps", "5", "--threads", "1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let rate: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(rate["particles"], 4096);
    if let Some(bytes) = rate["bytes_per_particle"].as_f64() {
        // positions, velocities, the neighbour list's rows: at least a few
        // hundred bytes, and not the megabytes a leak per particle would be
        assert!(
            (100.0..100_000.0).contains(&bytes),
            "{bytes} bytes per particle"
        );
    }
}

#[test]
fn the_pair_timings_measure_every_loop_on_the_same_pairs() {
    let scene = common::scene("sedov.toml", 2000);
    let timings = bench::pair_timings(&scene).unwrap();
    assert_eq!(timings.particles, 2000);
    // η = 1.2 in 2D: π (2.4)² ≈ 18 neighbours within 2h, more in the shell
    assert!(
        (15.0..30.0).contains(&timings.pairs_per_particle),
        "{} pairs per particle",
        timings.pairs_per_particle
    );
    for (name, ns) in [
        ("bare scalar", timings.bare_scalar),
        ("bare vectorised", timings.bare_vectorised),
        ("force pass", timings.force_pass),
        ("density pass", timings.density_pass),
    ] {
        assert!(ns > 0.0 && ns.is_finite(), "{name}: {ns} ns per pair");
    }
}

#[test]
fn the_report_section_gives_each_loop_against_the_ceiling_and_the_speed_up_of_threads() {
    let run = |threads, rate| bench::BenchRun {
        scene: "studies/bench_box2d.toml".into(),
        dim: 2,
        particles: 64_000,
        threads,
        steps: 20,
        seconds: 64_000.0 * 20.0 / rate,
        particle_steps_per_second: rate,
        peak_memory_bytes: Some(200_000_000),
        bytes_per_particle: Some(3000.0),
    };
    let measured = bench::Performance {
        tier: blastsph::study::Tier::Quick,
        revision: "test".into(),
        code_hash: String::new(),
        throughput: Vec::new(),
        pairs: bench::PairTimings {
            scene: "sedov".into(),
            particles: 18_000,
            pairs_per_particle: 20.0,
            bare_scalar: 8.0,
            bare_vectorised: 2.0,
            force_pass: 30.0,
            density_pass: 10.0,
        },
        memory: vec![run(2, 1e6)],
        threads: vec![run(1, 1e6), run(2, 1.8e6)],
        // the same run on individual steps: a fifth of the particle steps
        // at half the rate takes 0.4 of the time
        step_modes: vec![(
            run(2, 1e6),
            bench::BenchRun {
                seconds: 0.512,
                ..run(2, 0.5e6)
            },
        )],
        processes: Vec::new(),
    };
    let mut page = String::new();
    performance::section(&mut page, &measured);
    assert!(
        page.contains("Not measured: this build has no MPI"),
        "{page}"
    );
    // 2 s a step on one process; 1.3 s on two, 0.2 s of it in the exchanges
    let on = |processes, seconds_per_step, exchange_share| ProcessesRun {
        processes,
        particles: 1_000_000,
        seconds_per_step,
        exchange_share,
        exchanges_per_step: 3.0,
        received_per_step: 136e6,
        halo: 40_000,
        imbalance: 1.01,
    };
    let shared = bench::Performance {
        processes: vec![on(1, 2.0, 0.0), on(2, 1.3, 0.2 / 1.3)],
        ..measured.clone()
    };
    let mut page = String::new();
    performance::section(&mut page, &shared);
    for row in [
        "| 2 | 1000000 | 1.3000 | 1.54 | 15.4 % | 136.0 MB | 40000 | 1.0100 |",
        "T_pairs = 1.800 s and T_replicated = 0.200 s",
        "272 B received per step",
        "| 1 | 100 % | 100 % | 100 % | 100 % |",
        "the replicated form's efficiency falls below 50 % at 16 processes sharing the particles",
    ] {
        assert!(page.contains(row), "no `{row}` in\n{page}");
    }
    let mut page = String::new();
    performance::section(&mut page, &measured);
    for row in [
        "| bare, vectorised (the ceiling) | 2.0 | 1.00 |",
        "| bare, scalar | 8.0 | 4.00 |",
        "| solver's force pass (every effect of the scene) | 30.0 | 15.00 |",
        "| solver's density pass (h iterations included) | 10.0 | 5.00 |",
        "| 1800000 (×1.80) | 200 | 3000 |",
        "| studies/bench_box2d.toml | 64000 | 20, 1.28 | 20, 0.51 | 0.200 | ×2.50 |",
    ] {
        assert!(page.contains(row), "no `{row}` in\n{page}");
    }
}
