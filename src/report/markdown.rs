//! reports/REPORT.md: one page that links every plot and holds the tables.

use super::performance::Performance;
use super::plots::{self, PlotError};
use super::{PlotLabel, Series};
use crate::snapshot::Snapshot;
use crate::solver::PhaseTimings;
use crate::study::{significant, Axis, CaseResult, GateVerdict, Quantity, StudyOutcome};
use std::fmt::Write;
use std::path::Path;

/// Draws a study's plots into `dir` (`reports/<study>`): the profiles of its
/// largest case against the exact solution, L1 against N with the fitted
/// orders, and error against solve time (the stepping, without the set-up).
pub fn study_plots(dir: &Path, outcome: &StudyOutcome, revision: &str) -> Result<(), PlotError> {
    let label = PlotLabel {
        scene: outcome.scene_name.clone(),
        kernel: outcome.largest.kernel.clone(),
        particles: outcome.largest.summary.particles,
        revision: revision.to_string(),
        units: outcome.units,
    };
    if outcome.spec.axis() == Axis::Tolerance {
        return tolerance_plots(dir, outcome, &label);
    }
    plots::profile_plot(dir, "profiles", &outcome.profiles, &label)?;
    if !outcome.variant_profiles.is_empty() {
        let label = PlotLabel {
            kernel: "each variant's".into(),
            ..label.clone()
        };
        plots::variant_profile_plot(dir, "profiles_variants", &outcome.variant_profiles, &label)?;
    }
    if let Some(last) = reaction_profile(outcome) {
        plots::reaction_plot(dir, "reaction_zone", last, &label)?;
    }
    if let Some((last, profile)) = field_profile(outcome) {
        plots::field_plot(dir, "field", last, profile, &label)?;
    }
    if !outcome.peaks.is_empty() {
        let levels = outcome.profiles.last().map_or(&[][..], |p| &p.levels[..]);
        plots::peak_plot(dir, "peaks", &outcome.peaks, levels, &label)?;
    }
    if let Some(d_cj) = detonation_speed_cj(outcome) {
        let series: Vec<Series> = variant_names(outcome)
            .into_iter()
            .map(|variant| {
                let rows = variant_cases(outcome, variant);
                Series {
                    name: variant.to_string(),
                    x: rows
                        .iter()
                        .map(|c| c.figure("particles_per_half_length"))
                        .collect(),
                    y: rows.iter().map(|c| c.figure("detonation_speed")).collect(),
                    fit: None,
                }
            })
            .collect();
        plots::level_plot(
            dir,
            "detonation_speed",
            [
                "Detonation speed D (fitted to the fronts) against resolution",
                "particles per half-reaction length",
                "D",
            ],
            &series,
            ("D_CJ (exact)", d_cj),
            &label,
        )?;
    }
    for quantity in &outcome.spec.quantities {
        let series = |x_of: &dyn Fn(&CaseResult) -> f64, costs: bool| {
            error_series(outcome, *quantity, x_of, costs)
        };
        let name = quantity.name();
        let mut convergence = series(&|c| c.summary.spacing, false);
        convergence.extend(peer_series(outcome, *quantity));
        plots::loglog_plot(
            dir,
            &format!("convergence_{name}"),
            &format!("L1({name}) against mean particle spacing"),
            &label.axis("mean particle spacing (V/N)^(1/d)", "x"),
            &label.axis(&format!("L1({name})"), name),
            &convergence,
            &label,
        )?;
        plots::loglog_plot(
            dir,
            &format!("work_precision_{name}"),
            &format!("L1({name}) against solve time"),
            "solve seconds (set-up excluded)",
            &label.axis(&format!("L1({name})"), name),
            &series(&|c| c.summary.solve_seconds, true),
            &label,
        )?;
    }
    Ok(())
}

/// The last profile of the largest case, where it carries the reacted fraction.
/// The end time's radial profile of a 2D or 3D study, shown beside the
/// picture of its particles.
fn field_profile(outcome: &StudyOutcome) -> Option<(&Snapshot, &crate::study::Profile)> {
    let last = outcome.largest_final.as_ref().filter(|s| s.dim >= 2)?;
    Some((last, outcome.profiles.last()?))
}

