//! The temperature form of JWL, and the condensed explosive whose unreacted
//! phase and products are in pressure–temperature equilibrium.
//!
//! The explosive is LX-17 (TATB/Kel-F, ρ₀ = 1.903 g/cm³) with the
//! ignition-and-growth JWL pair of C. M. Tarver, "Ignition and growth
//! modeling of LX-17 hockey puck experiments", Propellants Explos.
//! Pyrotech. 30 (2005) 109–117, the set also used by Kapila, Schwendeman,
//! Bdzil & Henshaw, "A study of detonation diffraction in the
//! ignition-and-growth model", Combust. Theory Model. 11 (2007) 781–822.
//! The values are quoted from those papers as recalled here, not checked
//! against the printed tables, so they are this test's data, not a
//! calibration. Two checks they pass: the unreacted p(ρ₀, 298 K) is
//! −2.5e4 Pa, zero to the rounding of the printed B (the terms are 1e9 Pa),
//! and the products' CJ state from E₀ is D = 7.57 km/s, p = 27.4 GPa
//! (LX-17 detonates at 7.6 km/s, about 27 GPa).

use crate::common;

use blastsph::effects::Effect;
use blastsph::materials::detonation::chapman_jouguet;
use blastsph::materials::equilibrium::{Mixture, Phases};
use blastsph::materials::{Eos, Equilibrium, Jwl, MaterialSpec, MaterialState, Materials};
use blastsph::particles::Particles;
use blastsph::scene::Scene;
use blastsph::solver::Solver;
use blastsph::space::Vector;
use std::path::Path;

/// 1 Mbar in Pa; Tarver's tables are in Mbar, g/cm³ and Mbar/K per cm³.
const MBAR: f64 = 1e11;
const RHO0: f64 = 1903.0;
/// The unreacted explosive's initial temperature.
const T0: f64 = 298.0;

/// Unreacted LX-17: A = 778.1 Mbar, B = −0.05031 Mbar, R₁ = 11.3,
/// R₂ = 1.13, ω = 0.8938, C_v = 2.487e-5 Mbar/K per cm³.
const UNREACTED: Jwl = Jwl {
    a: 778.1 * MBAR,
    b: -0.05031 * MBAR,
    r1: 11.3,
    r2: 1.13,
    omega: 0.8938,
    rho0: RHO0,
    cv: Some(2.487e-5 * MBAR / RHO0),
};

/// LX-17 products: A = 6.5467 Mbar, B = 0.071236 Mbar, R₁ = 4.5, R₂ = 1.2,
/// ω = 0.5, C_v = 1.0e-5 Mbar/K per cm³.
const PRODUCTS: Jwl = Jwl {
    a: 6.5467 * MBAR,
    b: 0.071236 * MBAR,
    r1: 4.5,
    r2: 1.2,
    omega: 0.5,
    rho0: RHO0,
    cv: Some(1.0e-5 * MBAR / RHO0),
};

/// The products' detonation energy, E₀ = 0.069 Mbar cm³/cm³, per unit mass:
/// the explosive at rest holds it in the products' frame.
const E0: f64 = 0.069 * MBAR / RHO0;

/// The heat of reaction that puts the unreacted explosive at rest at 298 K
/// at E₀ in the products' frame.
fn heat_of_reaction() -> f64 {
    E0 - UNREACTED.energy_at_temperature(RHO0, T0).unwrap()
}

/// LX-17 as materials: the mixture first, then its phases.
fn lx17_materials() -> Materials {
    Materials::new(&[
        MaterialSpec {
            name: "lx17".into(),
            eos: Eos::Equilibrium(Equilibrium {
                unreacted: "unreacted".into(),
                products: "products".into(),
                q: heat_of_reaction(),
            }),
        },
        MaterialSpec {
            name: "unreacted".into(),
            eos: Eos::Jwl(UNREACTED),
        },
        MaterialSpec {
            name: "products".into(),
            eos: Eos::Jwl(PRODUCTS),
        },
    ])
    .expect("valid LX-17")
}

fn mixture() -> Mixture {
    Mixture {
        unreacted: UNREACTED,
        products: PRODUCTS,
        q: heat_of_reaction(),
    }
}

