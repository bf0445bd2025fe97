//! Finite-rate kinetics: a uniform periodic box at rest, where each particle
//! is a constant-volume reactor, against the closed form of a first-order
//! reaction without activation and against the integrator itself at a tight
//! tolerance; a stiff rate takes a bounded number of substeps; the
//! mass-action mechanisms keep Σ Y = 1 and the total energy; bad mechanisms
//! are refused naming the file and key.

use blastsph::effects::kinetics::integrator::integrate;
use blastsph::effects::kinetics::mass_action::{MassAction, MassActionReactor};
use blastsph::effects::kinetics::mechanism::{LeeTarver, Mechanism, RateLaw};
use blastsph::effects::kinetics::one_step::OneStep;
use blastsph::materials::{MaterialSpec, Materials};
use blastsph::scene::Scene;
use blastsph::simulation;
use std::path::Path;

fn one_step_mechanism(k: f64, activation: f64) -> String {
    format!(
        r#"
[effects.kinetics.mechanism]
species = [{{ name = "fuel" }}, {{ name = "ash" }}]

[[effects.kinetics.mechanism.reactions]]
reactants = {{ fuel = 1 }}
products = {{ ash = 1 }}
rate = {{ law = "arrhenius", k = {k}, order = 1.0, activation = {activation} }}
"#
    )
}

/// A gas at rest in a periodic line, its material and kinetics given.
fn box_scene(eos: &str, kinetics: &str) -> String {
    format!(
        r#"
name = "reactor"
dim = 1
end_time = 0.5

[domain]
lower = [0.0]
upper = [1.0]
boundary = ["periodic"]

[particles]
count = 100

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "gas"
eos = {eos}

[time_step]
courant = 0.3

[[regions]]
lower = [0.0]
upper = [1.0]
rho = 1.0
e = 2.5

[effects.kinetics]
{kinetics}
"#
    )
}

/// A heat-releasing gas at rest in a periodic line, reacting at rate k.
fn reactor_scene(k: f64, activation: f64, tolerance: f64) -> Scene {
    let text = box_scene(
        r#"{ kind = "heat_release", gamma = 1.4, q = 2.0 }"#,
        &format!(
            "tolerance = {tolerance}
{}",
            one_step_mechanism(k, activation)
        ),
    );
    blastsph::simulation::parse_scene(&text, Path::new("reactor.toml")).unwrap()
}

fn column(scene: &Scene, name: &str) -> (Vec<f64>, simulation::Summary) {
    let outcome = simulation::run(scene, &mut |_, _| {}).unwrap();
    let last = outcome.snapshots.last().unwrap();
    let column = last.extra.iter().find(|(column, _)| column == name);
    (column.unwrap().1.clone(), outcome.summary)
}

fn reacted(scene: &Scene) -> (Vec<f64>, simulation::Summary) {
    column(scene, "ash")
}

/// The heat-releasing gas of the reactor scene, as materials.
fn gas() -> Materials {
    let spec: MaterialSpec =
        toml::from_str("name = \"gas\"\neos = { kind = \"heat_release\", gamma = 1.4, q = 2.0 }")
            .unwrap();
    Materials::new(&[spec]).unwrap()
}

/// λ after `duration` from 0 at (ρ, e) = (1, 2.5), and the substeps.
fn advance(materials: &Materials, law: RateLaw, duration: f64, tolerance: f64) -> (f64, u64, u64) {
    let reactor = OneStep {
        law,
        materials,
        material: 0,
        rho: 1.0,
        e: 2.5,
    };
    let ([lambda], steps) = integrate(&reactor, &[0.0], duration, tolerance).unwrap();
    (lambda, steps.taken, steps.rejected)
}

fn arrhenius(k: f64, activation: f64) -> RateLaw {
    RateLaw::Arrhenius {
        k,
        order: 1.0,
        activation,
    }
}

#[test]
fn first_order_without_activation_follows_the_closed_form() {
    let k = 3.0;
    for tolerance in [1e-6, 1e-9] {
        let (lambda, summary) = reacted(&reactor_scene(k, 0.0, tolerance));
        let exact = 1.0 - (-k * 0.5_f64).exp();
        let error = lambda.iter().map(|l| (l - exact).abs()).fold(0.0, f64::max);
        assert!(
            error <= 10.0 * tolerance,
            "tolerance {tolerance}: error {error:e}"
        );
        // the heat went into the pressure at constant energy: total energy kept
        assert!(summary.energy_error < 1e-12, "{}", summary.energy_error);
        assert!(summary.effects["kinetics_substeps"] > 0);
    }
}

