//! What the hard cases hold to beyond their gates: conservation to
//! round-off where the scheme conserves exactly, net of what walls did.

use crate::common;

use blastsph::simulation;

/// The pair forces are central, so the vortex's angular momentum about the
/// box's centre changes only by the walls' torque, and its momentum only by
/// their impulse (the paper's claim of angular momentum to round-off).
#[test]
fn the_vortex_conserves_angular_momentum_net_of_the_walls() {
    let mut scene = common::scene("hard/gresho.toml", 1600);
    scene.end_time = 0.2;
    let summary = simulation::run(&scene, &mut |_, _| {}).unwrap().summary;
    let angular = summary.angular_momentum_error.expect("a 2D run");
    assert!(angular < 1e-13, "angular momentum error {angular:e}");
    assert!(
        summary.momentum_error < 1e-13,
        "momentum error {:e}",
        summary.momentum_error
    );
    assert!(summary.energy_error < 1e-6, "{:e}", summary.energy_error);
}

/// Noh's cold inflow: the lowest energy stays the inflow's own, and the
/// centre's wall heating is reported apart from the L1 outside it.
#[test]
fn noh_reports_the_wall_heating_apart() {
    let summary = simulation::run(&common::scene("hard/noh1d.toml", 400), &mut |_, _| {})
        .unwrap()
        .summary;
    assert!(
        summary.min_e > 0.0 && summary.min_e <= 1.5e-6 * 1.0001,
        "{}",
        summary.min_e
    );
    for name in ["center_rho_error", "center_e_error", "shock_radius_error"] {
        let value = summary.figures[name];
        assert!(value.abs() < 0.05, "{name} = {value}");
    }
    let l1 = summary.l1.expect("an exact solution");
    assert!(l1.rho < 0.05, "{}", l1.rho);
}
