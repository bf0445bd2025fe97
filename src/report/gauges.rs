//! A study of a scene's gauges (a charge in open air): their records, every
//! gauge's peak overpressure, positive impulse, arrival time and positive
//! duration per case, and how the peak converges; where the scene names a
//! TNT charge, those figures against the Kingery–Bulmash free-air fits, on
//! log–log axes of the scaled distance Z, with their errors.

use super::plots::{self, GaugeTrace, PlotError};
use super::tables::{gate_verdict, phase_table, variant_cases, variant_names};
use super::{PlotLabel, Series};
use crate::gauges::{fit_at, fit_values, GaugeSummary, FIT_FIGURES};
use crate::scene::KingeryBulmash;
use crate::study::{CaseResult, StudyOutcome};
use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

/// Each figure of `FIT_FIGURES`: its title and the unit symbol of its axis.
const FIGURE_AXES: [(&str, &str); 4] = [
    ("peak overpressure", "p"),
    ("positive-phase impulse", "impulse"),
    ("arrival time", "t"),
    ("positive-phase duration", "t"),
];

/// The points of the fit curves drawn across the gauges' range of Z.
const CURVE_POINTS: usize = 24;

/// The figures of a gauge study: the largest case's records, and with a
/// charge each of the four figures against Z with the fits.
pub fn gauge_plots(dir: &Path, outcome: &StudyOutcome, label: &PlotLabel) -> Result<(), PlotError> {
    let charge = outcome.charge.as_ref();
    let traces: Vec<GaugeTrace> = outcome
        .largest_gauges
        .iter()
        .map(|record| {
            let p0 = record.samples.first().map_or(f64::NAN, |s| s.p);
            GaugeTrace {
                name: record.name.clone(),
                points: record.samples.iter().map(|s| (s.t, s.p - p0)).collect(),
                level: charge
                    .and_then(|charge| fit_at(charge, &record.position).ok())
                    .map(|f| f.overpressure),
            }
        })
        .collect();
    let level = charge.map(|_| "the Kingery–Bulmash peak");
    plots::gauge_plot(dir, "gauges", &traces, level, label)?;
    match charge {
        Some(charge) => fit_plots(dir, outcome, charge, label),
        None => Ok(()),
    }
}

/// Each of the four figures against Z, every case beside the fits' curve.
fn fit_plots(
    dir: &Path,
    outcome: &StudyOutcome,
    charge: &KingeryBulmash,
    label: &PlotLabel,
) -> Result<(), PlotError> {
    let scaled: Vec<f64> = (outcome.largest.summary.gauges.iter())
        .filter_map(|g| fit_at(charge, &g.position).ok())
        .map(|f| f.scaled_distance)
        .collect();
    let (lowest, highest) = scaled.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &z| {
        (lo.min(z), hi.max(z))
    });
    let scale = charge.charge_mass.cbrt();
    let curve: Vec<(f64, [f64; 4])> = (0..CURVE_POINTS)
        .filter_map(|k| {
            let z = lowest * (highest / lowest).powf(k as f64 / (CURVE_POINTS - 1) as f64);
            fit_at(charge, &[z * scale])
                .ok()
                .map(|f| (z, fit_values(&f)))
        })
        .collect();
    for (figure, (name, (title, symbol))) in FIT_FIGURES.iter().zip(FIGURE_AXES).enumerate() {
        let mut series: Vec<Series> = outcome
            .cases
            .iter()
            .map(|case| {
                let (z, y): (Vec<f64>, Vec<f64>) =
                    measured(case, charge, figure).into_iter().unzip();
                Series {
                    name: format!("{} N={}", case.variant, case.summary.particles),
                    x: z,
                    y,
                    fit: None,
                }
            })
            .collect();
        series.push(Series {
            name: "Kingery–Bulmash (1984) free-air fit".into(),
            x: curve.iter().map(|c| c.0).collect(),
            y: curve.iter().map(|c| c.1[figure]).collect(),
            fit: None,
        });
        plots::loglog_plot(
            dir,
            &format!("kingery_bulmash_{name}"),
            &format!("The {title} against the scaled distance"),
            "Z = R / W^(1/3) [m/kg^(1/3)]",
            &label.axis(title, symbol),
            &series,
            label,
        )?;
    }
    Ok(())
}

/// A case's gauges as (Z, figure `figure` of `FIT_FIGURES`), where measured.
fn measured(case: &CaseResult, charge: &KingeryBulmash, figure: usize) -> Vec<(f64, f64)> {
    case.summary
        .gauges
        .iter()
        .filter_map(|g| {
            let fit = fit_at(charge, &g.position).ok()?;
            Some((fit.scaled_distance, g.fit_figures()[figure]?))
        })
        .collect()
}

