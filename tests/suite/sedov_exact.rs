//! The Sedov–Taylor similarity solution against published values, energy
//! conservation and the γ at which the closed-form solution is degenerate.

use blastsph::exact::sedov::{Geometry, SedovError, SedovSolution};
use std::f64::consts::PI;

const GEOMETRIES: [Geometry; 3] = [Geometry::Planar, Geometry::Cylindrical, Geometry::Spherical];

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// `σ_j`: a planar blast counts one half space (the Kamm & Timmes
/// convention, see the module docs).
fn measure(geometry: Geometry) -> f64 {
    match geometry {
        Geometry::Planar => 1.0,
        Geometry::Cylindrical => 2.0 * PI,
        Geometry::Spherical => 4.0 * PI,
    }
}

/// ∫₀^R q(r) σ r^(j−1) dr by 5-point Gauss–Legendre on `panels` panels.
fn integrate(sol: &SedovSolution, t: f64, panels: usize, integrand: impl Fn(f64) -> f64) -> f64 {
    let j = sol.geometry().exponent() as i32;
    const NODES: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const WEIGHTS: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let radius = sol.shock_radius(t);
    // r = R u² grades the panels towards the centre, where the density may
    // go like a small power of r (ρ ∝ r^(j/(γ−1))).
    let h = 1.0 / panels as f64;
    let mut sum = 0.0;
    for k in 0..panels {
        let mid = (k as f64 + 0.5) * h;
        for (x, w) in NODES.iter().zip(WEIGHTS) {
            let u = mid + 0.5 * h * x;
            let r = radius * u * u;
            sum += w * integrand(r) * r.powi(j - 1) * 2.0 * radius * u;
        }
    }
    0.5 * h * sum * measure(sol.geometry())
}

/// E = ∫₀^R (½ρv² + p/(γ−1)) σ r^(j−1) dr through `state` only.
fn energy_by_quadrature(sol: &SedovSolution, t: f64, panels: usize) -> f64 {
    let gamma = sol.gamma();
    integrate(sol, t, panels, |r| {
        let (rho, v, p) = sol.state(r, t);
        0.5 * rho * v * v + p / (gamma - 1.0)
    })
}

#[test]
fn kamm_timmes_spherical_standard_case() {
    // Kamm & Timmes (2007), LA-UR-07-2849, Tables 4 and 5: γ = 1.4,
    // E = 0.851072, ρ₀ = 1, t = 1.
    let sol = SedovSolution::new(1.4, Geometry::Spherical, 0.851072, 1.0).unwrap();
    assert!(
        (sol.shock_radius(1.0) - 1.0).abs() < 1e-5,
        "{}",
        sol.shock_radius(1.0)
    );
    assert!(rel(sol.alpha(), 0.851060) < 2e-5, "alpha {}", sol.alpha());
    let (rho, v, p) = sol.post_shock(1.0);
    assert!(rel(rho, 6.0) < 1e-12, "rho2 {rho}");
    assert!(rel(v, 1.0 / 3.0) < 2e-6, "v2 {v}");
    assert!(rel(p, 0.133333) < 3e-6, "p2 {p}");
    // specific internal energy e₂ = 5.55559e-2 (Table 5)
    assert!(rel(p / (0.4 * rho), 5.55559e-2) < 1e-5);
    // the profile meets the post-shock state at the shock, the ambient gas
    // lies beyond it
    let radius = sol.shock_radius(1.0);
    let inside = sol.state(radius * (1.0 - 1e-12), 1.0);
    assert!(rel(inside.0, rho) < 1e-9 && rel(inside.1, v) < 1e-9 && rel(inside.2, p) < 1e-9);
    assert_eq!(sol.state(radius, 1.0), (rho, v, p));
    assert_eq!(sol.state(radius * (1.0 + 1e-12), 1.0), (1.0, 0.0, 0.0));
    assert_eq!(sol.state(2.0, 1.0), (1.0, 0.0, 0.0));
}