fn reaction_profile(outcome: &StudyOutcome) -> Option<&crate::study::Profile> {
    outcome.profiles.last().filter(|p| !p.reacted.is_empty())
}

/// D_CJ, where the cases measure a detonation speed at a resolution.
fn detonation_speed_cj(outcome: &StudyOutcome) -> Option<f64> {
    let figures = &outcome.largest.summary.figures;
    let measured = ["detonation_speed", "particles_per_half_length"]
        .iter()
        .all(|name| figures.contains_key(*name));
    figures
        .get("detonation_speed_cj")
        .copied()
        .filter(|_| measured)
}

/// Each variant's L1 error of `quantity` against `x_of` of its cases, with
/// its fitted order (against the resolution) or its cost fit (`costs`).
fn error_series(
    outcome: &StudyOutcome,
    quantity: Quantity,
    x_of: &dyn Fn(&CaseResult) -> f64,
    costs: bool,
) -> Vec<Series> {
    variant_names(outcome)
        .into_iter()
        .map(|variant| {
            let rows = variant_cases(outcome, variant);
            let fit = if costs {
                outcome
                    .costs
                    .iter()
                    .find(|c| c.variant == variant && c.quantity == quantity)
                    .map(|c| c.fit)
            } else {
                outcome
                    .orders
                    .iter()
                    .find(|o| o.variant == variant && o.quantity == quantity)
                    .map(|o| o.fit)
            };
            Series {
                name: variant.to_string(),
                x: rows.iter().map(|c| x_of(c)).collect(),
                y: rows.iter().map(|c| c.error(quantity)).collect(),
                fit,
            }
        })
        .collect()
}

/// Another code's errors of `quantity` (`peer_errors`), at the spacing of
/// their particle counts in the study's volume.
fn peer_series(outcome: &StudyOutcome, quantity: Quantity) -> Vec<Series> {
    let largest = &outcome.largest.summary;
    let volume = largest.spacing.powi(largest.dim as i32) * largest.particles as f64;
    outcome
        .spec
        .peer_errors
        .iter()
        .filter(|peer| peer.quantity == quantity)
        .map(|peer| Series {
            name: peer.name.clone(),
            x: peer
                .particles
                .iter()
                .map(|&n| (volume / n as f64).powf(1.0 / largest.dim as f64))
                .collect(),
            y: peer.l1.clone(),
            fit: None,
        })
        .collect()
}

/// The cases of one variant, in the sweep's order.
fn variant_cases<'a>(
    outcome: &'a StudyOutcome,
    variant: &str,
) -> Vec<&'a crate::study::CaseResult> {
    outcome
        .cases
        .iter()
        .filter(|c| c.variant == variant)
        .collect()
}