/// LX-17 as a scene writes it (q, c_v rounded).
const LX17: &str = r#"
name = "lx17"
dim = 1
end_time = 1e-6

[domain]
lower = [0.0]
upper = [0.01]
boundary = ["open"]

[particles]
count = 100

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "lx17"
eos = { kind = "equilibrium", unreacted = "lx17_unreacted", products = "lx17_products", q = 3.9474e6 }

[[materials]]
name = "lx17_unreacted"
eos = { kind = "jwl", a = 7.781e13, b = -5.031e9, r1 = 11.3, r2 = 1.13, omega = 0.8938, rho0 = 1903.0, cv = 1306.9 }

[[materials]]
name = "lx17_products"
eos = { kind = "jwl", a = 6.5467e11, b = 7.1236e9, r1 = 4.5, r2 = 1.2, omega = 0.5, rho0 = 1903.0, cv = 525.5 }

[time_step]
courant = 0.3

[[regions]]
lower = [0.0]
upper = [0.01]
material = "lx17_products"
rho = 1903.0
e = 3.626e6
"#;

fn relative(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// States along the Rayleigh line of the products' CJ detonation, from the
/// unreacted at rest to the von Neumann spike (v ≈ 0.69 v₀): the path of a
/// particle through a steady reaction zone (e − e₀ = ½ p (v₀ − v)). Past
/// v = 0.56 v₀ the line runs below the unreacted isotherm, T < 0.
fn reaction_zone_states() -> Vec<(f64, f64)> {
    let d = chapman_jouguet(&PRODUCTS, E0).unwrap().detonation_speed;
    let v0 = 1.0 / RHO0;
    (1..=30)
        .map(|k| {
            let v = v0 * (1.0 - 0.4 * k as f64 / 30.0);
            let p = RHO0 * RHO0 * d * d * (v0 - v);
            (1.0 / v, E0 + 0.5 * p * (v0 - v))
        })
        .collect()
}

const FRACTIONS: [f64; 11] = [
    1e-9,
    1e-6,
    1e-3,
    0.05,
    0.2,
    0.4,
    0.5,
    0.6,
    0.8,
    0.999,
    0.999_999_999,
];

#[test]
fn the_parameter_set_is_consistent_with_lx17() {
    // the unreacted explosive at rest has no pressure (to the printed digits)
    let p = UNREACTED.pressure_at_temperature(RHO0, T0).unwrap();
    assert!(p.abs() < 1e5, "p = {p}");
    let cj = chapman_jouguet(&PRODUCTS, E0).unwrap();
    assert!(
        (cj.detonation_speed - 7567.0).abs() < 5.0,
        "{}",
        cj.detonation_speed
    );
    assert!((cj.p - 27.4e9).abs() < 0.2e9, "{}", cj.p);
}

#[test]
fn the_temperature_form_of_jwl_is_the_standard_pressure_and_round_trips() {
    let tnt = Jwl {
        cv: Some(600.0),
        ..Jwl::TNT
    };
    for jwl in [UNREACTED, PRODUCTS, tnt] {
        for eta in [0.5, 0.8, 1.0, 1.3, 1.7] {
            let rho = eta * jwl.rho0;
            for t in [10.0, 298.0, 1500.0, 4000.0] {
                let e = jwl.energy_at_temperature(rho, t).unwrap();
                let standard = jwl.pressure(rho, e);
                let from_t = jwl.pressure_at_temperature(rho, t).unwrap();
                // to the round-off of the standard form's terms
                let v = jwl.rho0 / rho;
                let terms = (jwl.a * (-jwl.r1 * v).exp()).abs()
                    + (jwl.b * (-jwl.r2 * v).exp()).abs()
                    + (jwl.omega * rho * e).abs();
                assert!(
                    (standard - from_t).abs() <= 1e-14 * terms,
                    "rho = {rho}, T = {t}: {standard} vs {from_t}"
                );
                let back = jwl.temperature(rho, e).unwrap();
                assert!(relative(back, t) < 1e-9, "T = {t} back as {back}");
            }
        }
    }
    // without c_v there is no temperature, and the pressure is unchanged
    assert_eq!(Jwl::TNT.cv, None);
    assert_eq!(Jwl::TNT.temperature(1630.0, 4.29e6), None);
    assert_eq!(tnt.pressure(1800.0, 5e6), Jwl::TNT.pressure(1800.0, 5e6));
    // Materials::temperature gives it for a JWL material with c_v only
    let materials = Materials::new(&[
        MaterialSpec {
            name: "with".into(),
            eos: Eos::Jwl(tnt),
        },
        MaterialSpec {
            name: "without".into(),
            eos: Eos::Jwl(Jwl::TNT),
        },
    ])
    .unwrap();
    let state = MaterialState::new(1800.0, 5e6);
    assert_eq!(
        materials.temperature(0, &state),
        tnt.temperature(1800.0, 5e6)
    );
    assert_eq!(materials.temperature(1, &state), None);
}

/// Checks the four equations on the solved phases with the JWLs' standard
/// forms, independently of the solver's own evaluation.
fn check_equations(mixture: &Mixture, rho: f64, e: f64, lambda: f64, phases: &Phases) {
    let case = format!("rho = {rho}, e = {e:e}, lambda = {lambda}: {phases:?}");
    let (u, p) = (&mixture.unreacted, &mixture.products);
    let (rho_u, rho_p) = (1.0 / phases.v_unreacted, 1.0 / phases.v_products);
    let e_u = phases.e_unreacted - mixture.q;
    let v = (1.0 - lambda) * phases.v_unreacted + lambda * phases.v_products;
    assert!(relative(v, 1.0 / rho) < 1e-12, "volume: {case}");
    let energy = (1.0 - lambda) * phases.e_unreacted + lambda * phases.e_products;
    let scale = e.abs() + phases.e_unreacted.abs() + phases.e_products.abs();
    assert!((energy - e).abs() < 1e-12 * scale, "energy: {case}");
    let (p_u, p_p) = (u.pressure(rho_u, e_u), p.pressure(rho_p, phases.e_products));
    assert!(
        relative(p_u, p_p) < 1e-10,
        "pressure {p_u} vs {p_p}: {case}"
    );
    assert!(relative(phases.p, p_p) < 1e-10, "{case}");
    let (t_u, t_p) = (
        u.temperature(rho_u, e_u).unwrap(),
        p.temperature(rho_p, phases.e_products).unwrap(),
    );
    assert!(
        relative(t_u, t_p) < 1e-10,
        "temperature {t_u} vs {t_p}: {case}"
    );
    assert!(relative(phases.t, t_p) < 1e-10, "{case}");
    assert!(phases.c > 0.0, "{case}");
}

#[test]
fn the_solved_phases_satisfy_volume_energy_pressure_and_temperature() {
    let mixture = mixture();
    let mut iterations = Vec::new();
    for (rho, e) in reaction_zone_states() {
        for lambda in FRACTIONS {
            let phases = mixture
                .solve(rho, e, lambda)
                .unwrap_or_else(|| panic!("rho = {rho}, e = {e:e}, lambda = {lambda}"));
            check_equations(&mixture, rho, e, lambda, &phases);
            iterations.push(phases.iterations);
            // the EOS call is the solve
            let out = mixture.evaluate(&MaterialState::with(rho, e, &[lambda]));
            assert_eq!((out.p, out.c), (phases.p, phases.c));
        }
    }
    // hot and compressed, and expanded states off the Rayleigh line
    for (eta, de) in [(1.3, 3e6), (1.1, 1e6), (0.8, 2e6), (0.6, 6e6)] {
        for lambda in FRACTIONS {
            let (rho, e) = (eta * RHO0, E0 + de);
            let phases = mixture.solve(rho, e, lambda).unwrap();
            check_equations(&mixture, rho, e, lambda, &phases);
        }
    }
    // Newton from v_u = v_p = v: a few evaluations through a reaction zone
    let mean = iterations.iter().sum::<u32>() as f64 / iterations.len() as f64;
    let most = *iterations.iter().max().unwrap();
    assert!(mean < 7.0 && most <= 12, "mean {mean}, most {most}");
}

#[test]
fn the_pure_phases_need_no_iteration_and_the_mixture_tends_to_them() {
    let mixture = mixture();
    let q = mixture.q;
    for (rho, e) in reaction_zone_states().into_iter().step_by(3) {
        let at = |reacted| mixture.evaluate(&MaterialState::with(rho, e, &[reacted]));
        let temperature = |reacted| mixture.temperature(&MaterialState::with(rho, e, &[reacted]));
        // λ = 0: the unreacted JWL at e − q; λ = 1: the products' JWL at e
        let unreacted = UNREACTED.evaluate(&MaterialState::new(rho, e - q));
        let products = PRODUCTS.evaluate(&MaterialState::new(rho, e));
        assert_eq!(at(0.0), unreacted);
        assert_eq!(at(1.0), products);
        assert_eq!(temperature(0.0), UNREACTED.temperature(rho, e - q));
        assert_eq!(temperature(1.0), PRODUCTS.temperature(rho, e));
        // continuous at both ends: within O(λ) of the pure phase
        for epsilon in [1e-6, 1e-9] {
            let case = format!("rho = {rho}, e = {e:e}, epsilon = {epsilon}");
            let (near_0, near_1) = (at(epsilon), at(1.0 - epsilon));
            let bound = 1e3 * epsilon;
            assert!(
                relative(near_0.p, unreacted.p) < bound,
                "{case}: {near_0:?}"
            );
            assert!(
                relative(near_0.c, unreacted.c) < bound,
                "{case}: {near_0:?}"
            );
            assert!(relative(near_1.p, products.p) < bound, "{case}: {near_1:?}");
            assert!(relative(near_1.c, products.c) < bound, "{case}: {near_1:?}");
            let t = temperature(epsilon).unwrap();
            assert!(relative(t, temperature(0.0).unwrap()) < bound, "{case}");
            let t = temperature(1.0 - epsilon).unwrap();
            assert!(relative(t, temperature(1.0).unwrap()) < bound, "{case}");
        }
    }
}

#[test]
fn the_scene_syntax_parses_and_bad_phases_name_the_key() {
    let scene = Scene::parse(LX17, Path::new("lx17.toml")).expect("LX-17 parses");
    let materials = scene.materials();
    let id = materials.id("lx17").unwrap();
    assert!(materials.reacts(id));
    assert_eq!(
        materials.eos(id),
        &Eos::Equilibrium(Equilibrium {
            unreacted: "lx17_unreacted".into(),
            products: "lx17_products".into(),
            q: 3.9474e6,
        })
    );
    // the phases resolved by name: the particles' EOS is their mixture's
    let phase = |name: &str| match materials.eos(materials.id(name).unwrap()) {
        Eos::Jwl(jwl) => *jwl,
        other => panic!("{name} is {other:?}"),
    };
    let resolved = Mixture {
        unreacted: phase("lx17_unreacted"),
        products: phase("lx17_products"),
        q: 3.9474e6,
    };
    assert_eq!(resolved.unreacted.b, -5.031e9);
    assert_eq!(resolved.products.cv, Some(525.5));
    let state = MaterialState::with(1.2 * RHO0, E0, &[0.5]);
    assert_eq!(materials.evaluate(id, &state), resolved.evaluate(&state));
    // unreacted, at rest: the energy of zero pressure, and 298 K (rounded)
    let e = materials.energy_for_pressure(id, RHO0, 0.0).unwrap();
    let t = materials
        .temperature(id, &MaterialState::new(RHO0, e))
        .unwrap();
    assert!((t - T0).abs() < 1.0, "T = {t}");
    assert!(relative(e, E0) < 1e-4, "e = {e}");

    let error = |text: &str| {
        Scene::parse(text, Path::new("bad.toml"))
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        error(&LX17.replace(", rho0 = 1903.0, cv = 525.5 }", ", rho0 = 1903.0 }")),
        "bad.toml: key `materials[0].eos.products`: `lx17_products` has no cv: the p-T \
         equilibrium needs its temperature"
    );
    assert_eq!(
        error(&LX17.replace("unreacted = \"lx17_unreacted\"", "unreacted = \"tatb\"")),
        "bad.toml: key `materials[0].eos.unreacted`: no material named `tatb`"
    );
    let gas = LX17.replace(
        "eos = { kind = \"jwl\", a = 7.781e13, b = -5.031e9, r1 = 11.3, r2 = 1.13, omega = 0.8938, rho0 = 1903.0, cv = 1306.9 }",
        "eos = { kind = \"ideal_gas\", gamma = 1.4, cv = 717.5 }",
    );
    assert_eq!(
        error(&gas),
        "bad.toml: key `materials[0].eos.unreacted`: `lx17_unreacted` must be a JWL material \
         with cv"
    );
    assert_eq!(
        error(&LX17.replace("cv = 1306.9", "cv = -1.0")),
        "bad.toml: key `materials[1].eos.cv`: must be positive (got -1)"
    );
    assert_eq!(
        error(&LX17.replace("q = 3.9474e6", "q = nan")),
        "bad.toml: key `materials[0].eos.q`: must be finite (got NaN)"
    );
    // B < 0 is an unreacted fit's, but A > −B
    assert_eq!(
        error(&LX17.replace("b = -5.031e9", "b = -8e13")),
        "bad.toml: key `materials[1].eos.b`: must be finite and no less than -a (got -80000000000000)"
    );
    // an equilibrium material needs a reaction that advances its λ
    let message = error(&LX17.replace("material = \"lx17_products\"", "material = \"lx17\""));
    assert!(
        message.contains("key `regions[0].material`: `lx17` reacts"),
        "{message}"
    );
}

/// Half the explosive has reacted, everywhere.
struct HalfReacted;

impl Effect for HalfReacted {
    type PairSum = ();

    fn material_state(&self, _i: usize, _material: u32, state: &mut MaterialState) {
        state.extra[0] = 0.5;
    }
}

#[test]
fn no_equilibrium_stops_the_run_naming_the_particle_and_the_material() {
    let mixture = mixture();
    // half reacted with no internal energy: below the isotherms of both
    // phases at every split of the volume, so no positive temperature
    let (rho, e) = (RHO0, 0.0);
    assert_eq!(mixture.solve(rho, e, 0.5), None);
    assert!(mixture
        .evaluate(&MaterialState::with(rho, e, &[0.5]))
        .p
        .is_nan());
    let materials = lx17_materials();
    let half = MaterialState::with(1.1 * RHO0, E0, &[0.5]);
    assert_eq!(materials.evaluate(0, &half), mixture.evaluate(&half));
    // a line of explosive at rest, half reacted; particle 7 has lost its energy
    let n = 100;
    let dx = 1e-4;
    let mut e = vec![E0; n];
    e[7] = 0.0;
    let particles = Particles::new(
        (0..n).map(|i| Vector([(i as f64 + 0.5) * dx])).collect(),
        vec![Vector::zero(); n],
        vec![RHO0 * dx; n],
        e,
        vec![1.2 * dx; n],
    );
    let config = common::open_line(n as f64 * dx, materials);
    let Err(breakdown) = Solver::new(config, HalfReacted, particles) else {
        panic!("the run should have stopped");
    };
    assert_eq!(
        (
            breakdown.particle,
            breakdown.material.as_str(),
            breakdown.quantity
        ),
        (7, "lx17", "p")
    );
    let message = breakdown.to_string();
    assert!(
        message.starts_with("step 0, t = 0e0: particle 7 (material `lx17`): p = NaN (")
            && message.contains("pressure-temperature equilibrium")
            && message.contains("did not converge"),
        "{message}"
    );
    // the audit gives the same reason for a NaN pressure of this material,
    // and the usual one for a negative pressure or another material's NaN
    let materials = lx17_materials();
    assert_eq!(materials.pressure_fault(0, f64::NAN), breakdown.reason);
    let usual = "negative or non-finite pressure";
    assert_eq!(materials.pressure_fault(0, -1.0), usual);
    assert_eq!(materials.pressure_fault(2, f64::NAN), usual);
}
