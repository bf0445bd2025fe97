//! Individual time steps (`time_step.mode = "individual"`) against the
//! same scene on a global step: on the 2D Sedov blast at 2000 particles the
//! run lands on its end time, steps far fewer particles, and stays close
//! to the global-step run and to the similarity solution; between walls
//! and on a radius (whose centre is a mirror) it books the walls' push
//! particle by particle.

use crate::common;

use blastsph::scene::Scene;
use blastsph::simulation::{self, Summary};
use blastsph::solver::StepMode;

/// A shipped scene at `particles` on `mode`, without the energy control
/// (which needs a global step).
fn run_scene(file: &str, particles: usize, mode: StepMode) -> Summary {
    let mut scene: Scene = common::scene(file, particles);
    scene.time_step.energy_tolerance = None;
    scene.time_step.mode = mode;
    simulation::run(&scene, &mut |_, _| {}).unwrap().summary
}

/// The report's Sedov scene at 2000 particles on `mode`.
fn run(mode: StepMode) -> Summary {
    run_scene("sedov.toml", 2000, mode)
}

#[test]
fn individual_steps_follow_the_global_step_run_for_fewer_particle_steps() {
    let global = run(StepMode::Global);
    let individual = run(StepMode::Individual);
    assert_eq!(individual.time, 0.1, "the last step lands on the end time");
    assert_eq!(global.particle_steps, 2000 * global.steps);
    // measured: 0.36 of the global run's particle steps (102 848 of 288 000)
    assert!(
        2 * individual.particle_steps < global.particle_steps,
        "{} particle steps individually, {} globally",
        individual.particle_steps,
        global.particle_steps
    );
    let figure = |summary: &Summary, name: &str| summary.figures[name];
    // measured: the shock at 1.046 of the exact radius (global 1.047)
    assert!(
        (figure(&individual, "shock_radius_ratio") - 1.0).abs() < 0.05,
        "{:?}",
        individual.figures
    );
    // measured: L1(ρ) 0.2804 against 0.2810, the energy error 1.8e-4
    // against 6.5e-4 (issue 25's goals: within 2 %, at most 2e-4); before
    // the switches advanced every particle's coefficient and the steps
    // started on the shortest level, 0.296 and 7.0e-3
    let (l1, l1_global) = (individual.l1.unwrap().rho, global.l1.unwrap().rho);
    assert!(l1 < 1.02 * l1_global, "L1(rho) {l1} against {l1_global}");
    assert!(
        individual.energy_error < 2e-4,
        "energy error {:e}",
        individual.energy_error
    );
}

#[test]
fn between_walls_each_particle_books_its_own_push_of_the_walls() {
    // Sod's tube between walls at 800 particles, to t = 0.2: the waves have
    // not reached the walls, so each wall pushes on gas at rest at a
    // constant pressure, and the impulse booked kick by kick must be the
    // global step's; what the interior's pairs do not share (their kicks
    // at different times) is the momentum left unexplained
    let global = run_scene("sod.toml", 800, StepMode::Global);
    let individual = run_scene("sod.toml", 800, StepMode::Individual);
    assert_eq!(individual.time, global.time);
    let (wall, wall_global) = (individual.wall_impulse[0], global.wall_impulse[0]);
    // measured: 0.179682997516742 against 0.179682997516730
    assert!(
        (wall - wall_global).abs() < 1e-12 * wall_global.abs(),
        "wall impulse {wall} against {wall_global}"
    );
    // measured: 1.8e-4 (global 7.7e-16), energy error 2.4e-5 (1.2e-6),
    // L1(ρ) 0.002238 against 0.002209
    let (momentum, energy) = (individual.momentum_error, individual.energy_error);
    assert!(momentum < 1e-3, "momentum error {momentum}");
    assert!(energy < 1e-4, "energy error {energy}");
    let (l1, l1_global) = (individual.l1.unwrap().rho, global.l1.unwrap().rho);
    assert!(l1 < 1.02 * l1_global, "L1(rho) {l1} against {l1_global}");
}

#[test]
fn on_a_radius_the_steps_reach_the_end_with_the_shock_in_place() {
    // the spherical Sedov blast at 400 shells: its centre's mirrors and
    // the hoop terms are booked with the walls', and the inactive shells'
    // ρ is predicted from their line density λ through ĝ
    let global = run_scene("sedov_spherical.toml", 400, StepMode::Global);
    let individual = run_scene("sedov_spherical.toml", 400, StepMode::Individual);
    assert_eq!(individual.time, global.time);
    // measured: 6.5e5 particle steps against 5.37e6
    assert!(
        4 * individual.particle_steps < global.particle_steps,
        "{} against {}",
        individual.particle_steps,
        global.particle_steps
    );
    // measured: the shock at 1.0033 of the exact radius (global 1.0022);
    // the energy error 7.8e-3 against 6.4e-4 and L1(ρ) 0.028 against 0.013:
    // in 1D the cold gas ahead of the shock steps far longer than the hot
    // gas behind it, and their pairs' kicks are not shared (the planar
    // line loses as much, 4.1e-3 against 2.3e-4)
    let ratio = individual.figures["shock_radius_ratio"];
    assert!((ratio - 1.0).abs() < 0.01, "shock radius ratio {ratio}");
    assert!(
        individual.energy_error < 1e-2,
        "{}",
        individual.energy_error
    );
}
