//! The Chapman–Jouguet state of a JWL explosive and the Taylor wave behind
//! a planar CJ detonation started at a wall, against closed forms, an
//! independent ODE integration and the conservation laws.

use blastsph::exact::cj::{chapman_jouguet, plateau_summary, CjError, CjState, TaylorWave};
use blastsph::materials::Jwl;

/// TNT's detonation energy per unit mass (7.0 GJ/m³ at ρ₀ = 1630 kg/m³).
const TNT_E0: f64 = 4.29e6;

/// The JWL without its exponential terms: an ideal gas with γ = 1 + ω.
fn ideal(omega: f64) -> Jwl {
    Jwl {
        a: 0.0,
        b: 0.0,
        omega,
        ..Jwl::TNT
    }
}

fn relative(value: f64, expected: f64) -> f64 {
    (value - expected).abs() / expected.abs()
}

/// The products' Hugoniot energy at density ρ, from e − e₀ = ½ p (v₀ − v) by
/// fixed-point iteration (a contraction: ∂p/∂e · (v₀ − v)/2 = ω(ρ/ρ₀ − 1)/2).
fn hugoniot_energy(jwl: &Jwl, e0: f64, rho: f64) -> f64 {
    let dv = 1.0 / jwl.rho0 - 1.0 / rho;
    let mut e = e0;
    for _ in 0..500 {
        let next = e0 + 0.5 * jwl.pressure(rho, e) * dv;
        if next == e {
            break;
        }
        e = next;
    }
    e
}

/// D² of the Rayleigh line from the unreacted state through the Hugoniot at ρ.
fn rayleigh_d2(jwl: &Jwl, e0: f64, rho: f64) -> f64 {
    let p = jwl.pressure(rho, hugoniot_energy(jwl, e0, rho));
    p / (jwl.rho0 * jwl.rho0 * (1.0 / jwl.rho0 - 1.0 / rho))
}

/// e and c from a sampled (ρ, p).
fn energy_and_sound_speed(jwl: &Jwl, rho: f64, p: f64) -> (f64, f64) {
    let e = jwl.energy_for_pressure(rho, p);
    (e, jwl.sound_speed_squared(rho, e).sqrt())
}

/// ∫ f over [a, b] by composite five-point Gauss–Legendre on `panels` panels.
fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const NODES: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683_1,
        0.0,
        0.538_469_310_105_683_1,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.236_926_885_056_189_1,
        0.478_628_670_499_366_5,
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
    ];
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = a + (k as f64 + 0.5) * h;
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// Some explosives: TNT, variations of it, and ideal gases.
fn explosives() -> Vec<(&'static str, Jwl, f64)> {
    vec![
        ("TNT", Jwl::TNT, TNT_E0),
        ("TNT, half energy", Jwl::TNT, 0.5 * TNT_E0),
        ("TNT, double energy", Jwl::TNT, 2.0 * TNT_E0),
        (
            "TNT, omega 0.4",
            Jwl {
                omega: 0.4,
                ..Jwl::TNT
            },
            TNT_E0,
        ),
        ("ideal 1.3", ideal(0.3), TNT_E0),
        ("ideal 5/3", ideal(2.0 / 3.0), 1e5),
    ]
}

fn describe(cj: &CjState) -> String {
    format!(
        "D = {:.3} m/s, p = {:.4} GPa, rho = {:.3} kg/m3, u = {:.3} m/s, e = {:.6e} J/kg, c = {:.3} m/s",
        cj.detonation_speed,
        cj.p * 1e-9,
        cj.rho,
        cj.u,
        cj.e,
        cj.c
    )
}

#[test]
fn ideal_gas_cj_state_has_the_closed_form() {
    for omega in [0.3, 0.4, 2.0 / 3.0, 1.0] {
        for e0 in [1e5, TNT_E0, 1e7] {
            for rho0 in [1.0, 1630.0] {
                let jwl = Jwl {
                    rho0,
                    ..ideal(omega)
                };
                let gamma = 1.0 + omega;
                let cj = chapman_jouguet(&jwl, e0).unwrap();
                let d = (2.0 * (gamma * gamma - 1.0) * e0).sqrt();
                let case = format!(
                    "omega = {omega}, e0 = {e0}, rho0 = {rho0}: {}",
                    describe(&cj)
                );
                assert!(relative(cj.detonation_speed, d) < 1e-9, "{case}");
                assert!(
                    relative(cj.rho, rho0 * (gamma + 1.0) / gamma) < 1e-9,
                    "{case}"
                );
                assert!(
                    relative(cj.p, rho0 * d * d / (gamma + 1.0)) < 1e-9,
                    "{case}"
                );
                assert!(relative(cj.u, d / (gamma + 1.0)) < 1e-9, "{case}");
                assert!(relative(cj.c, gamma * d / (gamma + 1.0)) < 1e-9, "{case}");
                assert!(
                    relative(cj.e, 2.0 * gamma * e0 / (gamma + 1.0)) < 1e-9,
                    "{case}"
                );
            }
        }
    }
}

