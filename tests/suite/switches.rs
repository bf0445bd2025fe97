//! The dissipation switches: where they raise their coefficient, where they
//! leave it at its floor, and that switching keeps what the scheme conserves.

use crate::common;

use blastsph::effects::conduction::ConductionSpec;
use blastsph::effects::conduction_switch::ConductionSwitchSpec;
use blastsph::effects::viscosity_switch::ViscositySwitchSpec;
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunOutcome};
use blastsph::snapshot::Snapshot;

fn run(scene: &Scene) -> RunOutcome {
    simulation::run(scene, &mut |_, _| {}).unwrap()
}

fn with_viscosity_switch(mut scene: Scene, switch: ViscositySwitchSpec) -> Scene {
    scene.effects.viscosity.as_mut().unwrap().switch = Some(switch);
    scene
}

fn field<'a>(snapshot: &'a Snapshot, name: &str) -> &'a [f64] {
    let names: Vec<_> = snapshot.extra.iter().map(|(n, _)| n).collect();
    &snapshot
        .extra
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no field {name} among {names:?}"))
        .1
}

/// Sod's tube at t = 0.2: the shock is near x = 0.35, the head of the
/// rarefaction near −0.24 (its smoothed precursor reaches −0.36); beyond
/// both the gas has not moved.
fn sod_alpha(switch: ViscositySwitchSpec) -> (f64, f64) {
    let outcome = run(&with_viscosity_switch(
        common::scene("sod.toml", 400),
        switch,
    ));
    let last = outcome.snapshots.last().unwrap();
    let alpha = field(last, "alpha_viscosity");
    let x = &last.x[0];
    let largest_in = |lower: f64, upper: f64| {
        (0..x.len())
            .filter(|&i| lower <= x[i] && x[i] < upper)
            .map(|i| alpha[i])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    (
        largest_in(0.3, 0.4),
        largest_in(0.42, 0.5).max(largest_in(-0.5, -0.4)),
    )
}

#[test]
fn cullen_dehnen_raises_alpha_at_the_shock_and_nowhere_the_gas_is_at_rest() {
    let (shock, quiet) = sod_alpha(ViscositySwitchSpec::CullenDehnen {
        alpha_min: 0.02,
        decay: 0.05,
    });
    // a Mach 1.7 shock: α_loc is below α_max by design
    assert!(shock > 0.3, "largest α at the shock {shock}");
    assert!(
        quiet < 0.02 + 1e-9,
        "largest α where the gas is at rest {quiet}"
    );
}

#[test]
fn morris_monaghan_raises_alpha_at_the_shock_and_nowhere_the_gas_is_at_rest() {
    let (shock, quiet) = sod_alpha(ViscositySwitchSpec::MorrisMonaghan {
        alpha_min: 0.1,
        decay: 0.1,
    });
    assert!(shock > 0.3, "largest α at the shock {shock}");
    // it answers any compression, the smoothed waves' faint precursors too
    assert!(
        quiet < 0.1 + 0.01,
        "largest α where the gas is at rest {quiet}"
    );
}

/// The vortex shears without converging: Cullen and Dehnen's limiter keeps
/// α near its floor, so the rotation decays less than with a fixed α.
#[test]
fn the_cullen_dehnen_limiter_keeps_the_vortex_nearly_inviscid() {
    // to t = 1, about a turn of the core
    let fixed = common::scene("hard/gresho.toml", 1600);
    let switched = with_viscosity_switch(
        fixed.clone(),
        ViscositySwitchSpec::CullenDehnen {
            alpha_min: 0.0,
            decay: 0.05,
        },
    );
    let fixed = run(&fixed).summary;
    let outcome = run(&switched);
    let alpha = field(outcome.snapshots.last().unwrap(), "alpha_viscosity");
    let mean = alpha.iter().sum::<f64>() / alpha.len() as f64;
    assert!(mean < 0.1, "mean α {mean}");
    let (fixed_v, switched_v) = (fixed.l1.unwrap().v, outcome.summary.l1.unwrap().v);
    assert!(
        switched_v < 0.8 * fixed_v,
        "L1(v) {switched_v} switched against {fixed_v} fixed"
    );
    let angular = outcome.summary.angular_momentum_error.unwrap();
    assert!(angular < 1e-13, "angular momentum error {angular:e}");
}

/// The conduction's switch raises α_u at Sod's contact and leaves it at its
/// floor in the uniform gas; with both switches the periodic tube keeps its
/// momentum to round-off (ᾱ_ij keeps each pair's terms antisymmetric).
#[test]
fn switched_dissipation_acts_at_the_contact_and_conserves_momentum() {
    let mut scene = with_viscosity_switch(
        common::scene("sod.toml", 400),
        ViscositySwitchSpec::CullenDehnen {
            alpha_min: 0.0,
            decay: 0.05,
        },
    );
    scene.domain.boundary = vec![blastsph::domain::Boundary::Periodic];
    scene.end_time = 0.1;
    scene.effects.conduction = Some(ConductionSpec {
        alpha: 1.0,
        switch: Some(ConductionSwitchSpec {
            alpha_min: 0.0,
            decay: 0.1,
        }),
    });
    let outcome = run(&scene);
    let summary = &outcome.summary;
    assert!(
        summary.momentum_error < 1e-12,
        "{:e}",
        summary.momentum_error
    );
    assert!(summary.energy_error < 1e-3, "{:e}", summary.energy_error);
    let last = outcome.snapshots.last().unwrap();
    let alpha = field(last, "alpha_conduction");
    let x = &last.x[0];
    // at t = 0.1 the contact is near x = 0.09; the left state is untouched
    // between the rarefactions from x = 0 and from the periodic seam at ±0.5
    // (heads at −0.12 and −0.38, their smoothed precursors 0.05 ahead)
    let largest_in = |lower: f64, upper: f64| {
        (0..x.len())
            .filter(|&i| lower <= x[i] && x[i] < upper)
            .map(|i| alpha[i])
            .fold(0.0, f64::max)
    };
    let (contact, quiet) = (largest_in(0.06, 0.13), largest_in(-0.28, -0.21));
    assert!(contact > 0.3, "largest α_u at the contact {contact}");
    assert!(quiet < 1e-6, "largest α_u in the still gas {quiet}");
}

#[test]
fn on_a_radius_the_switch_reads_the_divergence_with_its_hoop_strains() {
    // Noh's uniform inflow, v = −1, before the shock reaches r = 0.4: ∇·v =
    // −(j − 1)/r, which ∂v/∂r alone (zero) misses. With a negligible decay
    // (c ≈ 1e-3), Morris & Monaghan's α follows dα/dt = −∇·v (α_max − α)
    // along r = r0 − t: α = 1 − (1 − α_min) (r/r0)^(j − 1) at t = 0.05,
    // α_min on a line (j = 1). Measured: within 7.8e-4 (cylinder), 9.0e-4
    // (sphere) and 8e-16 (line)
    let switch = ViscositySwitchSpec::MorrisMonaghan {
        alpha_min: 0.05,
        decay: 0.1,
    };
    for (scene, hoop_axes) in [
        ("hard/noh1d.toml", 0.0),
        ("hard/noh_cylindrical.toml", 1.0),
        ("hard/noh_spherical.toml", 2.0),
    ] {
        let mut scene = with_viscosity_switch(common::scene(scene, 400), switch);
        scene.end_time = 0.05;
        let outcome = run(&scene);
        let last = outcome.snapshots.last().unwrap();
        let alpha = field(last, "alpha_viscosity");
        for i in (0..last.len()).filter(|&i| (0.4..0.6).contains(&last.x[0][i].abs())) {
            let r = last.x[0][i].abs();
            let expected = 1.0 - 0.95 * (r / (r + 0.05)).powf(hoop_axes);
            assert!(
                (alpha[i] / expected - 1.0).abs() < 2e-3,
                "{}: α {} at r = {r}, expected {expected}",
                scene.name,
                alpha[i]
            );
        }
    }
}
