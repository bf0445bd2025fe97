//! The plots are written as PNG and SVG, with the right size and the label on them.
//!
//! To look at them, set PLOTS_PREVIEW to a folder: the tests copy their plots there.

use std::path::Path;

use blastsph::exact::reference::Level;
use blastsph::metrics::fit_power_law;
use blastsph::report::plots::{field_plot, loglog_plot, peak_plot, profile_plot};
use blastsph::report::{PlotLabel, Series};
use blastsph::scene::Units;
use blastsph::snapshot::Snapshot;
use blastsph::study::{PeakHistory, Profile};

const GAMMA: f64 = 1.4;

/// The exact Sod solution (ρ, v, p) at `x` and time `t`, diaphragm at 0.5.
fn sod(x: f64, t: f64) -> [f64; 3] {
    let c_left = GAMMA.sqrt();
    let (rho_star_left, rho_star_right, v_star, p_star) = (0.4263, 0.2656, 0.9275, 0.3031);
    let c_star = c_left - 0.5 * (GAMMA - 1.0) * v_star;
    let xi = (x - 0.5) / t;
    if xi < -c_left {
        [1.0, 0.0, 1.0]
    } else if xi < v_star - c_star {
        let v = 2.0 / (GAMMA + 1.0) * (c_left + xi);
        let c = c_left - 0.5 * (GAMMA - 1.0) * v;
        let ratio = c / c_left;
        let rho = ratio.powf(2.0 / (GAMMA - 1.0));
        [rho, v, rho.powf(GAMMA)]
    } else if xi < v_star {
        [rho_star_left, v_star, p_star]
    } else if xi < 1.7522 {
        [rho_star_right, v_star, p_star]
    } else {
        [0.125, 0.0, 0.1]
    }
}

/// A Sod profile: the exact line, and 200 "particles" that smear it like SPH does.
fn sod_profile(t: f64) -> Profile {
    let row = |x: f64, [rho, v, p]: [f64; 3]| [x, rho, v, p];
    let exact = (0..=1000)
        .map(|i| i as f64 / 1000.0)
        .map(|x| row(x, sod(x, t)))
        .collect();
    let particles = (0..200)
        .map(|i| (i as f64 + 0.5) / 200.0)
        .map(|x| {
            let mut mean = [0.0; 3];
            for k in -4..=4 {
                let sample = sod(x + 0.004 * k as f64, t);
                for (m, s) in mean.iter_mut().zip(sample) {
                    *m += s / 9.0;
                }
            }
            row(x, mean)
        })
        .collect();
    Profile {
        time: t,
        coordinate: "x",
        particles,
        exact,
        levels: Vec::new(),
        reacted: Vec::new(),
        reacted_exact: Vec::new(),
    }
}

/// A detonation-like front in SI units moving out at D, with its CJ state as levels.
fn detonation_profiles() -> Vec<Profile> {
    let (detonation_speed, rho_cj, v_cj, p_cj) = (7000.0, 2200.0, 1800.0, 2.6e10);
    (1..=14)
        .map(|i| {
            let time = i as f64 * 2.0e-6;
            let front = detonation_speed * time;
            let state = |r: f64| {
                let s = (r / front).min(1.0).powi(3);
                if r <= front {
                    [
                        r,
                        1000.0 + (rho_cj - 1000.0) * s,
                        v_cj * s,
                        1e9 + (p_cj - 1e9) * s,
                    ]
                } else {
                    [r, 1600.0, 0.0, 1e5]
                }
            };
            let radii = |n: usize| (0..n).map(move |k| 0.11 * k as f64 / n as f64);
            Profile {
                time,
                coordinate: "r",
                particles: radii(300).map(state).collect(),
                exact: radii(2000).map(state).collect(),
                levels: [rho_cj, v_cj, p_cj]
                    .into_iter()
                    .enumerate()
                    .map(|(panel, value)| Level {
                        name: "CJ state".into(),
                        panel,
                        value,
                    })
                    .collect(),
                reacted: Vec::new(),
                reacted_exact: Vec::new(),
            }
        })
        .collect()
}