#[test]
fn kamm_timmes_cylindrical_and_planar_standard_cases() {
    // Kamm & Timmes (2007), Tables 4 and 5 (γ = 1.4, ρ₀ = 1, t = 1): their
    // energies put the shock at 0.75 (cylindrical) and 0.5 (planar), not 1,
    // so that all three cases fit one plot (also ExactPack's documentation).
    //   j  E          α (Table 4)  r₂    u₂          p₂
    let cases = [
        (
            Geometry::Cylindrical,
            0.311357,
            0.984041,
            0.75,
            0.3125,
            1.17188e-1,
        ),
        (
            Geometry::Planar,
            0.0673185,
            0.538548,
            0.5,
            0.277778,
            9.25926e-2,
        ),
    ];
    for (geometry, energy, alpha, r2, u2, p2) in cases {
        let sol = SedovSolution::new(1.4, geometry, energy, 1.0).unwrap();
        let radius = sol.shock_radius(1.0);
        let (rho, v, p) = sol.post_shock(1.0);
        eprintln!(
            "{geometry:?}: alpha {:.7} R {radius:.7} v2 {v:.7} p2 {p:.7}",
            sol.alpha()
        );
        assert!(rel(rho, 6.0) < 1e-12);
        // Our α is 3.5e-5 (cylindrical) and 3.6e-4 (planar) above Table 4:
        // the kinetic parts of the energy integral agree to 1e-6, the
        // thermal ones (Kamm & Timmes' J₂, whose integrand is singular at the
        // end of their V range) do not; see the module docs. The shock radius
        // moves by a third (planar) or a quarter of that.
        let tolerance = match geometry {
            Geometry::Planar => 4e-4,
            _ => 5e-5,
        };
        assert!(
            rel(sol.alpha(), alpha) < tolerance,
            "{geometry:?} alpha {}",
            sol.alpha()
        );
        let r_tolerance = match geometry {
            Geometry::Planar => 1.5e-4,
            _ => 1e-5,
        };
        assert!(rel(radius, r2) < r_tolerance, "{geometry:?} R {radius}");
        assert!(rel(v, u2) < 2.0 * r_tolerance, "{geometry:?} v2 {v}");
        assert!(rel(p, p2) < 3.0 * r_tolerance, "{geometry:?} p2 {p}");
        // the strong-shock relations themselves, exactly
        let j = geometry.exponent() as f64;
        let speed = 2.0 / (j + 2.0) * radius;
        assert!(rel(v, 2.0 / 2.4 * speed) < 1e-14);
        assert!(rel(p, 2.0 / 2.4 * speed * speed) < 1e-14);
    }
}

#[test]
fn alpha_is_consistent_with_the_shock_radius() {
    for geometry in GEOMETRIES {
        let sol = SedovSolution::new(5.0 / 3.0, geometry, 2.7, 0.3).unwrap();
        let j = geometry.exponent() as i32;
        for t in [0.01, 0.5, 3.0] {
            let r = sol.shock_radius(t);
            assert!(rel(sol.alpha() * 0.3 * r.powi(j + 2) / (t * t), 2.7) < 1e-13);
        }
        assert_eq!(sol.shock_radius(0.0), 0.0);
        assert_eq!(sol.state(0.3, 0.0), (0.3, 0.0, 0.0));
    }
}

/// Kamm (2000), LA-UR-00-6055, Tables 1–3: the γ = 1.4 profiles (Kamm's
/// computed columns) as transcribed in the unit tests of LANL's ExactPack
/// (`exactpack/tests/test_sedov_kamm.py`). Rows are (λ = r/r₂, f = v/v₂,
/// g = ρ/ρ₂, h = p/p₂): Sedov's and Kamm's `f` is the velocity ratio.
const KAMM_PLANAR: [[f64; 4]; 18] = [
    [0.9797, 0.9699, 0.8620, 0.9159],
    [0.9420, 0.9157, 0.6662, 0.7917],
    [0.9013, 0.8598, 0.5159, 0.6922],
    [0.8565, 0.8017, 0.3981, 0.6119],
    [0.8050, 0.7390, 0.3020, 0.5458],
    [0.7419, 0.6677, 0.2201, 0.4905],
    [0.7029, 0.6263, 0.1823, 0.4661],
    [0.6553, 0.5780, 0.1453, 0.4437],
    [0.5925, 0.5173, 0.1075, 0.4230],
    [0.5396, 0.4682, 0.0826, 0.4112],
    [0.4912, 0.4244, 0.0641, 0.4037],
    [0.4589, 0.3957, 0.0535, 0.4001],
    [0.4161, 0.3580, 0.0415, 0.3964],
    [0.3480, 0.2988, 0.0263, 0.3929],
    [0.2810, 0.2410, 0.0153, 0.3911],
    [0.2320, 0.1989, 0.0095, 0.3905],
    [0.1680, 0.1440, 0.0042, 0.3901],
    [0.1040, 0.0891, 0.0013, 0.3900],
];

