//! Individual time steps (`time_step.mode = "individual"`) on the 2D Sedov
//! blast at 2000 particles, against the same scene on a global step: the
//! run lands on its end time, steps far fewer particles, and stays close
//! to the global-step run and to the similarity solution.

use crate::common;

use blastsph::scene::Scene;
use blastsph::simulation::{self, Summary};
use blastsph::solver::StepMode;

/// The report's Sedov scene at 2000 particles on `mode`, without the
/// energy control (which needs a global step).
fn run(mode: StepMode) -> Summary {
    let mut scene: Scene = common::scene("sedov.toml", 2000);
    scene.time_step.energy_tolerance = None;
    scene.time_step.mode = mode;
    simulation::run(&scene, &mut |_, _| {}).unwrap().summary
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
