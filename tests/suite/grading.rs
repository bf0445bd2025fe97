//! Graded regions (`grading`): cells that grow geometrically from the
//! region's lower end fill it exactly, a uniform gas laid out on them reads
//! its own density, and a sweep refines the grading with the spacing.

use crate::common;

use blastsph::scene::{Region, Scene};
use blastsph::simulation;

/// A uniform gas on [0, 1] between walls, graded from `spacing` by
/// `grading`, in `geometry`, its count the cells' own.
fn graded_scene(geometry: &str, spacing: f64, grading: f64) -> Scene {
    let keys = format!("spacing = {spacing}\ngrading = {grading}");
    let probe = format!("lower = [0.0]\nupper = [1.0]\nrho = 1.0\np = 1.0\n{keys}");
    let region: Region = toml::from_str(&probe).expect("a region");
    let count = region.graded_cells().expect("graded").len();
    common::uniform_line(geometry, "wall", (count, 1e-9), &keys)
}

#[test]
fn graded_cells_grow_by_the_grading_and_fill_the_region() {
    for grading in [1.0, 1.01, 1.05] {
        let region = &graded_scene("planar", 0.002, grading).regions[0];
        let cells = region.graded_cells().unwrap();
        let total: f64 = cells.iter().sum();
        assert!((total - 1.0).abs() < 1e-12, "{grading}: cells span {total}");
        // the first cell is the spacing, scaled down to fit by less than
        // the last cell's share of the region
        let last = cells[cells.len() - 1];
        assert!(cells[0] <= 0.002 * (1.0 + 1e-12), "{grading}: {}", cells[0]);
        assert!(cells[0] >= 0.002 / (1.0 + last), "{grading}: {}", cells[0]);
        for pair in cells.windows(2) {
            assert!((pair[1] / pair[0] - grading).abs() < 1e-12, "{grading}");
        }
    }
}

#[test]
fn a_uniform_gas_on_graded_cells_reads_its_density() {
    // measured: a planar geometric line reads the same density at every
    // particle away from its walls (it looks alike from every cell, to
    // round-off); a spherical one within 3e-5 past r = 0.05
    for (geometry, grading, bound) in [
        ("planar", 1.05, 1e-12),
        ("spherical", 1.01, 1e-4),
        ("spherical", 1.05, 1e-4),
    ] {
        let outcome = simulation::run(&graded_scene(geometry, 0.002, grading), &mut |_, _| {})
            .expect("the run ends");
        let snapshot = outcome.snapshots.last().unwrap();
        let worst = (0..snapshot.len())
            .filter(|&i| (0.05..0.9).contains(&snapshot.x[0][i]))
            .map(|i| (snapshot.rho[i] - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < bound,
            "{geometry}, grading {grading}: |ρ − 1| up to {worst}"
        );
    }
}

#[test]
fn a_sweep_refines_the_grading_with_the_spacing() {
    let mut scene = graded_scene("spherical", 0.004, 1.02);
    let before = scene.regions[0].graded_cells().unwrap();
    scene.set_particle_count(2 * before.len());
    let after = scene.regions[0].graded_cells().unwrap();
    // half the first spacing, the growth per unit length kept: about twice the cells
    assert!((scene.regions[0].grading.unwrap() - 1.02_f64.sqrt()).abs() < 1e-12);
    let ratio = after.len() as f64 / before.len() as f64;
    assert!(
        (1.9..2.1).contains(&ratio),
        "{} to {} cells",
        before.len(),
        after.len()
    );
}
