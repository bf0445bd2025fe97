//! Conservation, determinism, and effects that run only when asked for.

use crate::common;

use blastsph::domain::Boundary;
use blastsph::effects::conduction::ConductionSpec;
use blastsph::effects::conduction_switch::ConductionSwitchSpec;
use blastsph::effects::viscosity_switch::ViscositySwitchSpec;
use blastsph::output::snapshot_csv;
use blastsph::particles::Particles;
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunOutcome};
use blastsph::solver::{Solver, StepMode};
use blastsph::space::Vector;

fn run(scene: &Scene) -> RunOutcome {
    simulation::run(scene, &mut |_, _| {}).unwrap()
}

/// Sod with periodic ends: no wall pushes on the gas, so momentum is conserved.
fn periodic_sod() -> Scene {
    let mut scene = common::scene("sod.toml", 400);
    scene.domain.boundary = vec![Boundary::Periodic];
    scene
}

/// The 2D periodic box with a velocity perturbation, small.
fn perturbed_box() -> Scene {
    let mut scene = common::scene("bench_box2d.toml", 1600);
    scene.end_time = 0.3;
    scene
}

fn assert_conserves(scene: &Scene) {
    let summary = run(scene).summary;
    assert!(
        summary.steps > 20,
        "{}: only {} steps",
        scene.name,
        summary.steps
    );
    assert!(
        summary.momentum_error <= 1e-12,
        "{}: momentum error {:e}",
        scene.name,
        summary.momentum_error
    );
    assert!(
        summary.energy_error <= 1e-3,
        "{}: energy error {:e}",
        scene.name,
        summary.energy_error
    );
}

#[test]
fn periodic_sod_conserves_momentum_and_energy() {
    assert_conserves(&periodic_sod());
}

#[test]
fn perturbed_periodic_box_conserves_momentum_and_energy() {
    let scene = perturbed_box();
    assert_conserves(&scene);
}

/// The walls hold the gas at rest against p_L − p_R = 0.9 until a wave
/// reaches them (none does by t = 0.2): the momentum gained is their
/// impulse, 0.9 × 0.2 up to the few particles whose pressure the smoothing
/// spreads, and the momentum error net of it is round-off.
#[test]
fn walled_sod_conserves_energy_and_momentum_net_of_the_walls() {
    let summary = run(&common::scene("sod.toml", 400)).summary;
    assert!(
        summary.energy_error <= 1e-3,
        "energy error {:e}",
        summary.energy_error
    );
    let impulse = summary.wall_impulse[0];
    assert!(
        (impulse - 0.18).abs() < 0.01 * 0.18,
        "wall impulse {impulse}"
    );
    assert!(
        summary.momentum_error <= 1e-12,
        "momentum change {:?} against the walls' impulse {:?}",
        summary.momentum_change,
        summary.wall_impulse
    );
    assert!(summary.min_rho > 0.12 && summary.min_rho < 0.125);
}

/// Everything a run reports except its wall-clock timings: the summary, and
/// every snapshot as the CSV that `run` writes (numbers in their shortest
/// exact form, so equal text means bit-identical results).
fn output_without_timings(outcome: &RunOutcome) -> (serde_json::Value, Vec<Vec<u8>>) {
    let mut summary = serde_json::to_value(&outcome.summary).unwrap();
    let fields = summary.as_object_mut().unwrap();
    for timing in [
        "wall_seconds",
        "setup_seconds",
        "solve_seconds",
        "phase_seconds",
    ] {
        assert!(fields.remove(timing).is_some(), "the summary has {timing}");
    }
    let snapshots = outcome
        .snapshots
        .iter()
        .map(|snapshot| snapshot_csv(snapshot).unwrap())
        .collect();
    (summary, snapshots)
}

