//! The ZND study's stiff variant (E_a = 50, E_a / T_vN = 10.4): the dotted
//! keys reach the inlined mechanism, and the run stays numerically stable
//! (no fault, the energy conserved, the substeps bounded) beside the
//! standard case (E_a = 20) at the same resolution.

use crate::common;

use blastsph::exact::znd::{ZndProblem, ZndSolution};
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunOutcome};
use blastsph::study::Study;

fn variant(name: &str) -> Scene {
    let study = Study::load(&common::studies().join("znd.study.toml")).unwrap();
    study
        .variants
        .into_iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("the znd study has a variant `{name}`"))
        .scene
}

/// Kinetics substeps per particle-step.
fn substeps(outcome: &RunOutcome) -> f64 {
    let s = &outcome.summary;
    s.effects["kinetics_substeps"] as f64 / (s.particles as f64 * s.steps as f64)
}

/// The largest pressure at every output time.
fn peaks(outcome: &RunOutcome) -> Vec<f64> {
    outcome
        .snapshots
        .iter()
        .map(|s| s.p.iter().fold(0.0_f64, |a, &p| a.max(p)))
        .collect()
}

#[test]
fn the_stiff_variant_sets_the_inlined_mechanisms_rate() {
    let scene = variant("stiff");
    let kinetics = scene.effects.kinetics.as_ref().unwrap();
    assert_eq!(kinetics.arrhenius(), Some((2411.3508, 1.0, 50.0)));
    // the standard variant keeps the mechanism file's rate
    let standard = variant("cubic");
    let kinetics = standard.effects.kinetics.as_ref().unwrap();
    assert_eq!(kinetics.arrhenius(), Some((16.4397, 1.0, 20.0)));
    // k makes the half-reaction length 1; the induction zone is stiff
    let summary = ZndSolution::new(ZndProblem {
        gamma: 1.2,
        q: 50.0,
        rho0: 1.0,
        p0: 1.0,
        k: 2411.3508,
        order: 1.0,
        activation: 50.0,
        overdrive: 1.0,
    })
    .unwrap()
    .summary();
    assert!((summary.half_reaction_length - 1.0).abs() < 1e-6);
    assert!(50.0 / (summary.p_vn / summary.rho_vn) > 10.0);
}

/// Both cases at 4 particles per half-reaction length. The stiff wave is
/// lit like the standard one (the hot layer, the piston at 2.6) and, the
/// lead shock outrunning the reaction, decays: D fitted over t = 4 to 8 is
/// 24 % below D_CJ and the peak pressure half of p_vN at t = 8, alike at 8,
/// 16 and 32 particles per half-length (the fronts agree to 0.05), so it is
/// the wave's behaviour, not the resolution's. What is gated is that the
/// integration stays sound through it.
#[test]
fn the_stiff_case_runs_without_a_fault_and_conserves_the_energy() {
    let run = |name: &str| {
        let mut scene = variant(name);
        scene.particles.count = 288;
        simulation::run(&scene, &mut |_, _| {}).expect("no fault")
    };
    let (standard, stiff) = (run("cubic"), run("stiff"));
    for (name, outcome) in [("standard", &standard), ("stiff", &stiff)] {
        let s = &outcome.summary;
        eprintln!(
            "{name}: energy error {:e}, d_error {:e}, peak p {:?}, substeps per particle-step {:.3} (rejected {}), chemistry {:.1} % of {:.2} s",
            s.energy_error,
            s.figures["d_error"],
            peaks(outcome),
            substeps(outcome),
            s.effects["kinetics_rejected"],
            100.0 * s.phase_seconds.effects / s.solve_seconds,
            s.solve_seconds,
        );
    }
    // measured: 8.2e-6 (the standard case 7.8e-6)
    let s = &stiff.summary;
    assert!(s.energy_error < 5e-5, "energy error {:e}", s.energy_error);
    // measured: 0.82 substeps per particle-step (the standard case 0.96)
    let (n, n_standard) = (substeps(&stiff), substeps(&standard));
    assert!(n < 1.5 && n < 1.25 * n_standard, "{n} vs {n_standard}");
    // measured: D 24.7 % slow; the peak pressure falls from 59 to 24 (p_vN = 42.06)
    let d_error = s.figures["d_error"];
    assert!((-0.30..=-0.18).contains(&d_error), "d_error {d_error:e}");
    let peaks = peaks(&stiff);
    assert!(peaks.iter().all(|p| p.is_finite()), "{peaks:?}");
    assert!(*peaks.last().unwrap() < 0.7 * 42.06, "{peaks:?}");
    // the standard case at the same resolution runs at D_CJ
    let d_standard = standard.summary.figures["d_error"];
    assert!(d_standard.abs() < 0.01, "d_error {d_standard:e}");
}