/// A tolerance sweep's plots: L1 against the tolerance with the fitted
/// slopes (and the line L1 = tolerance), the substeps taken against the
/// tolerance, and L1 against the chemistry's seconds.
fn tolerance_plots(dir: &Path, outcome: &StudyOutcome, label: &PlotLabel) -> Result<(), PlotError> {
    let rows = |variant: &str| variant_cases(outcome, variant);
    let tolerances = |rows: &[&CaseResult]| -> Vec<f64> {
        rows.iter()
            .map(|c| c.tolerance.unwrap_or(f64::NAN))
            .collect()
    };
    for quantity in &outcome.spec.quantities {
        let name = quantity.name();
        let series = |x_of: &dyn Fn(&CaseResult) -> f64, costs: bool| {
            error_series(outcome, *quantity, x_of, costs)
        };
        let mut against_tolerance = series(&|c| c.tolerance.unwrap_or(f64::NAN), false);
        let all = tolerances(&outcome.cases.iter().collect::<Vec<_>>());
        let mut line: Vec<f64> = all.clone();
        line.sort_by(f64::total_cmp);
        line.dedup();
        against_tolerance.push(Series {
            name: format!("L1({name}) = tolerance"),
            x: line.clone(),
            y: line,
            fit: None,
        });
        plots::loglog_plot(
            dir,
            &format!("error_vs_tolerance_{name}"),
            &format!("L1({name}) against the kinetics' tolerance"),
            "substep tolerance",
            &format!("L1({name})"),
            &against_tolerance,
            label,
        )?;
        plots::loglog_plot(
            dir,
            &format!("work_precision_{name}"),
            &format!("L1({name}) against the chemistry's time"),
            "seconds in the reaction pass",
            &format!("L1({name})"),
            &series(&|c| c.chemistry_seconds(), true),
            label,
        )?;
    }
    let substeps: Vec<Series> = variant_names(outcome)
        .into_iter()
        .map(|variant| {
            let rows = rows(variant);
            Series {
                name: variant.to_string(),
                x: tolerances(&rows),
                y: rows.iter().map(|c| c.substeps().0 as f64).collect(),
                fit: outcome
                    .substeps
                    .iter()
                    .find(|s| s.variant == variant)
                    .map(|s| s.fit),
            }
        })
        .collect();
    plots::loglog_plot(
        dir,
        "substeps_vs_tolerance",
        "Substeps taken against the kinetics' tolerance",
        "substep tolerance",
        "substeps taken (all particles and steps)",
        &substeps,
        label,
    )
}

fn variant_names(outcome: &StudyOutcome) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for case in &outcome.cases {
        if !names.contains(&case.variant.as_str()) {
            names.push(&case.variant);
        }
    }
    names
}

/// The report's Markdown for every study, and the performance section
/// where `performance` was measured.
pub fn report(
    outcomes: &[StudyOutcome],
    performance: Option<&Performance>,
    revision: &str,
) -> String {
    let mut page = String::new();
    let _ = writeln!(page, "# blastsph verification report\n");
    let _ = writeln!(
        page,
        "Written by `cargo run --release --bin study` at revision `{revision}`. Every error is an L1 norm \
         Σ V_i |q_i − q_exact(x_i)| / Σ V_i over the particles of the analysis region, against an exact \
         solution computed by the code. Orders are fitted by least squares to log L1 = a + p log(spacing), \
         with the spacing (V/N)^(1/d); ± is one standard error.\n"
    );
    let (hard, others): (Vec<&StudyOutcome>, Vec<&StudyOutcome>) =
        outcomes.iter().partition(|o| o.spec.hard_case);
    for outcome in others {
        study_section(&mut page, outcome);
    }
    if !hard.is_empty() {
        hard_cases_section(&mut page, &hard);
    }
    if let Some(performance) = performance {
        super::performance::section(&mut page, outcomes, performance);
    }
    page
}

/// How the hard cases held up: for every case, whether it ran to its end
/// time or stopped (and the diagnostic), the lowest ρ and e any particle
/// reached, and the conservation errors; momentum net of what the walls
/// pushed, with the walls' impulse beside it. Then each study's own section.
fn hard_cases_section(page: &mut String, outcomes: &[&StudyOutcome]) {
    let _ = writeln!(
        page,
        "# Hard cases\n\nScenes chosen to break a solver (`studies/hard/`). A case that stops is \
         listed with the solver's diagnostic, never left out. Momentum error: |ΔP − J_wall| / Σ m|v|, \
         the momentum not accounted for by the walls' impulse J_wall (listed beside it); angular \
         momentum likewise about the domain's centre, net of the walls' torque.\n"
    );
    let _ = writeln!(
        page,
        "| study | variant | N | outcome | min ρ | min e | energy error | momentum error | J_wall | angular momentum error | steps | solve s |\n\
         |---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for outcome in outcomes {
        for case in &outcome.cases {
            let s = &case.summary;
            let ran = match &s.stopped {
                Some(reason) => format!("stopped: {reason}"),
                None => format!("ran to t = {}", significant(s.time, 4)),
            };
            let impulse = s
                .wall_impulse
                .iter()
                .map(|j| format!("{j:.2e}"))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                page,
                "| {} | {} | {} | {ran} | {} | {} | {:.2e} | {:.2e} | ({impulse}) | {} | {} | {:.2} |",
                outcome.spec.name,
                case.variant,
                s.particles,
                significant(s.min_rho, 4),
                significant(s.min_e, 4),
                s.energy_error,
                s.momentum_error,
                s.angular_momentum_error.map_or("–".into(), |e| format!("{e:.2e}")),
                s.steps,
                s.solve_seconds
            );
        }
    }
    let _ = writeln!(page);
    for outcome in outcomes {
        study_section(page, outcome);
    }
}