#[test]
fn activated_reaction_converges_to_the_tight_integration() {
    let materials = gas();
    // the state of the scene's gas: ρ = 1, e = 2.5
    let (reference, _, _) = advance(&materials, arrhenius(5.0, 2.0), 0.5, 1e-12);
    assert!(reference > 0.1 && reference < 0.999, "λ = {reference}");
    let mut last_error = f64::INFINITY;
    for tolerance in [1e-4, 1e-6, 1e-8] {
        let (lambda, taken, _) = advance(&materials, arrhenius(5.0, 2.0), 0.5, tolerance);
        let error = (lambda - reference).abs();
        assert!(error < last_error, "tolerance {tolerance}: error {error:e}");
        assert!(
            error <= 100.0 * tolerance,
            "tolerance {tolerance}: error {error:e}"
        );
        assert!(taken > 0);
        last_error = error;
    }
    // the hydrodynamic run agrees with the reactor it splits into
    let (lambda, _) = reacted(&reactor_scene(5.0, 2.0, 1e-8));
    assert!(
        lambda.iter().all(|l| (l - reference).abs() < 1e-5),
        "{}",
        lambda[0]
    );
}

/// The implicit substeps follow the reaction, not the interval: a rate whose
/// time 1e-8 is eight decades below the interval takes about as many
/// substeps as one a hundredth of it (the transient, resolved to the
/// tolerance, then steps growing fourfold to the end).
#[test]
fn a_stiff_rate_takes_a_bounded_number_of_substeps() {
    let materials = gas();
    let substeps = |k: f64| {
        let (lambda, taken, rejected) = advance(&materials, arrhenius(k, 0.0), 1.0, 1e-6);
        assert!((lambda - 1.0).abs() < 1e-6, "k = {k}: λ = {lambda}");
        taken + rejected
    };
    let (mild, stiff) = (substeps(1e2), substeps(1e8));
    assert!(
        stiff < 2 * mild && stiff < 2000,
        "{stiff} substeps for k = 1e8, {mild} for 1e2"
    );
}

/// A rate too slow to matter over the interval (a gas ahead of a front)
/// takes a single explicit step, still to the closed form.
#[test]
fn a_negligible_rate_takes_one_step() {
    let (lambda, taken, rejected) = advance(&gas(), arrhenius(1e-9, 0.0), 1.0, 1e-6);
    assert_eq!((taken, rejected), (1, 0));
    let exact = -(-1e-9_f64).exp_m1();
    assert!(
        (lambda - exact).abs() <= 1e-6 * exact,
        "{lambda} vs {exact}"
    );
}

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A gas mixture at rest reacting by a mechanism file of `studies/mechanisms/`.
fn mixture_scene(mechanism: &str, e: f64, tolerance: f64) -> Scene {
    let text = box_scene(
        r#"{ kind = "gas_mixture" }"#,
        &format!("mechanism = \"mechanisms/{mechanism}\"\ntolerance = {tolerance}"),
    )
    .replace("e = 2.5", &format!("e = {e}"));
    blastsph::simulation::parse_scene(&text, &manifest().join("studies/reactor.toml")).unwrap()
}

#[test]
fn every_shipped_mechanism_is_valid() {
    let folder = manifest().join("studies/mechanisms");
    let mut count = 0;
    for entry in std::fs::read_dir(&folder).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        Mechanism::parse(&text, &path).unwrap_or_else(|e| panic!("{e:?}"));
        count += 1;
    }
    assert!(count >= 4, "{count} mechanisms");
}

/// The composition after `duration` of one constant-volume reactor of a
/// mechanism file at (ρ, e), from pure fuel, and its substeps.
fn mixture_reactor(file: &str, e: f64, duration: f64, tolerance: f64) -> (Vec<f64>, u64) {
    let path = manifest().join("studies/mechanisms").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let mechanism = Mechanism::parse(&text, &path).unwrap();
    let mechanism = MassAction::new(&mechanism);
    let reactor = MassActionReactor {
        mechanism: &mechanism,
        rho: 1.0,
        e,
    };
    let mut y0 = vec![0.0; mechanism.species()];
    y0[0] = 1.0;
    let (y, steps) = integrate(&reactor, &y0, duration, tolerance).unwrap();
    (y, steps.taken + steps.rejected)
}

