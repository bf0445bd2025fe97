//! Hopkinson–Cranz scaling on the particles: a TNT sphere going off in
//! air, run at 1 kg and at 1000 kg with every length and time scaled by
//! W^(1/3) = 10, gives its gauges the same overpressure and the same
//! arrival times and impulses in scaled units, as the blast engineer's
//! curves assume (Kingery & Bulmash 1984). Nothing in the scheme may carry
//! a length or a time of its own.

use blastsph::gauges::Phase;
use blastsph::scene::Scene;
use blastsph::simulation::{self, RunOutcome};
use std::path::Path;

/// W kg of TNT (the paper's JWL products, ρ 1630 kg/m³) as a sphere of 20
/// shells lit at its centre, in air (γ 1.4, 1.225 kg/m³, 101 325 Pa)
/// graded outward to 0.5 W^(1/3) m, with gauges at 0.07, 0.1 and 0.13
/// W^(1/3) m, run to 30 W^(1/3) µs: the shock has passed the gauges.
fn charge_in_air(mass: f64) -> RunOutcome {
    let scale = mass.cbrt();
    let radius = (3.0 * mass / (4.0 * std::f64::consts::PI * 1630.0)).cbrt();
    let spacing = radius / 20.0;
    let text = format!(
        r#"
name = "charge_in_air"
dim = 1
geometry = "spherical"
density = "number"
units = "si"
end_time = {end_time:e}

[domain]
lower = [0.0]
upper = [{upper:e}]
boundary = ["wall"]

[particles]
count = 120

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "tnt"
eos = {{ kind = "reacting", unreacted = "tnt_unreacted", products = "tnt_products" }}

[[materials]]
name = "tnt_products"
eos = {{ kind = "jwl", a = 3.7e11, b = 3.2e9, r1 = 4.15, r2 = 0.95, omega = 0.3, rho0 = 1630.0 }}

[[materials]]
name = "tnt_unreacted"
eos = {{ kind = "unreacted", products = "tnt_products", rho0 = 1630.0, e0 = 4.29e6 }}

[[materials]]
name = "air"
eos = {{ kind = "ideal_gas", gamma = 1.4 }}

[effects.viscosity]
alpha = 1.0
beta = 2.0

[effects.adaptive_h]
tolerance = 1e-6

[effects.burn]
origin = [0.0]
mode = "ramp"

[time_step]
courant = 0.3

[[regions]]
lower = [0.0]
upper = [{radius:e}]
material = "tnt"
rho = 1630.0
e = 4.29e6
spacing = {spacing:e}

[[regions]]
lower = [{radius:e}]
upper = [{upper:e}]
material = "air"
rho = 1.225
p = 101325.0
spacing = {spacing:e}
grading = 1.01

[[gauges]]
name = "near"
position = [{near:e}]

[[gauges]]
name = "middle"
position = [{middle:e}]

[[gauges]]
name = "far"
position = [{far:e}]
"#,
        end_time = 30e-6 * scale,
        upper = 0.5 * scale,
        near = 0.07 * scale,
        middle = 0.1 * scale,
        far = 0.13 * scale,
    );
    let scene = Scene::parse(&text, Path::new("charge_in_air.toml")).expect("a valid scene");
    simulation::run(&scene, &mut |_, _| {}).expect("the run ends")
}

#[test]
fn a_thousandfold_charge_gives_the_same_blast_in_scaled_units() {
    // measured: 1 452 steps each, and the gauges' peak overpressure
    // (587, 78.6 and 33.1 MPa) and arrival time (11.1, 17.6 and 21.7 µs)
    // agree to 1e-13 (their positive phases have not ended by the end)
    let (small, large) = (charge_in_air(1.0), charge_in_air(1000.0));
    assert_eq!(
        small.summary.steps, large.summary.steps,
        "the steps scale with the times"
    );
    for (a, b) in small.summary.gauges.iter().zip(&large.summary.gauges) {
        assert!(a.phase != Phase::NotReached, "{}: the shock passed", a.name);
        let pairs = [
            (
                "peak overpressure",
                a.peak_overpressure,
                b.peak_overpressure,
                1.0,
            ),
            ("arrival time", a.arrival_time, b.arrival_time, 10.0),
            (
                "positive impulse",
                a.positive_impulse,
                b.positive_impulse,
                10.0,
            ),
        ];
        for (what, small, large, factor) in pairs {
            let (Some(small), Some(large)) = (small, large) else {
                assert_eq!(
                    small, large,
                    "{} {what}: measured at one charge only",
                    a.name
                );
                continue;
            };
            let scaled = large / factor;
            assert!(
                (scaled / small - 1.0).abs() < 1e-11,
                "{} {what}: {small} at 1 kg, {scaled} scaled from 1000 kg",
                a.name
            );
        }
    }
}