fn study_section(page: &mut String, outcome: &StudyOutcome) {
    let spec = &outcome.spec;
    let sweep = if outcome.quick {
        "quick sweep"
    } else {
        "full sweep"
    };
    let _ = writeln!(page, "## {} (`{}`, {sweep})\n", spec.title, spec.name);
    if !spec.about.is_empty() {
        let _ = writeln!(page, "{}\n", spec.about.trim());
    }
    if spec.axis() == Axis::Tolerance {
        tolerance_section(page, outcome);
        return;
    }
    let _ = writeln!(page, "![profiles]({}/profiles.png)\n", spec.name);
    let _ = writeln!(
        page,
        "Profiles of the largest case ({} particles, kernel {}) against the exact solution.\n",
        outcome.largest.summary.particles, outcome.largest.kernel
    );
    if let Some((last, _)) = field_profile(outcome) {
        let slice = match last.dim {
            3 => " (a slice through the middle, half a smoothing length thick)",
            _ => "",
        };
        let _ = writeln!(
            page,
            "![the particles coloured by density]({}/field.png)\n\nThe largest case's particles \
             at the end time{slice}, coloured by density, beside the radial density profile.\n",
            spec.name
        );
    }
    if !outcome.peaks.is_empty() {
        let _ = writeln!(
            page,
            "![peaks against time]({}/peaks.png)\n\nThe largest density, speed and pressure over \
             the particles at each output time, one line per particle count, with the reference's \
             levels (a detonation's CJ state) dashed: how the peaks converge in time.\n",
            spec.name
        );
    }
    if !outcome.variant_profiles.is_empty() {
        let _ = writeln!(
            page,
            "![profiles of the variants]({}/profiles_variants.png)\n\nEvery variant at the end \
             time, each at {} particles.\n",
            spec.name, outcome.largest.summary.particles
        );
    }
    if reaction_profile(outcome).is_some() {
        let _ = writeln!(
            page,
            "![reaction zone]({0}/reaction_zone.png)\n\nPressure and reacted fraction at the end \
             time against the exact profile, behind the front measured in the particles.\n",
            spec.name
        );
    }
    if detonation_speed_cj(outcome).is_some() {
        let _ = writeln!(
            page,
            "![detonation speed]({0}/detonation_speed.png)\n\nThe detonation speed fitted to the \
             front positions, against the particles per half-reaction length.\n",
            spec.name
        );
    }

    let quantities = &spec.quantities;
    let mut header = String::from("| variant | N | steps | set-up s | solve s |");
    let mut rule = String::from("|---|---:|---:|---:|---:|");
    for q in quantities {
        let _ = write!(header, " L1({}) |", q.name());
        rule.push_str("---:|");
    }
    header.push_str(" energy error |");
    rule.push_str("---:|");
    for name in &spec.golden_figures {
        let _ = write!(header, " {name} |");
        rule.push_str("---:|");
    }
    let _ = writeln!(page, "{header}\n{rule}");
    for case in &outcome.cases {
        let s = &case.summary;
        let _ = write!(
            page,
            "| {} | {} | {} | {:.2} | {:.2} |",
            case.variant, s.particles, s.steps, s.setup_seconds, s.solve_seconds
        );
        for q in quantities {
            let _ = write!(page, " {:.3e} |", case.error(*q));
        }
        let _ = write!(page, " {:.2e} |", s.energy_error);
        for name in &spec.golden_figures {
            let _ = write!(page, " {} |", significant(case.figure(name), 4));
        }
        let _ = writeln!(page);
    }

    scan_table(page, outcome);
    let _ = writeln!(page, "\n**Fitted orders** (L1 ∝ spacing^p)\n");
    order_table(page, outcome, quantities, false);
    for q in quantities {
        let _ = write!(
            page,
            "![L1({0}) against N]({1}/convergence_{0}.png) ",
            q.name(),
            spec.name
        );
    }
    let _ = writeln!(
        page,
        "\n\n**What accuracy costs** (L1 ∝ solve seconds^p, set-up excluded; time to reach the target read off the fit)\n"
    );
    let _ = writeln!(
        page,
        "| variant | quantity | p | target | seconds to target |\n|---|---|---:|---:|---:|"
    );
    for row in &outcome.costs {
        let _ = writeln!(
            page,
            "| {} | {} | {} ± {} | {} | {} |",
            row.variant,
            row.quantity.name(),
            significant(row.fit.order, 3),
            significant(row.fit.order_stderr, 2),
            row.target.map_or("–".into(), |t| format!("{t:e}")),
            row.seconds_to_target
                .map_or("–".into(), |s| format!("{s:.3e}"))
        );
    }
    let _ = writeln!(page);
    for q in quantities {
        let _ = write!(
            page,
            "![L1({0}) against solve time]({1}/work_precision_{0}.png) ",
            q.name(),
            spec.name
        );
    }
    phase_table(page, outcome);
    gate_verdict(page, outcome);
}

