//! The convergence gate: what every gated variant's sweep must show.

use super::cases::refinement;
use super::{CaseResult, Quantity, StudyError, StudyOutcome};

impl StudyOutcome {
    /// The variants the gate applies to: the study's scene when it has no
    /// variants, else those not marked `gated = false`.
    pub fn gated_variants(&self) -> Vec<&str> {
        if self.spec.variants.is_empty() {
            vec![self.largest.variant.as_str()]
        } else {
            self.spec
                .variants
                .iter()
                .filter(|v| v.gated)
                .map(|v| v.name.as_str())
                .collect()
        }
    }

    /// What the gate says of the sweep; a study none of whose variants is
    /// gated is neither passed nor failed.
    pub fn gate(&self) -> GateVerdict {
        if self.gated_variants().is_empty() {
            return GateVerdict::NotGated;
        }
        let failures = self.gate_failures();
        if failures.is_empty() {
            GateVerdict::Passes
        } else {
            GateVerdict::Fails(failures)
        }
    }

    /// Why the gated variants fail the convergence gate; empty when they
    /// pass, and when nothing is gated (see `gate`).
    pub fn gate_failures(&self) -> Vec<String> {
        let mut failures = Vec::new();
        let gated = self.gated_variants();
        for &variant in &gated {
            let mut rows: Vec<&CaseResult> =
                self.cases.iter().filter(|c| c.variant == variant).collect();
            // coarsest first
            rows.sort_by(|a, b| refinement(a.point()).total_cmp(&refinement(b.point())));
            for case in &rows {
                self.case_failures(case, &mut failures);
            }
            if let Some(finest) = rows.last() {
                self.figure_failures(finest, &mut failures);
            }
            let converges = self
                .spec
                .variants
                .iter()
                .find(|v| v.name == variant)
                .is_none_or(|v| v.converges);
            if converges {
                self.convergence_failures(variant, &rows, &mut failures);
            }
        }
        self.substep_failures(&gated, &mut failures);
        failures
    }

    /// Why one case fails: it stopped, or its energy error or an L1 error
    /// (absolute, or against the tolerance) is over its bound.
    fn case_failures(&self, case: &CaseResult, failures: &mut Vec<String>) {
        let gate = &self.spec.gate;
        let (variant, s) = (&case.variant, &case.summary);
        let at = case.point().label();
        if let Some(reason) = &s.stopped {
            failures.push(format!("{variant} {at}: stopped: {reason}"));
        }
        if !(s.energy_error <= gate.max_energy_error) {
            failures.push(format!(
                "{variant} {at}: energy error {:e} exceeds {:e}",
                s.energy_error, gate.max_energy_error
            ));
        }
        for (name, &bound) in &gate.max_error {
            let quantity = Quantity::from_name(name).expect("validated on load");
            let error = case.error(quantity);
            if !(error <= bound) {
                failures.push(format!(
                    "{variant} {at}: L1({}) = {error:e} exceeds {bound:e}",
                    quantity.name()
                ));
            }
        }
        for (name, &factor) in &gate.max_error_over_tolerance {
            let quantity = Quantity::from_name(name).expect("validated on load");
            let error = case.error(quantity);
            let tolerance = case.tolerance.unwrap_or(f64::NAN);
            if !(error <= factor * tolerance) {
                failures.push(format!(
                    "{variant} {at}: L1({}) = {error:e} exceeds {factor} × the tolerance",
                    quantity.name()
                ));
            }
        }
    }

    /// Why a variant's finest case fails: a figure over its bound, or missing.
    fn figure_failures(&self, finest: &CaseResult, failures: &mut Vec<String>) {
        let variant = &finest.variant;
        let at = finest.point().label();
        for (name, &bound) in &self.spec.gate.max_figure {
            match finest.summary.figures.get(name) {
                Some(value) if value.abs() <= bound => {}
                Some(value) => failures.push(format!(
                    "{variant} {at}: |{name}| = {:e} exceeds {bound:e}",
                    value.abs()
                )),
                None => failures.push(format!("{variant} {at}: no figure {name}")),
            }
        }
    }

    /// Why a converging variant fails: an error that does not fall from one
    /// case to the next finer, or a fitted order below its bound.
    fn convergence_failures(
        &self,
        variant: &str,
        rows: &[&CaseResult],
        failures: &mut Vec<String>,
    ) {
        for &quantity in &self.spec.quantities {
            for pair in rows.windows(2) {
                let (ea, eb) = (pair[0].error(quantity), pair[1].error(quantity));
                if !(eb < ea) {
                    failures.push(format!(
                        "{variant}: L1({}) grows from {ea:e} at {} to {eb:e} at {}",
                        quantity.name(),
                        pair[0].point().label(),
                        pair[1].point().label()
                    ));
                }
            }
        }
        for (name, &min) in &self.spec.gate.min_order {
            let quantity = Quantity::from_name(name).expect("validated on load");
            match self
                .orders
                .iter()
                .find(|o| o.variant == variant && o.quantity == quantity)
            {
                Some(row) if row.fit.order >= min => {}
                Some(row) => failures.push(format!(
                    "{variant}: fitted order of L1({}) is {:.3}, below {min}",
                    quantity.name(),
                    row.fit.order
                )),
                None => failures.push(format!(
                    "{variant}: no fitted order for L1({})",
                    quantity.name()
                )),
            }
        }
    }

    /// Why a gated variant's substeps exceed their bound by another's.
    fn substep_failures(&self, gated: &[&str], failures: &mut Vec<String>) {
        let attempts = |c: &CaseResult| {
            let (taken, rejected) = c.substeps();
            taken + rejected
        };
        for bound in &self.spec.gate.max_substeps {
            if !gated.contains(&bound.variant.as_str()) {
                continue;
            }
            let (name, other) = (&bound.variant, &bound.relative_to);
            for case in self.cases.iter().filter(|c| &c.variant == name) {
                let at = case.point();
                let Some(twin) = self
                    .cases
                    .iter()
                    .find(|c| &c.variant == other && c.point() == at)
                else {
                    failures.push(format!("{name} {}: {other} has no case there", at.label()));
                    continue;
                };
                let (mine, theirs) = (attempts(case), attempts(twin));
                if !(mine as f64 <= bound.factor * theirs as f64) {
                    failures.push(format!(
                        "{name} {}: {mine} substeps (taken + rejected) exceed {} × the {theirs} of {other}",
                        at.label(),
                        bound.factor
                    ));
                }
            }
        }
    }
}

/// What the convergence gate says of a sweep.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GateVerdict {
    Passes,
    /// No variant is gated: shown, not checked.
    NotGated,
    Fails(Vec<String>),
}

/// Refuses a study whose outcome fails its gate (a study that is not gated
/// is not refused, nor said to pass).
pub fn enforce_gate(outcome: &StudyOutcome) -> Result<(), StudyError> {
    match outcome.gate() {
        GateVerdict::Passes | GateVerdict::NotGated => Ok(()),
        GateVerdict::Fails(failures) => Err(StudyError::Gate {
            study: outcome.spec.name.clone(),
            failures,
        }),
    }
}
