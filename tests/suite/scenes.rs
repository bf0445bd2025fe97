//! A malformed or unphysical scene is a clear error naming the file, the key
//! and the reason.

use crate::common;

use blastsph::scene::Scene;
use std::path::Path;

/// The error message for the Sod scene with `from` replaced by `to`.
fn error_for(from: &str, to: &str) -> String {
    let text = common::scene_text("sod.toml");
    assert!(text.contains(from), "the Sod scene has `{from}`");
    let file = Path::new("bad.toml");
    match Scene::parse(&text.replacen(from, to, 1), file) {
        Ok(_) => panic!("`{to}` was accepted"),
        Err(error) => error.to_string(),
    }
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(
            message.contains(part),
            "`{message}` does not mention `{part}`"
        );
    }
}

#[test]
fn the_shipped_sod_scene_is_valid() {
    let scene = common::scene("sod.toml", 400);
    assert_eq!(scene.dim, 1);
    assert_eq!(scene.snapshot_times(), vec![0.2]);
}

#[test]
fn unknown_key() {
    let message = error_for("eta = 1.2", "eta = 1.2\ncolour = \"red\"");
    assert_mentions(
        &message,
        &[
            "bad.toml",
            "key `kernel.colour`",
            "unknown field `colour`",
            "line 19",
        ],
    );
}

#[test]
fn gamma_at_most_one() {
    let message = error_for("gamma = 1.4", "gamma = 1.0");
    assert_eq!(
        message,
        "bad.toml: key `materials[0].eos.gamma`: must be greater than 1 (got 1)"
    );
}

#[test]
fn negative_density() {
    let message = error_for("rho = 0.125", "rho = -0.125");
    assert_eq!(
        message,
        "bad.toml: key `regions[1].rho`: density must be positive (got -0.125)"
    );
}

#[test]
fn zero_particles() {
    let message = error_for("count = 800", "count = 0");
    assert_eq!(
        message,
        "bad.toml: key `particles.count`: must be at least 1 (got 0)"
    );
}

#[test]
fn eta_not_positive() {
    let message = error_for("eta = 1.2", "eta = -1.2");
    assert_eq!(
        message,
        "bad.toml: key `kernel.eta`: must be positive (got -1.2)"
    );
}

#[test]
fn end_time_not_positive() {
    let message = error_for("end_time = 0.2", "end_time = 0.0");
    assert_eq!(
        message,
        "bad.toml: key `end_time`: must be positive and finite (got 0)"
    );
}

#[test]
fn missing_file() {
    let error = Scene::load(Path::new("studies/no-such-scene.toml")).unwrap_err();
    assert_mentions(
        &error.to_string(),
        &["studies/no-such-scene.toml", "cannot read the scene file"],
    );
}

#[test]
fn wrong_type_names_the_key() {
    let message = error_for("gamma = 1.4", "gamma = \"hot\"");
    assert_mentions(
        &message,
        &[
            "bad.toml",
            "key `materials[0].eos",
            "invalid type: string \"hot\", expected f64",
        ],
    );
}

#[test]
fn regions_must_tile_the_domain() {
    let message = error_for("upper = [0.5]\nrho = 0.125", "upper = [0.4]\nrho = 0.125");
    assert_mentions(
        &message,
        &["bad.toml", "key `regions`", "must tile the domain"],
    );
}

#[test]
fn boundary_per_axis() {
    let message = error_for("boundary = [\"wall\"]", "boundary = [\"wall\", \"wall\"]");
    assert_eq!(
        message,
        "bad.toml: key `domain.boundary`: needs one entry per axis (1), got 2"
    );
}

#[test]
fn output_time_past_the_end() {
    let message = error_for(
        "end_time = 0.2",
        "end_time = 0.2\noutput_times = [0.1, 0.3]",
    );
    assert_eq!(
        message,
        "bad.toml: key `output_times`: every time must lie in (0, end_time = 0.2] (got 0.3)"
    );
}

#[test]
fn unknown_effect() {
    let message = error_for(
        "[effects.viscosity]",
        "[effects.gravity]\ng = 1.0\n\n[effects.viscosity]",
    );
    assert_mentions(
        &message,
        &[
            "bad.toml",
            "key `effects.gravity`",
            "unknown field `gravity`",
        ],
    );
}

/// Every scene shipped in studies/ (its folders too, the mechanisms aside)
/// passes the load-time checks: its initial states among them.
#[test]
fn every_shipped_scene_loads() {
    let mut folders = vec![common::studies()];
    let mut loaded = 0;
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.is_dir() && name != "mechanisms" {
                folders.push(path);
            } else if name.ends_with(".toml") && !name.ends_with(".study.toml") {
                Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
                loaded += 1;
            }
        }
    }
    assert!(loaded >= 29, "{loaded} scenes");
}