/// A scan's table: each variant's L1 of the first quantity at every value
/// of the scanned key, at its largest count, and the value that does best.
fn scan_table(page: &mut String, outcome: &StudyOutcome) {
    let Some(scan) = &outcome.spec.scan else {
        return;
    };
    let quantity = outcome.spec.quantities[0];
    let _ = writeln!(
        page,
        "\n**Scan of `{}`**: L1({}) at each variant's largest count; the best value in bold\n",
        scan.key,
        quantity.name()
    );
    let mut header = String::from("| variant | N |");
    let mut rule = String::from("|---|---:|");
    for value in &scan.values {
        let _ = write!(header, " {value} |");
        rule.push_str("---:|");
    }
    let _ = writeln!(page, "{header} best |\n{rule}---:|");
    for base in &outcome.spec.variants {
        let at_value: Vec<Option<&CaseResult>> = scan
            .values
            .iter()
            .map(|&value| {
                let name = scan.variant_name(&base.name, value);
                variant_cases(outcome, &name)
                    .into_iter()
                    .max_by_key(|c| c.summary.particles)
            })
            .collect();
        let errors: Vec<f64> = at_value
            .iter()
            .map(|case| case.map_or(f64::NAN, |c| c.error(quantity)))
            .collect();
        let best = (0..errors.len())
            .filter(|&k| errors[k].is_finite())
            .min_by(|&a, &b| errors[a].total_cmp(&errors[b]));
        let particles = at_value
            .iter()
            .flatten()
            .map(|c| c.summary.particles)
            .max()
            .unwrap_or(0);
        let _ = write!(page, "| {} | {particles} |", base.name);
        for (k, error) in errors.iter().enumerate() {
            let text = if error.is_finite() {
                format!("{error:.4}")
            } else {
                "–".into()
            };
            let _ = if Some(k) == best {
                write!(page, " **{text}** |")
            } else {
                write!(page, " {text} |")
            };
        }
        let best = best.map_or("–".into(), |k| scan.values[k].to_string());
        let _ = writeln!(page, " {best} |");
    }
}

/// The gate's verdict on the study.
fn gate_verdict(page: &mut String, outcome: &StudyOutcome) {
    let verdict = match outcome.gate() {
        GateVerdict::Passes => "passes".to_string(),
        GateVerdict::NotGated => "not gated (every variant says `gated = false`)".to_string(),
        GateVerdict::Fails(failures) => format!("fails: {}", failures.join("; ")),
    };
    let _ = writeln!(page, "\n**Gate:** {verdict}\n");
}

