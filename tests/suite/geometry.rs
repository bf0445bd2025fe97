//! SPH on a radius (`geometry = "cylindrical" | "spherical"`): the smoothed
//! measure against the kernel sum it stands for, a uniform gas that reads
//! its own density up to the centre and stays at rest there, shells'
//! masses, and the blast's energy conserved through the hoop terms.

use crate::common;

use blastsph::geometry::Geometry;
use blastsph::kernel::{Kernel, KernelKind, SUPPORT};
use blastsph::scene::Scene;
use blastsph::simulation;
use blastsph::solver::curvilinear::LineMeasure;

/// A uniform gas (ρ = 1, p = 1, at rest) on a radius [0, 1] of `count`
/// shells, an open outer end, run to `end_time`.
fn uniform_radius(geometry: &str, count: usize, end_time: f64) -> Scene {
    common::uniform_line(geometry, "open", (count, end_time), "")
}

#[test]
fn the_smoothed_measure_is_the_kernel_sum_of_the_shells_measure() {
    // ĝ(r, h) = ∫ g(|s|) W(r − s, h) ds, summed here on a fine lattice,
    // plus, for a sphere, a shell's own spread: the mass of a cell of width
    // d = h/η is 4π (r² + d²/12) d
    let kernel = Kernel::<1>::new(KernelKind::Cubic);
    let (h, eta) = (0.1, 1.2);
    for geometry in [Geometry::Cylindrical, Geometry::Spherical] {
        let line = LineMeasure::new(geometry, &kernel, eta);
        let spread = match geometry {
            Geometry::Spherical => 4.0 * std::f64::consts::PI * h * h / (12.0 * eta * eta),
            _ => 0.0,
        };
        for r in [0.0, 0.013, 0.05, 0.12, 0.19, 0.35] {
            let ds = 1e-5;
            let count = (2.0 * SUPPORT * h / ds) as i64;
            let (mut sum, mut slope) = (0.0, 0.0);
            for k in 0..=count {
                let s = r - SUPPORT * h + k as f64 * ds;
                let measure = geometry.measure() * s.abs().powi(geometry.exponent() as i32 - 1);
                sum += measure * kernel.value((r - s).abs(), h) * ds;
                // ∂ĝ/∂r = ∫ g(|s|) ∂W(r − s)/∂r ds
                let direction = if r > s { 1.0 } else { -1.0 };
                slope += measure * kernel.derivative((r - s).abs(), h) * direction * ds;
            }
            let sum = sum + spread;
            let (value, derivative) = (line.at(r, h).value, line.at(r, h).slope);
            let scale = geometry.measure() * h.max(r).powi(geometry.exponent() as i32 - 1);
            assert!(
                (value - sum).abs() < 1e-6 * scale,
                "{geometry:?} at r = {r}: ĝ {value} against the sum {sum}"
            );
            assert!(
                (derivative - slope).abs() < 1e-4 * scale / h,
                "{geometry:?} at r = {r}: ∂ĝ/∂r {derivative} against the sum {slope}"
            );
        }
    }
    // beyond the support the cylinder's is its measure itself
    let measure = LineMeasure::new(Geometry::Cylindrical, &kernel, eta).at(0.5, h);
    let (value, derivative) = (measure.value, measure.slope);
    let circle = 2.0 * std::f64::consts::PI;
    assert!((value - circle * 0.5).abs() < 1e-12 && (derivative - circle).abs() < 1e-12);
}

/// The largest |ρ − 1| and |v| over the shells from the `skip`-th on
/// within r < 0.5 (which an open outer end at r = 1 leaves alone until
/// t = 0.4 at the sound speed c ≈ 1.18), and |ρ − 1| of the innermost.
fn disturbance(snapshot: &blastsph::snapshot::Snapshot, skip: usize) -> (f64, f64, f64) {
    let inner = (skip..snapshot.len()).filter(|&i| snapshot.x[0][i] < 0.5);
    let rho = inner
        .clone()
        .map(|i| (snapshot.rho[i] - 1.0).abs())
        .fold(0.0, f64::max);
    let v = inner.map(|i| snapshot.v[0][i].abs()).fold(0.0, f64::max);
    (rho, v, (snapshot.rho[0] - 1.0).abs())
}

