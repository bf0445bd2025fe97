//! The study machinery: bad study files, resuming, results, and a gate that can fail.

use crate::common;

use blastsph::metrics::fit_power_law;
use blastsph::report::{figures, page};
use blastsph::simulation;
use blastsph::study::Tier;
use blastsph::study::{self, significant, GateVerdict, Quantity, Study, SweepOptions};
use std::path::{Path, PathBuf};

/// A small Sod study written into `dir`, with `extra` appended.
fn write_study(dir: &Path, body: &str) -> PathBuf {
    let scene = common::studies().join("sod.toml");
    let text = format!(
        "name = \"tiny\"\ntitle = \"tiny Sod\"\nscene = {:?}\n{body}",
        scene.to_string_lossy()
    );
    let path = dir.join("tiny.study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

const GOOD: &str = r#"counts = [100, 200]
quick_counts = [100, 200]
quantities = ["rho", "p"]
[gate]
min_order = { rho = 0.5 }
max_energy_error = 1e-3
"#;

fn load_error(body: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = write_study(dir.path(), body);
    format!("{:#}", Study::load(&path).unwrap_err())
}

/// The report of one study's outcome.
fn report_page(study: &Study, outcome: &study::StudyOutcome) -> String {
    page::page(&[page::Section::of(study, outcome, "test")], None)
}

fn sweep(study: &Study, out: &Path) -> study::StudyOutcome {
    let options = SweepOptions {
        tier: Tier::Quick,
        out: out.to_path_buf(),
        threads: None,
        vtk: false,
        progress: &|_| {},
    };
    let outcome = study::sweep(study, &options).unwrap();
    study::write_results(&out.join("results.csv"), &outcome).unwrap();
    outcome
}

#[test]
fn missing_scene_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.study.toml");
    std::fs::write(
        &path,
        format!("name = \"s\"\ntitle = \"s\"\nscene = \"nowhere.toml\"\n{GOOD}"),
    )
    .unwrap();
    let message = format!("{:#}", Study::load(&path).unwrap_err());
    assert!(message.contains("s.study.toml: key `scene`"), "{message}");
    assert!(message.contains("nowhere.toml"), "{message}");
}

#[test]
fn empty_particle_list_is_refused() {
    let message = load_error(&GOOD.replace("counts = [100, 200]\nquick", "counts = []\nquick"));
    assert!(
        message.contains("tiny.study.toml: key `counts`: the particle list is empty"),
        "{message}"
    );
}

#[test]
fn variant_key_the_scene_lacks_is_refused() {
    let body =
        format!("{GOOD}\n[[variants]]\nname = \"odd\"\nset = {{ \"kernel.colour\" = \"red\" }}\n");
    let message = load_error(&body);
    assert!(
        message.contains("tiny.study.toml: key `variants[0].set`: variant `odd`: the scene has no key `kernel.colour`"),
        "{message}"
    );
}

#[test]
fn variant_value_is_validated_like_a_scene() {
    let body = format!(
        "{GOOD}\n[[variants]]\nname = \"cold\"\nset = {{ \"materials.0.eos.gamma\" = 0.5 }}\n"
    );
    let message = load_error(&body);
    assert!(message.contains("variant `cold`"), "{message}");
    assert!(
        message.contains("key `materials[0].eos.gamma`: must be greater than 1"),
        "{message}"
    );
}

#[test]
fn threshold_that_is_not_a_number_is_refused() {
    let message = load_error(&GOOD.replace("rho = 0.5", "rho = \"high\""));
    assert!(
        message.contains("tiny.study.toml: key `gate.min_order.rho`"),
        "{message}"
    );
    assert!(
        message.contains("invalid type: string \"high\""),
        "{message}"
    );
}

#[test]
fn the_cases_a_study_shares_among_processes_are_its_large_ones() {
    let dir = tempfile::tempdir().unwrap();
    let shared = format!("{GOOD}[processes]\nfrom_particles = 200\ncount = 2\n");
    let study = Study::load(&write_study(dir.path(), &shared)).unwrap();
    let processes: Vec<(String, usize)> = study
        .cases(Tier::Quick)
        .into_iter()
        .map(|case| (case.id, case.processes))
        .collect();
    assert_eq!(
        processes,
        [("cubic-100".into(), 1), ("cubic-200".into(), 2)]
    );
    let message = load_error(&shared.replace("count = 2", "count = 1"));
    assert!(
        message.contains("tiny.study.toml: key `processes.count`: 1: give at least 2 processes"),
        "{message}"
    );
    let message = load_error(&shared.replace("from_particles = 200", "from_particles = 0"));
    assert!(
        message.contains("key `processes.from_particles`: give a count of at least 1"),
        "{message}"
    );
    let message = load_error(&shared.replace("count = 2", "count = 2\nranks = 4"));
    assert!(message.contains("unknown field `ranks`"), "{message}");
    let path = write_reactor_study(
        dir.path(),
        "[gate]\nmax_energy_error = 1e-12\n[processes]\nfrom_particles = 1\ncount = 2\n",
    );
    let message = format!("{:#}", Study::load(&path).unwrap_err());
    assert!(
        message
            .contains("key `processes`: shares the large cases of a sweep of the particle count"),
        "{message}"
    );
}

#[test]
fn sweep_writes_results_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let study = Study::load(&write_study(dir.path(), GOOD)).unwrap();
    let out = dir.path().join("out");
    let first = sweep(&study, &out);
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&str> = results.lines().collect();
    assert!(lines[0].starts_with(
        "variant,kernel,particles,spacing,mean_h,steps,wall_seconds,setup_seconds,solve_seconds,l1_rho"
    ));
    assert_eq!(lines.len(), 3, "a header and one row per case");

    // A second sweep reuses every finished case: same wall times, files untouched.
    let summary = |n: usize| {
        out.join("cases")
            .join(format!("cubic-{n}"))
            .join("summary.json")
    };
    let modified = |n: usize| std::fs::metadata(summary(n)).unwrap().modified().unwrap();
    let before = (modified(100), modified(200));
    let second = sweep(&study, &out);
    assert_eq!(first.cases, second.cases);
    assert_eq!(before, (modified(100), modified(200)));

    // An interrupted case (no summary yet) runs again, and only it.
    std::fs::remove_file(summary(200)).unwrap();
    let third = sweep(&study, &out);
    assert_eq!(modified(100), before.0);
    assert!(summary(200).exists());
    assert_eq!(third.cases[0], first.cases[0]);
    assert_eq!(
        third.cases[1].summary.l1, first.cases[1].summary.l1,
        "a rerun computes the same numbers"
    );

    // A case that other code computed runs again: its fingerprint is not this build's.
    let text = std::fs::read_to_string(summary(100)).unwrap();
    let mut stale: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(stale["code_hash"], simulation::CODE_HASH);
    stale["code_hash"] = "an older solver".into();
    std::fs::write(summary(100), stale.to_string()).unwrap();
    let before = modified(100);
    let fifth = sweep(&study, &out);
    assert_ne!(modified(100), before, "the stale case was not run again");
    assert_eq!(fifth.cases[0].summary.code_hash, simulation::CODE_HASH);
    assert_eq!(fifth.cases[0].summary.l1, first.cases[0].summary.l1);

    // A changed scene does not reuse old results.
    let mut changed = study.clone();
    changed.variants[0].scene.end_time = 0.1;
    let fourth = sweep(&changed, &out);
    assert!(fourth
        .cases
        .iter()
        .all(|c| (c.summary.time - 0.1).abs() < 1e-15));
}

