//! Pressure gauges: the interpolation is exact on a uniform state in every
//! dimension, the phases read off a record match closed forms, and a gauge
//! in Sod's tube sees the exact shock arrive.

use crate::common;

use blastsph::domain::{Boundary, Domain};
use blastsph::exact::riemann::RiemannProblem;
use blastsph::gauges::{self, GaugeSummary, Phase, Record, Sample};
use blastsph::kernel::{Kernel, KernelKind};
use blastsph::particles::Particles;
use blastsph::scene::Gauge;
use blastsph::simulation;
use blastsph::space::Vector;
use std::path::Path;
use std::process::Command;

/// A periodic unit box of a lattice of n per axis, at ρ = 2, p = 3, v = (0.5, …).
fn uniform_box<const D: usize>(n: usize) -> (Particles<D>, Domain<D>) {
    let dx = 1.0 / n as f64;
    let count = n.pow(D as u32);
    let x: Vec<Vector<D>> = (0..count)
        .map(|i| {
            let mut x = Vector::zero();
            for k in 0..D {
                x[k] = ((i / n.pow(k as u32)) % n) as f64 * dx + 0.5 * dx;
            }
            x
        })
        .collect();
    let mut v = Vector::zero();
    v[0] = 0.5;
    let mass = 2.0 * dx.powi(D as i32);
    let mut particles = Particles::new(
        x,
        vec![v; count],
        vec![mass; count],
        vec![1.0; count],
        vec![1.3 * dx; count],
    );
    particles.rho = vec![2.0; count];
    particles.p = vec![3.0; count];
    let domain = Domain {
        lower: Vector::zero(),
        upper: Vector::from_slice(&[1.0; D]),
        boundary: [Boundary::Periodic; D],
    };
    (particles, domain)
}

fn assert_uniform<const D: usize>(n: usize) {
    let (particles, domain) = uniform_box::<D>(n);
    let kernel = Kernel::<D>::new(KernelKind::Cubic);
    // off the lattice, and across the periodic seam
    for at in [0.37, 0.999] {
        let position = Vector::from_slice(&[at; D]);
        let s = gauges::sample(
            (&position, 0.5),
            &particles,
            (&kernel, &domain),
            0..particles.len(),
            |j| (particles.rho[j], particles.p[j]),
        )
        .unwrap();
        assert_eq!(s.t, 0.5);
        assert!((s.rho - 2.0).abs() < 1e-12, "{D}D rho {}", s.rho);
        assert!((s.p - 3.0).abs() < 1e-12, "{D}D p {}", s.p);
        assert!((s.v[0] - 0.5).abs() < 1e-12 && s.v[1..].iter().all(|v| v.abs() < 1e-12));
    }
}

#[test]
fn a_gauge_in_a_uniform_state_reads_it_exactly_in_every_dimension() {
    assert_uniform::<1>(50);
    assert_uniform::<2>(20);
    assert_uniform::<3>(10);
}

#[test]
fn a_gauge_no_particle_reaches_has_no_sample() {
    let (particles, _) = uniform_box::<1>(10);
    let open = Domain {
        lower: Vector::from_slice(&[-5.0]),
        upper: Vector::from_slice(&[5.0]),
        boundary: [Boundary::Open],
    };
    let kernel = Kernel::<1>::new(KernelKind::Cubic);
    let far = Vector::from_slice(&[-3.0]);
    assert_eq!(
        gauges::sample(
            (&far, 0.0),
            &particles,
            (&kernel, &open),
            0..particles.len(),
            |j| { (particles.rho[j], particles.p[j]) }
        ),
        None
    );
}

/// A record of p(t) = 1 + dp(t) sampled every dt up to `end`.
fn record(dp: impl Fn(f64) -> f64, dt: f64, end: f64) -> Record {
    let steps = (end / dt).round() as usize;
    Record {
        name: "g".into(),
        position: vec![0.0],
        samples: (0..=steps)
            .map(|k| {
                let t = k as f64 * dt;
                Sample {
                    t,
                    rho: 1.0,
                    p: 1.0 + dp(t),
                    v: vec![0.0],
                }
            })
            .collect(),
    }
}

