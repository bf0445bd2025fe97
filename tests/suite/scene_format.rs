//! The scene format's hard cases: velocity fields (radial flow, the Gresho
//! vortex), a blast on a warm ambient gas or with zero contrast, the
//! periodic wrap of the deposit, per-region particle counts and round
//! regions; and bad combinations are errors naming the key.

use crate::common;

use blastsph::domain::Domain;
use blastsph::init::{self, Initial};
use blastsph::scene::GreshoVortex;
use blastsph::scene::{Scene, VelocityField};
use blastsph::simulation;
use blastsph::space::Vector;
use std::path::Path;

/// A 2D box [-0.5, 0.5]² of one ideal gas (γ = 5/3) on a square lattice,
/// `regions` and anything else (a blast) appended.
fn box_scene(count: usize, boundary: &str, rest: &str) -> String {
    format!(
        r#"
name = "test"
dim = 2
end_time = 0.01

[domain]
lower = [-0.5, -0.5]
upper = [0.5, 0.5]
boundary = ["{boundary}", "{boundary}"]

[particles]
count = {count}

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "gas"
eos = {{ kind = "ideal_gas", gamma = 1.6666666666666667 }}

[time_step]
courant = 0.3
{rest}
"#
    )
}

const ONE_BOX: &str = r#"
[[regions]]
lower = [-0.5, -0.5]
upper = [0.5, 0.5]
rho = 1.0
p = 1.0
"#;