const KAMM_CYLINDRICAL: [[f64; 4]; 23] = [
    [0.9998, 0.9996, 0.9972, 0.9984],
    [0.9802, 0.9645, 0.7651, 0.8658],
    [0.9644, 0.9374, 0.6281, 0.7829],
    [0.9476, 0.9097, 0.5161, 0.7122],
    [0.9295, 0.8812, 0.4233, 0.6513],
    [0.9096, 0.8514, 0.3450, 0.5982],
    [0.8725, 0.7999, 0.2427, 0.5266],
    [0.8442, 0.7638, 0.1892, 0.4884],
    [0.8094, 0.7226, 0.1415, 0.4545],
    [0.7629, 0.6720, 0.0974, 0.4241],
    [0.7242, 0.6327, 0.0718, 0.4074],
    [0.6894, 0.5990, 0.0545, 0.3969],
    [0.6390, 0.5521, 0.0362, 0.3867],
    [0.5745, 0.4943, 0.0208, 0.3794],
    [0.5180, 0.4448, 0.0123, 0.3760],
    [0.4748, 0.4074, 0.0079, 0.3746],
    [0.4222, 0.3620, 0.0044, 0.3737],
    [0.3654, 0.3133, 0.0021, 0.3732],
    [0.3000, 0.2572, 0.0008, 0.3730],
    [0.2500, 0.2143, 0.0003, 0.3729],
    [0.2000, 0.1714, 0.0001, 0.3729],
    [0.1500, 0.1286, 0.0000, 0.3729],
    [0.1000, 0.0857, 0.0000, 0.3729],
];

const KAMM_SPHERICAL: [[f64; 4]; 16] = [
    [0.9913, 0.9814, 0.8388, 0.9116],
    [0.9773, 0.9529, 0.6454, 0.7992],
    [0.9622, 0.9238, 0.4984, 0.7082],
    [0.9342, 0.8745, 0.3248, 0.5929],
    [0.9080, 0.8335, 0.2275, 0.5238],
    [0.8747, 0.7872, 0.1508, 0.4674],
    [0.8359, 0.7398, 0.0968, 0.4273],
    [0.7950, 0.6952, 0.0620, 0.4021],
    [0.7493, 0.6497, 0.0379, 0.3857],
    [0.6788, 0.5844, 0.0174, 0.3732],
    [0.5794, 0.4971, 0.0052, 0.3672],
    [0.4560, 0.3909, 0.0009, 0.3656],
    [0.3600, 0.3086, 0.0001, 0.3655],
    [0.2960, 0.2537, 0.0000, 0.3655],
    [0.2000, 0.1714, 0.0000, 0.3655],
    [0.1040, 0.0891, 0.0000, 0.3655],
];

#[test]
fn profiles_match_kamm_2000_tables() {
    let tables: [(Geometry, &[[f64; 4]]); 3] = [
        (Geometry::Planar, &KAMM_PLANAR),
        (Geometry::Cylindrical, &KAMM_CYLINDRICAL),
        (Geometry::Spherical, &KAMM_SPHERICAL),
    ];
    for (geometry, table) in tables {
        let sol = SedovSolution::new(1.4, geometry, 1.0, 1.0).unwrap();
        let mut worst = 0.0_f64;
        for &[lambda, f, g, h] in table {
            let (density, velocity, pressure) = sol.profile(lambda);
            for (name, got, want) in [("f", velocity, f), ("g", density, g), ("h", pressure, h)] {
                // four published decimals, rounded
                let err = (got - want).abs();
                worst = worst.max(err);
                assert!(
                    err <= 1e-4,
                    "{geometry:?} λ = {lambda}: {name} = {got:.6}, Kamm {want}"
                );
            }
        }
        eprintln!("{geometry:?}: worst deviation from Kamm (2000) {worst:.2e}");
    }
}

