//! The finite-volume reference (`exact.kind = "finite_volume"`) against a
//! flow with a closed form: Sod's tube, whose exact Riemann solution the
//! shipped scene is measured against. The two references must agree to
//! the finite-volume solution's own error, and converge as it refines.

use blastsph::exact::Reference;
use blastsph::simulation::{parse_scene, reference_for};
use std::path::Path;

/// The shipped Sod scene measured against a finite-volume solution on `cells`.
fn sod_on(cells: usize) -> Box<dyn Reference> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/sod.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let exact = text.find("[exact]").unwrap();
    let text = format!(
        "{}[exact]\nkind = \"finite_volume\"\ncells = {cells}\nanalysis_lower = -0.4\n\
         analysis_upper = 0.4\n",
        &text[..exact]
    );
    reference_for(&parse_scene(&text, &file).unwrap())
        .unwrap()
        .unwrap()
}

/// The mean |ρ| and |p| difference of two references over [-0.4, 0.4] at t = 0.2.
fn difference(a: &dyn Reference, b: &dyn Reference) -> (f64, f64) {
    let points = 4000;
    let (mut rho, mut p) = (0.0, 0.0);
    for i in 0..points {
        let x = -0.4 + 0.8 * (i as f64 + 0.5) / points as f64;
        let (wa, wb) = (a.state(x, 0.2), b.state(x, 0.2));
        rho += (wa.rho - wb.rho).abs() / points as f64;
        p += (wa.p - wb.p).abs() / points as f64;
    }
    (rho, p)
}

#[test]
fn the_finite_volume_reference_of_sod_converges_to_the_exact_riemann_solution() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/sod.toml");
    let scene = blastsph::simulation::load_scene(&file).unwrap();
    let exact = reference_for(&scene).unwrap().unwrap();
    let (coarse, fine) = (sod_on(1600), sod_on(6400));
    let (rho_coarse, p_coarse) = difference(coarse.as_ref(), exact.as_ref());
    let (rho_fine, p_fine) = difference(fine.as_ref(), exact.as_ref());
    // 6 400 cells: within a tenth of the particles' L1(ρ) at 800 (about 4e-3).
    assert!(
        rho_fine < 4e-4 && p_fine < 4e-4,
        "ρ {rho_fine:e}, p {p_fine:e}"
    );
    // First order at the discontinuities (contact and shock): about 4× less
    // for 4× the cells, at least 2.5×.
    assert!(
        rho_coarse / rho_fine > 2.5,
        "ρ {rho_coarse:e} → {rho_fine:e}"
    );
    assert!(p_coarse / p_fine > 2.5, "p {p_coarse:e} → {p_fine:e}");
    assert_eq!(fine.analysis(0.2), (-0.4, 0.4));
}