fn series(name: &str, order: f64, scale: f64) -> Series {
    let x = vec![50.0, 100.0, 200.0, 400.0, 800.0];
    let wobble = [1.05, 0.97, 1.02, 0.96, 1.03];
    let y: Vec<f64> = x
        .iter()
        .zip(wobble)
        .map(|(x, w): (&f64, f64)| scale * x.powf(-order) * w)
        .collect();
    let fit = Some(fit_power_law(&x, &y).expect("the points are positive"));
    Series {
        name: name.into(),
        x,
        y,
        fit,
    }
}

fn label(scene: &str, particles: usize) -> PlotLabel {
    PlotLabel {
        scene: scene.into(),
        kernel: "cubic".into(),
        particles,
        revision: "1a2b3c4-test".into(),
        units: None,
    }
}

/// Width and height from the IHDR chunk, which a PNG must start with.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("the PNG was written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
    (word(16), word(20))
}

/// Checks both files of `stem` and copies them to $PLOTS_PREVIEW if set; returns the SVG.
fn check_outputs(dir: &Path, stem: &str, size: (u32, u32)) -> String {
    let png = dir.join(format!("{stem}.png"));
    assert_eq!(png_size(&png), size);
    if let Some(preview) = std::env::var_os("PLOTS_PREVIEW") {
        std::fs::create_dir_all(&preview).unwrap();
        for extension in ["png", "svg"] {
            let name = format!("{stem}.{extension}");
            std::fs::copy(dir.join(&name), Path::new(&preview).join(name)).unwrap();
        }
    }
    let svg =
        std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("the SVG was written");
    assert!(svg.contains("1a2b3c4-test"), "the revision is on the plot");
    assert!(svg.contains("<circle"), "particles or markers are dots");
    assert!(
        svg.contains("<polyline") || svg.contains("<path"),
        "lines are drawn"
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    svg
}

#[test]
fn sod_profile_plot_is_written() {
    let dir = tempfile::tempdir().unwrap();
    // The folder does not exist yet: the plot creates it.
    let out = dir.path().join("plots");
    profile_plot(&out, "sod-profile", &[sod_profile(0.2)], &label("sod", 200)).unwrap();
    let svg = check_outputs(&out, "sod-profile", (1200, 450));
    assert!(svg.contains("sod"));
    assert!(svg.contains("N = 200"));
    assert!(svg.contains("t = 0.2"));
}

#[test]
fn many_times_are_shown_as_small_multiples() {
    let dir = tempfile::tempdir().unwrap();
    let profiles = detonation_profiles();
    // A full commit hash makes the title long; its font shrinks to fit (look via PLOTS_PREVIEW).
    let mut label = label("detonation", 300);
    label.revision = "1a2b3c4-test-5d6e7f8091a2b3c4d5e6f708192a3b4c5d6e7f8-dirty".into();
    profile_plot(dir.path(), "detonation", &profiles, &label).unwrap();
    // 14 times in rows of at most four: four rows of three panels
    let svg = check_outputs(dir.path(), "detonation", (1200, 60 + 4 * 330));
    assert!(svg.contains("detonation"));
    assert!(svg.contains("CJ state"));
    assert!(svg.contains("14 times"));
    assert_eq!(svg.matches("density ρ").count(), 4);
}

/// A 2D blast-like snapshot: a dense ring at r = 0.3 on a polar lattice.
fn ring_snapshot(dim: usize) -> Snapshot {
    let mut snapshot = Snapshot::empty(0.1, dim);
    for k in 0..2000 {
        let (r, angle) = (0.5 * (k % 40) as f64 / 40.0, (k / 40) as f64 * 0.1257);
        let position = [r * angle.cos(), r * angle.sin(), 0.01 * (k % 3) as f64];
        for (axis, &coordinate) in position.iter().take(dim).enumerate() {
            snapshot.x[axis].push(coordinate);
            snapshot.v[axis].push(0.0);
        }
        let rho = 1.0 + 3.0 * (-((r - 0.3) / 0.03).powi(2)).exp();
        for (field, value) in [
            (&mut snapshot.m, 1e-3),
            (&mut snapshot.rho, rho),
            (&mut snapshot.p, rho),
            (&mut snapshot.e, 1.0),
            (&mut snapshot.h, 0.05),
        ] {
            field.push(value);
        }
    }
    snapshot
}

#[test]
fn a_blast_is_pictured_coloured_by_density_beside_its_profile() {
    let dir = tempfile::tempdir().unwrap();
    let profile = sod_profile(0.2);
    for dim in [2, 3] {
        let stem = format!("field{dim}d");
        field_plot(
            dir.path(),
            &stem,
            &ring_snapshot(dim),
            &profile,
            &label("ring", 2000),
        )
        .unwrap();
        let svg = check_outputs(dir.path(), &stem, (1300, 620));
        assert!(svg.contains("N = 2000") && svg.contains("t = 0.1"));
        assert_eq!(
            svg.contains("slice"),
            dim == 3,
            "a 3D blast is shown as a slice"
        );
    }
    // a 1D run has no plane to picture
    assert!(field_plot(
        dir.path(),
        "line",
        &ring_snapshot(1),
        &profile,
        &label("ring", 1)
    )
    .is_err());
}

#[test]
fn peaks_are_drawn_against_time_with_their_levels() {
    let dir = tempfile::tempdir().unwrap();
    let peaks: Vec<PeakHistory> = [500, 1000]
        .iter()
        .map(|&particles| PeakHistory {
            particles,
            rows: (1..=5)
                .map(|k| {
                    let t = k as f64 * 1e-6;
                    let approach = 1.0 - 0.5 / (k as f64 * particles as f64 / 500.0);
                    [t, 2200.0 * approach, 1800.0 * approach, 2e10 * approach]
                })
                .collect(),
        })
        .collect();
    let levels = detonation_profiles()[0].levels.clone();
    let si = PlotLabel {
        units: Some(Units::Si),
        ..label("tnt", 1000)
    };
    peak_plot(dir.path(), "peaks", &peaks, &levels, &si).unwrap();
    let svg = check_outputs(dir.path(), "peaks", (1300, 460));
    assert!(svg.contains("N = 500") && svg.contains("N = 1000") && svg.contains("CJ state"));
    // a scene in SI units has them on its axes
    for axis in [
        "largest density ρ [kg/m³]",
        "largest pressure p [Pa]",
        "t [s]",
    ] {
        assert!(svg.contains(axis), "{axis}");
    }
    assert!(peak_plot(dir.path(), "none", &[], &levels, &label("tnt", 1)).is_err());
}

#[test]
fn convergence_plot_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let series = [series("cubic", 0.79, 0.3), series("quintic", 1.1, 0.8)];
    let stem = "sod-convergence";
    let title = "L1 density error";
    loglog_plot(
        dir.path(),
        stem,
        title,
        "N",
        "L1(ρ)",
        &series,
        &label("sod", 800),
    )
    .unwrap();
    let svg = check_outputs(dir.path(), stem, (800, 600));
    assert!(svg.contains("sod"));
    assert!(
        svg.contains("cubic: order -0.8"),
        "the fitted order is in the key"
    );
    // Writing again replaces the files in place.
    loglog_plot(
        dir.path(),
        stem,
        title,
        "N",
        "L1(ρ)",
        &series,
        &label("sod", 800),
    )
    .unwrap();
    check_outputs(dir.path(), stem, (800, 600));
}

#[test]
fn log_axes_skip_what_they_cannot_show() {
    let dir = tempfile::tempdir().unwrap();
    // Within one decade, with a zero error and a constant series and no fit.
    let narrow = Series {
        name: "narrow".into(),
        x: vec![100.0, 200.0, 400.0],
        y: vec![0.031, 0.0, 0.022],
        fit: None,
    };
    let flat = Series {
        name: "flat".into(),
        x: vec![100.0, 200.0, 400.0],
        y: vec![0.025; 3],
        fit: None,
    };
    let series = [narrow, flat];
    loglog_plot(
        dir.path(),
        "narrow",
        "error",
        "N",
        "e",
        &series,
        &label("box", 400),
    )
    .unwrap();
    check_outputs(dir.path(), "narrow", (800, 600));

    let nothing = Series {
        name: "nothing".into(),
        x: vec![1.0],
        y: vec![-1.0],
        fit: None,
    };
    assert!(loglog_plot(
        dir.path(),
        "none",
        "e",
        "N",
        "e",
        &[nothing],
        &label("box", 1)
    )
    .is_err());
    assert!(profile_plot(dir.path(), "none", &[], &label("box", 1)).is_err());
}