#[test]
fn the_gate_fails_when_the_order_is_out_of_reach() {
    let dir = tempfile::tempdir().unwrap();
    let body = GOOD.replace(
        "min_order = { rho = 0.5 }",
        "min_order = { rho = 5.0 }\nmax_error = { p = 1e-9 }",
    );
    let study = Study::load(&write_study(dir.path(), &body)).unwrap();
    let failures = sweep(&study, &dir.path().join("out")).gate_failures();
    assert!(
        failures
            .iter()
            .any(|f| f.contains("fitted order of L1(rho)") && f.contains("below 5")),
        "{failures:?}"
    );
    assert!(
        failures
            .iter()
            .any(|f| f.contains("L1(p)") && f.contains("exceeds 1e-9")),
        "{failures:?}"
    );
}

#[test]
fn significant_figures() {
    assert_eq!(significant(0.99712, 3), "0.997");
    assert_eq!(significant(1.0234, 3), "1.02");
    assert_eq!(significant(-0.004551, 3), "-0.00455");
    assert_eq!(significant(12.34, 3), "12.3");
}

#[test]
fn the_gate_bounds_figures_of_merit_at_the_largest_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = common::studies().join("tnt.toml");
    let study_with = |bounds: &str| {
        let text = format!(
            "name = \"tiny_tnt\"\ntitle = \"tiny TNT\"\nscene = {:?}\ncounts = [100, 200]\n\
             quick_counts = [100, 200]\nquantities = [\"p\"]\n[gate]\nmax_figure = {{ {bounds} }}\n\
             max_energy_error = 1.0\n",
            scene.to_string_lossy()
        );
        let path = dir.path().join("tiny_tnt.study.toml");
        std::fs::write(&path, text).unwrap();
        Study::load(&path).unwrap()
    };
    let out = dir.path().join("out");
    let loose = sweep(&study_with("peak_p_error_t10us = 1.0"), &out);
    let figure = loose.cases[1].summary.figures["peak_p_error_t10us"];
    assert!(
        !loose.gate_failures().iter().any(|f| f.contains("figure")),
        "{:?}",
        loose.gate_failures()
    );
    let tight = study_with("peak_p_error_t10us = 1e-9, no_such_figure = 1.0");
    let failures = sweep(&tight, &out).gate_failures();
    assert!(
        failures.contains(&format!(
            "cubic N=200: |peak_p_error_t10us| = {:e} exceeds 1e-9",
            figure.abs()
        )),
        "{failures:?}"
    );
    assert!(
        failures.contains(&"cubic N=200: no figure no_such_figure".to_string()),
        "{failures:?}"
    );
}

