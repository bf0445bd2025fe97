//! The steady ZND detonation (one-step Arrhenius, polytropic gas) against
//! closed forms: the CJ speed, the von Neumann shock jump, the sonic CJ
//! plane, the conservation laws across the zone, and a reaction zone whose
//! length integrates in closed form.

use blastsph::exact::znd::{ZndError, ZndProblem, ZndSolution};

/// The standard case of the one-step detonation literature: γ = 1.2,
/// q = 50, E_a = 20, p₀ = ρ₀ = 1, first order.
fn standard() -> ZndProblem {
    ZndProblem {
        gamma: 1.2,
        q: 50.0,
        rho0: 1.0,
        p0: 1.0,
        k: 1.0,
        order: 1.0,
        activation: 20.0,
        overdrive: 1.0,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn cj_speed_has_the_closed_form() {
    // M_CJ = sqrt(1 + H) + sqrt(H), H = (γ² − 1) q / (2 c₀²)
    for (gamma, q, p0) in [(1.2, 50.0, 1.0), (1.4, 10.0, 2.0), (5.0 / 3.0, 3.0, 0.5)] {
        let problem = ZndProblem {
            gamma,
            q,
            p0,
            ..standard()
        };
        let c0 = (gamma * p0 / problem.rho0).sqrt();
        let h = (gamma * gamma - 1.0) * q / (2.0 * c0 * c0);
        let d = ((1.0 + h).sqrt() + h.sqrt()) * c0;
        assert!(relative(problem.cj_speed(), d) < 1e-12, "γ = {gamma}");
    }
    // the standard case: D_CJ = 6.80947...
    assert!((standard().cj_speed() - 6.809474).abs() < 1e-6);
    // the strong limit p₀ = 0: D_CJ² = 2 (γ² − 1) q
    let strong = ZndProblem {
        p0: 0.0,
        ..standard()
    };
    assert!(relative(strong.cj_speed(), (2.0 * 0.44 * 50.0_f64).sqrt()) < 1e-12);
}

#[test]
fn von_neumann_state_is_the_shock_jump_and_cj_is_sonic() {
    for overdrive in [1.0, 1.6] {
        let solution = ZndSolution::new(ZndProblem {
            overdrive,
            ..standard()
        })
        .unwrap();
        let summary = solution.summary();
        let gamma = 1.2;
        let mach2 = summary.d.powi(2) / gamma;
        let rho_vn = (gamma + 1.0) * mach2 / ((gamma - 1.0) * mach2 + 2.0);
        let p_vn = (2.0 * gamma * mach2 - (gamma - 1.0)) / (gamma + 1.0);
        assert!(relative(summary.rho_vn, rho_vn) < 1e-12, "f = {overdrive}");
        assert!(relative(summary.p_vn, p_vn) < 1e-12, "f = {overdrive}");
        assert!(relative(summary.u_vn, summary.d * (1.0 - 1.0 / rho_vn)) < 1e-12);
        // relative to the shock the products leave at the sound speed (CJ)
        // or below it (overdriven)
        let w = summary.d * (1.0 / summary.rho_cj);
        let c = (gamma * summary.p_cj / summary.rho_cj).sqrt();
        if overdrive == 1.0 {
            assert!(relative(w, c) < 1e-6, "w = {w}, c = {c}");
        } else {
            assert!(w < 0.9 * c, "w = {w}, c = {c}");
        }
    }
}

#[test]
fn mass_momentum_and_energy_fluxes_are_uniform_across_the_zone() {
    let problem = ZndProblem {
        overdrive: 1.2,
        ..standard()
    };
    let solution = ZndSolution::new(problem).unwrap();
    let d = solution.speed();
    let g = problem.gamma / (problem.gamma - 1.0);
    let upstream = (d, 1.0 + d * d, g + 0.5 * d * d);
    for k in 0..=20 {
        let s = solution.state_at(k as f64 / 20.0);
        let w = d - s.u;
        let fluxes = (
            s.rho * w,
            s.p + s.rho * w * w,
            g * s.p / s.rho + 0.5 * w * w - s.lambda * problem.q,
        );
        assert!(relative(fluxes.0, upstream.0) < 1e-12, "λ = {}", s.lambda);
        assert!(relative(fluxes.1, upstream.1) < 1e-12, "λ = {}", s.lambda);
        assert!(relative(fluxes.2, upstream.2) < 1e-12, "λ = {}", s.lambda);
    }
}

/// Zeroth order without activation in the strong limit: r = k, and
/// x(λ) = (D/k) ∫ τ dλ with τ the root of a quadratic, in closed form.
#[test]
fn zone_length_integrates_in_closed_form() {
    let problem = ZndProblem {
        p0: 0.0,
        order: 0.0,
        activation: 0.0,
        k: 2.0,
        overdrive: 1.3,
        ..standard()
    };
    let solution = ZndSolution::new(problem).unwrap();
    let d = solution.speed();
    let g = problem.gamma / (problem.gamma - 1.0);
    let (a, b, q) = (g - 0.5, g, problem.q / (d * d));
    let radicand = |l: f64| b * b - 2.0 * a - 4.0 * a * q * l;
    let integral = |l: f64| {
        (b * l + (radicand(l).powf(1.5) - radicand(0.0).powf(1.5)) / (6.0 * a * q)) / (2.0 * a)
    };
    for lambda in [0.1, 0.5, 0.9, 1.0] {
        let exact = d / problem.k * integral(lambda);
        let x = solution.position_of(lambda);
        assert!(relative(x, exact) < 1e-9, "λ = {lambda}: {x} vs {exact}");
    }
    let summary = solution.summary();
    assert!(
        relative(
            summary.reaction_length.unwrap(),
            d / problem.k * integral(1.0)
        ) < 1e-9
    );
}

#[test]
fn first_order_never_completes_and_lengths_scale_with_1_over_k() {
    let slow = ZndSolution::new(standard()).unwrap().summary();
    let fast = ZndSolution::new(ZndProblem {
        k: 4.0,
        ..standard()
    })
    .unwrap()
    .summary();
    assert_eq!(slow.reaction_length, None);
    assert!(relative(fast.half_reaction_length * 4.0, slow.half_reaction_length) < 1e-12);
    // the rate constant that gives the standard case a unit half-reaction length
    let unit = ZndSolution::new(ZndProblem {
        k: slow.half_reaction_length,
        ..standard()
    })
    .unwrap();
    assert!((unit.summary().half_reaction_length - 1.0).abs() < 1e-12);
    // λ rises monotonically behind the shock, without an end
    let profile = unit.profile(201, None);
    assert!(profile.windows(2).all(|w| w[1].1.lambda > w[0].1.lambda));
    assert!((unit.lambda_at(1.0) - 0.5).abs() < 1e-6);
    assert!(unit.position_of(1.0 - 1e-9) > 5.0);
}

#[test]
fn unphysical_parameters_are_refused() {
    for (name, problem) in [
        (
            "gamma",
            ZndProblem {
                gamma: 1.0,
                ..standard()
            },
        ),
        (
            "q",
            ZndProblem {
                q: -1.0,
                ..standard()
            },
        ),
        (
            "k",
            ZndProblem {
                k: 0.0,
                ..standard()
            },
        ),
        (
            "overdrive",
            ZndProblem {
                overdrive: 0.9,
                ..standard()
            },
        ),
        (
            "p0",
            ZndProblem {
                p0: f64::NAN,
                ..standard()
            },
        ),
    ] {
        match ZndSolution::new(problem) {
            Err(ZndError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Half order (a finite zone) with activation: x(λ) against an independent
/// composite Simpson rule in u = sqrt(1 − λ), where the integrand is smooth.
#[test]
fn half_order_zone_matches_an_independent_quadrature() {
    let problem = ZndProblem {
        order: 0.5,
        ..standard()
    };
    let solution = ZndSolution::new(problem).unwrap();
    let x_of = |lambda: f64| {
        // x = ∫ Dτ / (k sqrt(1 − λ) e^(−E_a ρ/p)) dλ, dλ = −2u du
        let f = |u: f64| {
            let s = solution.state_at(1.0 - u * u);
            let tau = problem.rho0 / s.rho;
            2.0 * solution.speed() * tau / (problem.k * (-problem.activation * s.rho / s.p).exp())
        };
        let (a, b, n) = ((1.0 - lambda).sqrt(), 1.0, 20_000);
        let h = (b - a) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h))
            .sum();
        h / 3.0 * (f(a) + inner + f(b))
    };
    for lambda in [0.3, 0.5, 0.99, 1.0] {
        let (x, independent) = (solution.position_of(lambda), x_of(lambda));
        assert!(
            relative(x, independent) < 1e-9,
            "λ = {lambda}: {x} vs {independent}"
        );
    }
    let summary = solution.summary();
    assert!(relative(summary.reaction_length.unwrap(), x_of(1.0)) < 1e-9);
    assert!(relative(summary.half_reaction_length, x_of(0.5)) < 1e-9);
}

#[test]
fn the_command_line_prints_the_summary_and_the_profile() {
    let run = |extra: &[&str]| {
        let output = std::process::Command::new(env!("CARGO_BIN_EXE_study"))
            .args([
                "exact", "znd", "--gamma", "1.2", "--q", "50", "--rho0", "1", "--p0", "1",
            ])
            .args(["--k", "1", "--order", "0.5", "--activation", "20"])
            .args(extra)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        String::from_utf8(output.stdout).unwrap()
    };
    let summary: serde_json::Value = serde_json::from_str(&run(&["--summary"])).unwrap();
    assert!((summary["d_cj"].as_f64().unwrap() - 6.809474).abs() < 1e-6);
    assert!(summary["reaction_length"].as_f64().unwrap() > 0.0);
    let csv = run(&["--points", "11"]);
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "x,lambda,rho,u,p");
    assert_eq!(rows.len(), 12);
    // an unphysical value is a clear error naming it, not a panic
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_study"))
        .args([
            "exact", "znd", "--gamma", "1.2", "--q", "50", "--rho0", "1", "--p0", "1",
        ])
        .args([
            "--k",
            "1",
            "--order",
            "1",
            "--activation",
            "20",
            "--overdrive",
            "0.5",
        ])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(
        stderr.contains("overdrive must be at least 1 (got 0.5)"),
        "{stderr}"
    );
}