/// The two-step mechanism in a gas mixture at constant volume: the
/// composition keeps Σ Y = 1 to round-off and stays in [0, 1], the heat
/// goes into the temperature at constant total energy, and the run agrees
/// with one reactor integrated at a tolerance of 1e-10.
#[test]
fn two_step_mechanism_keeps_mass_and_energy() {
    // T = 5 at the start: e = e_fuel + c_v T = 50 + 5 × 5
    let (reference, _) = mixture_reactor("two_step.toml", 75.0, 0.5, 1e-10);
    let scene = mixture_scene("two_step.toml", 75.0, 1e-6);
    let outcome = simulation::run(&scene, &mut |_, _| {}).unwrap();
    let last = outcome.snapshots.last().unwrap();
    let column = |name: &str| {
        let found = last.extra.iter().find(|(column, _)| column == name);
        found
            .unwrap_or_else(|| panic!("no column {name}"))
            .1
            .clone()
    };
    let species = [column("fuel"), column("radical"), column("product")];
    let temperature = column("temperature");
    for i in 0..species[0].len() {
        let y: Vec<f64> = species.iter().map(|s| s[i]).collect();
        let sum: f64 = y.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12, "particle {i}: Σ Y = {sum}");
        assert!(y.iter().all(|&y| (0.0..=1.0).contains(&y)), "{y:?}");
        // T = (e − Σ Y e_k)/c_v with e unchanged: 5 + 10 Y_product
        let expected = 5.0 + 10.0 * y[2];
        assert!(
            (temperature[i] - expected).abs() < 1e-9,
            "{}",
            temperature[i]
        );
        for (k, s) in species.iter().enumerate() {
            let error = (s[i] - reference[k]).abs();
            assert!(error < 1e-4, "species {k}: error {error:e}");
        }
    }
    // the reaction has gone through both steps
    assert!(
        species[2][0] > 0.05 && species[0][0] < 0.95,
        "{:?}",
        species[2][0]
    );
    assert!(
        outcome.summary.energy_error < 1e-12,
        "{}",
        outcome.summary.energy_error
    );
}

/// Time scales eight decades apart (1e-8 and 1): the fast step is done
/// within the first substeps, the slow one follows its closed form, and the
/// substeps are bounded by the slow step's accuracy: about as many as with
/// a fast step of 1e-2.
#[test]
fn a_mechanism_spanning_eight_decades_takes_bounded_substeps() {
    let (y, stiff) = mixture_reactor("stiff.toml", 15.0, 1.0, 1e-8);
    assert!(y[0] < 1e-12, "fuel {}", y[0]);
    let exact = -(-1.0_f64).exp_m1();
    assert!((y[2] - exact).abs() < 1e-6, "{} vs {exact}", y[2]);
    let mild_text = std::fs::read_to_string(manifest().join("studies/mechanisms/stiff.toml"))
        .unwrap()
        .replace("a = 1e8", "a = 1e2");
    let mild: Mechanism = toml::from_str(&mild_text).unwrap();
    let mild = MassAction::new(&mild);
    let reactor = MassActionReactor {
        mechanism: &mild,
        rho: 1.0,
        e: 15.0,
    };
    let (_, steps) = integrate(&reactor, &vec![1.0, 0.0, 0.0], 1.0, 1e-8).unwrap();
    let mild = steps.taken + steps.rejected;
    assert!(stiff < 2 * mild, "{stiff} substeps for 1e8, {mild} for 1e2");
    // in the hydrodynamic run, Σ Y stays 1 and the slow step its closed form
    let scene = mixture_scene("stiff.toml", 15.0, 1e-8);
    let outcome = simulation::run(&scene, &mut |_, _| {}).unwrap();
    let last = outcome.snapshots.last().unwrap();
    let product = &last.extra.iter().find(|(c, _)| c == "product").unwrap().1;
    let exact = -(-0.5_f64).exp_m1();
    assert!(
        (product[0] - exact).abs() < 1e-6,
        "{} vs {exact}",
        product[0]
    );
}