#[test]
fn a_negative_figure_bound_is_refused() {
    let message = load_error(&GOOD.replace(
        "max_energy_error",
        "max_figure = { peak_p_error_t10us = -0.1 }\nmax_energy_error",
    ));
    assert!(
        message.contains("tiny.study.toml: key `gate.max_figure.peak_p_error_t10us`"),
        "{message}"
    );
    assert!(message.contains("finite number ≥ 0"), "{message}");
}

#[test]
fn set_up_and_solve_are_timed_apart_and_the_cost_is_fitted_on_the_solve() {
    let dir = tempfile::tempdir().unwrap();
    let study = Study::load(&write_study(dir.path(), GOOD)).unwrap();
    let outcome = sweep(&study, &dir.path().join("out"));
    for case in &outcome.cases {
        let s = &case.summary;
        assert!(s.setup_seconds > 0.0 && s.solve_seconds > 0.0, "{s:?}");
        assert_eq!(s.wall_seconds, s.setup_seconds + s.solve_seconds);
    }
    let seconds: Vec<f64> = outcome
        .cases
        .iter()
        .map(|c| c.summary.solve_seconds)
        .collect();
    let errors: Vec<f64> = outcome
        .cases
        .iter()
        .map(|c| c.error(Quantity::Rho))
        .collect();
    let cost = outcome
        .costs
        .iter()
        .find(|c| c.quantity == Quantity::Rho)
        .unwrap();
    assert_eq!(cost.fit, fit_power_law(&seconds, &errors).unwrap());
}

#[test]
fn a_study_whose_variants_are_all_ungated_is_not_gated() {
    let dir = tempfile::tempdir().unwrap();
    // An order no sweep reaches: a gated variant would fail.
    let body = r#"counts = [100, 200]
quick_counts = [100, 200]
quantities = ["rho", "p"]
[[variants]]
name = "shown"
gated = false
set = { "kernel.kind" = "cubic" }
[gate]
min_order = { rho = 5.0 }
max_energy_error = 1e-3
"#;
    let study = Study::load(&write_study(dir.path(), body)).unwrap();
    assert!(!study.variants[0].gated);
    let outcome = sweep(&study, &dir.path().join("out"));
    assert_eq!(outcome.gate(), GateVerdict::NotGated);
    assert!(study::enforce_gate(&outcome).is_ok());
    let page = report_page(&study, &outcome);
    assert!(page.contains("**Gate:** not gated"), "{page}");
    assert!(!page.contains("**Gate:** passes"), "{page}");
}