#[test]
fn a_uniform_gas_reads_its_density_and_stays_at_rest_but_at_the_centre() {
    // measured (200 shells): at t = 1e-3 the shells past the innermost
    // read ρ within 1.9e-3 (cylinder) and 7.1e-3 (sphere), the innermost
    // 6.3 % and 0.6 % off (the residual of its neighbours' terms, whose ĝ
    // is not their own g); by t = 0.1 the centre's start has sent a wave
    // out: shells 6 on within 4.4e-3 and 9.4e-3, |v| ≤ 6e-3, the innermost
    // 18 % and 7.6 % off; the energy to 6.4e-6 and 5.2e-6
    for (geometry, start_bound, later) in
        [("cylindrical", 2.5e-3, 6e-3), ("spherical", 1e-2, 1.2e-2)]
    {
        let start = simulation::run(&uniform_radius(geometry, 200, 1e-3), &mut |_, _| {})
            .expect("the run ends");
        let (rho, _, innermost) = disturbance(start.snapshots.last().unwrap(), 1);
        assert!(
            rho < start_bound && innermost < 0.08,
            "{geometry} at the start: {rho}, {innermost}"
        );
        let outcome = simulation::run(&uniform_radius(geometry, 200, 0.1), &mut |_, _| {})
            .expect("the run ends");
        let (rho, v, innermost) = disturbance(outcome.snapshots.last().unwrap(), 6);
        assert!(
            rho < later && v < 8e-3 && innermost < 0.25,
            "{geometry} at t = 0.1: |ρ − 1| {rho}, |v| {v}, innermost {innermost}"
        );
        assert!(
            outcome.summary.energy_error.abs() < 2e-5,
            "{geometry}: {}",
            outcome.summary.energy_error
        );
    }
}

#[test]
fn a_shell_carries_the_mass_of_its_volume() {
    for geometry in [Geometry::Cylindrical, Geometry::Spherical] {
        let name = format!("{geometry:?}").to_lowercase();
        let outcome = simulation::run(&uniform_radius(&name, 100, 1e-9), &mut |_, _| {})
            .expect("the run ends");
        let start = &outcome.snapshots[0];
        // cell-centred shells of width 1/100, every one the same mass per
        // volume (the set-up scales masses by the median's summed density)
        let width = 0.01;
        let per_volume: Vec<f64> = (0..start.len())
            .map(|i| {
                let r = start.x[0][i];
                start.m[i] / geometry.volume_between(r - 0.5 * width, r + 0.5 * width)
            })
            .collect();
        let first = per_volume[0];
        assert!(
            per_volume.iter().all(|q| (q / first - 1.0).abs() < 1e-6),
            "{name}: {per_volume:?}"
        );
        assert!(
            (first - 1.0).abs() < 5e-3,
            "{name}: mass per volume {first}"
        );
    }
}

#[test]
fn the_spherical_blast_keeps_its_energy_and_finds_the_shock() {
    let scene = common::scene("sedov_spherical.toml", 250);
    let outcome = simulation::run(&scene, &mut |_, _| {}).expect("the run ends");
    let summary = &outcome.summary;
    assert!(
        summary.energy_error.abs() < 2e-4,
        "{}",
        summary.energy_error
    );
    // the radial momentum changes only by what the centre and the hoop
    // terms gave it: booked, to round-off
    assert!(summary.momentum_error < 1e-12, "{}", summary.momentum_error);
    let ratio = summary.figures["shock_radius_ratio"];
    assert!((ratio - 1.0).abs() < 5e-3, "shock radius ratio {ratio}");
}