#[test]
fn tnt_cj_state_matches_the_published_values() {
    let cj = chapman_jouguet(&Jwl::TNT, TNT_E0).unwrap();
    eprintln!("TNT CJ state: {}", describe(&cj));
    assert!(
        relative(cj.detonation_speed, 6930.0) < 2e-3,
        "D = {}",
        cj.detonation_speed
    );
    assert!(relative(cj.p, 21e9) < 5e-3, "p = {}", cj.p);
}

#[test]
fn cj_state_is_sonic_on_the_hugoniot_and_the_rayleigh_line() {
    for (name, jwl, e0) in explosives() {
        let cj = chapman_jouguet(&jwl, e0).unwrap();
        let case = format!("{name}: {}", describe(&cj));
        let d = cj.detonation_speed;
        // Jouguet's rule.
        assert!(
            relative(d - cj.u, cj.c) < 1e-8,
            "{case}: D − u − c = {}",
            d - cj.u - cj.c
        );
        // The state is the EOS's.
        assert!(relative(cj.p, jwl.pressure(cj.rho, cj.e)) < 1e-12, "{case}");
        assert!(
            relative(cj.c, jwl.sound_speed_squared(cj.rho, cj.e).sqrt()) < 1e-12,
            "{case}"
        );
        // Rankine–Hugoniot: mass, momentum, energy across the front.
        assert!(
            relative(cj.rho * (d - cj.u), jwl.rho0 * d) < 1e-12,
            "{case}"
        );
        assert!(relative(cj.p, jwl.rho0 * d * cj.u) < 1e-12, "{case}");
        let dv = 1.0 / jwl.rho0 - 1.0 / cj.rho;
        assert!(relative(cj.e - e0, 0.5 * cj.p * dv) < 1e-10, "{case}");
        assert!(relative(cj.e - e0, 0.5 * cj.u * cj.u) < 1e-10, "{case}");
    }
}

#[test]
fn rayleigh_line_is_tangent_to_the_hugoniot_at_the_cj_point() {
    for (name, jwl, e0) in explosives() {
        let cj = chapman_jouguet(&jwl, e0).unwrap();
        let d2 = cj.detonation_speed * cj.detonation_speed;
        assert!(
            relative(rayleigh_d2(&jwl, e0, cj.rho), d2) < 1e-12,
            "{name}"
        );
        let v = 1.0 / cj.rho;
        for delta in [1e-4, 1e-3, 1e-2, 1e-1] {
            for side in [-1.0, 1.0] {
                let rho = 1.0 / (v * (1.0 + side * delta));
                let neighbour = rayleigh_d2(&jwl, e0, rho);
                assert!(
                    neighbour > d2,
                    "{name}: D² = {neighbour} at v(1 {side:+} {delta}) below D²_CJ = {d2}"
                );
            }
        }
        // And D_CJ is the global minimum over the Hugoniot.
        let eta_max = 1.0 + 2.0 / jwl.omega;
        for k in 1..10_000 {
            let eta = 1.0 + (eta_max - 1.0) * k as f64 / 10_000.0;
            let d2_here = rayleigh_d2(&jwl, e0, eta * jwl.rho0);
            assert!(
                d2_here >= d2 * (1.0 - 1e-13),
                "{name}: D² = {d2_here} at rho/rho0 = {eta}"
            );
        }
    }
}