/// A small reactor study (studies/reactor.toml, two tolerances) written
/// into `dir`, with `body` after its sweep.
fn write_reactor_study(dir: &Path, body: &str) -> PathBuf {
    let scene = common::studies().join("reactor.toml");
    let text = format!(
        "name = \"tiny_reactor\"\ntitle = \"tiny reactor\"\nscene = {:?}\n\
         tolerances = [1e-4, 1e-6]\nquick_tolerances = [1e-4, 1e-6]\nquantities = [\"y\"]\n{body}",
        scene.to_string_lossy()
    );
    let path = dir.join("tiny_reactor.study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

const REACTOR_VARIANTS: &str = r#"
[[variants]]
name = "a"
[[variants]]
name = "b"
set = { "effects.kinetics.mechanism.reactions.0.rate.k" = 6.0 }
"#;

#[test]
fn tolerance_studies_are_checked_on_load() {
    let dir = tempfile::tempdir().unwrap();
    let error = |body: &str| {
        let path = write_reactor_study(dir.path(), body);
        format!("{:#}", Study::load(&path).unwrap_err())
    };
    let gate = "[gate]\nmax_energy_error = 1e-12\n";
    let message = error(&format!("counts = [100]\nquick_counts = [100]\n{gate}"));
    assert!(
        message.contains("key `tolerances`: a study sweeps either the particle count"),
        "{message}"
    );
    let message = error(&format!(
        "{REACTOR_VARIANTS}{gate}[[gate.max_substeps]]\nvariant = \"a\"\nrelative_to = \"c\"\nfactor = 2.0\n"
    ));
    assert!(
        message.contains("key `gate.max_substeps[0]`: no variant named `c`"),
        "{message}"
    );
    // a sweep of the tolerance needs kinetics in every scene
    let sod = common::studies().join("sod.toml");
    let message = error(&format!(
        "[[variants]]\nname = \"sod\"\nscene = {:?}\n{gate}",
        sod.to_string_lossy()
    ));
    assert!(
        message.contains("variant `sod`: its scene has no [effects.kinetics]"),
        "{message}"
    );
    // the tolerance bounds belong to tolerance sweeps
    let message = load_error(&GOOD.replace(
        "max_energy_error",
        "max_error_over_tolerance = { rho = 1.0 }\nmax_energy_error",
    ));
    assert!(
        message.contains("key `gate.max_error_over_tolerance`: bounds a sweep of the tolerance"),
        "{message}"
    );
}

#[test]
fn a_tolerance_sweep_fits_the_slope_and_its_gate_can_fail() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "{REACTOR_VARIANTS}[gate]\nmin_order = {{ y = 0.8 }}\n\
         max_error_over_tolerance = {{ y = 1.0 }}\nmax_energy_error = 1e-12\n"
    );
    let study = Study::load(&write_reactor_study(dir.path(), &body)).unwrap();
    let out = dir.path().join("out");
    let outcome = sweep(&study, &out);
    assert_eq!(outcome.gate(), GateVerdict::Passes, "{:?}", outcome.gate());
    let case = &outcome.cases[1];
    assert_eq!(case.tolerance, Some(1e-6));
    assert!(out.join("cases/a-tol1e-6/summary.json").exists());
    // the error is the particles' species columns against λ = 1 − exp(−3 t)
    let error = case.error(Quantity::Y);
    assert!(error > 0.0 && error < 1e-6, "{error:e}");
    let (taken, _) = case.substeps();
    assert!(taken > outcome.cases[0].substeps().0, "{taken}");
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(results.starts_with(
        "variant,exact,particles,tolerance,steps,substeps,rejected,wall_seconds,setup_seconds,solve_seconds,chemistry_seconds"
    ));
    assert!(results.contains("a,closed form,16,1e-6,"), "{results}");
    let order = &outcome.orders[0];
    assert!(order.fit.order > 0.8, "{:?}", order.fit);
    assert!(outcome
        .golden_table()
        .starts_with("variant,tolerance,l1_y,substeps,rejected,energy_error\na,1e-4,"));

    // bounds out of reach fail, each naming the case
    let tight = body
        .replace("y = 1.0", "y = 1e-3")
        .replace("max_energy_error = 1e-12", "max_energy_error = 1e-12\n[[gate.max_substeps]]\nvariant = \"b\"\nrelative_to = \"a\"\nfactor = 0.5");
    let study = Study::load(&write_reactor_study(dir.path(), &tight)).unwrap();
    let failures = sweep(&study, &out).gate_failures();
    assert!(
        failures
            .iter()
            .any(|f| f.starts_with("a tol=1e-6: L1(y) = ")
                && f.ends_with("exceeds 0.001 × the tolerance")),
        "{failures:?}"
    );
    assert!(
        failures
            .iter()
            .any(|f| f.starts_with("b tol=1e-4: ") && f.contains("exceed 0.5 × the")),
        "{failures:?}"
    );
}

