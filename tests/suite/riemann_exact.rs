//! The exact Riemann solver between two materials (ideal gases of one or
//! two γ, JWL products): against the closed-form ideal-gas solver, Toro's
//! tabulated star states, the classical shock-tube relation for two γ, and
//! the conservation laws and isentrope invariants across every wave.

use blastsph::exact::cj::chapman_jouguet;
use blastsph::exact::riemann::{Primitive, RiemannError, RiemannProblem, StarRegion};
use blastsph::exact::riemann_eos::{EosRiemannProblem, Fluid};
use blastsph::materials::{IdealGas, Jwl};

/// TNT's detonation energy per unit mass (studies/tnt.toml).
const TNT_E0: f64 = 4.29e6;

fn state(rho: f64, v: f64, p: f64) -> Primitive {
    Primitive { rho, v, p }
}

fn ideal(gamma: f64) -> Fluid {
    Fluid::IdealGas(IdealGas { gamma, cv: None })
}

/// JWL without its exponentials: an ideal gas of γ = 1 + ω, but solved
/// along the general-EOS path (the one-gas shortcut takes two ideal gases
/// of one γ only).
fn jwl_ideal(gamma: f64) -> Fluid {
    Fluid::Jwl(Jwl {
        a: 0.0,
        b: 0.0,
        omega: gamma - 1.0,
        ..Jwl::TNT
    })
}

/// Asserts `actual` rounds to `quoted` in its last quoted decimal.
fn assert_quoted(what: &str, actual: f64, quoted: &str) {
    let decimals = quoted
        .split_once('.')
        .map_or(0, |(_, fraction)| fraction.len());
    let expected: f64 = quoted.parse().unwrap();
    let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
    assert!(
        (actual - expected).abs() <= half_unit,
        "{what}: {actual} does not round to {quoted}"
    );
}

fn assert_rel(what: &str, actual: f64, expected: f64, tol: f64) {
    assert!(
        (actual - expected).abs() <= tol * expected.abs().max(1e-300),
        "{what}: {actual} vs {expected} (relative tolerance {tol})"
    );
}

/// Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd
/// ed., Table 4.1 (tests 1–5 at γ = 1.4; test 5 from Toro's tabulated,
/// rounded inputs); LeBlanc's tube at γ = 5/3 (ρ e = 0.1 | 1e-10, as in
/// Loubère and Shashkov, J. Comput. Phys. 204 (2005) 155–186, §7).
fn cases() -> Vec<(&'static str, f64, Primitive, Primitive)> {
    let leblanc = |rho: f64, e: f64| state(rho, 0.0, 2.0 / 3.0 * rho * e);
    vec![
        (
            "Toro 1 (Sod)",
            1.4,
            state(1.0, 0.0, 1.0),
            state(0.125, 0.0, 0.1),
        ),
        (
            "Toro 2 (123)",
            1.4,
            state(1.0, -2.0, 0.4),
            state(1.0, 2.0, 0.4),
        ),
        (
            "Toro 3",
            1.4,
            state(1.0, 0.0, 1000.0),
            state(1.0, 0.0, 0.01),
        ),
        ("Toro 4", 1.4, state(1.0, 0.0, 0.01), state(1.0, 0.0, 100.0)),
        (
            "Toro 5",
            1.4,
            state(5.99924, 19.5975, 460.894),
            state(5.99242, -6.19633, 46.0950),
        ),
        ("LeBlanc", 5.0 / 3.0, leblanc(1.0, 0.1), leblanc(1e-3, 1e-7)),
    ]
}

fn close(a: &Primitive, b: &Primitive, tol: f64) -> bool {
    let scale = a.v.abs().max(b.v.abs()).max(1.0);
    (a.rho - b.rho).abs() <= tol * b.rho
        && (a.p - b.p).abs() <= tol * b.p.max(1e-300)
        && (a.v - b.v).abs() <= tol * scale
}