#[test]
fn invalid_parameters_are_rejected() {
    let bad_energy = [0.0, -1.0, f64::NAN, f64::INFINITY];
    for e0 in bad_energy {
        assert!(matches!(
            chapman_jouguet(&Jwl::TNT, e0),
            Err(CjError::InvalidEnergy { .. })
        ));
        assert!(matches!(
            TaylorWave::new(&Jwl::TNT, e0),
            Err(CjError::InvalidEnergy { .. })
        ));
    }
    let bad = [
        (
            "a",
            Jwl {
                a: -1.0,
                ..Jwl::TNT
            },
        ),
        (
            "b",
            Jwl {
                b: f64::NAN,
                ..Jwl::TNT
            },
        ),
        (
            "r1",
            Jwl {
                r1: 0.0,
                ..Jwl::TNT
            },
        ),
        (
            "r2",
            Jwl {
                r2: f64::INFINITY,
                ..Jwl::TNT
            },
        ),
        (
            "omega",
            Jwl {
                omega: 0.0,
                ..Jwl::TNT
            },
        ),
        (
            "rho0",
            Jwl {
                rho0: -1630.0,
                ..Jwl::TNT
            },
        ),
    ];
    for (field, jwl) in bad {
        match chapman_jouguet(&jwl, TNT_E0) {
            Err(CjError::InvalidParameter { name, .. }) => assert_eq!(name, field),
            other => panic!("{field}: expected InvalidParameter, got {other:?}"),
        }
    }
    let message = chapman_jouguet(
        &Jwl {
            omega: -0.3,
            ..Jwl::TNT
        },
        TNT_E0,
    )
    .unwrap_err()
    .to_string();
    assert!(message.contains("omega"), "{message}");
}

fn waves() -> Vec<(&'static str, Jwl, f64, TaylorWave)> {
    explosives()
        .into_iter()
        .map(|(name, jwl, e0)| (name, jwl, e0, TaylorWave::new(&jwl, e0).unwrap()))
        .collect()
}

#[test]
fn wave_is_continuous_at_the_front_and_at_the_plateau_edge() {
    for (name, _, _, wave) in waves() {
        let cj = wave.cj();
        let (rho_p, p_p, edge) = wave.plateau();
        let t = 1e-5;
        let d = cj.detonation_speed;
        // On and just behind the front: the CJ state (to round-off: x/t
        // recovers D only to an ulp).
        let (rho, u, p) = wave.state(d * t, t);
        assert!(
            relative(rho, cj.rho) < 1e-13,
            "{name}: rho {rho} vs {}",
            cj.rho
        );
        assert!(relative(u, cj.u) < 1e-13, "{name}: u {u} vs {}", cj.u);
        assert!(relative(p, cj.p) < 1e-13, "{name}: p {p} vs {}", cj.p);
        assert_eq!(wave.state(d, 1.0), (cj.rho, cj.u, cj.p), "{name}");
        for eps in [1e-6, 1e-8, 1e-10] {
            let (rho, u, p) = wave.state(d * t * (1.0 - eps), t);
            assert!(
                relative(rho, cj.rho) < 10.0 * eps,
                "{name}: rho {rho} vs {}",
                cj.rho
            );
            assert!(relative(u, cj.u) < 10.0 * eps, "{name}: u {u} vs {}", cj.u);
            assert!(relative(p, cj.p) < 10.0 * eps, "{name}: p {p} vs {}", cj.p);
            let (rho, u, p) = wave.state(edge * t * (1.0 + eps), t);
            assert!(
                relative(rho, rho_p) < 10.0 * eps,
                "{name}: rho {rho} vs {rho_p}"
            );
            assert!(u.abs() < 10.0 * eps * cj.u, "{name}: u {u}");
            assert!(relative(p, p_p) < 10.0 * eps, "{name}: p {p} vs {p_p}");
        }
        // Ahead of the front: the explosive at rest.
        let rho0 = wave.state(0.0, 0.0).0;
        assert_eq!(
            wave.state(d * t * (1.0 + 1e-12), t),
            (rho0, 0.0, 0.0),
            "{name}"
        );
        assert_eq!(
            wave.state(d * (1.0 + 1e-14), 1.0),
            (rho0, 0.0, 0.0),
            "{name}"
        );
        // The plateau, down to the wall.
        for fraction in [0.0, 0.3, 1.0] {
            assert_eq!(
                wave.state(fraction * edge * t, t),
                (rho_p, 0.0, p_p),
                "{name}"
            );
        }
        // Plateau values are the EOS's at rest on the CJ isentrope.
        assert!(
            edge > 0.0 && edge < cj.c && rho_p < cj.rho && p_p < cj.p,
            "{name}"
        );
    }
}

