//! `density = "number"`: sums weighted by one rather than by mass
//! (ρ_i = m_i Σ_j W_ij, Hu & Adams 2006). Across a contact whose masses
//! differ 1000-fold each side reads its own density, and the pressure
//! terms in volumes keep energy and momentum as the mass form does.

use crate::common;

use blastsph::density::DensityEstimate;
use blastsph::scene::Scene;
use blastsph::simulation;

/// A gas at rest and uniform pressure, ρ = 1000 on [0, 0.5] and 1 on
/// [0.5, 1], 200 particles each side (equal spacing: masses 1000 : 1),
/// between walls, to t = 0.05, with the density estimate `density`.
fn contact_at_rest(density: DensityEstimate) -> Scene {
    let mut scene = common::uniform_line("planar", "wall", (200, 0.05), "count = 200");
    let mut light = scene.regions[0].clone();
    (light.lower, scene.regions[0].upper) = (vec![0.5], vec![0.5]);
    scene.regions[0].rho = 1000.0;
    scene.regions.push(light);
    scene.particles.count = 400;
    scene.density = density;
    scene
}

/// The largest |ρ/ρ_side − 1| and |v| of the particles at the end.
fn disturbance(scene: &Scene) -> (f64, f64) {
    let outcome = simulation::run(scene, &mut |_, _| {}).expect("the run ends");
    let end = outcome.snapshots.last().unwrap();
    let rho = (0..end.len())
        .map(|i| {
            let side = if end.x[0][i] < 0.5 { 1000.0 } else { 1.0 };
            (end.rho[i] / side - 1.0).abs()
        })
        .fold(0.0, f64::max);
    let v = end.v[0].iter().fold(0.0, |acc: f64, v| acc.max(v.abs()));
    (rho, v)
}

#[test]
fn a_heavy_contact_at_rest_stays_at_rest_with_number_densities() {
    // measured: the number form keeps ρ to 2e-14 and |v| to 2e-14; the
    // mass form reads the light side's first particles 88 % too dense,
    // and the pressure jump this makes drives |v| = 0.046
    let (rho, v) = disturbance(&contact_at_rest(DensityEstimate::Number));
    assert!(
        rho < 1e-10 && v < 1e-10,
        "number: |ρ − ρ_side| {rho}, |v| {v}"
    );
    let (rho, v) = disturbance(&contact_at_rest(DensityEstimate::Mass));
    assert!(rho > 0.5 && v > 1e-2, "mass: |ρ − ρ_side| {rho}, |v| {v}");
}

#[test]
fn number_densities_keep_energy_and_momentum_across_products_and_air() {
    // the hard case's JWL products at 21 GPa beside air at 1e5 Pa, masses
    // 1330 : 1. Measured at 300 particles: energy 8.1e-6 (the mass form
    // 2.7e-6), momentum 1.8e-15, L1(ρ) 7.42 and L1(p) 7.25e7 against the
    // exact solution (the mass form 6.87 and 6.65e7)
    // (the shipped 1 500, refined down as a sweep does)
    let mut scene = common::scene("hard/products_air.toml", 1500);
    scene.set_particle_count(300);
    scene.density = DensityEstimate::Number;
    let outcome = simulation::run(&scene, &mut |_, _| {}).expect("the run ends");
    let summary = &outcome.summary;
    assert!(
        summary.energy_error < 2e-5,
        "energy {}",
        summary.energy_error
    );
    assert!(
        summary.momentum_error < 1e-13,
        "momentum {}",
        summary.momentum_error
    );
    let l1 = summary
        .l1
        .as_ref()
        .expect("measured against the Riemann solution");
    assert!(
        l1.rho < 8.0 && l1.p < 8e7,
        "L1(ρ) {}, L1(p) {}",
        l1.rho,
        l1.p
    );
}
