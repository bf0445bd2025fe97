//! The JWL equation of state: its sound speed against finite differences of
//! its pressure, the inverse for the energy, and the ideal-gas limit A = B = 0.

use blastsph::materials::{IdealGas, Jwl, MaterialState};

/// 0.2 ρ₀ … 2.5 ρ₀ and 1e5 … 1e7 J/kg, geometrically spaced.
fn grid(jwl: &Jwl) -> Vec<(f64, f64)> {
    let geometric =
        |lo: f64, hi: f64, n: usize, k: usize| lo * (hi / lo).powf(k as f64 / (n - 1) as f64);
    let mut points = Vec::new();
    for i in 0..24 {
        for j in 0..16 {
            points.push((
                geometric(0.2, 2.5, 24, i) * jwl.rho0,
                geometric(1e5, 1e7, 16, j),
            ));
        }
    }
    points
}

#[test]
fn sound_speed_matches_finite_differences_of_pressure() {
    let jwl = Jwl::TNT;
    let mut worst: f64 = 0.0;
    for (rho, e) in grid(&jwl) {
        let (h_rho, h_e) = (1e-5 * rho, 1e-4 * e);
        let dp_drho = (jwl.pressure(rho + h_rho, e) - jwl.pressure(rho - h_rho, e)) / (2.0 * h_rho);
        let dp_de = (jwl.pressure(rho, e + h_e) - jwl.pressure(rho, e - h_e)) / (2.0 * h_e);
        let p = jwl.pressure(rho, e);
        let expected = dp_drho + p / (rho * rho) * dp_de;
        let c2 = jwl.sound_speed_squared(rho, e);
        // Relative to the size of the terms, in case they nearly cancel.
        let scale = dp_drho.abs() + (p / (rho * rho) * dp_de).abs();
        let error = (c2 - expected).abs() / scale;
        worst = worst.max(error);
        assert!(
            error < 1e-6,
            "rho = {rho}, e = {e}: c² = {c2}, finite differences give {expected}"
        );
        assert!(c2 > 0.0, "rho = {rho}, e = {e}: c² = {c2}");
    }
    eprintln!("worst relative c² error against finite differences: {worst:.2e}");
}

#[test]
fn energy_for_pressure_inverts_pressure() {
    let jwl = Jwl::TNT;
    for (rho, e) in grid(&jwl) {
        let p = jwl.pressure(rho, e);
        let back = jwl.energy_for_pressure(rho, p);
        // The cold part can dwarf ωρe, so measure against the pressure scale.
        let cold = jwl.pressure(rho, 0.0);
        let tolerance = 1e-13 * (cold.abs() + p.abs()) / (jwl.omega * rho);
        assert!(
            (back - e).abs() <= tolerance.max(1e-12 * e),
            "rho = {rho}: e = {e} -> p = {p} -> e = {back}"
        );
        let again = jwl.pressure(rho, back);
        assert!(
            (again - p).abs() <= 1e-12 * (cold.abs() + p.abs()),
            "p = {p} vs {again}"
        );
    }
}

#[test]
fn energy_increases_pressure_at_rate_omega_rho() {
    let jwl = Jwl::TNT;
    for (rho, e) in grid(&jwl) {
        let slope = (jwl.pressure(rho, 2.0 * e) - jwl.pressure(rho, e)) / e;
        let scale = jwl.pressure(rho, 2.0 * e).abs() / e;
        assert!(
            (slope - jwl.omega * rho).abs() <= 1e-12 * scale,
            "rho = {rho}, e = {e}"
        );
    }
}

#[test]
fn without_exponential_terms_jwl_is_an_ideal_gas_with_gamma_one_plus_omega() {
    for omega in [0.3, 0.4, 2.0 / 3.0] {
        let jwl = Jwl {
            a: 0.0,
            b: 0.0,
            omega,
            ..Jwl::TNT
        };
        let gamma = 1.0 + omega;
        let ideal = IdealGas { gamma, cv: None };
        for (rho, e) in grid(&jwl) {
            let p = jwl.pressure(rho, e);
            assert!((p - omega * rho * e).abs() <= 1e-14 * p, "p = {p}");
            let c2 = jwl.sound_speed_squared(rho, e);
            let expected = gamma * p / rho;
            assert!(
                (c2 - expected).abs() <= 1e-14 * expected,
                "c² = {c2} vs {expected}"
            );
            let back = jwl.energy_for_pressure(rho, p);
            assert!((back - e).abs() <= 1e-14 * e);

            let state = MaterialState::new(rho, e);
            let (as_jwl, as_ideal) = (jwl.evaluate(&state), ideal.evaluate(&state));
            assert!((as_jwl.p - as_ideal.p).abs() <= 1e-14 * as_ideal.p);
            assert!((as_jwl.c - as_ideal.c).abs() <= 1e-14 * as_ideal.c);
            let e_ideal = ideal.energy_for_pressure(rho, p);
            assert!((jwl.energy_for_pressure(rho, p) - e_ideal).abs() <= 1e-14 * e);
        }
    }
}

#[test]
fn tnt_constants_are_the_papers_table_1() {
    let tnt = Jwl::TNT;
    assert_eq!(
        (tnt.a, tnt.b, tnt.r1, tnt.r2, tnt.omega, tnt.rho0),
        (3.7e11, 3.2e9, 4.15, 0.95, 0.3, 1630.0)
    );
}
