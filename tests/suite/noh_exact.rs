//! Noh's implosion and the Gresho–Chan vortex: their closed forms against
//! the published values and the conservation laws, and as scenes'
//! `[exact]` references measured on particles placed at the exact state.

use blastsph::exact;
use blastsph::exact::noh::NohSolution;
use blastsph::exact::reference::weighted_l1;
use blastsph::scene::Scene;
use blastsph::snapshot::Snapshot;
use std::path::Path;

fn noh(gamma: f64, dim: usize) -> NohSolution {
    NohSolution {
        gamma,
        dim,
        rho0: 1.0,
        speed: 1.0,
    }
}

#[test]
fn stagnated_state_matches_noh_1987() {
    // Noh 1987, §V (γ = 5/3, |v| = 1): ρ = 4, 16, 64 and p = 4/3, 16/3,
    // 64/3 behind a shock at r = t/3.
    for (dim, rho) in [(1, 4.0), (2, 16.0), (3, 64.0)] {
        let solution = noh(5.0 / 3.0, dim);
        let post = solution.post_shock();
        assert!(
            (post.rho - rho).abs() < 1e-12 * rho,
            "{dim}D rho {}",
            post.rho
        );
        assert!(
            (post.p - rho / 3.0).abs() < 1e-12 * rho,
            "{dim}D p {}",
            post.p
        );
        assert_eq!(post.v, 0.0);
        assert!((solution.shock_radius(0.6) - 0.2).abs() < 1e-15);
        // ahead of the shock: (1 + t/r)^(d − 1) at r = 2 r_s, t = 0.6
        let ahead = solution.state(0.4, 0.6);
        assert!((ahead.rho - 2.5f64.powi(dim as i32 - 1)).abs() < 1e-12);
        assert_eq!((ahead.v, ahead.p), (-1.0, 0.0));
    }
}

#[test]
fn the_shock_satisfies_rankine_hugoniot() {
    for gamma in [1.4, 5.0 / 3.0, 3.0] {
        for dim in 1..=3 {
            let solution = NohSolution {
                speed: 2.5,
                rho0: 0.7,
                ..noh(gamma, dim)
            };
            let t = 0.8;
            let r_s = solution.shock_radius(t);
            let speed = r_s / t;
            let (a, b) = (
                solution.state(r_s * (1.0 + 1e-14), t),
                solution.state(r_s, t),
            );
            let mass = |w: &exact::Primitive| w.rho * (w.v - speed);
            let momentum = |w: &exact::Primitive| w.rho * w.v * (w.v - speed) + w.p;
            let energy = |w: &exact::Primitive| {
                let total = w.p / (gamma - 1.0) + 0.5 * w.rho * w.v * w.v;
                total * (w.v - speed) + w.p * w.v
            };
            for (name, f) in [
                ("mass", &mass as &dyn Fn(&exact::Primitive) -> f64),
                ("momentum", &momentum),
                ("energy", &energy),
            ] {
                let gap = (f(&a) - f(&b)).abs();
                assert!(
                    gap < 1e-10 * f(&b).abs().max(b.p),
                    "γ {gamma} {dim}D {name}: {gap}"
                );
            }
        }
    }
}

/// A scene of the given `[exact]` table on [-1, 1]^dim, one ideal-gas region.
fn scene(dim: usize, gamma: f64, region: &str, exact: &str) -> Result<Scene, String> {
    let axes = |v: &str| vec![v; dim].join(", ");
    let text = format!(
        r#"
name = "hard"
dim = {dim}
end_time = 0.6
[domain]
lower = [{lower}]
upper = [{upper}]
boundary = [{boundary}]
[particles]
count = 1000
[kernel]
kind = "cubic"
eta = 1.2
[[materials]]
name = "gas"
eos = {{ kind = "ideal_gas", gamma = {gamma} }}
[time_step]
courant = 0.3
[[regions]]
lower = [{lower}]
upper = [{upper}]
{region}
[exact]
{exact}
"#,
        lower = axes("-1.0"),
        upper = axes("1.0"),
        boundary = axes("\"open\""),
    );
    blastsph::simulation::parse_scene(&text, Path::new("hard.toml")).map_err(|e| e.to_string())
}

/// Particles on a lattice of spacing `dx` over [-1, 1]² carrying `state`
/// (ρ, velocity, p) at each position, with the ideal gas's e.
fn lattice(
    time: f64,
    dx: f64,
    gamma: f64,
    state: impl Fn(&[f64]) -> (f64, [f64; 2], f64),
) -> Snapshot {
    let n = (2.0 / dx).round() as usize;
    let mut s = Snapshot::empty(time, 2);
    for i in 0..n {
        for j in 0..n {
            let x = [-1.0 + (i as f64 + 0.5) * dx, -1.0 + (j as f64 + 0.5) * dx];
            let (rho, v, p) = state(&x);
            for k in 0..2 {
                s.x[k].push(x[k]);
                s.v[k].push(v[k]);
            }
            s.m.push(rho * dx * dx);
            s.rho.push(rho);
            s.p.push(p);
            s.e.push(p / ((gamma - 1.0) * rho));
            s.h.push(1.2 * dx);
        }
    }
    s
}