/// The ignition term of Lee–Tarver alone, with b = 1, at fixed compression
/// η: λ = 1 − exp(−I η^x t) until λ reaches its limit, where it stops.
#[test]
fn lee_tarver_ignition_follows_its_closed_form_and_stops_at_its_limit() {
    let law = |ignition_max| {
        RateLaw::LeeTarver(LeeTarver {
            i: 2.0,
            b: 1.0,
            a: 0.1,
            x: 2.0,
            g1: 0.0,
            c: 0.667,
            d: 1.0,
            y: 2.0,
            g2: 0.0,
            e: 0.667,
            g: 0.667,
            z: 1.0,
            ignition_max,
            growth1_max: 0.8,
            growth2_min: 0.8,
            rho0: 0.5,
        })
    };
    let materials = gas();
    // η = ρ/ρ0 − 1 − a = 0.9
    let (lambda, _, _) = advance(&materials, law(1.0), 0.5, 1e-10);
    let exact = -(-2.0 * 0.81 * 0.5_f64).exp_m1();
    assert!((lambda - exact).abs() < 1e-8, "{lambda} vs {exact}");
    let (lambda, _, _) = advance(&materials, law(0.3), 0.5, 1e-10);
    assert!((lambda - 0.3).abs() < 1e-8, "{lambda}");
}

/// The JWL++ law with b = 0 is first order: λ = 1 − exp(−G t); with b > 0
/// it reacts faster as the reaction raises the pressure.
#[test]
fn pressure_law_follows_the_pressure() {
    let materials = gas();
    let law = |b| RateLaw::Pressure {
        g: 1.0,
        b,
        order: 1.0,
    };
    let (lambda, _, _) = advance(&materials, law(0.0), 0.5, 1e-10);
    let exact = -(-0.5_f64).exp_m1();
    assert!((lambda - exact).abs() < 1e-8, "{lambda} vs {exact}");
    // p = (γ − 1) ρ (e + λ q) ≥ 1 here, so the rate is at least G (1 − λ)
    let (faster, _, _) = advance(&materials, law(1.0), 0.5, 1e-10);
    assert!(faster > lambda, "{faster} vs {lambda}");
}