#[test]
fn a_sine_pulse_gives_both_phases_in_closed_form() {
    // dp = A sin(2π (t − t0)/P) for one period from t0, then zero
    let (a, period, t0) = (0.4, 2.0, 1.0);
    let dp = |t: f64| {
        let phase = (t - t0) / period;
        if (0.0..1.0).contains(&phase) {
            a * (2.0 * std::f64::consts::PI * phase).sin()
        } else {
            0.0
        }
    };
    let summary = GaugeSummary::of(&record(dp, 1e-4, 5.0));
    assert_eq!(summary.phase, Phase::Complete);
    assert_eq!(summary.ambient_pressure, 1.0);
    let close = |x: Option<f64>, expected: f64, what: &str| {
        let x = x.unwrap_or_else(|| panic!("{what} missing"));
        assert!(
            (x - expected).abs() < 1e-6,
            "{what}: {x} against {expected}"
        );
    };
    close(summary.peak_overpressure, a, "peak");
    close(summary.peak_time, t0 + 0.25 * period, "peak time");
    // half the peak is reached a twelfth of a period in (sin = 1/2)
    close(summary.arrival_time, t0 + period / 12.0, "arrival");
    let lobe = a * period / std::f64::consts::PI;
    close(summary.positive_impulse, lobe, "positive impulse");
    close(
        summary.positive_duration,
        period / 2.0 - period / 12.0,
        "positive duration",
    );
    close(summary.negative_peak, -a, "negative peak");
    close(summary.negative_impulse, -lobe, "negative impulse");
    close(summary.negative_duration, period / 2.0, "negative duration");
}

#[test]
fn a_friedlander_wave_has_its_impulse_and_a_negative_phase_still_open() {
    // dp = Ps (1 − τ/T) exp(−bτ/T), τ = t − ta: never back to zero from below
    let (ps, big_t, b, ta) = (2.0, 0.5, 1.5, 0.25);
    let dp = |t: f64| {
        let tau = t - ta;
        if tau < 0.0 {
            0.0
        } else {
            ps * (1.0 - tau / big_t) * (-b * tau / big_t).exp()
        }
    };
    let summary = GaugeSummary::of(&record(dp, 1e-5, 3.0));
    assert_eq!(summary.phase, Phase::Negative);
    // the jump lies within one sample interval
    assert!((summary.arrival_time.unwrap() - ta).abs() <= 1e-5);
    assert!((summary.peak_overpressure.unwrap() - ps).abs() < 1e-4 * ps);
    let impulse = ps * big_t * (1.0 / b - (1.0 - (-b).exp()) / (b * b));
    let measured = summary.positive_impulse.unwrap();
    assert!(
        (measured - impulse).abs() < 1e-4 * impulse,
        "{measured} against {impulse}"
    );
    assert!((summary.positive_duration.unwrap() - big_t).abs() < 2e-5);
    // the negative phase has not ended: reported as absent, not as zero
    assert_eq!(
        (
            summary.negative_peak,
            summary.negative_impulse,
            summary.negative_duration
        ),
        (None, None, None)
    );
}

#[test]
fn a_gauge_the_shock_never_reached_says_so() {
    let summary = GaugeSummary::of(&record(|t| 1e-4 * t, 1e-2, 1.0));
    assert_eq!(summary.phase, Phase::NotReached);
    assert_eq!(
        (summary.arrival_time, summary.peak_overpressure),
        (None, None)
    );
}

#[test]
fn the_samples_read_back_from_their_csv() {
    let gauges = [Gauge {
        name: "g".into(),
        position: vec![0.0],
    }];
    let records = vec![record(|t| t * t, 0.1, 1.0)];
    let text = gauges::records_csv(&records, 1).unwrap();
    assert_eq!(gauges::records_from_csv(&text, &gauges, 1), Some(records));
    assert_eq!(gauges::records_from_csv(&text, &gauges, 2), None);
}

/// Sod's tube with a gauge at x = 0.3, which the shock passes at
/// t = 0.3 / S (S ≈ 1.752), and one at x = −0.3, which the rarefaction's
/// head (speed −c_L ≈ −1.183) reaches only after the end time 0.2.
fn sod_with_gauges() -> String {
    common::scene_text("sod.toml")
        + "\n[[gauges]]\nname = \"right\"\nposition = [0.3]\n\
           \n[[gauges]]\nname = \"left\"\nposition = [-0.3]\n"
}