#[test]
fn fan_lies_on_straight_c_plus_characteristics() {
    for (name, jwl, _, wave) in waves() {
        let cj = wave.cj();
        let (_, _, edge) = wave.plateau();
        let t = 2e-5;
        let n = 2000;
        let mut previous = wave.plateau();
        let mut previous_u = 0.0;
        for k in 1..n {
            let xi = edge + (cj.detonation_speed - edge) * k as f64 / n as f64;
            let (rho, u, p) = wave.state(xi * t, t);
            let (_, c) = energy_and_sound_speed(&jwl, rho, p);
            assert!(
                relative(u + c, xi) < 1e-8,
                "{name}: at x/t = {xi}, u + c = {}",
                u + c
            );
            // Everything rises toward the front.
            assert!(
                rho > previous.0 && p > previous.1 && u > previous_u,
                "{name} at {xi}"
            );
            previous = (rho, p, 0.0);
            previous_u = u;
        }
    }
}

#[test]
fn fan_is_isentropic_and_keeps_the_c_minus_invariant() {
    for (name, jwl, _, wave) in waves() {
        let cj = wave.cj();
        let (_, _, edge) = wave.plateau();
        let at = |xi: f64| {
            let (rho, u, p) = wave.state(xi, 1.0);
            (rho, u, p, jwl.energy_for_pressure(rho, p))
        };
        // Locally: de = (p/ρ²) dρ and du = (c/ρ) dρ, by secants across ±δ in ξ.
        let delta = 1e-4 * cj.detonation_speed;
        for k in 1..200 {
            let xi = edge + (cj.detonation_speed - edge) * k as f64 / 200.0;
            if xi - delta <= edge || xi + delta >= cj.detonation_speed {
                continue;
            }
            let (rho_m, u_m, _, e_m) = at(xi - delta);
            let (rho, _, p, e) = at(xi);
            let (rho_p, u_p, _, e_p) = at(xi + delta);
            let de_drho = (e_p - e_m) / (rho_p - rho_m);
            assert!(
                relative(de_drho, p / (rho * rho)) < 1e-6,
                "{name} at x/t = {xi}: de/dρ = {de_drho}, p/ρ² = {}",
                p / (rho * rho)
            );
            let c = jwl.sound_speed_squared(rho, e).sqrt();
            let du_drho = (u_p - u_m) / (rho_p - rho_m);
            assert!(
                relative(du_drho, c / rho) < 1e-6,
                "{name} at x/t = {xi}: du/dρ = {du_drho}, c/ρ = {}",
                c / rho
            );
        }
        // Globally: every JWL isentrope is
        // ρ₀e = (A/R₁)e^(−R₁V) + (B/R₂)e^(−R₂V) + K V^(−ω), V = ρ₀/ρ.
        let exponential =
            |v: f64| jwl.a / jwl.r1 * (-jwl.r1 * v).exp() + jwl.b / jwl.r2 * (-jwl.r2 * v).exp();
        let v_cj = jwl.rho0 / cj.rho;
        let k_cj = (jwl.rho0 * cj.e - exponential(v_cj)) * v_cj.powf(jwl.omega);
        for k in 0..100 {
            let xi = edge + (cj.detonation_speed - edge) * k as f64 / 100.0;
            let (rho, _, _, e) = at(xi);
            let v = jwl.rho0 / rho;
            let expected = (exponential(v) + k_cj * v.powf(-jwl.omega)) / jwl.rho0;
            assert!(
                relative(e, expected) < 1e-10,
                "{name} at x/t = {xi}: e = {e} vs {expected}"
            );
        }
    }
}