#[test]
fn a_noh_scene_measures_the_exact_state_as_exact() {
    let gamma = 5.0 / 3.0;
    let scene = scene(
        2,
        gamma,
        "rho = 1.0\np = 0.0\nvelocity = { kind = \"radial\", speed = -1.0, center = [0.0, 0.0] }",
        "kind = \"noh\"\ncenter = [0.0, 0.0]\nanalysis_radius = 1.5\ncore_radius = 0.5",
    )
    .unwrap();
    let reference = blastsph::simulation::reference_for(&scene)
        .unwrap()
        .unwrap();
    let solution = noh(gamma, 2);
    let t = 0.6;
    let snapshot = lattice(t, 0.005, gamma, |x| {
        let r = x[0].hypot(x[1]);
        let w = solution.state(r, t);
        (w.rho, [w.v * x[0] / r, w.v * x[1] / r], w.p)
    });
    let l1 = weighted_l1(&snapshot, reference.as_ref());
    assert!(l1.iter().all(|e| e.abs() < 1e-12), "{l1:?}");
    let (core, outer) = reference.analysis(t);
    assert!((core - 0.1).abs() < 1e-12 && (outer - 0.3).abs() < 1e-12);
    let figures = reference.figures(&[snapshot]);
    let figure = |name: &str| figures.iter().find(|(n, _)| n == name).unwrap().1;
    assert!(figure("center_rho_error").abs() < 1e-12);
    assert!(figure("center_e_error").abs() < 1e-12);
    // shells one spacing thick place the shock to within about one spacing
    assert!(figure("shock_radius_error").abs() < 0.05, "{figures:?}");
}

#[test]
fn noh_and_vortex_scenes_are_validated() {
    let noh = |region: &str, exact: &str| scene(2, 1.4, region, exact).err();
    let bad_center = noh(
        "rho = 1.0\np = 0.0\nvelocity = { kind = \"radial\", speed = -1.0, center = [0.0, 0.0] }",
        "kind = \"noh\"\ncenter = [3.0, 0.0]\nanalysis_radius = 1.5\ncore_radius = 0.5",
    );
    assert!(bad_center.unwrap().contains("exact.center"));
    let bad_core = noh(
        "rho = 1.0\np = 0.0\nvelocity = { kind = \"radial\", speed = -1.0, center = [0.0, 0.0] }",
        "kind = \"noh\"\ncenter = [0.0, 0.0]\nanalysis_radius = 1.5\ncore_radius = 2.0",
    );
    assert!(bad_core.unwrap().contains("exact.core_radius"));
    let at_rest = noh(
        "rho = 1.0\np = 0.0",
        "kind = \"noh\"\ncenter = [0.0, 0.0]\nanalysis_radius = 1.5\ncore_radius = 0.5",
    );
    assert!(at_rest.unwrap().contains("regions[0].velocity"));
    let vortex_3d = scene(
        3,
        1.4,
        "rho = 1.0\np = 5.0",
        "kind = \"vortex\"\ncenter = [0.0, 0.0, 0.0]\nanalysis_radius = 0.5",
    );
    assert!(vortex_3d.unwrap_err().contains("2D"));
    let dense = scene(
        2,
        1.4,
        "rho = 2.0\np = 5.0",
        "kind = \"vortex\"\ncenter = [0.0, 0.0]\nanalysis_radius = 0.5",
    );
    assert!(dense.unwrap_err().contains("regions[0].rho"));
}

#[test]
fn a_vortex_scene_measures_the_azimuthal_velocity() {
    let gamma = 1.4;
    let scene = scene(
        2,
        gamma,
        "rho = 1.0\np = 5.0",
        "kind = \"vortex\"\ncenter = [0.0, 0.0]\nanalysis_radius = 0.5",
    )
    .unwrap();
    let reference = blastsph::simulation::reference_for(&scene)
        .unwrap()
        .unwrap();
    let vortex = blastsph::scene::GreshoVortex { p_center: 5.0 };
    let snapshot = lattice(1.0, 0.01, gamma, |x| {
        let r = x[0].hypot(x[1]);
        let v = vortex.velocity(r);
        (1.0, [-v * x[1] / r, v * x[0] / r], vortex.pressure(r))
    });
    let l1 = weighted_l1(&snapshot, reference.as_ref());
    assert!(l1.iter().all(|e| e.abs() < 1e-14), "{l1:?}");
    // the rotation reversed is measured as its own magnitude, twice over
    let mut reversed = snapshot.clone();
    reversed.v.iter_mut().flatten().for_each(|v| *v = -*v);
    let [_, l1_v, _] = weighted_l1(&reversed, reference.as_ref());
    assert!(l1_v > 0.1, "{l1_v}");
}

#[test]
fn gresho_profile_is_continuous_and_balanced() {
    let vortex = blastsph::scene::GreshoVortex { p_center: 5.0 };
    // continuous at the ring's edges r = 0.2 and 0.4
    for r in [0.2, 0.4] {
        let below = r * (1.0 - 1e-12);
        assert!((vortex.velocity(below) - vortex.velocity(r)).abs() < 1e-10);
        assert!((vortex.pressure(below) - vortex.pressure(r)).abs() < 1e-10);
    }
    assert_eq!((vortex.velocity(0.2), vortex.pressure(0.0)), (1.0, 5.0));
    assert!((vortex.pressure(1.0) - (3.0 + 4.0 * 2f64.ln())).abs() < 1e-14);
    // dp/dr = ρ v_φ²/r with ρ = 1 (the steady state's radial balance)
    let h = 1e-6;
    for k in 1..50 {
        let r = 0.01 * k as f64 + 0.003;
        let dp = (vortex.pressure(r + h) - vortex.pressure(r - h)) / (2.0 * h);
        let v = vortex.velocity(r);
        assert!(
            (dp - v * v / r).abs() < 1e-6,
            "r = {r}: {dp} vs {}",
            v * v / r
        );
    }
}