#[test]
fn general_path_reproduces_the_one_gas_solver() {
    for (name, gamma, left, right) in cases() {
        let exact = RiemannProblem::new(left, right, gamma, 0.0).unwrap();
        for (sides, (l, r)) in [
            ("jwl|ideal", (jwl_ideal(gamma), ideal(gamma))),
            ("ideal|jwl", (ideal(gamma), jwl_ideal(gamma))),
        ] {
            let general = EosRiemannProblem::new((l, left), (r, right), 0.0).unwrap();
            let (a, b) = (general.star(), exact.star());
            let what = |q: &str| format!("{name} {sides} {q}");
            assert_rel(&what("p*"), a.p, b.p, 1e-8);
            assert!(
                (a.v - b.v).abs() <= 1e-8 * b.v.abs().max(1.0),
                "{}",
                what("u*")
            );
            assert_rel(&what("rho*L"), a.rho_left, b.rho_left, 1e-8);
            assert_rel(&what("rho*R"), a.rho_right, b.rho_right, 1e-8);
            // the profile, away from the discontinuities' own points
            let t = 0.1;
            let reach = 1.2
                * [left.v, right.v, 30.0]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
            for k in 0..400 {
                let x = reach * t * (k as f64 / 200.0 - 1.0 + 1.234e-4);
                let (w, e) = (general.sample(x, t), exact.sample(x, t));
                assert!(
                    close(&w, &e, 1e-8),
                    "{} at x = {x}: {w:?} vs {e:?}",
                    what("profile")
                );
            }
        }
    }
}

#[test]
fn star_states_match_toro_table_4_3_on_both_paths() {
    // Toro 3rd ed. §4.3.3, Table 4.3 (exact solution, tests 2 and 3).
    let quoted = [
        (
            state(1.0, -2.0, 0.4),
            state(1.0, 2.0, 0.4),
            ["0.00189", "0.00000", "0.02185", "0.02185"],
        ),
        (
            state(1.0, 0.0, 1000.0),
            state(1.0, 0.0, 0.01),
            ["460.894", "19.5975", "0.57506", "5.99924"],
        ),
    ];
    for (left, right, [p, u, rho_l, rho_r]) in quoted {
        for fluids in [(ideal(1.4), ideal(1.4)), (jwl_ideal(1.4), ideal(1.4))] {
            let star = EosRiemannProblem::new((fluids.0, left), (fluids.1, right), 0.0)
                .unwrap()
                .star();
            for (what, value, quoted) in [
                ("p*", star.p, p),
                ("u*", star.v, u),
                ("rho*L", star.rho_left, rho_l),
                ("rho*R", star.rho_right, rho_r),
            ] {
                assert_quoted(what, value, quoted);
            }
        }
    }
}

/// The fluid's specific internal energy.
fn energy(fluid: &Fluid, w: &Primitive) -> f64 {
    fluid.energy(w.rho, w.p)
}

/// The speed of the discontinuity between the undisturbed state at `from`
/// and the star state at `to` (at time `t`), located by bisection on the
/// sampled profile, and the states behind and ahead of it.
fn locate(problem: &EosRiemannProblem, t: f64, from: f64, to: f64) -> (f64, Primitive, Primitive) {
    let undisturbed = problem.sample(from, t);
    let (mut outer, mut inner) = (from, to);
    for _ in 0..200 {
        let mid = 0.5 * (outer + inner);
        if problem.sample(mid, t) == undisturbed {
            outer = mid;
        } else {
            inner = mid;
        }
    }
    let speed = (0.5 * (outer + inner) - problem.x0) / t;
    (speed, problem.sample(inner, t), problem.sample(outer, t))
}

/// Mass, momentum and energy fluxes through a discontinuity moving at
/// `speed` balance (Rankine–Hugoniot).
fn check_rankine_hugoniot(fluid: &Fluid, speed: f64, a: &Primitive, b: &Primitive) {
    let mass = |w: &Primitive| w.rho * (w.v - speed);
    let momentum = |w: &Primitive| w.rho * w.v * (w.v - speed) + w.p;
    let total_energy = |w: &Primitive| {
        let e = w.rho * (energy(fluid, w) + 0.5 * w.v * w.v);
        e * (w.v - speed) + w.p * w.v
    };
    let scale = |f: &dyn Fn(&Primitive) -> f64| f(a).abs().max(f(b).abs()).max(a.p.max(b.p));
    for (name, flux) in [
        ("mass", &mass as &dyn Fn(&Primitive) -> f64),
        ("momentum", &momentum),
        ("energy", &total_energy),
    ] {
        let gap = (flux(a) - flux(b)).abs();
        assert!(
            gap <= 1e-9 * scale(flux),
            "{name} flux: {} vs {}",
            flux(a),
            flux(b)
        );
    }
}