/// The solver splits each parallel pass into tasks of 256 particles at
/// least, so a run of N particles has about N/256 of them: the scenes here
/// have 4096 (16 tasks a pass, shared by up to 3 threads), and stop early
/// (about 17 s for the fifteen runs).
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let particles = 4096;
    // the 2D periodic box, uniform gas in motion: 64 x 64 particles, with
    // both dissipation switches (their coefficients are per particle too)
    let mut perturbed = common::scene("bench_box2d.toml", particles);
    perturbed.end_time = 0.1;
    perturbed.effects.viscosity.as_mut().unwrap().switch =
        Some(ViscositySwitchSpec::CullenDehnen {
            alpha_min: 0.0,
            decay: 0.05,
        });
    perturbed.effects.conduction = Some(ConductionSpec {
        alpha: 1.0,
        switch: Some(ConductionSwitchSpec {
            alpha_min: 0.0,
            decay: 0.1,
        }),
    });
    // Sod's tube in 1D, between walls (their mirror particles included)
    let mut sod = common::scene("sod.toml", particles);
    sod.end_time = 0.01;
    // the TNT slab in 1D: by 1 us the burn has lit about 280 particles (the
    // front has travelled 6.9 mm each way)
    let mut tnt = common::scene("tnt.toml", particles);
    tnt.end_time = 1e-6;
    tnt.output_times = vec![0.5e-6];
    // the 2D Sedov blast on individual steps: the hot centre on short
    // steps, the cold gas woken as the shock reaches it
    let mut blast = common::scene("sedov.toml", particles);
    blast.end_time = 0.01;
    blast.time_step.energy_tolerance = None;
    blast.time_step.mode = StepMode::Individual;
    // the spherical blast on individual steps: a radius whose centre is a
    // mirror, to an outer wall
    let mut sphere = common::scene("sedov_spherical.toml", particles);
    sphere.end_time = 2e-5;
    sphere.time_step.energy_tolerance = None;
    sphere.time_step.mode = StepMode::Individual;
    let scenes = [
        (perturbed, 30),
        (sod, 300),
        (tnt, 500),
        (blast, 50),
        (sphere, 50),
    ];
    for (scene, min_steps) in scenes {
        let output = |threads| {
            let outcome = simulation::with_threads(Some(threads), || run(&scene)).unwrap();
            assert_eq!(outcome.summary.particles, particles);
            assert!(
                outcome.summary.steps >= min_steps,
                "{}: only {} steps",
                scene.name,
                outcome.summary.steps
            );
            output_without_timings(&outcome)
        };
        let one = output(1);
        for threads in [2, 3] {
            let other = output(threads);
            assert!(
                one.0 == other.0,
                "{}: the summary differs between 1 and {threads} threads",
                scene.name
            );
            assert!(
                one.1 == other.1,
                "{}: a snapshot differs between 1 and {threads} threads",
                scene.name
            );
        }
    }
}

#[test]
fn an_effect_the_scene_omits_is_neither_allocated_nor_run() {
    let plain = common::scene("sod.toml", 200);
    assert!(plain.effects.conduction.is_none());
    let outcome = run(&plain);
    let effects = outcome.summary.effects;
    assert!(!effects.contains_key("conduction"), "{effects:?}");
    assert!(effects["viscosity"] > 0 && effects["adaptive_h"] > 0);
    let last = outcome.snapshots.last().unwrap();
    assert!(
        last.extra.is_empty(),
        "no effect fields: {:?}",
        last.extra.iter().map(|e| &e.0).collect::<Vec<_>>()
    );

    let mut conducting = plain.clone();
    conducting.effects.conduction = Some(ConductionSpec {
        alpha: 1.0,
        switch: None,
    });
    conducting.effects.viscosity = None;
    conducting.effects.adaptive_h = None;
    let outcome = run(&conducting);
    let effects = outcome.summary.effects;
    assert_eq!(effects.keys().collect::<Vec<_>>(), ["conduction"]);
    assert!(effects["conduction"] > 0);
    let last = outcome.snapshots.last().unwrap();
    let names: Vec<&str> = last.extra.iter().map(|e| e.0.as_str()).collect();
    assert_eq!(names, vec!["du_conduction"]);
    // conduction moved heat: some particle has a non-zero rate
    assert!(last.extra[0].1.iter().any(|&rate| rate != 0.0));
}

#[test]
fn an_unphysical_particle_stops_the_run_with_a_diagnostic_naming_it() {
    let dx = 1.0 / 200.0;
    let stop = |spoil: &dyn Fn(&mut Particles<1>)| {
        let (config, effects, mut particles) = common::gas_line(1.2 * dx);
        spoil(&mut particles);
        match Solver::new(config, effects, particles) {
            Err(breakdown) => breakdown,
            Ok(_) => panic!("the set-up should have stopped"),
        }
    };
    // Negative energy: e is checked before the pressure it makes negative.
    let breakdown = stop(&|p| p.e[120] = -1.0);
    assert_eq!(
        (breakdown.particle, breakdown.quantity, breakdown.value),
        (120, "e", -1.0)
    );
    assert_eq!(breakdown.reason, "negative or non-finite internal energy");
    // The lowest index wins when several particles are wrong.
    let breakdown = stop(&|p| {
        p.v[150] = Vector([f64::NAN]);
        p.v[40] = Vector([f64::INFINITY]);
    });
    assert_eq!((breakdown.particle, breakdown.quantity), (40, "v"));
    assert_eq!(breakdown.reason, "non-finite velocity");
}

/// A cold gas at rest (p = 0 everywhere) has no signal to limit its step:
/// it takes the whole time in one step, and stays as it is.
#[test]
fn a_gas_at_rest_without_pressure_runs_to_the_end() {
    let mut scene = common::scene("sod.toml", 200);
    scene.exact = None;
    for region in &mut scene.regions {
        region.p = Some(0.0);
    }
    let outcome = run(&scene);
    assert!((outcome.summary.time - 0.2).abs() < 1e-15);
    assert_eq!(outcome.summary.steps, 1);
    let last = outcome.snapshots.last().unwrap();
    assert!(last.p.iter().all(|&p| p == 0.0));
    assert!(last.v.iter().flatten().all(|&v| v == 0.0));
}
