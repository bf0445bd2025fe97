//! The ZND study's reference: built from the scene (the material's γ and q,
//! the kinetics' rate law, the unshocked region's state), the front it
//! finds in particles, the speed it fits and the errors it measures, on
//! particles laid on the exact steady profile; the scene errors it refuses.

use crate::common;

use blastsph::exact::znd::{ZndProblem, ZndSolution};
use blastsph::exact::Reference;
use blastsph::metrics;
use blastsph::snapshot::Snapshot;
use std::path::Path;

fn reference() -> Box<dyn Reference> {
    blastsph::simulation::reference_for(&common::scene("znd.toml", 576))
        .unwrap()
        .expect("the ZND scene names its exact solution")
}

/// The standard case, as the scene states it.
fn standard() -> ZndSolution {
    ZndSolution::new(ZndProblem {
        gamma: 1.2,
        q: 50.0,
        rho0: 1.0,
        p0: 1.0,
        k: 16.4397,
        order: 1.0,
        activation: 20.0,
        overdrive: 1.0,
    })
    .unwrap()
}

const V0: f64 = -2.6;

/// Particles `dx` apart on [0, 60] carrying the exact profile (lab frame
/// shifted by the unshocked gas's velocity V0) with the shock at `front`.
fn on_the_profile(time: f64, front: f64, dx: f64) -> Snapshot {
    let solution = standard();
    let n = (60.0 / dx) as usize;
    let mut s = Snapshot::empty(time, 1);
    s.extra.push(("product".into(), Vec::new()));
    for i in 0..n {
        let x = (i as f64 + 0.5) * dx;
        let xi = front - x;
        let (state, lambda) = if xi < 0.0 {
            ((1.0, 0.0, 1.0), 0.0)
        } else {
            let z = solution.state_at(solution.lambda_at(xi));
            ((z.rho, z.u, z.p), z.lambda)
        };
        s.x[0].push(x);
        s.v[0].push(V0 + state.1);
        s.m.push(state.0 * dx);
        s.rho.push(state.0);
        s.p.push(state.2);
        s.e.push(0.0);
        s.h.push(1.2 * dx);
        s.extra[0].1.push(lambda);
    }
    s
}

fn figure(figures: &[(String, f64)], name: &str) -> f64 {
    figures
        .iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no figure {name}"))
        .1
}

#[test]
fn the_reference_is_the_scenes_znd_solution() {
    let reference = reference();
    let snapshots = [on_the_profile(8.0, 30.0, 0.01)];
    let figures = reference.figures(&snapshots);
    let exact = standard().summary();
    assert_eq!(figure(&figures, "detonation_speed_cj"), exact.d_cj);
    assert!((exact.d_cj - 6.809475).abs() < 1e-6);
    // CJ and von Neumann levels in the frame of the scene (the gas at V0)
    let levels = reference.levels();
    let level = |name: &str, panel: usize| {
        levels
            .iter()
            .find(|l| l.name == name && l.panel == panel)
            .unwrap()
            .value
    };
    assert_eq!(level("von Neumann state", 2), exact.p_vn);
    assert_eq!(level("CJ state", 0), exact.rho_cj);
    assert!((level("CJ state", 1) - (V0 + exact.u_cj)).abs() < 1e-12);
    // 2 particles per half-reaction length at 0.5 apart
    let coarse = reference.figures(&[on_the_profile(8.0, 30.0, 0.5)]);
    let ppl = figure(&coarse, "particles_per_half_length");
    assert!(
        (ppl - exact.half_reaction_length / 0.5).abs() < 1e-9,
        "{ppl}"
    );
}

#[test]
fn particles_on_the_exact_profile_give_its_speed_and_small_errors() {
    let reference = reference();
    let d_lab = standard().d_cj() + V0;
    // the front placed off the particle grid differently at every time
    let snapshots: Vec<Snapshot> = (1..=8)
        .map(|k| {
            let t = k as f64;
            on_the_profile(t, 3.0037 + d_lab * t, 0.01)
        })
        .collect();
    let figures = reference.figures(&snapshots);
    for (k, snapshot) in snapshots.iter().enumerate() {
        let front = figure(&figures, &format!("front_t{:02}", k + 1));
        let true_front = 3.0037 + d_lab * snapshot.time;
        // the crossing lies between the last particle ahead and the first behind
        assert!(
            (front - true_front).abs() <= 0.01,
            "{front} vs {true_front}"
        );
    }
    let d_error = figure(&figures, "d_error");
    assert!(d_error.abs() < 1e-3, "d_error {d_error:e}");
    // the profile errors are those of the shock's one-particle misplacement
    let l1 = metrics::l1_errors(snapshots.last().unwrap(), reference.as_ref());
    assert!(l1.p < 0.2 && l1.rho < 0.05 && l1.v < 0.02, "{l1:?}");
    assert!(figure(&figures, "l1_lambda") < 1e-3);
    let peak = figure(&figures, "peak_p_ratio");
    assert!((0.99..=1.0).contains(&peak), "{peak}");
}

#[test]
fn a_faster_front_shows_in_the_speed_error() {
    let reference = reference();
    let d_cj = standard().d_cj();
    let snapshots: Vec<Snapshot> = (4..=8)
        .map(|k| {
            let t = k as f64;
            on_the_profile(t, 3.0 + (1.01 * d_cj + V0) * t, 0.01)
        })
        .collect();
    let d_error = figure(&reference.figures(&snapshots), "d_error");
    assert!((d_error - 0.01).abs() < 1e-3, "d_error {d_error:e}");
}

/// The error message for the ZND scene with `from` replaced by `to`.
fn error_for(from: &str, to: &str) -> String {
    let text = common::scene_text("znd.toml");
    assert!(text.contains(from), "the ZND scene has `{from}`");
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/bad.toml");
    match blastsph::simulation::parse_scene(&text.replacen(from, to, 1), &file) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(error) => error.to_string(),
    }
}

#[test]
fn scenes_the_znd_solution_does_not_describe_are_refused() {
    let message = error_for(
        "[effects.kinetics]\nmechanism = \"mechanisms/one_step.toml\"\ntolerance = 1e-6\n",
        "",
    );
    // without kinetics the gas cannot react at all
    assert!(
        message.contains("bad.toml: key `regions[0].material`"),
        "{message}"
    );
    let message = error_for("window = 4.0", "window = 0.0");
    assert!(
        message.contains("bad.toml: key `exact.window`: must be positive"),
        "{message}"
    );
    let message = error_for("fit_from = 4.0", "fit_from = 7.5");
    assert!(
        message.contains("bad.toml: key `exact.fit_from`"),
        "{message}"
    );
    assert!(message.contains("at least two"), "{message}");
    let message = error_for("p = 1.0\nv = [-2.6]", "e = 5.0\nv = [-2.6]");
    assert!(
        message.contains("bad.toml: key `exact.kind`: znd needs a planar 1D scene"),
        "{message}"
    );
}