/// A tolerance sweep's section: every case's error, substeps and chemistry
/// time, the fitted slopes, the plots and the gate.
fn tolerance_section(page: &mut String, outcome: &StudyOutcome) {
    let spec = &outcome.spec;
    let quantities = &spec.quantities;
    let _ = writeln!(
        page,
        "A uniform periodic box at rest of {} particles per variant: no particle moves, so each is a \
         constant-volume, adiabatic reactor, and the sweep is over the kinetics' substep tolerance. \
         L1(y) = Σ V_i max_k |Y_ik − Y_k,ref| / Σ V_i over the particles' species columns at the end \
         time, against the variant's reference: the closed form where the mechanism has one (a chain \
         of first-order reactions without activation), else the code's own integrator on one reactor \
         at tolerance 1e-10, computed on each run. Substeps are summed over the particles and the \
         hydrodynamic steps; the chemistry's seconds are the reaction pass's.\n",
        outcome.largest.summary.particles
    );
    let mut header = String::from(
        "| variant | reference | tolerance | steps | substeps | rejected | chemistry s |",
    );
    let mut rule = String::from("|---|---|---:|---:|---:|---:|---:|");
    for q in quantities {
        let _ = write!(header, " L1({0}) | L1({0}) / tolerance |", q.name());
        rule.push_str("---:|---:|");
    }
    header.push_str(" energy error |");
    rule.push_str("---:|");
    let _ = writeln!(page, "{header}\n{rule}");
    for case in &outcome.cases {
        let s = &case.summary;
        let tolerance = case.tolerance.unwrap_or(f64::NAN);
        let (taken, rejected) = case.substeps();
        let _ = write!(
            page,
            "| {} | {} | {tolerance:e} | {} | {taken} | {rejected} | {:.2e} |",
            case.variant,
            case.exact,
            s.steps,
            case.chemistry_seconds()
        );
        for q in quantities {
            let error = case.error(*q);
            let _ = write!(page, " {error:.3e} | {:.3} |", error / tolerance);
        }
        let _ = writeln!(page, " {:.2e} |", s.energy_error);
    }
    let _ = writeln!(
        page,
        "\n**Fitted slopes** (L1 ∝ tolerance^p; substeps taken ∝ tolerance^q)\n"
    );
    order_table(page, outcome, quantities, true);
    for q in quantities {
        let _ = write!(
            page,
            "![L1({0}) against the tolerance]({1}/error_vs_tolerance_{0}.png) ",
            q.name(),
            spec.name
        );
    }
    let _ = writeln!(
        page,
        "![substeps against the tolerance]({}/substeps_vs_tolerance.png)\n",
        spec.name
    );
    for bound in &spec.gate.max_substeps {
        let (name, other) = (&bound.variant, &bound.relative_to);
        let _ = writeln!(
            page,
            "**Substeps of `{name}` against `{other}`** (taken + rejected; the gate allows {} times)\n",
            bound.factor
        );
        let _ = writeln!(
            page,
            "| tolerance | {name} | {other} | ratio |\n|---:|---:|---:|---:|"
        );
        let attempts = |c: &CaseResult| {
            let (taken, rejected) = c.substeps();
            taken + rejected
        };
        for case in outcome.cases.iter().filter(|c| &c.variant == name) {
            let twin = outcome
                .cases
                .iter()
                .find(|c| &c.variant == other && c.tolerance == case.tolerance);
            if let (Some(twin), Some(tolerance)) = (twin, case.tolerance) {
                let (mine, theirs) = (attempts(case), attempts(twin));
                let _ = writeln!(
                    page,
                    "| {tolerance:e} | {mine} | {theirs} | {:.3} |",
                    mine as f64 / theirs as f64
                );
            }
        }
        let _ = writeln!(page);
    }
    let _ = writeln!(
        page,
        "**What accuracy costs** (L1 ∝ chemistry seconds^p)\n\n| variant | quantity | p |\n|---|---|---:|"
    );
    for row in &outcome.costs {
        let _ = writeln!(
            page,
            "| {} | {} | {} |",
            row.variant,
            row.quantity.name(),
            fit_text(Some(&row.fit))
        );
    }
    let _ = writeln!(page);
    for q in quantities {
        let _ = write!(
            page,
            "![L1({0}) against the chemistry's time]({1}/work_precision_{0}.png) ",
            q.name(),
            spec.name
        );
    }
    let _ = writeln!(
        page,
        "\n\n**Time per phase** of the tightest case of `{}` ({} particles, {} steps)\n",
        outcome.largest.variant, outcome.largest.summary.particles, outcome.largest.summary.steps
    );
    phase_table(page, outcome);
    gate_verdict(page, outcome);
}

