//! Sod's shock tube: the exact Riemann solution and SPH convergence to it.

use crate::common;

use blastsph::exact::riemann::RiemannProblem;
use blastsph::metrics::fit_power_law;
use blastsph::simulation;

#[test]
fn exact_solver_gives_toros_star_state_for_sod() {
    let (left, right) = common::sod_states();
    let star = RiemannProblem::new(left, right, 1.4, 0.0).unwrap().star();
    assert!((star.p - 0.30313).abs() < 5e-6, "p* = {}", star.p);
    assert!((star.v - 0.92745).abs() < 5e-6, "u* = {}", star.v);
}

#[test]
fn density_error_falls_with_resolution_at_order_above_0_6() {
    let counts = [200, 400, 800, 1600];
    let mut spacing = Vec::new();
    let mut rho_error = Vec::new();
    for n in counts {
        let outcome = simulation::run(&common::scene("sod.toml", n), &mut |_, _| {}).unwrap();
        let l1 = outcome
            .summary
            .l1
            .expect("the Sod scene has an exact solution");
        spacing.push(outcome.summary.spacing);
        rho_error.push(l1.rho);
        // the profile is close to the exact one at every resolution
        assert!(
            l1.rho < 0.02 && l1.v < 0.05 && l1.p < 0.02,
            "N = {n}: {l1:?}"
        );
    }
    for pair in rho_error.windows(2) {
        assert!(pair[1] < pair[0], "L1(rho) must fall with N: {rho_error:?}");
    }
    let fit = fit_power_law(&spacing, &rho_error).unwrap();
    assert!(
        fit.order >= 0.6,
        "fitted order {} < 0.6 ({rho_error:?})",
        fit.order
    );
}