fn parse(text: &str) -> Scene {
    Scene::parse(text, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn error(text: &str) -> String {
    match Scene::parse(text, Path::new("bad.toml")) {
        Ok(_) => panic!("the scene was accepted"),
        Err(error) => error.to_string(),
    }
}

fn initial(scene: &Scene) -> Initial<2> {
    init::initial_particles::<2>(scene, &scene.materials(), &init::glass::Relaxed).unwrap()
}

fn domain(scene: &Scene) -> Domain<2> {
    Domain {
        lower: Vector::from_slice(&scene.domain.lower),
        upper: Vector::from_slice(&scene.domain.upper),
        boundary: std::array::from_fn(|k| scene.domain.boundary[k]),
    }
}

/// e of the gas at (ρ, p).
fn gas_energy(rho: f64, p: f64) -> f64 {
    p / ((5.0 / 3.0 - 1.0) * rho)
}

#[test]
fn radial_inflow_points_to_the_centre_at_the_given_speed() {
    let scene = parse(&box_scene(
        400,
        "open",
        &ONE_BOX.replace(
            "p = 1.0",
            "p = 1.0\nvelocity = { kind = \"radial\", speed = -2.0, center = [0.1, 0.0] }",
        ),
    ));
    let particles = initial(&scene).particles;
    assert_eq!(particles.len(), 400);
    let center = Vector([0.1, 0.0]);
    for (x, v) in particles.x.iter().zip(&particles.v) {
        let offset = *x - center;
        assert!((v.norm() - 2.0).abs() < 1e-12, "|v| = {}", v.norm());
        // antiparallel to the offset from the centre
        let cosine = (v[0] * offset[0] + v[1] * offset[1]) / (v.norm() * offset.norm());
        assert!((cosine + 1.0).abs() < 1e-12, "cos = {cosine}");
    }
    let field = VelocityField::Radial {
        speed: -2.0,
        center: vec![0.1, 0.0],
    };
    assert_eq!(field.velocity(&[0.1, 0.0]), vec![0.0, 0.0]);
}

const VORTEX: &str = r#"
[[regions]]
lower = [-0.5, -0.5]
upper = [0.5, 0.5]
rho = 1.0
p = 5.0
velocity = { kind = "gresho_vortex", center = [0.0, 0.0] }
"#;

/// Each particle's distance from the vortex's centre, azimuthal velocity
/// and radial velocity.
fn vortex_frame(x: &[Vec<f64>], v: &[Vec<f64>]) -> Vec<(f64, f64, f64)> {
    (0..x[0].len())
        .map(|i| {
            let (dx, dy) = (x[0][i], x[1][i]);
            let r = dx.hypot(dy);
            let v_phi = (-dy * v[0][i] + dx * v[1][i]) / r;
            let v_r = (dx * v[0][i] + dy * v[1][i]) / r;
            (r, v_phi, v_r)
        })
        .collect()
}

#[test]
fn the_gresho_vortex_starts_on_its_profile() {
    let scene = parse(&box_scene(2500, "periodic", VORTEX));
    let particles = initial(&scene).particles;
    for i in 0..particles.len() {
        let (x, v) = (particles.x[i], particles.v[i]);
        let r = x.norm();
        let v_phi = GreshoVortex { p_center: 5.0 }.velocity(r);
        assert!((v[0] + v_phi * x[1] / r).abs() < 1e-12);
        assert!((v[1] - v_phi * x[0] / r).abs() < 1e-12);
        let e = gas_energy(1.0, GreshoVortex { p_center: 5.0 }.pressure(r));
        assert!((particles.e[i] - e).abs() < 1e-12 * e);
    }
}

#[test]
fn the_gresho_vortex_stays_in_equilibrium() {
    // 50 × 50 particles: at t = 0.05 (about 20 steps) the rotation is kept
    // and no radial flow has started.
    let text = box_scene(2500, "periodic", VORTEX).replace("end_time = 0.01", "end_time = 0.05");
    let outcome = simulation::run(&parse(&text), &mut |_, _| {}).unwrap();
    let last = outcome.snapshots.last().unwrap();
    let frame = vortex_frame(&last.x, &last.v);
    let n = frame.len() as f64;
    let phi_error = frame
        .iter()
        .map(|(r, v_phi, _)| (v_phi - GreshoVortex { p_center: 5.0 }.velocity(*r)).abs())
        .sum::<f64>()
        / n;
    let radial = frame.iter().map(|(_, _, v_r)| v_r.abs()).sum::<f64>() / n;
    assert!(phi_error < 0.02, "mean |v_φ error| = {phi_error}");
    assert!(radial < 0.02, "mean |v_r| = {radial}");
}

/// The Sedov scene on a lattice of 1600 particles with the blast's lines
/// replaced.
fn sedov_text(from: &str, to: &str) -> String {
    let text = common::scene_text("sedov.toml")
        .replace("arrangement = \"glass\"", "arrangement = \"lattice\"")
        .replace("count = 8000", "count = 1600")
        .replace("end_time = 0.1", "end_time = 0.01");
    assert!(text.contains(from), "the Sedov scene has `{from}`");
    text.replacen(from, to, 1)
}

/// The initial particles of `scene` with its blast deposited, and their
/// specific energies before the deposit.
fn deposited(scene: &Scene) -> (Initial<2>, Vec<f64>) {
    let mut initial = initial(scene);
    let before = initial.particles.e.clone();
    let spacing = (1.0 / initial.particles.len() as f64).sqrt();
    let blast = scene.blast.as_ref().unwrap();
    init::deposit_blast(
        &mut initial.particles,
        blast,
        scene.kernel.eta * spacing,
        &domain(scene),
    )
    .unwrap();
    (initial, before)
}

#[test]
fn a_warm_ambient_blast_adds_the_blast_energy_to_the_regions() {
    let text = sedov_text("p = 0.0", "p = 0.1")
        .replace("contrast = 1e-6", "ambient = \"region\"")
        .replace("energy = 1.0", "energy = 0.5");
    let (initial, before) = deposited(&parse(&text));
    let p = &initial.particles;
    let added: f64 = (0..p.len()).map(|i| p.m[i] * (p.e[i] - before[i])).sum();
    assert!((added - 0.5).abs() < 1e-12, "added {added}");
    let warm = gas_energy(1.0, 0.1);
    assert!(before.iter().all(|&e| e == warm));
    assert!(p.e.iter().all(|&e| e >= warm));
    let untouched = p.e.iter().filter(|&&e| e == warm).count();
    assert!(untouched > p.len() / 2, "{untouched} of {}", p.len());
}

#[test]
fn zero_contrast_leaves_the_ambient_gas_cold_and_runs() {
    let scene = parse(&sedov_text("contrast = 1e-6", "contrast = 0.0"));
    let (initial, _) = deposited(&scene);
    let cold = initial.particles.e.iter().filter(|&&e| e == 0.0).count();
    assert!(cold > initial.particles.len() / 2);
    let summary = simulation::run(&scene, &mut |_, _| {}).unwrap().summary;
    assert!(summary.energy_error < 1e-3, "{}", summary.energy_error);
}

#[test]
fn a_blast_on_a_periodic_corner_wraps_around() {
    let text = sedov_text("center = [0.0, 0.0]", "center = [0.5, 0.5]")
        .replace("contrast = 1e-6", "contrast = 0.0");
    let (initial, _) = deposited(&parse(&text));
    let p = &initial.particles;
    let mut quadrants = [0.0; 4];
    for i in 0..p.len() {
        let q = usize::from(p.x[i][0] > 0.0) + 2 * usize::from(p.x[i][1] > 0.0);
        quadrants[q] += p.m[i] * p.e[i];
    }
    for q in quadrants {
        assert!((q - 0.25).abs() < 1e-12, "{quadrants:?}");
    }
}

const TWO_BOXES: &str = r#"
[[regions]]
lower = [-0.5, -0.5]
upper = [0.5, 0.0]
rho = 1.0
p = 1.0
count = 200

[[regions]]
lower = [-0.5, 0.0]
upper = [0.5, 0.5]
rho = 0.01
p = 0.01
spacing = 0.1
"#;

#[test]
fn a_region_gets_its_own_count_or_spacing() {
    let initial = initial(&parse(&box_scene(250, "periodic", TWO_BOXES)));
    let owned = |r: usize| initial.owner.iter().filter(|&&o| o == r).count();
    assert_eq!((owned(0), owned(1)), (200, 50));
    let p = &initial.particles;
    let mass = |r: usize| p.m[initial.owner.iter().position(|&o| o == r).unwrap()];
    assert!((mass(0) - 0.5 / 200.0).abs() < 1e-15);
    assert!((mass(1) - 0.01 * 0.5 / 50.0).abs() < 1e-15);
}

fn with_sphere(sphere: &str) -> String {
    let region = format!(
        "{ONE_BOX}\n[[regions]]\nshape = {{ kind = \"sphere\", center = [0.1, 0.0], radius = 0.2 }}\nrho = 2.0\np = 3.0\n{sphere}"
    );
    box_scene(1600, "periodic", &region)
}

#[test]
fn a_sphere_takes_the_particles_inside_it() {
    let initial = initial(&parse(&with_sphere("")));
    let p = &initial.particles;
    assert_eq!(p.len(), 1600);
    let box_mass = 1.0 / 1600.0;
    for i in 0..p.len() {
        let inside = (p.x[i] - Vector([0.1, 0.0])).norm() < 0.2;
        let (owner, rho, pressure) = if inside { (1, 2.0, 3.0) } else { (0, 1.0, 1.0) };
        assert_eq!(initial.owner[i], owner, "particle at {:?}", p.x[i]);
        assert!((p.e[i] - gas_energy(rho, pressure)).abs() < 1e-14);
        assert!((p.m[i] - rho * box_mass).abs() < 1e-15);
    }
}

#[test]
fn a_sphere_with_its_own_count_replaces_the_box_particles() {
    let initial = initial(&parse(&with_sphere("count = 400")));
    let p = &initial.particles;
    let inside = |i: usize| (p.x[i] - Vector([0.1, 0.0])).norm() < 0.2;
    let in_sphere: Vec<usize> = (0..p.len()).filter(|&i| inside(i)).collect();
    assert!(in_sphere.iter().all(|&i| initial.owner[i] == 1));
    assert!(
        (in_sphere.len() as f64 - 400.0).abs() < 0.1 * 400.0,
        "{} particles in the sphere",
        in_sphere.len()
    );
    let outside = (0..p.len()).filter(|&i| !inside(i)).count();
    assert!((1600.0 * (1.0 - std::f64::consts::PI * 0.04) - outside as f64).abs() < 40.0);
}

fn assert_key(message: &str, key: &str) {
    assert!(
        message.starts_with(&format!("bad.toml: key `{key}`: ")),
        "`{message}` does not name `{key}`"
    );
}

#[test]
fn bad_combinations_name_the_key() {
    let vortex = |from: &str, to: &str| box_scene(2500, "periodic", &VORTEX.replace(from, to));
    assert_key(
        &error(&vortex("p = 5.0", "p = 5.0\nv = [0.0, 0.0]")),
        "regions[0].velocity",
    );
    assert_key(
        &error(&vortex("p = 5.0", "e = 5.0")),
        "regions[0].velocity.kind",
    );
    assert_key(
        &error(&vortex("rho = 1.0", "rho = 2.0")),
        "regions[0].velocity.kind",
    );
    assert_key(
        &error(&vortex("center = [0.0, 0.0]", "center = [0.0]")),
        "regions[0].velocity.center",
    );
    let three_d = box_scene(2500, "periodic", VORTEX)
        .replace("dim = 2", "dim = 3")
        .replace("[-0.5, -0.5]", "[-0.5, -0.5, -0.5]")
        .replace("[0.5, 0.5]", "[0.5, 0.5, 0.5]")
        .replace(
            "\"periodic\", \"periodic\"",
            "\"periodic\", \"periodic\", \"periodic\"",
        )
        .replace("center = [0.0, 0.0]", "center = [0.0, 0.0, 0.0]");
    assert_key(&error(&three_d), "regions[0].velocity.kind");

    let boxes = |from: &str, to: &str| box_scene(250, "periodic", &TWO_BOXES.replace(from, to));
    assert_key(
        &error(&boxes("count = 200", "count = 200\nspacing = 0.1")),
        "regions[0].count",
    );
    assert_key(&error(&boxes("spacing = 0.1", "")), "regions[1].count");
    assert_key(
        &error(&boxes("spacing = 0.1", "spacing = -0.1")),
        "regions[1].spacing",
    );
    assert_key(
        &error(&boxes("count = 200", "count = 2000")),
        "particles.count",
    );

    assert_key(
        &error(&with_sphere("").replace("radius = 0.2", "radius = 0.45")),
        "regions[1].shape.radius",
    );
    assert_key(
        &error(&with_sphere("lower = [0.0, 0.0]")),
        "regions[1].shape",
    );
    let two_spheres = with_sphere(
        "\n[[regions]]\nshape = { kind = \"shell\", center = [0.0, 0.0], inner = 0.25, outer = 0.3 }\nrho = 1.0\np = 1.0",
    );
    assert_key(&error(&two_spheres), "regions[2].shape");
    // a shell around the sphere, clear of it, is fine
    parse(
        &two_spheres
            .replace("inner = 0.25", "inner = 0.32")
            .replace("outer = 0.3", "outer = 0.4"),
    );

    for (from, to) in [
        ("contrast = 1e-6", "contrast = 1.0"),
        ("contrast = 1e-6", "contrast = -1e-6"),
        ("contrast = 1e-6", ""),
        ("contrast = 1e-6", "contrast = 1e-6\nambient = \"region\""),
    ] {
        let message = error(&sedov_text(from, to));
        assert!(
            message.starts_with("bad.toml: key `blast.contrast`: "),
            "{message}"
        );
    }
}