#[test]
fn profiles_are_normalised_at_the_shock() {
    for geometry in GEOMETRIES {
        for gamma in [1.1, 1.4, 2.0, 7.0, 8.0] {
            let sol = SedovSolution::new(gamma, geometry, 1.0, 1.0).unwrap();
            assert_eq!(sol.profile(1.0), (1.0, 1.0, 1.0));
            let (f, g, h) = sol.profile(1.5);
            assert!(rel(f, (gamma - 1.0) / (gamma + 1.0)) < 1e-15 && g == 0.0 && h == 0.0);
            // mirror symmetry
            assert_eq!(sol.profile(-0.3), sol.profile(0.3));
            assert_eq!(sol.state(-0.2, 0.7), sol.state(0.2, 0.7));
        }
    }
}

#[test]
fn central_pressure_and_velocity_follow_the_known_asymptotics() {
    // v ∝ r near the centre, v = 2r/((j+2)γt) in physical units; for γ = 1.4
    // the central pressure is 0.3900 p₂ (planar), 0.3729 p₂ (cylindrical)
    // and 0.3655 p₂ (spherical) (Kamm 2000, last rows of Tables 1–3).
    let centre = [0.3900, 0.3729, 0.3655];
    for (geometry, h0) in GEOMETRIES.into_iter().zip(centre) {
        let sol = SedovSolution::new(1.4, geometry, 1.0, 1.0).unwrap();
        let (rho, v, p) = sol.state(1e-4 * sol.shock_radius(2.0), 2.0);
        let r = 1e-4 * sol.shock_radius(2.0);
        let j = geometry.exponent() as f64;
        assert!(
            rel(v, 2.0 * r / ((j + 2.0) * 1.4 * 2.0)) < 1e-9,
            "{geometry:?} v {v}"
        );
        assert!((0.0..1e-8).contains(&rho));
        let (_, _, p2) = sol.post_shock(2.0);
        assert!((p / p2 - h0).abs() < 1e-4, "{geometry:?} h(0) {}", p / p2);
        let (f0, g0, hc) = sol.profile(0.0);
        assert_eq!((f0, g0), (0.0, 0.0));
        assert!((hc - h0).abs() < 1e-4);
    }
}

#[test]
fn energy_integral_returns_the_blast_energy() {
    // The usual, the unusual and the γ at which Kamm & Timmes' closed form
    // needs special cases: γ = 2 (their denom3 = 0 for a uniform medium),
    // γ = 7 spherical (the singular case) and γ > 7 spherical (vacuum core).
    let mut cases = Vec::new();
    for geometry in GEOMETRIES {
        for gamma in [1.1, 1.4, 5.0 / 3.0, 2.0, 3.0] {
            cases.push((gamma, geometry));
        }
    }
    cases.extend([
        (7.0, Geometry::Spherical),
        (6.9, Geometry::Spherical),
        (7.1, Geometry::Spherical),
        (8.0, Geometry::Spherical),
        (20.0, Geometry::Spherical),
        (7.0, Geometry::Cylindrical),
        (7.0, Geometry::Planar),
    ]);
    for (gamma, geometry) in cases {
        let (energy, rho0, t) = (2.5, 0.8, 0.37);
        let sol = SedovSolution::new(gamma, geometry, energy, rho0).unwrap();
        let e = energy_by_quadrature(&sol, t, 20_000);
        eprintln!(
            "γ = {gamma:.4} {geometry:?}: α = {:.7}, E by quadrature off by {:.1e}",
            sol.alpha(),
            rel(e, energy)
        );
        assert!(rel(e, energy) < 1e-6, "γ = {gamma} {geometry:?}: E = {e}");
    }
}