/// The section of a gauge study: the figures, each case's gauges (against
/// the fits, with a charge), the peak's convergence, the time per phase and
/// the gate.
pub fn gauge_section(page: &mut String, outcome: &StudyOutcome) {
    let name = &outcome.spec.name;
    let _ = writeln!(
        page,
        "![gauge records]({name}/gauges.png)\n\nThe largest case's overpressure at each gauge \
         ({} particles){}.\n",
        outcome.largest.summary.particles,
        match outcome.charge {
            Some(_) => ", the Kingery–Bulmash peak dashed",
            None => "",
        }
    );
    if let Some(charge) = &outcome.charge {
        fit_figures(page, name, charge);
    }
    gauge_table(page, outcome);
    peak_convergence(page, outcome);
    phase_table(page, outcome);
    gate_verdict(page, outcome);
}

/// The plots of the four figures against Z, with their caption.
fn fit_figures(page: &mut String, name: &str, charge: &KingeryBulmash) {
    for (figure, (title, _)) in FIT_FIGURES.iter().zip(FIGURE_AXES) {
        let _ = write!(
            page,
            "![{title} against Z]({name}/kingery_bulmash_{figure}.png) "
        );
    }
    let _ = writeln!(
        page,
        "\n\nEach case's {} against Z = R / W^(1/3) for W = {} kg of TNT, with the \
         Kingery–Bulmash free-air fits (ARBRL-TR-02555, 1984).\n",
        FIGURE_AXES.map(|a| a.0).join(", "),
        charge.charge_mass
    );
}

/// Per case and gauge: its distance, then each figure with its error
/// against the fit where the run compared them (`gauges::fit_errors`);
/// then the same model's, where the harness ran it.
fn gauge_table(page: &mut String, outcome: &StudyOutcome) {
    let _ = writeln!(
        page,
        "| case | energy error | gauge | R | peak (error) | impulse (error) | \
         arrival (error) | duration (error) |\n|---|---:|---|---:|---:|---:|---:|---:|"
    );
    for case in &outcome.cases {
        let summary = &case.summary;
        let label = format!("{} N={}", case.variant, summary.particles);
        gauge_rows(
            page,
            &label,
            summary.energy_error,
            &summary.gauges,
            &summary.figures,
        );
    }
    if let Some(same) = &outcome.same_model {
        let zoning = same.zoning;
        let label = format!(
            "same model, {} zones across, q = {}",
            zoning.charge_zones, zoning.grading
        );
        gauge_rows(
            page,
            &label,
            same.energy_error,
            &same.gauges,
            &same.fit_errors,
        );
    }
    let _ = writeln!(
        page,
        "\nR in m, the peak in Pa, the impulse in Pa·s, the times in s (SI scenes).{}\n",
        match outcome.same_model {
            Some(_) =>
                " The same model is the scene's on a Lagrangian line \
                        (`exact/lagrangian.rs`: its materials and regions, each explosive \
                        detonated at once at constant volume), none of the particles' \
                        numerics: what it misses of the fits is the model's, the rest \
                        the particles'.",
            None => "",
        }
    );
}

/// One row per gauge: `label`, the run's energy error, the gauge's distance
/// and each figure with its error against the fit where `figures` has it
/// (`<figure>_error_<gauge>`).
fn gauge_rows(
    page: &mut String,
    label: &str,
    energy_error: f64,
    gauges: &[GaugeSummary],
    figures: &BTreeMap<String, f64>,
) {
    for gauge in gauges {
        let _ = write!(
            page,
            "| {label} | {energy_error:.1e} | {} | {:.3} |",
            gauge.name,
            gauge.distance(),
        );
        for (value, figure) in gauge.fit_figures().into_iter().zip(FIT_FIGURES) {
            let error = figures.get(&format!("{figure}_error_{}", gauge.name));
            let _ = match (value, error) {
                (Some(v), Some(e)) => write!(page, " {v:.4e} ({:+.1} %) |", 100.0 * e),
                (Some(v), None) => write!(page, " {v:.4e} |"),
                (None, _) => write!(page, " not reached by the end |"),
            };
        }
        let _ = writeln!(page);
    }
}

/// How much each gauge's peak moved between each variant's two finest cases.
fn peak_convergence(page: &mut String, outcome: &StudyOutcome) {
    let _ = writeln!(page, "\n**The peak's convergence**: the change of each gauge's peak between each variant's two finest cases\n");
    let mut compared = false;
    for variant in variant_names(outcome) {
        let mut cases = variant_cases(outcome, variant);
        cases.sort_by_key(|c| c.summary.particles);
        let [.., coarse, fine] = cases[..] else {
            continue;
        };
        compared = true;
        let changes: Vec<String> = fine
            .summary
            .gauges
            .iter()
            .zip(&coarse.summary.gauges)
            .filter_map(|(f, c)| {
                let change = f.peak_overpressure? / c.peak_overpressure? - 1.0;
                Some(format!("{} {:+.1} %", f.name, 100.0 * change))
            })
            .collect();
        let _ = writeln!(
            page,
            "- {variant}, N = {} to {}: {}",
            coarse.summary.particles,
            fine.summary.particles,
            changes.join(", ")
        );
    }
    if !compared {
        let _ = writeln!(page, "- one case per variant: nothing to compare");
    }
}