#[test]
fn a_variant_may_name_its_own_scene_and_each_variant_shows_its_cost() {
    let dir = tempfile::tempdir().unwrap();
    // the same tube with another kernel, as a scene file of its own
    let other =
        common::scene_text("sod.toml").replace("kind = \"cubic\"", "kind = \"wendland_c2\"");
    assert_ne!(other, common::scene_text("sod.toml"));
    std::fs::write(dir.path().join("other.toml"), other).unwrap();
    let body = format!(
        "{GOOD}\n[[variants]]\nname = \"base\"\n\n[[variants]]\nname = \"other\"\nscene = \"other.toml\"\n"
    );
    let study = Study::load(&write_study(dir.path(), &body)).unwrap();
    assert_eq!(study.variants[0].scene.kernel.kind.name(), "cubic");
    assert_eq!(study.variants[1].scene.kernel.kind.name(), "wendland_c2");
    let outcome = sweep(&study, &dir.path().join("out"));
    let largest: Vec<&str> = outcome
        .largest_per_variant()
        .iter()
        .map(|c| c.variant.as_str())
        .collect();
    assert_eq!(largest, ["base", "other"]);
    let page = report_page(&study, &outcome);
    assert!(
        page.contains("| phase | base s | base share | other s | other share |"),
        "{page}"
    );
}

#[test]
fn a_variant_scene_that_cannot_be_read_is_named() {
    let message = load_error(&format!(
        "{GOOD}\n[[variants]]\nname = \"lost\"\nscene = \"nowhere.toml\"\n"
    ));
    assert!(
        message.contains("tiny.study.toml: key `variants[0].scene`: cannot read the scene file"),
        "{message}"
    );
    assert!(message.contains("nowhere.toml"), "{message}");
}

#[test]
fn a_variant_that_does_not_converge_is_gated_on_its_figures_alone() {
    let dir = tempfile::tempdir().unwrap();
    // An order no sweep reaches, and an energy bound every sweep meets.
    let body = r#"counts = [100, 200]
quick_counts = [100, 200]
quantities = ["rho", "p"]
[[variants]]
name = "limit_elsewhere"
converges = false
[gate]
min_order = { rho = 5.0 }
max_energy_error = 1e-3
"#;
    let study = Study::load(&write_study(dir.path(), body)).unwrap();
    let outcome = sweep(&study, &dir.path().join("out"));
    assert_eq!(outcome.gate(), GateVerdict::Passes);
    assert!(!outcome.orders.is_empty(), "the orders are still fitted");
    let strict = body.replace("converges = false\n", "");
    let study = Study::load(&write_study(dir.path(), &strict)).unwrap();
    let outcome = sweep(&study, &dir.path().join("out"));
    assert!(matches!(outcome.gate(), GateVerdict::Fails(_)));
}

/// A case that stops is kept and reported as such, never hidden: the sweep
/// goes on, the gate fails naming the stop, the report's Hard cases table
/// lists it with the solver's diagnostic, and a rerun reuses it.
#[test]
fn a_case_that_stops_is_reported_and_fails_the_gate() {
    let dir = tempfile::tempdir().unwrap();
    let scene =
        common::scene_text("sod.toml").replace("courant = 0.3", "courant = 0.3\nmax_steps = 5");
    std::fs::write(dir.path().join("sod.toml"), scene).unwrap();
    let path = dir.path().join("stops.study.toml");
    let text = format!(
        "name = \"stops\"\ntitle = \"stops\"\nscene = \"sod.toml\"\npart = \"hard\"\n{GOOD}"
    );
    std::fs::write(&path, text).unwrap();
    let study = Study::load(&path).unwrap();
    let out = dir.path().join("out");
    let outcome = sweep(&study, &out);
    assert_eq!(outcome.cases.len(), 2);
    for case in &outcome.cases {
        let s = &case.summary;
        let reason = s.stopped.as_deref().unwrap_or_default();
        assert!(reason.contains("time_step.max_steps"), "{reason:?}");
        assert_eq!(s.steps, 5);
        assert!(s.time < 0.2 && s.l1.is_none());
    }
    let failures = outcome.gate_failures();
    assert!(
        failures
            .iter()
            .any(|f| f.contains("N=100: stopped: step 5")),
        "{failures:?}"
    );
    let report = report_page(&study, &outcome);
    assert!(report.contains("# Hard cases"), "{report}");
    assert!(
        report.contains("| stops | cubic | 200 | stopped: step 5"),
        "{report}"
    );
    let again = sweep(&study, &out);
    assert_eq!(again.cases, outcome.cases, "the stopped cases are reused");
}