/// "p ± stderr" of a fit, or "–".
fn fit_text(fit: Option<&crate::metrics::PowerLawFit>) -> String {
    fit.map_or("–".into(), |f| {
        format!(
            "{} ± {}",
            significant(f.order, 3),
            significant(f.order_stderr, 2)
        )
    })
}

/// One phase's seconds in a breakdown.
type Phase = fn(&PhaseTimings) -> f64;

/// Seconds and share of each phase in each variant's largest case (one
/// column pair per variant): the effects' own passes are the chemistry of a
/// kinetics run, the reacted fraction of a burn.
fn phase_table(page: &mut String, outcome: &StudyOutcome) {
    let largest = outcome.largest_per_variant();
    let cases: Vec<String> = largest
        .iter()
        .map(|c| {
            format!(
                "{} ({} particles, {} steps)",
                c.variant, c.summary.particles, c.summary.steps
            )
        })
        .collect();
    let _ = writeln!(
        page,
        "\n\n**Time per phase** of the largest case of each variant: {}\n",
        cases.join(", ")
    );
    let mut header = String::from("| phase |");
    let mut rule = String::from("|---|");
    for case in &largest {
        let _ = write!(header, " {0} s | {0} share |", case.variant);
        rule.push_str("---:|---:|");
    }
    let _ = writeln!(page, "{header}\n{rule}");
    let phases: Vec<_> = largest.iter().map(|c| c.summary.phase_seconds).collect();
    let rows: [(&str, Phase); 5] = [
        ("neighbour search", |p| p.neighbors),
        ("density / h, EOS", |p| p.density),
        ("forces", |p| p.forces),
        ("effects' own passes (a reaction: chemistry, burn)", |p| {
            p.effects
        }),
        ("integration", |p| p.integration),
    ];
    for (name, seconds) in rows {
        let _ = write!(page, "| {name} |");
        for p in &phases {
            let _ = write!(
                page,
                " {:.3} | {:.1} % |",
                seconds(p),
                100.0 * seconds(p) / p.total()
            );
        }
        let _ = writeln!(page);
    }
    let _ = write!(page, "| total |");
    for p in &phases {
        let _ = write!(page, " {:.3} | 100 % |", p.total());
    }
    let _ = writeln!(page);
}

/// Each variant's fitted order per quantity, and with `substeps` the
/// slope of its substeps against the tolerance.
fn order_table(page: &mut String, outcome: &StudyOutcome, quantities: &[Quantity], substeps: bool) {
    let mut header = String::from("| variant |");
    let mut rule = String::from("|---|");
    for q in quantities {
        let _ = write!(header, " p({}) |", q.name());
        rule.push_str("---:|");
    }
    if substeps {
        header.push_str(" q |");
        rule.push_str("---:|");
    }
    let _ = writeln!(page, "{header}\n{rule}");
    for variant in variant_names(outcome) {
        let _ = write!(page, "| {variant} |");
        for q in quantities {
            let row = outcome
                .orders
                .iter()
                .find(|o| o.variant == variant && o.quantity == *q);
            let _ = write!(page, " {} |", fit_text(row.map(|o| &o.fit)));
        }
        if substeps {
            let row = outcome.substeps.iter().find(|s| s.variant == variant);
            let _ = write!(page, " {} |", fit_text(row.map(|s| &s.fit)));
        }
        let _ = writeln!(page);
    }
    let _ = writeln!(page);
}