/// Samples the left-facing fan between the similarity speeds `head` and
/// `tail`: u − c = x/t on its characteristics, du = −(c/ρ) dρ between
/// neighbouring samples (the C+ invariant), and `entropy` constant.
fn check_left_fan(
    problem: &EosRiemannProblem,
    fluid: &Fluid,
    head: f64,
    tail: f64,
    entropy: impl Fn(&Primitive) -> f64,
) {
    let t = 1.0;
    let sound = |w: &Primitive| fluid.sound_speed_squared(w.rho, energy(fluid, w)).sqrt();
    let outer = problem.sample(problem.x0 + head * t - 1e-9 * head.abs(), t);
    let mut previous: Option<Primitive> = None;
    for k in 1..200 {
        let xi = head + (tail - head) * k as f64 / 200.0;
        let w = problem.sample(problem.x0 + xi * t, t);
        assert_rel("u - c on the characteristic", w.v - sound(&w), xi, 1e-9);
        assert_rel("entropy", entropy(&w), entropy(&outer), 1e-9);
        if let Some(a) = previous {
            let slope = (w.v - a.v) / (w.rho - a.rho);
            let mean = 0.5 * (sound(&a) / a.rho + sound(&w) / w.rho);
            assert_rel("du/drho = -c/rho", -slope, mean, 1e-3);
        }
        previous = Some(w);
    }
}

/// Contact: p and u continuous, ρ jumping to the two star densities.
fn check_contact(problem: &EosRiemannProblem, star: &StarRegion) {
    let t = 1.0;
    let contact = problem.x0 + star.v * t;
    let h = 1e-9 * star.v.abs().max(1.0);
    let (a, b) = (
        problem.sample(contact - h, t),
        problem.sample(contact + h, t),
    );
    assert_eq!((a.p, a.v, a.rho), (star.p, star.v, star.rho_left));
    assert_eq!((b.p, b.v, b.rho), (star.p, star.v, star.rho_right));
}

#[test]
fn two_gammas_satisfy_the_shock_tube_relation() {
    // Helium (γ = 5/3) driving air (γ = 1.4): p4/p1 = (p2/p1) {1 − (γ4 − 1)
    // (a1/a4)(p2/p1 − 1) / √(2γ1 [2γ1 + (γ1 + 1)(p2/p1 − 1)])}^(−2γ4/(γ4 − 1))
    // (J. D. Anderson, "Modern Compressible Flow", 3rd ed., eq. 7.94; 4 the
    // driver, 1 the driven gas, 2 behind the shock).
    let (g4, g1) = (5.0 / 3.0, 1.4);
    let (driver, driven) = (state(1.0, 0.0, 1.0), state(0.125, 0.0, 0.1));
    let problem = EosRiemannProblem::new((ideal(g4), driver), (ideal(g1), driven), 0.0).unwrap();
    let star = problem.star();
    let (a4, a1) = (
        (g4 * driver.p / driver.rho).sqrt(),
        (g1 * driven.p / driven.rho).sqrt(),
    );
    let r = star.p / driven.p;
    let bracket = 1.0
        - (g4 - 1.0) * (a1 / a4) * (r - 1.0)
            / (2.0 * g1 * (2.0 * g1 + (g1 + 1.0) * (r - 1.0))).sqrt();
    assert_rel(
        "p4/p1",
        r * bracket.powf(-2.0 * g4 / (g4 - 1.0)),
        driver.p / driven.p,
        1e-10,
    );

    check_contact(&problem, &star);
    let (speed, behind, ahead) = locate(&problem, 1.0, 10.0, star.v + 1e-9);
    assert_eq!(ahead, driven);
    check_rankine_hugoniot(&ideal(g1), speed, &behind, &ahead);
    let head = -(g4 * driver.p / driver.rho).sqrt();
    let tail = star.v - (g4 * star.p / star.rho_left).sqrt();
    check_left_fan(&problem, &ideal(g4), head, tail, |w| w.p / w.rho.powf(g4));
}