#[test]
fn a_gauge_in_sods_tube_sees_the_exact_shock_arrive() {
    let scene = simulation::parse_scene(&sod_with_gauges(), Path::new("sod.toml")).unwrap();
    let outcome = simulation::run(&scene, &mut |_, _| {}).unwrap();
    assert_eq!(outcome.gauges.len(), 2);
    assert_eq!(
        outcome.gauges[0].samples.len() as u64,
        outcome.summary.steps + 1
    );
    let (left, right) = common::sod_states();
    let star = RiemannProblem::new(left, right, 1.4, 0.0).unwrap().star();
    // mass conservation across the right-moving shock
    let shock_speed = star.rho_right * star.v / (star.rho_right - right.rho);
    let [g_right, g_left] = &outcome.summary.gauges[..] else {
        panic!("two gauges")
    };
    assert_eq!(g_right.phase, Phase::Positive);
    assert!((g_right.ambient_pressure - 0.1).abs() < 1e-9);
    let arrival = g_right.arrival_time.unwrap();
    // the shock is spread over a few smoothing lengths of the shocked gas
    let h = 1.2 * 0.5 / (800.0 / 9.0) / 4.0;
    assert!(
        (arrival - 0.3 / shock_speed).abs() < 3.0 * h / shock_speed,
        "arrival {arrival} against {}",
        0.3 / shock_speed
    );
    let peak = g_right.peak_overpressure.unwrap();
    let exact = star.p - 0.1;
    assert!(
        (peak - exact).abs() < 0.03 * exact,
        "peak {peak} against {exact}"
    );
    // the positive phase lasts past the end time: no impulse is claimed
    assert_eq!(g_right.positive_impulse, None);
    assert_eq!(g_left.phase, Phase::NotReached);
}

#[test]
fn a_run_writes_its_gauges_csv_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("sod.toml");
    std::fs::write(&scene, sod_with_gauges()).unwrap();
    let out = dir.path().join("out");
    let status = Command::new(env!("CARGO_BIN_EXE_study"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--particles",
            "200",
            "--no-vtk",
        ])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(status.status.success(), "{status:?}");
    let csv = std::fs::read_to_string(out.join("gauges.csv")).unwrap();
    assert!(csv.starts_with("gauge,t,rho,p,vx\n"), "{}", &csv[..40]);
    assert!(csv.lines().filter(|l| l.starts_with("right,")).count() > 100);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["gauges"][0]["name"], "right");
    assert_eq!(summary["gauges"][1]["phase"], "not_reached");
}

#[test]
fn each_figure_is_compared_with_the_kingery_bulmash_fit_at_the_gauges_distance() {
    use blastsph::exact::kingery_bulmash::FreeAirBlast;
    use blastsph::scene::KingeryBulmash;
    // a Friedlander wave at 2 m from an 8 kg charge (Z = 1): its figures,
    // and the fit's there
    let fit = FreeAirBlast::new(8.0, 2.0).unwrap();
    let (ps, big_t, ta) = (0.9 * fit.overpressure, 0.002, 0.001);
    let dp = |t: f64| {
        let tau = t - ta;
        match tau < 0.0 {
            true => 0.0,
            false => ps * (1.0 - tau / big_t) * (-1.5 * tau / big_t).exp(),
        }
    };
    let mut record = record(dp, 1e-7, 0.004);
    record.name = "far".into();
    record.position = vec![2.0];
    let summary = GaugeSummary::of(&record);
    let charge = KingeryBulmash { charge_mass: 8.0 };
    let errors: std::collections::BTreeMap<String, f64> =
        gauges::fit_errors(&charge, std::slice::from_ref(&summary))
            .into_iter()
            .collect();
    let measured = summary.fit_figures().map(Option::unwrap);
    let fitted = gauges::fit_values(&fit);
    assert_eq!(errors.len(), 4, "{errors:?}");
    for (k, name) in gauges::FIT_FIGURES.iter().enumerate() {
        let error = errors[&format!("{name}_error_far")];
        assert_eq!(error, measured[k] / fitted[k] - 1.0, "{name}");
    }
    // the peak was built 10 % under the fit's
    assert!((errors["peak_error_far"] + 0.1).abs() < 1e-6, "{errors:?}");
    // a gauge whose phase did not end has no impulse nor duration to compare
    let open = GaugeSummary {
        positive_impulse: None,
        positive_duration: None,
        ..summary
    };
    let names: Vec<String> = gauges::fit_errors(&charge, &[open])
        .into_iter()
        .map(|(name, _)| name)
        .collect();
    assert_eq!(names, ["peak_error_far", "arrival_error_far"]);
}

