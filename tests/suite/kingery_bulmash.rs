//! The Kingery–Bulmash free-air fits (ARBRL-TR-02555) as the code
//! evaluates them, against values of the same fits transcribed
//! independently (a stand-alone evaluation of the published coefficients,
//! which agrees with the UFC 3-340-02 Fig. 2-7 tables OpenRadioss ships
//! to 4e-4), Hopkinson–Cranz scaling, and the ranges refused.

use blastsph::exact::kingery_bulmash::{FreeAirBlast, KingeryBulmashError};

#[test]
fn the_fits_give_the_published_free_air_values() {
    // W = 1 kg: Z, overpressure kPa, impulse kPa·ms, arrival ms, duration ms
    let table = [
        (1.0, 934.86, 174.54, 0.5318, 1.7949),
        (2.0, 194.67, 92.12, 1.9440, 1.8459),
        (5.0, 31.30, 40.62, 8.9953, 3.3334),
        (10.0, 11.09, 21.13, 22.722, 4.1995),
        (20.0, 4.45, 10.75, 50.968, 5.1425),
    ];
    for (z, pressure, impulse, arrival, duration) in table {
        let blast = FreeAirBlast::new(1.0, z).expect("inside the fits");
        let close =
            |got: f64, want: f64, digits: f64| (got / want - 1.0).abs() < 0.6 * digits / want;
        assert!(
            close(blast.overpressure / 1e3, pressure, 0.01),
            "Z = {z}: {blast:?}"
        );
        assert!(close(blast.impulse, impulse, 0.01), "Z = {z}: {blast:?}");
        assert!(
            close(blast.arrival * 1e3, arrival, 1e-4 * arrival.max(1.0)),
            "Z = {z}: {blast:?}"
        );
        assert!(
            close(blast.duration * 1e3, duration, 1e-4),
            "Z = {z}: {blast:?}"
        );
    }
}

#[test]
fn a_thousand_times_the_charge_is_ten_times_the_length_and_time() {
    for z in [0.5, 1.0, 3.0, 12.0, 35.0] {
        let small = FreeAirBlast::new(1.0, z).unwrap();
        let large = FreeAirBlast::new(1000.0, 10.0 * z).unwrap();
        let same = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-12;
        assert!(same(large.scaled_distance, small.scaled_distance));
        assert!(same(large.overpressure, small.overpressure));
        assert!(same(large.impulse, 10.0 * small.impulse));
        assert!(same(large.arrival, 10.0 * small.arrival));
        assert!(same(large.duration, 10.0 * small.duration));
    }
}

#[test]
fn the_overpressure_falls_and_the_arrival_grows_with_distance() {
    let mut last = FreeAirBlast::new(1.0, 0.15).unwrap();
    for k in 1..=400 {
        let z = 0.15 * (40.0_f64 / 0.15).powf(k as f64 / 400.0);
        let blast = FreeAirBlast::new(1.0, z.min(40.0)).unwrap();
        assert!(blast.overpressure < last.overpressure, "Z = {z}");
        assert!(blast.arrival > last.arrival, "Z = {z}");
        last = blast;
    }
}

#[test]
fn outside_the_fits_nothing_is_extrapolated() {
    assert!(matches!(
        FreeAirBlast::new(1.0, 40.5),
        Err(KingeryBulmashError::OutOfRange { .. })
    ));
    // inside the pressure fit, below the duration's
    match FreeAirBlast::new(1.0, 0.1) {
        Err(KingeryBulmashError::OutOfRange {
            quantity, lower, ..
        }) => {
            assert_eq!((quantity, lower), ("positive-phase duration", 0.147));
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        FreeAirBlast::new(-1.0, 5.0),
        Err(KingeryBulmashError::Mass { .. })
    ));
    assert!(matches!(
        FreeAirBlast::new(1.0, f64::NAN),
        Err(KingeryBulmashError::Distance { .. })
    ));
}

/// The shipped free-air scene's gauges to 6 ms, as the same model records
/// them on a Lagrangian line of `charge_zones` zones across the charge.
fn same_model_peaks(charge_zones: usize, grading: f64) -> Vec<(String, f64, f64)> {
    use blastsph::exact::lagrangian::Zoning;
    use blastsph::gauges::SameModelFigures;
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/free_air.toml");
    let mut scene = blastsph::simulation::load_scene(&file).unwrap();
    scene.end_time = 0.006;
    let zoning = Zoning {
        charge_zones,
        grading,
    };
    let figures = SameModelFigures::of(&scene, zoning).unwrap();
    // compatible: the energy is kept to round-off
    assert!(
        figures.energy_error.abs() < 1e-12,
        "{}",
        figures.energy_error
    );
    figures
        .gauges
        .iter()
        .filter_map(|g| Some((g.name.clone(), g.distance(), g.peak_overpressure?)))
        .collect()
}

/// What the model itself gives (JWL products without afterburning, ideal
/// air), apart from the particles: within 20 % of the fits' peaks from
/// Z = 1 to 3 (about +5 %, -12 %, -11 % converged), and the same within
/// 10 % when the zones are halved.
#[test]
fn the_same_model_on_a_lagrangian_line_comes_near_the_fits() {
    let coarse = same_model_peaks(8, 1.0075);
    let fine = same_model_peaks(16, 1.00375);
    for z in [1.0, 2.0, 3.0] {
        let peak = |peaks: &[(String, f64, f64)]| {
            peaks
                .iter()
                .find(|(_, r, _)| *r == z)
                .map(|(_, _, p)| *p)
                .unwrap_or_else(|| panic!("the gauge at Z = {z} saw the blast by 6 ms"))
        };
        let fit = FreeAirBlast::new(1.0, z).unwrap().overpressure;
        let (coarse, fine) = (peak(&coarse), peak(&fine));
        assert!(
            (fine / fit - 1.0).abs() < 0.2,
            "Z = {z}: {fine} Pa against {fit}"
        );
        assert!(
            (coarse / fine - 1.0).abs() < 0.1,
            "Z = {z}: {coarse} → {fine} Pa"
        );
    }
}