#[test]
fn swept_up_mass_is_inside_the_shock() {
    // ∫₀^R ρ σ r^(j−1) dr = ρ₀ σ R^j / j: an independent check of the
    // profiles (the integration never uses mass conservation globally).
    for geometry in GEOMETRIES {
        for gamma in [1.1, 1.4, 2.0, 7.0, 8.0] {
            let sol = SedovSolution::new(gamma, geometry, 1.0, 1.3).unwrap();
            let t = 0.8;
            let radius = sol.shock_radius(t);
            let j = geometry.exponent() as i32;
            let mass = integrate(&sol, t, 10_000, |r| sol.state(r, t).0);
            let swept = 1.3 * measure(geometry) * radius.powi(j) / j as f64;
            assert!(
                rel(mass, swept) < 1e-6,
                "γ = {gamma} {geometry:?}: {mass} vs {swept}"
            );
        }
    }
}

#[test]
fn energy_is_conserved_in_time() {
    let sol = SedovSolution::new(1.4, Geometry::Cylindrical, 1.0, 1.0).unwrap();
    for t in [1e-3, 0.1, 10.0] {
        assert!(rel(energy_by_quadrature(&sol, t, 4_000), 1.0) < 1e-6);
    }
}

#[test]
fn solution_is_self_similar() {
    let sol = SedovSolution::new(5.0 / 3.0, Geometry::Spherical, 1.0, 1.0).unwrap();
    for xi in [0.1, 0.5, 0.9, 0.999] {
        let mut first = None;
        for t in [0.2, 1.0, 5.0] {
            let (rho, v, p) = sol.state(xi * sol.shock_radius(t), t);
            let (rho2, v2, p2) = sol.post_shock(t);
            let scaled = (rho / rho2, v / v2, p / p2);
            let reference = *first.get_or_insert(scaled);
            assert!(rel(scaled.0, reference.0) < 1e-12);
            assert!(rel(scaled.1, reference.1) < 1e-12);
            assert!(rel(scaled.2, reference.2) < 1e-12);
            assert!(rel(scaled.0, sol.profile(xi).0) < 1e-12);
        }
    }
}

#[test]
fn spherical_gamma_7_is_the_singular_power_law() {
    // Kamm & Timmes' singular case: V is constant, ρ/ρ₂ = λ, v/v₂ = λ and
    // p/p₂ = λ³, and α = 4π (2/5)² ∫₀¹ ξ⁵/12 dξ = 2π/225.
    let sol = SedovSolution::new(7.0, Geometry::Spherical, 1.0, 1.0).unwrap();
    assert!(
        rel(sol.alpha(), 2.0 * PI / 225.0) < 1e-10,
        "alpha {}",
        sol.alpha()
    );
    for xi in [1e-6, 0.01, 0.2, 0.5, 0.77, 0.99] {
        let (f, g, h) = sol.profile(xi);
        assert!(rel(f, xi) < 1e-9 && rel(g, xi) < 1e-9 && rel(h, xi.powi(3)) < 1e-9);
    }
}

#[test]
fn alpha_is_continuous_across_degenerate_gamma() {
    // where a closed form switches formulas, the integrated α must not jump
    for (gamma, geometry) in [
        (2.0, Geometry::Planar),
        (2.0, Geometry::Cylindrical),
        (2.0, Geometry::Spherical),
        (7.0, Geometry::Spherical),
    ] {
        let alpha = |g: f64| SedovSolution::new(g, geometry, 1.0, 1.0).unwrap().alpha();
        let d = 1e-3;
        let (below, at, above) = (alpha(gamma - d), alpha(gamma), alpha(gamma + d));
        let curvature = (below - 2.0 * at + above) / at;
        assert!(
            curvature.abs() < 1e-5,
            "γ = {gamma} {geometry:?}: {below} {at} {above}"
        );
    }
}

