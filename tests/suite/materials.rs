//! Materials: one EOS per material, chosen per particle; a reacting
//! explosive mixes its unreacted phase and its products.

use crate::common;

use blastsph::materials::{Eos, Jwl, MaterialSpec, MaterialState, Materials, Reacting, Unreacted};
use blastsph::scene::Scene;
use blastsph::simulation;
use std::path::Path;

/// JWL detonation products at about the CJ pressure next to ideal-gas air,
/// both at rest, in 1D. (Particle masses are constant, so mass is conserved
/// by construction.)
const PRODUCTS_AND_AIR: &str = r#"
name = "products_and_air"
dim = 1
end_time = 4e-6

[domain]
lower = [-0.1]
upper = [0.1]
boundary = ["open"]

[particles]
count = 1100

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "products"
eos = { kind = "jwl", a = 3.7e11, b = 3.2e9, r1 = 4.15, r2 = 0.95, omega = 0.3, rho0 = 1630.0 }

[[materials]]
name = "air"
eos = { kind = "ideal_gas", gamma = 1.4 }

[effects.viscosity]
alpha = 1.0
beta = 2.0

[effects.adaptive_h]

[time_step]
courant = 0.3

[[regions]]
lower = [-0.1]
upper = [0.0]
material = "products"
rho = 1630.0
p = 2e10

[[regions]]
lower = [0.0]
upper = [0.1]
material = "air"
rho = 163.0
p = 1e8
"#;

#[test]
fn products_next_to_air_conserve_mass_momentum_and_energy() {
    let scene = Scene::parse(PRODUCTS_AND_AIR, Path::new("products_and_air.toml")).unwrap();
    let outcome = simulation::run(&scene, &mut |_, _| {}).expect("the two materials run");
    let summary = &outcome.summary;
    assert!((summary.time - 4e-6).abs() < 1e-18);
    // momentum: pairwise forces, to round-off
    assert!(summary.momentum_error < 1e-12, "{}", summary.momentum_error);
    // energy: to the leapfrog's error
    assert!(summary.energy_error < 1e-4, "{}", summary.energy_error);
    let last = outcome.snapshots.last().unwrap();
    // each side kept its own EOS: where no wave has arrived yet (from the
    // contact or the free ends) the states are the initial ones, to the
    // summation density's noise on the lattice
    for i in 0..last.len() {
        let x = last.x[0][i];
        if (-0.07..-0.03).contains(&x) {
            assert!(
                (last.p[i] / 2e10 - 1.0).abs() < 1e-5,
                "p = {} at {x}",
                last.p[i]
            );
        } else if (0.03..0.08).contains(&x) {
            assert!(
                (last.p[i] / 1e8 - 1.0).abs() < 1e-5,
                "p = {} at {x}",
                last.p[i]
            );
        }
    }
    // the products pushed the air: the contact moved right
    let pushed = (0..last.len()).any(|i| last.x[0][i] > 0.0 && last.v[0][i] > 100.0);
    assert!(pushed, "the air did not move");
}

fn tnt() -> Materials {
    let jwl = Jwl::TNT;
    Materials::new(&[
        MaterialSpec {
            name: "tnt".into(),
            eos: Eos::Reacting(Reacting {
                unreacted: "unreacted".into(),
                products: "products".into(),
            }),
        },
        MaterialSpec {
            name: "products".into(),
            eos: Eos::Jwl(jwl),
        },
        MaterialSpec {
            name: "unreacted".into(),
            eos: Eos::Unreacted(Unreacted {
                products: "products".into(),
                rho0: 1630.0,
                e0: 4.29e6,
            }),
        },
    ])
    .expect("valid TNT")
}

#[test]
fn unreacted_explosive_is_stiff_but_cannot_pull_and_mixes_by_the_reacted_fraction() {
    let materials = tnt();
    let jwl = Jwl::TNT;
    let products = |rho: f64, e: f64| jwl.pressure(rho, e);
    let at = |rho: f64, e: f64, reacted: f64| {
        materials.evaluate(0, &MaterialState::with(rho, e, &[reacted]))
    };
    let initial = products(1630.0, 4.29e6);
    // unreacted at its initial state: no pressure; compressed: the excess
    assert_eq!(at(1630.0, 4.29e6, 0.0).p, 0.0);
    let (rho, e) = (1800.0, 4.5e6);
    assert_eq!(at(rho, e, 0.0).p, products(rho, e) - initial);
    // expanded: no tension
    assert_eq!(at(1200.0, 1e6, 0.0).p, 0.0);
    // reacted: the products' pressure; half reacted: the mean
    assert_eq!(at(rho, e, 1.0).p, products(rho, e));
    let half = 0.5 * products(rho, e) + 0.5 * (products(rho, e) - initial);
    assert_eq!(at(rho, e, 0.5).p, half);
    // the sound speed is always the products'
    assert_eq!(at(rho, e, 0.0).c, jwl.sound_speed_squared(rho, e).sqrt());
    // the phases are materials of their own
    let unreacted = materials.id("unreacted").unwrap();
    let state = MaterialState::new(rho, e);
    assert_eq!(
        materials.evaluate(unreacted, &state).p,
        products(rho, e) - initial
    );
    let explosive = materials.explosive(0).unwrap();
    assert_eq!((explosive.rho0, explosive.e0), (1630.0, 4.29e6));
}