#[test]
fn ideal_gas_taylor_wave_has_the_closed_form() {
    for (omega, e0) in [(0.3, TNT_E0), (0.4, 1e6), (2.0 / 3.0, 1e5), (1.0, 3e6)] {
        let jwl = ideal(omega);
        let gamma = 1.0 + omega;
        let wave = TaylorWave::new(&jwl, e0).unwrap();
        let cj = wave.cj();
        let (c_cj, u_cj) = (cj.c, cj.u);
        let c_plateau = c_cj - 0.5 * (gamma - 1.0) * u_cj;
        let closed = |xi: f64| {
            let u = (xi - c_cj + 0.5 * (gamma - 1.0) * u_cj) / (0.5 * (gamma + 1.0));
            let c = xi - u;
            let rho = cj.rho * (c / c_cj).powf(2.0 / (gamma - 1.0));
            (rho, u, cj.p * (rho / cj.rho).powf(gamma))
        };
        let (rho_p, p_p, edge) = wave.plateau();
        assert!(
            relative(edge, c_plateau) < 1e-9,
            "omega {omega}: edge {edge} vs {c_plateau}"
        );
        let (rho_closed, _, p_closed) = closed(c_plateau);
        assert!(relative(rho_p, rho_closed) < 1e-9, "omega {omega}");
        assert!(relative(p_p, p_closed) < 1e-9, "omega {omega}");
        let t = 1e-3;
        for k in 0..=1000 {
            let xi = c_plateau + (cj.detonation_speed - c_plateau) * k as f64 / 1000.0;
            let (rho, u, p) = wave.state(xi * t, t);
            let (rho_e, u_e, p_e) = closed(xi);
            let case = format!("omega {omega} at x/t = {xi}");
            assert!(relative(rho, rho_e) < 1e-6, "{case}: rho {rho} vs {rho_e}");
            assert!((u - u_e).abs() < 1e-6 * u_cj, "{case}: u {u} vs {u_e}");
            assert!(relative(p, p_e) < 1e-6, "{case}: p {p} vs {p_e}");
        }
    }
    // With γ = 1.3 the plateau edge is exactly D/2.
    let wave = TaylorWave::new(&ideal(0.3), TNT_E0).unwrap();
    assert!(relative(wave.plateau().2, 0.5 * wave.cj().detonation_speed) < 1e-9);
}

#[test]
fn wave_conserves_mass_momentum_and_energy() {
    for (name, jwl, e0, wave) in waves() {
        let cj = wave.cj();
        let (rho_p, p_p, edge) = wave.plateau();
        let t = 3e-5;
        let (front, plateau_end) = (cj.detonation_speed * t, edge * t);
        let fan = |f: &dyn Fn(f64, f64, f64) -> f64| {
            integrate(
                |x| {
                    let (rho, u, p) = wave.state(x, t);
                    f(rho, u, p)
                },
                plateau_end,
                front,
                400,
            )
        };
        // All the explosive the front swept is behind it.
        let mass = rho_p * plateau_end + fan(&|rho, _, _| rho);
        assert!(
            relative(mass, jwl.rho0 * front) < 1e-6,
            "{name}: mass {mass}"
        );
        // The wall pushes with the plateau pressure.
        let momentum = fan(&|rho, u, _| rho * u);
        assert!(
            relative(momentum, p_p * t) < 1e-6,
            "{name}: momentum {momentum}"
        );
        // The front releases e₀ per unit mass swept, and nothing does work.
        let energy = rho_p * jwl.energy_for_pressure(rho_p, p_p) * plateau_end
            + fan(&|rho, u, p| rho * (jwl.energy_for_pressure(rho, p) + 0.5 * u * u));
        let expected = jwl.rho0 * e0 * front;
        assert!(
            relative(energy, expected) < 1e-6,
            "{name}: energy {energy} vs {expected}"
        );
    }
}

/// RK4 in ρ of de/dρ = p/ρ², du/dρ = c/ρ from the CJ state, down to u = 0:
/// the plateau found without the closed-form isentrope or the tables.
fn plateau_by_ode(jwl: &Jwl, cj: &CjState) -> (f64, f64, f64) {
    let rhs = |rho: f64, (e, _): (f64, f64)| {
        (
            jwl.pressure(rho, e) / (rho * rho),
            jwl.sound_speed_squared(rho, e).sqrt() / rho,
        )
    };
    let h = -cj.rho / 40_000.0;
    let (mut rho, mut y) = (cj.rho, (cj.e, cj.u));
    let step = |rho: f64, y: (f64, f64), h: f64| {
        let add = |y: (f64, f64), k: (f64, f64), s: f64| (y.0 + s * k.0, y.1 + s * k.1);
        let k1 = rhs(rho, y);
        let k2 = rhs(rho + 0.5 * h, add(y, k1, 0.5 * h));
        let k3 = rhs(rho + 0.5 * h, add(y, k2, 0.5 * h));
        let k4 = rhs(rho + h, add(y, k3, h));
        (
            y.0 + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
            y.1 + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
        )
    };
    loop {
        let next = step(rho, y, h);
        if next.1 <= 0.0 {
            // Secant on the step size for u = 0.
            let (mut h0, mut u0, mut h1, mut u1) = (0.0, y.1, h, next.1);
            for _ in 0..50 {
                let h2 = h1 - u1 * (h1 - h0) / (u1 - u0);
                let u2 = step(rho, y, h2).1;
                (h0, u0, h1, u1) = (h1, u1, h2, u2);
                if u2 == 0.0 || (h1 - h0).abs() < 1e-15 * rho {
                    break;
                }
            }
            let e = step(rho, y, h1).0;
            let rho = rho + h1;
            return (
                rho,
                jwl.pressure(rho, e),
                jwl.sound_speed_squared(rho, e).sqrt(),
            );
        }
        (rho, y) = (rho + h, next);
    }
}