#[test]
fn states_are_finite_for_unusual_gamma() {
    for geometry in GEOMETRIES {
        for gamma in [
            1.01,
            1.1,
            1.4,
            5.0 / 3.0,
            2.0,
            3.0,
            6.999,
            7.0,
            7.001,
            8.0,
            50.0,
        ] {
            let sol = SedovSolution::new(gamma, geometry, 1.0, 1.0).unwrap();
            assert!(sol.alpha().is_finite() && sol.alpha() > 0.0);
            let radius = sol.shock_radius(1.0);
            for k in 0..=2000 {
                let r = radius * k as f64 / 1000.0;
                let (rho, v, p) = sol.state(r, 1.0);
                assert!(
                    rho.is_finite() && v.is_finite() && p.is_finite(),
                    "γ = {gamma} {geometry:?} r = {r}: {rho} {v} {p}"
                );
                assert!(rho >= 0.0 && v >= 0.0 && p >= 0.0);
            }
        }
    }
}

#[test]
fn spherical_gamma_above_7_has_an_evacuated_core() {
    let sol = SedovSolution::new(8.0, Geometry::Spherical, 1.0, 1.0).unwrap();
    // the gas ends at a contact inside which there is vacuum
    let (f, g, h) = sol.profile(0.05);
    assert_eq!((f, g, h), (0.0, 0.0, 0.0));
    let (mut lo, mut hi) = (0.05, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if sol.profile(mid).0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let edge = hi;
    assert!(edge > 0.1 && edge < 0.9, "edge {edge}");
    // at the edge the gas moves with it, U = ξ, so v/v₂ = ξ (γ+1)/2, and
    // density and pressure fall to zero
    let (f, g, h) = sol.profile(edge * (1.0 + 1e-9));
    assert!(rel(g, edge * 4.5) < 1e-6, "{g}");
    let (f_further, _, h_further) = sol.profile(edge * (1.0 + 1e-6));
    let (f_far, _, _) = sol.profile(edge * 1.01);
    assert!(
        f < f_further && f_further < f_far && f_far < 1.0,
        "{f} {f_further} {f_far}"
    );
    assert!(h < 1e-9 && h < h_further, "{h}");
}

#[test]
fn bad_input_is_rejected() {
    let new = |gamma, energy, rho0| SedovSolution::new(gamma, Geometry::Spherical, energy, rho0);
    for gamma in [1.0, 0.5, -2.0, f64::NAN, f64::INFINITY] {
        let err = new(gamma, 1.0, 1.0).unwrap_err();
        assert!(matches!(err, SedovError::InvalidGamma { .. }), "{err:?}");
        assert!(err.to_string().contains(&gamma.to_string()), "{err}");
    }
    for energy in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = new(1.4, energy, 1.0).unwrap_err();
        assert!(matches!(err, SedovError::InvalidEnergy { .. }), "{err:?}");
        assert!(err.to_string().contains(&energy.to_string()), "{err}");
    }
    for rho0 in [0.0, -3.0, f64::NAN, f64::NEG_INFINITY] {
        let err = new(1.4, 1.0, rho0).unwrap_err();
        assert!(matches!(err, SedovError::InvalidDensity { .. }), "{err:?}");
        assert!(err.to_string().contains(&rho0.to_string()), "{err}");
    }
    assert_eq!(
        new(1.0, 1.0, 1.0).unwrap_err(),
        SedovError::InvalidGamma { value: 1.0 }
    );
}

#[test]
fn geometry_helpers() {
    for (dim, geometry) in (1..=3).zip(GEOMETRIES) {
        assert_eq!(Geometry::from_dim(dim), Some(geometry));
        assert_eq!(geometry.exponent(), dim);
    }
    assert_eq!(Geometry::from_dim(0), None);
    assert_eq!(Geometry::from_dim(4), None);
    assert_eq!(
        serde_json::to_string(&Geometry::Cylindrical).unwrap(),
        "\"cylindrical\""
    );
    let parsed: Geometry = serde_json::from_str("\"spherical\"").unwrap();
    assert_eq!(parsed, Geometry::Spherical);
    let sol = SedovSolution::new(1.4, Geometry::Planar, 2.0, 3.0).unwrap();
    assert_eq!(
        (sol.gamma(), sol.geometry(), sol.energy(), sol.rho0()),
        (1.4, Geometry::Planar, 2.0, 3.0)
    );
}