#[test]
fn a_long_record_is_thinned_to_each_bins_extremes_in_time_order() {
    // 100 001 samples of a pulse with one sharp peak and one trough
    let long = record(
        |t| match t {
            t if (t - 0.3).abs() < 1e-9 => 5.0,
            t if (t - 0.7).abs() < 1e-9 => -2.0,
            t => 0.1 * (20.0 * t).sin(),
        },
        1e-5,
        1.0,
    );
    let kept = gauges::thinned(&long.samples, |s| s.t, |s| s.p, 100);
    assert!(kept.len() <= 200 && kept.len() >= 100, "{}", kept.len());
    assert!(kept.windows(2).all(|w| w[0] < w[1]));
    let p: Vec<f64> = kept.iter().map(|&k| long.samples[k].p).collect();
    let top = p.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let bottom = p.iter().cloned().fold(f64::INFINITY, f64::min);
    assert_eq!(
        (top, bottom),
        (6.0, -1.0),
        "the peak and the trough are kept"
    );
    // the file keeps the thinned samples; a record of few samples whole
    let text = gauges::records_csv(std::slice::from_ref(&long), 1).unwrap();
    let rows = String::from_utf8(text).unwrap().lines().count() - 1;
    assert!(rows <= 2 * gauges::CSV_BINS, "{rows}");
    let short = record(|t| t, 0.1, 1.0);
    let all = gauges::thinned(&short.samples, |s| s.t, |s| s.p, 100);
    assert_eq!(all, (0..short.samples.len()).collect::<Vec<_>>());
}

/// A study of Sod's gauges with the same model beside the particles: its
/// section shows a row per gauge of the Lagrangian line's figures, with
/// its energy kept to round-off; at the gauge the shock reaches, the
/// line's peak and the finest particles' are the exact jump within 5 %.
#[test]
fn a_gauge_study_shows_the_same_model_beside_the_particles() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sod.toml"), sod_with_gauges()).unwrap();
    let study = dir.path().join("sod_gauges.study.toml");
    std::fs::write(
        &study,
        "name = \"sod_gauges\"\ntitle = \"Sod's gauges\"\nscene = \"sod.toml\"\n\
         counts = [200, 400]\nquick_counts = [200, 400]\nquantities = []\n\
         same_model = { charge_zones = 100, grading = 1.0 }\n\n[gate]\nmax_energy_error = 1e-3\n",
    )
    .unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_study"))
        .args(["sweep", study.to_str().unwrap(), "--quick", "--no-vtk"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(status.status.success(), "{status:?}");
    let section: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("reports/sod_gauges/section.json")).unwrap(),
    )
    .unwrap();
    let markdown = section["markdown"].as_str().unwrap();
    let rows: Vec<&str> = markdown
        .lines()
        .filter(|l| l.starts_with("| same model, 100 zones across, q = 1 |"))
        .collect();
    assert_eq!(rows.len(), 2, "{markdown}");
    let cells: Vec<&str> = rows[0].split('|').map(str::trim).collect();
    let energy: f64 = cells[2].parse().unwrap();
    assert!(energy.abs() < 1e-12, "{}", rows[0]);
    assert_eq!(cells[3], "right");
    let (left, right) = common::sod_states();
    let exact = RiemannProblem::new(left, right, 1.4, 0.0).unwrap().star().p - 0.1;
    let particles = markdown
        .lines()
        .find(|l| l.starts_with("| cubic N=400 |") && l.contains("| right |"))
        .unwrap_or_else(|| panic!("{markdown}"));
    for row in [rows[0], particles] {
        let peak: f64 = row
            .split('|')
            .map(str::trim)
            .nth(5)
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (peak / exact - 1.0).abs() < 0.05,
            "{peak} against {exact}: {row}"
        );
    }
    assert!(rows[1].contains("| left |") && rows[1].contains("not reached by the end"));
}