#[test]
fn plateau_agrees_with_an_independent_ode_integration() {
    for (name, jwl, _, wave) in waves() {
        let (rho, p, edge) = wave.plateau();
        let (rho_ode, p_ode, edge_ode) = plateau_by_ode(&jwl, &wave.cj());
        assert!(
            relative(rho, rho_ode) < 1e-9,
            "{name}: rho {rho} vs {rho_ode}"
        );
        assert!(relative(p, p_ode) < 1e-9, "{name}: p {p} vs {p_ode}");
        assert!(
            relative(edge, edge_ode) < 1e-9,
            "{name}: edge {edge} vs {edge_ode}"
        );
    }
}

#[test]
fn tnt_plateau_is_in_the_expected_range() {
    let wave = TaylorWave::new(&Jwl::TNT, TNT_E0).unwrap();
    let cj = wave.cj();
    let (rho, p, edge) = wave.plateau();
    eprintln!(
        "TNT plateau: rho = {rho:.3} kg/m3 ({:.4} rho0), p = {:.4} GPa ({:.4} p_CJ), \
         edge speed = {edge:.3} m/s ({:.4} D)",
        rho / Jwl::TNT.rho0,
        p * 1e-9,
        p / cj.p,
        edge / cj.detonation_speed
    );
    eprintln!("{}", plateau_summary(&wave));
    // The γ = 3 rule of thumb gives (2/3)³ = 0.30 p_CJ and D/2; the JWL
    // products stiffen as they expand (effective exponent ≈ 3.1 over the wave
    // against ρc²/p = 2.73 at CJ), so the plateau pressure comes out lower.
    assert!(
        p / cj.p > 0.25 && p / cj.p < 0.4,
        "p_plateau / p_CJ = {}",
        p / cj.p
    );
    assert!(
        (edge / cj.detonation_speed - 0.5).abs() < 0.05,
        "edge / D = {}",
        edge / cj.detonation_speed
    );
}

#[test]
fn plateau_summary_names_the_plateau() {
    let wave = TaylorWave::new(&Jwl::TNT, TNT_E0).unwrap();
    let (rho, p, edge) = wave.plateau();
    let summary = plateau_summary(&wave);
    assert_eq!(summary["plateau_rho"].as_f64(), Some(rho));
    assert_eq!(summary["plateau_p"].as_f64(), Some(p));
    assert_eq!(summary["plateau_edge_speed"].as_f64(), Some(edge));
    assert_eq!(summary.as_object().map(|o| o.len()), Some(3));
    let json = serde_json::to_value(wave.cj()).unwrap();
    assert_eq!(
        json["detonation_speed"].as_f64(),
        Some(wave.cj().detonation_speed)
    );
}

#[test]
fn negative_x_mirrors_and_time_zero_is_undetonated() {
    let wave = TaylorWave::new(&Jwl::TNT, TNT_E0).unwrap();
    let t = 1e-5;
    let d = wave.cj().detonation_speed;
    for fraction in [0.1, 0.6, 0.8, 0.95, 1.0, 1.1] {
        let (rho, u, p) = wave.state(fraction * d * t, t);
        assert_eq!(wave.state(-fraction * d * t, t), (rho, -u, p));
    }
    assert_eq!(wave.state(0.0, 0.0), (Jwl::TNT.rho0, 0.0, 0.0));
    assert_eq!(wave.state(1.0, 0.0), (Jwl::TNT.rho0, 0.0, 0.0));
    let (rho, u, p) = wave.state(f64::NAN, t);
    assert!(rho.is_nan() && u.is_nan() && p.is_nan());
}

#[test]
#[should_panic(expected = "non-negative")]
fn negative_time_panics() {
    let wave = TaylorWave::new(&Jwl::TNT, TNT_E0).unwrap();
    wave.state(0.0, -1.0);
}