#[test]
fn bad_materials_name_the_key() {
    let scene = |text: &str| {
        Scene::parse(text, Path::new("bad.toml"))
            .unwrap_err()
            .to_string()
    };
    let tnt = common::scene_text("tnt.toml");
    assert_eq!(
        scene(&tnt.replace("products = \"tnt_products\" }", "products = \"tnt_gas\" }")),
        "bad.toml: key `materials[0].eos.products`: no material named `tnt_gas`"
    );
    assert_eq!(
        scene(&tnt.replace("material = \"tnt\"", "material = \"rdx\"")),
        "bad.toml: key `regions[0].material`: no material named `rdx`"
    );
    let message = scene(&tnt.replace("[effects.burn]", "[effects.unused]"));
    assert!(
        message.starts_with("bad.toml: key `effects.unused`:")
            && message.contains("expected one of `viscosity`, `conduction`, `adaptive_h`, `burn`"),
        "{message}"
    );
    assert_eq!(
        scene(&tnt.replace("rho0 = 1630.0, e0", "rho0 = 1600.0, e0")),
        "bad.toml: key `effects.burn`: the unreacted density of `tnt` (1600) differs from its \
         products' JWL rho0 (1630)"
    );
    let no_burn = tnt.replace(
        "[effects.burn]\norigin = [0.0]\nmode = \"ramp\"\nramp_width = 3.0\n",
        "",
    );
    let message = scene(&no_burn.replace("[exact]\nkind = \"detonation\"\n", ""));
    assert!(
        message.contains("key `regions[0].material`: `tnt` reacts"),
        "{message}"
    );
    let sod = common::scene_text("sod.toml");
    let two = sod.replace(
        "[[materials]]",
        "[[materials]]\nname = \"other\"\neos = { kind = \"ideal_gas\", gamma = 1.3 }\n\n[[materials]]",
    );
    assert_eq!(
        scene(&two),
        "bad.toml: key `regions[0].material`: the scene has several materials: name the region's"
    );
    assert_eq!(
        scene(&sod.replace("name = \"gas\"", "name = \"\"")),
        "bad.toml: key `materials[0].name`: must not be empty"
    );
}

#[test]
fn a_gas_with_a_specific_heat_writes_its_temperature() {
    let text = common::scene_text("sod.toml");
    let plain = Scene::parse(&text, Path::new("sod.toml")).unwrap();
    let with_cv = text.replace("gamma = 1.4 }", "gamma = 1.4, cv = 717.5 }");
    let mut scene = Scene::parse(&with_cv, Path::new("sod.toml")).unwrap();
    scene.particles.count = 200;
    let outcome = simulation::run(&scene, &mut |_, _| {}).unwrap();
    let last = outcome.snapshots.last().unwrap();
    let (name, temperature) = last.extra.last().unwrap();
    assert_eq!(name, "temperature");
    for (t, e) in temperature.iter().zip(&last.e) {
        assert_eq!(*t, e / 717.5);
    }
    // without c_v there is no temperature column
    let mut plain = plain;
    plain.particles.count = 200;
    let outcome = simulation::run(&plain, &mut |_, _| {}).unwrap();
    assert!(outcome.snapshots[0].extra.is_empty());
    let bad = text.replace("gamma = 1.4 }", "gamma = 1.4, cv = -1.0 }");
    assert_eq!(
        Scene::parse(&bad, Path::new("sod.toml"))
            .unwrap_err()
            .to_string(),
        "sod.toml: key `materials[0].eos.cv`: must be positive (got -1)"
    );
}

/// The burn lights its explosive only: air beside the slab keeps λ = 0.
#[test]
fn a_burn_lights_only_its_explosive() {
    let text = common::scene_text("tnt.toml")
        .replace("[exact]\nkind = \"detonation\"\n", "")
        .replace(
            "[[regions]]\nlower = [-0.1]\nupper = [0.1]",
            "[[regions]]\nlower = [0.05]\nupper = [0.1]\nmaterial = \"air\"\nrho = 1630.0\np = 1e5\n\n\
             [[regions]]\nlower = [-0.1]\nupper = [0.05]",
        )
        .replace(
            "[effects.viscosity]",
            "[[materials]]\nname = \"air\"\neos = { kind = \"ideal_gas\", gamma = 1.4 }\n\n[effects.viscosity]",
        );
    let mut scene = Scene::parse(&text, Path::new("tnt_air.toml")).unwrap();
    (scene.end_time, scene.output_times) = (9e-6, Vec::new());
    scene.particles.count = 1000;
    let outcome = simulation::run(&scene, &mut |_, _| {}).expect("TNT next to air runs");
    let last = outcome.snapshots.last().unwrap();
    let fraction = &last
        .extra
        .iter()
        .find(|e| e.0 == "burn_fraction")
        .unwrap()
        .1;
    let (mut air, mut lit) = (0, 0);
    for (&x0, &f) in last.x[0].iter().zip(fraction) {
        // by 9 us the front (6.9 km/s) has crossed into the air at 0.05
        if x0 > 0.06 {
            air += 1;
            assert_eq!(f, 0.0, "air lit at x = {x0}");
        } else if x0.abs() < 0.04 {
            lit += 1;
            assert_eq!(f, 1.0, "explosive unlit at x = {x0}");
        }
    }
    assert!(
        air > 100 && lit > 100,
        "{air} air, {lit} explosive particles checked"
    );
}