#[test]
fn tnt_products_at_the_cj_state_expand_into_air() {
    let cj = chapman_jouguet(&Jwl::TNT, TNT_E0).unwrap();
    let products = (Fluid::Jwl(Jwl::TNT), state(cj.rho, 0.0, cj.p));
    let air = (ideal(1.4), state(1.225, 0.0, 1e5));
    let problem = EosRiemannProblem::new(products, air, 0.0).unwrap();
    let star = problem.star();
    assert!(star.p > air.1.p && star.p < cj.p, "p* = {}", star.p);
    assert!(star.v > 0.0 && star.rho_left < cj.rho);

    check_contact(&problem, &star);
    let (speed, behind, ahead) = locate(&problem, 1.0, 1e5, star.v * (1.0 + 1e-9));
    assert_eq!(ahead, air.1);
    check_rankine_hugoniot(&air.0, speed, &behind, &ahead);

    // The isentrope's constant K = (ρ₀ e − A/R₁ e^(−R₁V) − B/R₂ e^(−R₂V)) V^ω
    // (the closed form of de = (p/ρ²) dρ for JWL, src/exact/cj.rs).
    let jwl = Jwl::TNT;
    let entropy = |w: &Primitive| {
        let v = jwl.rho0 / w.rho;
        let cold = jwl.a / jwl.r1 * (-jwl.r1 * v).exp() + jwl.b / jwl.r2 * (-jwl.r2 * v).exp();
        (jwl.rho0 * jwl.energy_for_pressure(w.rho, w.p) - cold) * v.powf(jwl.omega)
    };
    let c = |w: &Primitive| {
        jwl.sound_speed_squared(w.rho, jwl.energy_for_pressure(w.rho, w.p))
            .sqrt()
    };
    let inner = state(star.rho_left, star.v, star.p);
    check_left_fan(&problem, &products.0, -cj.c, star.v - c(&inner), entropy);
}

#[test]
fn cold_gas_at_rest_has_no_waves() {
    let cold = [
        (state(1.0, 0.0, 0.0), state(1.0, 0.0, 0.0)),
        (state(1.0, 0.5, 0.0), state(3.0, 0.5, 0.0)),
    ];
    for (left, right) in cold {
        let one_gas = RiemannProblem::new(left, right, 1.4, 0.0).unwrap();
        let two =
            EosRiemannProblem::new((ideal(1.4), left), (ideal(5.0 / 3.0), right), 0.0).unwrap();
        for problem_star in [one_gas.star(), two.star()] {
            assert_eq!(
                problem_star,
                StarRegion {
                    p: 0.0,
                    v: left.v,
                    rho_left: left.rho,
                    rho_right: right.rho
                }
            );
        }
        // the contact moves with the gas, to x = v t
        for x in [-1.0, -1e-3, 0.24, 0.26, 1.0] {
            let expected = if x < left.v * 0.5 { left } else { right };
            assert_eq!(one_gas.sample(x, 0.5), expected);
            assert_eq!(two.sample(x, 0.5), expected);
        }
    }
}

#[test]
fn separating_states_report_vacuum_with_their_numbers() {
    // Cold gas pulled apart, and hot gas beyond the escape speeds 2c/(γ − 1).
    let cases = [
        (state(1.0, -1.0, 0.0), state(1.0, 1.0, 0.0), 2.0, 0.0),
        (
            state(1.0, -4.0, 0.4),
            state(1.0, 4.0, 0.4),
            8.0,
            10.0 * (0.56_f64).sqrt(),
        ),
    ];
    for (left, right, du, critical) in cases {
        let one_gas = RiemannProblem::new(left, right, 1.4, 0.0).unwrap_err();
        let general =
            EosRiemannProblem::new((jwl_ideal(1.4), left), (ideal(1.4), right), 0.0).unwrap_err();
        for err in [one_gas, general] {
            let RiemannError::Vacuum { du: d, critical: c } = err else {
                panic!("expected vacuum, got {err:?}");
            };
            assert_eq!(d, du);
            assert!(
                (c - critical).abs() <= 1e-12 * critical.max(1.0),
                "{c} vs {critical}"
            );
            assert!(err.to_string().contains(&format!("{du}")));
        }
    }
}
