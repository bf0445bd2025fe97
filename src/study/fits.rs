//! The fitted orders (error against spacing, or against the tolerance),
//! the costs (error against seconds) and the substeps' growth.

use super::spec::Axis;
use super::{CaseResult, Quantity, Study, StudyError, Variant};
use crate::metrics::{fit_power_law, PowerLawFit};
use serde::Serialize;

/// A fitted order of one quantity in one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrderRow {
    pub variant: String,
    pub quantity: Quantity,
    /// log L1 = a + p log(spacing).
    pub fit: PowerLawFit,
}

/// How a tolerance sweep's substeps grow as the tolerance falls, in one variant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SubstepRow {
    pub variant: String,
    /// log(substeps taken) = a + q log(tolerance).
    pub fit: PowerLawFit,
}

/// Error against solve time (the stepping, without the set-up) of one
/// quantity in one variant; against the chemistry's time in a tolerance sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CostRow {
    pub variant: String,
    pub quantity: Quantity,
    /// log L1 = a + p log(seconds).
    pub fit: PowerLawFit,
    pub target: Option<f64>,
    /// Seconds to reach `target`, read off the fit.
    pub seconds_to_target: Option<f64>,
}

/// What the fits found: orders, costs and (tolerance sweeps) substeps.
type Fits = (Vec<OrderRow>, Vec<CostRow>, Vec<SubstepRow>);

/// Orders (error against spacing, or against the tolerance), costs (error
/// against seconds) per variant and quantity, and the substeps' growth as
/// the tolerance falls.
pub(super) fn fits(study: &Study, cases: &[CaseResult]) -> Result<Fits, StudyError> {
    let mut orders = Vec::new();
    let mut costs = Vec::new();
    let mut substeps = Vec::new();
    for Variant { name: variant, .. } in &study.variants {
        // a case that stopped has no errors to fit (the gate fails it)
        let rows: Vec<&CaseResult> = cases
            .iter()
            .filter(|c| &c.variant == variant && c.summary.stopped.is_none())
            .collect();
        if rows.len() < 2 {
            continue;
        }
        let context = |quantity: &'static str| {
            move |cause| StudyError::Fit {
                study: study.spec.name.clone(),
                variant: variant.clone(),
                quantity,
                cause,
            }
        };
        let resolution: Vec<f64> = rows.iter().map(|c| c.resolution()).collect();
        for &quantity in &study.spec.quantities {
            let errors: Vec<f64> = rows
                .iter()
                .map(|c| error_of(&study.spec.name, c, quantity))
                .collect::<Result<_, _>>()?;
            // The cost is the stepping alone: the set-up (trial solver, glass
            // relaxation or its cache) would skew the fit; in a tolerance
            // sweep, the chemistry alone.
            let seconds: Vec<f64> = rows.iter().map(|c| c.cost_seconds()).collect();
            orders.push(OrderRow {
                variant: variant.clone(),
                quantity,
                fit: fit_power_law(&resolution, &errors).map_err(context(quantity.name()))?,
            });
            let fit = fit_power_law(&seconds, &errors).map_err(context(quantity.name()))?;
            let target = study.spec.cost_target.get(quantity.name()).copied();
            costs.push(CostRow {
                variant: variant.clone(),
                quantity,
                fit,
                target,
                // only a fit whose error falls with cost can be read off
                seconds_to_target: target
                    .filter(|_| fit.order < 0.0)
                    .and_then(|t| fit.solve_for(t)),
            });
        }
        if study.spec.axis() == Axis::Tolerance {
            let taken: Vec<f64> = rows.iter().map(|c| c.substeps().0 as f64).collect();
            substeps.push(SubstepRow {
                variant: variant.clone(),
                fit: fit_power_law(&resolution, &taken).map_err(context("substeps"))?,
            });
        }
    }
    Ok((orders, costs, substeps))
}

fn error_of(study: &str, case: &CaseResult, quantity: Quantity) -> Result<f64, StudyError> {
    let l1 = case
        .summary
        .l1
        .as_ref()
        .ok_or_else(|| StudyError::NoErrors {
            study: study.to_string(),
            variant: case.variant.clone(),
            particles: case.summary.particles,
        })?;
    Ok(quantity.of(l1))
}