/// A scan runs every variant at every value of its key, as `<variant>-<key><value>`;
/// the report marks each variant's best value, and another code's errors
/// are drawn in the convergence plot under their name.
#[test]
fn a_scan_runs_each_variant_at_each_value_and_the_report_names_the_best() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "{GOOD}\n[scan]\nkey = \"kernel.eta\"\nvalues = [1.2, 1.6]\n\
         [[variants]]\nname = \"cubic\"\nset = {{ \"kernel.kind\" = \"cubic\" }}\n\
         [[variants]]\nname = \"wendland_c2\"\nset = {{ \"kernel.kind\" = \"wendland_c2\" }}\n\
         [[peer_errors]]\nname = \"a peer code\"\nquantity = \"rho\"\nparticles = [100, 200]\nl1 = [0.05, 0.03]\n"
    );
    let study = Study::load(&write_study(dir.path(), &body)).unwrap();
    let names: Vec<&str> = study.variants.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "cubic-eta1.2",
            "cubic-eta1.6",
            "wendland_c2-eta1.2",
            "wendland_c2-eta1.6"
        ]
    );
    assert_eq!(study.variants[1].scene.kernel.eta, 1.6);
    let outcome = sweep(&study, &dir.path().join("out"));
    let page = report_page(&study, &outcome);
    assert!(page.contains("**Scan of `kernel.eta`**"), "{page}");
    for base in ["cubic", "wendland_c2"] {
        let errors: Vec<f64> = ["1.2", "1.6"]
            .iter()
            .map(|value| {
                let name = format!("{base}-eta{value}");
                let case = outcome
                    .cases
                    .iter()
                    .filter(|c| c.variant == name)
                    .max_by_key(|c| c.summary.particles)
                    .unwrap();
                case.error(Quantity::Rho)
            })
            .collect();
        let best = if errors[0] <= errors[1] { "1.2" } else { "1.6" };
        let row = page
            .lines()
            .find(|line| line.starts_with(&format!("| {base} | 200 |")))
            .unwrap_or_else(|| panic!("no scan row for {base}:\n{page}"));
        assert!(row.ends_with(&format!(" {best} |")), "{row}");
        assert_eq!(row.matches("**").count(), 2, "{row}");
    }
    let plots = dir.path().join("plots");
    figures::study_plots(&plots, &outcome, "test").unwrap();
    let svg = std::fs::read_to_string(plots.join("convergence_rho.svg")).unwrap();
    assert!(
        svg.contains("a peer code"),
        "the peer's line is not in the key"
    );
    assert!(plots.join("profiles_variants.svg").exists());
}

#[test]
fn a_study_of_gauges_without_a_charge_reports_their_figures_and_no_errors() {
    let dir = tempfile::tempdir().unwrap();
    // Sod's tube with a gauge the shock passes, studied by its gauge alone
    let scene =
        common::scene_text("sod.toml") + "\n[[gauges]]\nname = \"right\"\nposition = [0.3]\n";
    std::fs::write(dir.path().join("gauged.toml"), scene).unwrap();
    let body = "scene = \"gauged.toml\"\ncounts = [100, 200]\nquick_counts = [100, 200]\n\
                quantities = []\n[gate]\nmax_energy_error = 1e-3\n";
    let path = dir.path().join("gauged.study.toml");
    std::fs::write(
        &path,
        format!("name = \"gauged\"\ntitle = \"gauged Sod\"\n{body}"),
    )
    .unwrap();
    let study = Study::load(&path).unwrap();
    let outcome = sweep(&study, &dir.path().join("out"));
    assert!(outcome.orders.is_empty());
    assert_eq!(outcome.largest_gauges.len(), 1);
    let page = report_page(&study, &outcome);
    // the gauge's row: its distance and figures, with no error against a fit
    let row = page
        .lines()
        .find(|line| line.starts_with("| cubic N=200 |") && line.contains("| right |"))
        .unwrap_or_else(|| panic!("{page}"));
    assert!(row.contains("| 0.300 |") && !row.contains('%'), "{row}");
    assert!(page.contains("gauges only (N=200)"), "{page}");
    assert!(!page.contains("kingery_bulmash_peak.png"), "{page}");
    // the records' figure is drawn from the gauge's samples
    let plots = dir.path().join("plots");
    blastsph::report::figures::study_plots(&plots, &outcome, "test").unwrap();
    assert!(plots.join("gauges.png").is_file());
}
