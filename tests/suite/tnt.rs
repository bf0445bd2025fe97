//! The TNT slab: JWL products lit by the programmed burn, against the CJ
//! state and the exact Taylor-wave profile.

use crate::common;

use blastsph::simulation;
use std::path::Path;

#[test]
fn detonation_at_2000_particles_reaches_the_cj_peaks() {
    let outcome = simulation::run(&common::scene("tnt.toml", 2000), &mut |_, _| {}).unwrap();
    let summary = &outcome.summary;
    assert_eq!(
        outcome.snapshots.len(),
        14,
        "a snapshot every microsecond from 1 to 14 us"
    );
    assert!(
        summary.energy_error <= 1e-3,
        "energy error {:e}",
        summary.energy_error
    );
    let figure = |name: &str| summary.figures[name];
    for name in [
        "peak_p_error_t10us",
        "peak_v_error_t10us",
        "peak_rho_error_t10us",
    ] {
        assert!(figure(name).abs() <= 0.10, "{name} = {}", figure(name));
    }
    // the burn ran, and its fields exist, then the material of the scene's several
    assert!(summary.effects["burn"] > 0);
    let names: Vec<&str> = outcome.snapshots[0]
        .extra
        .iter()
        .map(|e| e.0.as_str())
        .collect();
    assert_eq!(names, vec!["light_time", "burn_fraction", "material"]);
}

/// The explosive more than 20 h ahead of the front stays at rest and
/// unreacted, to 1e-4 of the CJ scales (the stiff unreacted state carries a
/// faint precursor, 1e-4 p_CJ at 11 h ahead); the reacted fraction is 1
/// more than 6 h behind the front.
#[test]
fn explosive_ahead_of_the_front_stays_at_rest() {
    let outcome = simulation::run(&common::scene("tnt.toml", 1000), &mut |_, _| {}).unwrap();
    let snapshot = outcome
        .snapshots
        .iter()
        .find(|s| (s.time - 5e-6).abs() < 1e-12)
        .unwrap();
    let front = 6918.2 * snapshot.time;
    let h = outcome.summary.mean_h;
    let fraction = &snapshot
        .extra
        .iter()
        .find(|e| e.0 == "burn_fraction")
        .unwrap()
        .1;
    let mut ahead = 0;
    for (i, &f) in fraction.iter().enumerate() {
        let x = snapshot.x[0][i].abs();
        if x > front + 20.0 * h {
            ahead += 1;
            assert!(
                snapshot.p[i].abs() <= 1e-4 * 21e9,
                "p = {} at x = {x}",
                snapshot.p[i]
            );
            assert!(
                snapshot.v[0][i].abs() <= 1e-4 * 1856.0,
                "v = {} at x = {x}",
                snapshot.v[0][i]
            );
            assert!(f <= 1e-4, "F = {f} at x = {x}");
        } else if x < front - 6.0 * h {
            assert_eq!(f, 1.0, "F at x = {x}");
        }
    }
    assert!(ahead > 400, "only {ahead} particles ahead of the front");
}

#[test]
fn a_burn_needs_jwl_products() {
    let text = common::scene_text("tnt.toml");
    let jwl = "eos = { kind = \"jwl\", a = 3.7e11, b = 3.2e9, r1 = 4.15, r2 = 0.95, omega = 0.3, rho0 = 1630.0 }";
    assert!(text.contains(jwl));
    let bad = text.replace(jwl, "eos = { kind = \"ideal_gas\", gamma = 1.4 }");
    let message = blastsph::simulation::parse_scene(&bad, Path::new("tnt.toml"))
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "tnt.toml: key `effects.burn`: the products of `tnt` must be JWL"
    );
}

/// The detonation reference of a kinetics-driven slab: its explosive is
/// the one the kinetics drives, the booster region of the products is
/// allowed, and its origin must be given.
#[test]
fn a_kinetics_detonation_needs_its_origin_and_its_explosive_at_rest() {
    let text = common::scene_text("tnt_kinetics.toml");
    let scene =
        blastsph::simulation::parse_scene(&text, &common::studies().join("tnt_kinetics.toml"))
            .unwrap();
    assert_eq!(scene.regions.len(), 3);
    let origin = "origin = [0.0]\n";
    assert!(text.contains(origin));
    let message = blastsph::simulation::parse_scene(
        &text.replace(origin, ""),
        &common::studies().join("tnt_kinetics.toml"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        message.ends_with(
            "key `exact.origin`: a detonation not lit by a burn needs its origin (where it is initiated)"
        ),
        "{message}"
    );
    let hot = text.replacen("e = 4.29e6", "e = 4.3e6", 1);
    let message =
        blastsph::simulation::parse_scene(&hot, &common::studies().join("tnt_kinetics.toml"))
            .unwrap_err()
            .to_string();
    assert!(
        message.contains("key `regions[0].e`: the detonation's explosive must be at rest"),
        "{message}"
    );
}
