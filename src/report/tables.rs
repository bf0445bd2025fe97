//! The tables a study's section holds: orders, phases, a scan, the gate.

use crate::solver::PhaseTimings;
use crate::study::{significant, CaseResult, GateVerdict, Quantity, StudyOutcome};
use std::fmt::Write;

/// The cases of one variant, in the sweep's order.
pub(super) fn variant_cases<'a>(
    outcome: &'a StudyOutcome,
    variant: &str,
) -> Vec<&'a crate::study::CaseResult> {
    outcome
        .cases
        .iter()
        .filter(|c| c.variant == variant)
        .collect()
}

/// The names of the variants, in the order their cases come.
pub(super) fn variant_names(outcome: &StudyOutcome) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for case in &outcome.cases {
        if !names.contains(&case.variant.as_str()) {
            names.push(&case.variant);
        }
    }
    names
}

/// A scan's table: each variant's L1 of the first quantity at every value
/// of the scanned key, at its largest count, and the value that does best.
pub(super) fn scan_table(page: &mut String, outcome: &StudyOutcome) {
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
pub(super) fn gate_verdict(page: &mut String, outcome: &StudyOutcome) {
    let verdict = match outcome.gate() {
        GateVerdict::Passes => "passes".to_string(),
        GateVerdict::NotGated => "not gated (every variant says `gated = false`)".to_string(),
        GateVerdict::Fails(failures) => format!("fails: {}", failures.join("; ")),
    };
    let _ = writeln!(page, "\n**Gate:** {verdict}\n");
}

/// "p ± stderr" of a fit, or "–".
pub(super) fn fit_text(fit: Option<&crate::metrics::PowerLawFit>) -> String {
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
pub(super) fn phase_table(page: &mut String, outcome: &StudyOutcome) {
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
pub(super) fn order_table(
    page: &mut String,
    outcome: &StudyOutcome,
    quantities: &[Quantity],
    substeps: bool,
) {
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
