//! The Sedov–Taylor blast: the SPH run against the similarity solution, and
//! the hard cases (a 1e-10 energy contrast, a run that must stop).

use crate::common;

use blastsph::simulation::{self, RunError};

/// Runs `scene` at 2000 particles to its end and checks it against the
/// similarity solution: the energy to 1e-3, the shock radius to 5 % of the
/// exact 0.3649, and the shell-averaged peak density, which the smoothed
/// shock keeps below the analytic one (0.70 of it at 2000 particles), but
/// not far.
fn check_blast(scene: &str) -> simulation::Summary {
    let outcome = simulation::run(&common::scene(scene, 2000), &mut |_, _| {}).unwrap();
    let summary = outcome.summary;
    assert!((summary.time - 0.1).abs() < 1e-15);
    assert!(
        summary.energy_error <= 1e-3,
        "energy error {:e}",
        summary.energy_error
    );
    let figure = |name: &str| summary.figures[name];
    assert!(
        (figure("shock_radius_exact") - 0.3649).abs() < 1e-3,
        "{:?}",
        summary.figures
    );
    assert!(
        (figure("shock_radius_ratio") - 1.0).abs() < 0.05,
        "{:?}",
        summary.figures
    );
    assert!(
        (0.6..1.0).contains(&figure("peak_rho_ratio")),
        "{:?}",
        summary.figures
    );
    summary
}

#[test]
fn blast_runs_to_the_end_close_to_the_similarity_solution() {
    let summary = check_blast("sedov.toml");
    assert!(
        summary.momentum_error <= 1e-12,
        "momentum error {:e}",
        summary.momentum_error
    );
}

#[test]
fn contrast_of_1e_minus_10_still_runs_to_the_end() {
    // The energy equation multiplies each particle's own p/ρ², so a cold
    // particle beside the hot ones is only heated: it cannot be driven
    // below zero energy, however cold it starts (the solver stops on one
    // that is). A colder ambient gas leaves the strong shock where it was:
    // measured at 2000 particles, the shock at 1.040 of the exact radius and
    // the peak density at 0.694 of the exact one, as with 1e-6.
    check_blast("stress/sedov_contrast_1e-10.toml");
}

#[test]
fn a_run_that_cannot_go_on_stops_with_a_diagnostic() {
    // Three particles in a periodic tube: the kernel support covers half the
    // box, so minimum images are ambiguous and the solver refuses to start.
    let mut scene = common::scene("sod.toml", 3);
    scene.domain.boundary = vec![blastsph::domain::Boundary::Periodic];
    let error = match simulation::run(&scene, &mut |_, _| {}) {
        Err(error @ RunError::Breakdown { .. }) => error.to_string(),
        Err(other) => panic!("unexpected error {other}"),
        Ok(_) => panic!("the run should have stopped"),
    };
    assert!(
        error.starts_with("scene `sod`: step 0, t = 0e0: particle "),
        "{error}"
    );
    assert!(
        error.contains(": h = ") && error.contains("kernel support reaches half the periodic box"),
        "{error}"
    );
}

/// A deposit that reaches no particle is a clear error naming the key, and
/// so is a blast centred outside the domain.
#[test]
fn a_blast_that_reaches_no_particle_is_refused() {
    let mut scene = common::scene("sedov.toml", 2000);
    scene.blast.as_mut().unwrap().center = vec![0.0123, 0.0071];
    scene.blast.as_mut().unwrap().radius_in_h = 1e-3;
    let Err(error) = simulation::run(&scene, &mut |_, _| {}) else {
        panic!("the run should have been refused");
    };
    let message = error.to_string();
    assert!(
        message.starts_with("scene `sedov`: key `blast.radius_in_h`: the deposit radius"),
        "{message}"
    );
    assert!(message.contains("reaches no particle"), "{message}");

    let text =
        common::scene_text("sedov.toml").replace("center = [0.0, 0.0]", "center = [0.7, 0.0]");
    let message = blastsph::scene::Scene::parse(&text, std::path::Path::new("sedov.toml"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "sedov.toml: key `blast.center`: must lie inside the domain (got [0.7, 0.0])"
    );
}

/// The first steps after the deposit make most of the energy error; the
/// energy control shortens the steps after one that changes the total energy
/// by more than the tolerance, and the energy history shows when the error
/// was made (its last entry is the run's energy error).
#[test]
fn the_energy_control_keeps_the_blast_s_energy_error_small() {
    let mut plain = common::scene("sedov.toml", 2000);
    plain.time_step.energy_tolerance = None;
    let mut controlled = plain.clone();
    controlled.time_step.energy_tolerance = Some(5e-7);
    let plain = simulation::run(&plain, &mut |_, _| {}).unwrap().summary;
    let controlled = simulation::run(&controlled, &mut |_, _| {})
        .unwrap()
        .summary;
    // measured at 2000 particles: 6.5e-4 plain, 1.08e-4 controlled
    assert!(
        controlled.energy_error < 1.5e-4 && controlled.energy_error < 0.25 * plain.energy_error,
        "energy error {:e} controlled, {:e} plain",
        controlled.energy_error,
        plain.energy_error
    );
    assert!(
        controlled.steps > plain.steps,
        "{} vs {}",
        controlled.steps,
        plain.steps
    );
    for summary in [&plain, &controlled] {
        let history = &summary.energy_history;
        let last = history.last().unwrap();
        assert_eq!((last.step, last.time), (summary.steps, summary.time));
        assert_eq!(last.error.abs(), summary.energy_error);
        assert!(history[..history.len() - 1]
            .iter()
            .all(|sample| sample.step.is_power_of_two()));
    }
    // without control, most of the error is made in the first 16 steps
    let early = plain.energy_history.iter().find(|s| s.step == 16).unwrap();
    assert!(
        early.error.abs() > 0.5 * plain.energy_error,
        "{:e} by step 16 of {:e}",
        early.error,
        plain.energy_error
    );
}