/// Each bad mechanism or kinetics table is refused naming the file, the key
/// and the reason.
#[test]
fn bad_mechanisms_are_refused_naming_file_and_key() {
    let folder = std::env::temp_dir().join(format!("blastsph-mechanisms-{}", std::process::id()));
    std::fs::create_dir_all(folder.join("mechanisms")).unwrap();
    let good =
        std::fs::read_to_string(manifest().join("studies/mechanisms/two_step.toml")).unwrap();
    let refusal = |mechanism: &str, eos: &str| {
        std::fs::write(folder.join("mechanisms/bad.toml"), mechanism).unwrap();
        let text = box_scene(eos, "mechanism = \"mechanisms/bad.toml\"");
        let error =
            blastsph::simulation::parse_scene(&text, &folder.join("scene.toml")).unwrap_err();
        error
            .to_string()
            .replace(&folder.display().to_string(), "DIR")
    };
    let gas_mixture = r#"{ kind = "gas_mixture" }"#;
    let cases = [
        (
            good.replace("[[reactions]]", "[[reactions]"),
            "DIR/mechanisms/bad.toml: TOML parse error",
        ),
        (
            good.replace("products = { product = 1 }", "products = { soot = 1 }"),
            "DIR/mechanisms/bad.toml: key `reactions[1].products.soot`: unknown species `soot`",
        ),
        (
            good.replace("products = { product = 1 }", "products = { product = 2 }"),
            "DIR/mechanisms/bad.toml: key `reactions[1].products`: does not conserve mass: the reactants weigh 1 and the products 2 (Σ ν W)",
        ),
        (
            good.replace("a = 27.0", "a = -27.0"),
            "DIR/mechanisms/bad.toml: key `reactions[1].rate.a`: must be non-negative and finite (got -27)",
        ),
        (
            good.replace("cv = 5.0, energy = 0.0", "energy = 0.0"),
            "DIR/mechanisms/bad.toml: key `species[2].cv`: a mass-action mechanism needs every species' cv (its temperature)",
        ),
        (
            good.replace("name = \"radical\"", "name = \"rho\""),
            "DIR/mechanisms/bad.toml: key `species[1].name`: `rho` is the name of a particle column",
        ),
    ];
    for (mechanism, expected) in cases {
        let message = refusal(&mechanism, gas_mixture);
        assert!(
            message.starts_with(expected),
            "{message}\nexpected {expected}"
        );
    }
    let missing = box_scene(gas_mixture, "mechanism = \"mechanisms/none.toml\"");
    let message = blastsph::simulation::parse_scene(&missing, &folder.join("scene.toml"))
        .unwrap_err()
        .to_string()
        .replace(&folder.display().to_string(), "DIR");
    assert!(
        message.starts_with(
            "DIR/scene.toml: key `effects.kinetics.mechanism`: cannot read the mechanism file DIR/mechanisms/none.toml"
        ),
        "{message}"
    );
    // kinetics for a material without a mixture EOS, and a one-step law for a gas mixture
    assert_eq!(
        refusal(&good, r#"{ kind = "ideal_gas", gamma = 1.4 }"#),
        "DIR/scene.toml: key `effects.kinetics`: needs a material with eos.kind = \"mixture\""
    );
    let one_step =
        std::fs::read_to_string(manifest().join("studies/mechanisms/one_step.toml")).unwrap();
    assert_eq!(
        refusal(&one_step, gas_mixture),
        "DIR/scene.toml: key `effects.kinetics.material`: `gas` is a gas mixture: its mechanism's reactions must be mass action"
    );
    std::fs::remove_dir_all(&folder).unwrap();
}

/// The reactor study's references: the closed form of a first-order chain
/// and the integrator at 1e-10 agree to far below the tightest swept
/// tolerance (1e-9), which bounds what the integrated reference (the
/// two-step case's) adds to the errors it measures.
#[test]
fn the_reactor_references_agree() {
    use blastsph::exact::reactor::ReactorReference;
    use blastsph::exact::reactor::ReactorSolution;
    for file in ["reactor.toml", "reactor_stiff.toml"] {
        let scene = Scene::load(&manifest().join("studies").join(file)).unwrap();
        let closed = ReactorSolution::new(&scene, ReactorReference::ClosedForm).unwrap();
        let integrated = ReactorSolution::new(&scene, ReactorReference::Integrator).unwrap();
        let t = scene.end_time;
        let (a, b) = (closed.composition(t), integrated.composition(t));
        let difference = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(difference < 1e-10, "{file}: {a:?} vs {b:?}");
        assert!(a[a.len() - 1] > 0.3, "{file}: the reaction has gone: {a:?}");
    }
    // the first-order box against λ = 1 − exp(−k t), k = 3
    let scene = Scene::load(&manifest().join("studies/reactor.toml")).unwrap();
    let closed = ReactorSolution::new(&scene, ReactorReference::ClosedForm).unwrap();
    let lambda = closed.composition(0.5)[1];
    assert!((lambda + (-1.5_f64).exp_m1()).abs() < 1e-15, "{lambda}");
    // the stiff chain: the fast step is done, the slow one at exp(−t)
    let scene = Scene::load(&manifest().join("studies/reactor_stiff.toml")).unwrap();
    let y = ReactorSolution::new(&scene, ReactorReference::ClosedForm)
        .unwrap()
        .composition(0.5);
    assert!(y[0] == 0.0 && (y[1] - 1e8 / (1e8 - 1.0) * (-0.5_f64).exp()).abs() < 1e-15);
}

/// A reactor scene is a uniform periodic box at rest of the kinetics'
/// material, and `closed_form` needs a first-order chain: others are
/// refused naming the key.
#[test]
fn reactor_scenes_are_checked() {
    let text = std::fs::read_to_string(manifest().join("studies/reactor_two_step.toml")).unwrap();
    let file = manifest().join("studies/reactor_x.toml");
    let refusal = |text: &str| {
        blastsph::simulation::parse_scene(text, &file)
            .unwrap_err()
            .to_string()
    };
    let closed = text.replace("reference = \"integrator\"", "reference = \"closed_form\"");
    assert!(
        refusal(&closed).contains(
            "key `exact.reference`: closed_form needs a chain of first-order reactions without activation"
        ),
        "{}",
        refusal(&closed)
    );
    let moving = text.replace("e = 55.0", "e = 55.0\nv = [0.1]");
    assert!(
        refusal(&moving).contains("key `exact.kind`: reactor needs kinetics and one region"),
        "{}",
        refusal(&moving)
    );
    let walled = text.replace("boundary = [\"periodic\"]", "boundary = [\"wall\"]");
    assert!(
        refusal(&walled).contains("key `exact.kind`: reactor needs"),
        "{}",
        refusal(&walled)
    );
    blastsph::simulation::parse_scene(&text, &file).unwrap();
}

/// A wall-time limit is honoured inside a step: once it has passed, the
/// kinetics' pass skips the particles left and the run stops after it,
/// instead of finishing a pass that may take far longer than the limit.
#[test]
fn the_wall_time_limit_stops_a_run_inside_its_kinetics_pass() {
    let mut scene = mixture_scene("two_step.toml", 75.0, 1e-14);
    scene.time_step.max_wall_seconds = Some(1e-9);
    let error = simulation::run(&scene, &mut |_, _| {}).unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("wall_seconds")
            && message.contains("time_step.max_wall_seconds reached inside a step"),
        "{message}"
    );
}
