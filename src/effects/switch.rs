//! What the dissipation switches share: a coefficient per particle that
//! relaxes toward a target between the evaluations of its rates.

use rayon::prelude::*;

use super::Evaluation;
use crate::particles::{CHUNK, SWEEP};

/// The coefficient moves over [min, max].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The lower bound, toward which the coefficient decays.
    pub min: f64,
    /// The upper bound, toward which the source drives it.
    pub max: f64,
}

/// Checks a switch's `alpha_min` against the coefficient it switches
/// (`alpha`, its largest value) and its `decay` constant, as (key, reason).
pub fn validate(alpha_min: f64, alpha: f64, decay: f64) -> Result<(), (String, String)> {
    if !(alpha_min >= 0.0 && alpha_min <= alpha) {
        return Err((
            "switch.alpha_min".into(),
            format!("must lie in [0, alpha = {alpha}] (got {alpha_min})"),
        ));
    }
    if !(decay > 0.0 && decay <= 1.0) {
        return Err((
            "switch.decay".into(),
            format!("must lie in (0, 1] (got {decay})"),
        ));
    }
    Ok(())
}

/// dα/dt = −(α − α_min)/τ + S (α_max − α) over `dt` with τ and S held
/// fixed, solved exactly: α relaxes at the rate 1/τ + S toward the balance
/// of decay and source. `decay_rate` = 1/τ and `source` = S may be 0 or
/// very large (a cold particle has no sound speed to decay with; a shock
/// reaching cold gas has an unbounded source) and the result stays within
/// the bounds.
#[inline]
pub fn relax(alpha: f64, dt: f64, decay_rate: f64, source: f64, bounds: Bounds) -> f64 {
    let (decay_rate, source) = (decay_rate.min(1e300), source.min(1e300));
    let rate = decay_rate + source;
    if rate == 0.0 {
        return alpha;
    }
    let balance = (decay_rate * bounds.min + source * bounds.max) / rate;
    (balance + (alpha - balance) * (-rate * dt).exp()).clamp(bounds.min, bounds.max)
}

/// Whose coefficients an evaluation advances.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Advance {
    /// The particles it evaluates, before the density pass.
    Evaluated,
    /// The inactive particles its force pass reads, after the density pass.
    ReadInactive,
}

/// The coefficients: each evaluation first advances every particle it
/// evaluates over the time since that particle's coefficient was last
/// advanced, with what the particle's latest force pass measured. With
/// individual steps the inactive particles the force pass reads advance
/// too, after the density pass has predicted them to the evaluation's
/// time, so that a pair's ᾱ_ij reads each side's coefficient now, not at
/// its last evaluation; the others wait until they are read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Coefficients {
    /// α_i of each particle, in the particles' order.
    pub alpha: Vec<f64>,
    /// The time each α_i was last advanced to (none before the first evaluation).
    advanced_to: Vec<Option<f64>>,
}

impl Coefficients {
    /// Every particle at the lower bound.
    pub fn new(n: usize, bounds: Bounds) -> Self {
        Self {
            alpha: vec![bounds.min; n],
            advanced_to: vec![None; n],
        }
    }

    /// Sets α_i to `update(i, α_i, elapsed)` for the particles `which`
    /// names, `elapsed` the time since α_i was last advanced (none at the
    /// first evaluation: α_i stays).
    pub fn advance(
        &mut self,
        evaluation: &Evaluation,
        which: Advance,
        update: impl Fn(usize, f64, f64) -> f64 + Sync,
    ) {
        let t = evaluation.t;
        let advanced = |i: usize, alpha: f64, advanced_to: Option<f64>| match advanced_to {
            Some(previous) => update(i, alpha, t - previous),
            None => alpha,
        };
        match which {
            Advance::Evaluated => (&mut self.alpha, &mut self.advanced_to)
                .into_par_iter()
                .enumerate()
                .with_min_len(SWEEP)
                .filter(|(i, _)| evaluation.evaluates(*i))
                .for_each(|(i, (alpha, advanced_to))| {
                    *alpha = advanced(i, *alpha, *advanced_to);
                    *advanced_to = Some(t);
                }),
            Advance::ReadInactive => {
                let (alpha, advanced_to) = (&self.alpha, &self.advanced_to);
                let read: Vec<(usize, f64)> = evaluation
                    .read_inactive()
                    .par_iter()
                    .with_min_len(CHUNK)
                    .filter(|&&i| advanced_to[i] != Some(t))
                    .map(|&i| (i, advanced(i, alpha[i], advanced_to[i])))
                    .collect();
                for (i, alpha) in read {
                    (self.alpha[i], self.advanced_to[i]) = (alpha, Some(t));
                }
            }
        }
    }

    /// ½ (α_i + α_j) of a pair (j the real particle behind a mirror).
    #[inline]
    pub fn pair_mean(&self, i: usize, source_j: usize) -> f64 {
        0.5 * (self.alpha[i] + self.alpha[source_j])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOUNDS: Bounds = Bounds { min: 0.1, max: 1.0 };

    #[test]
    fn relaxing_with_only_decay_reaches_the_lower_bound_at_the_decay_rate() {
        let alpha = relax(1.0, 2.0, 0.5, 0.0, BOUNDS);
        let expected = 0.1 + 0.9 * (-1.0f64).exp();
        assert!((alpha - expected).abs() < 1e-15, "{alpha} vs {expected}");
    }

    #[test]
    fn an_unbounded_source_sets_the_upper_bound_and_no_rate_changes_nothing() {
        assert_eq!(relax(0.1, 1e-3, 0.0, f64::INFINITY, BOUNDS), 1.0);
        assert_eq!(relax(0.1, 1e-3, f64::INFINITY, f64::INFINITY, BOUNDS), 0.55);
        assert_eq!(relax(0.3, 1.0, 0.0, 0.0, BOUNDS), 0.3);
    }

    #[test]
    fn decay_and_source_balance_in_the_long_run() {
        // −(α − 0.1) + 2 (1 − α) = 0 at α = 2.1 / 3
        let alpha = relax(0.1, 100.0, 1.0, 2.0, BOUNDS);
        assert!((alpha - 0.7).abs() < 1e-14, "{alpha}");
    }

    #[test]
    fn a_coefficient_advances_where_it_is_evaluated_or_read_each_over_its_own_elapsed_time() {
        let mut coefficients = Coefficients::new(3, BOUNDS);
        let add_elapsed = |_: usize, alpha: f64, elapsed: f64| alpha + elapsed;
        let all = Evaluation::all(0.0, None);
        coefficients.advance(&all, Advance::Evaluated, add_elapsed);
        assert_eq!(coefficients.alpha, vec![0.1; 3]);
        // particle 0 evaluated, particle 1 read by it, particle 2 neither
        let evaluation = Evaluation::each(0.5, (&[true, false, false], 1), &[0.0; 3]);
        coefficients.advance(&evaluation, Advance::Evaluated, add_elapsed);
        assert_eq!(coefficients.alpha, vec![0.6, 0.1, 0.1]);
        let read = [1];
        coefficients.advance(
            &evaluation.reading(&read),
            Advance::ReadInactive,
            add_elapsed,
        );
        assert_eq!(coefficients.alpha, vec![0.6, 0.6, 0.1]);
        // particle 2 catches up over the whole 0.75 when it is evaluated, and
        // a particle read twice in one evaluation advances once
        let evaluation = Evaluation::each(0.75, (&[false, false, true], 1), &[0.5, 0.0, 0.0]);
        coefficients.advance(&evaluation, Advance::Evaluated, add_elapsed);
        let read = [0, 0];
        coefficients.advance(
            &evaluation.reading(&read),
            Advance::ReadInactive,
            add_elapsed,
        );
        coefficients.advance(
            &evaluation.reading(&read),
            Advance::ReadInactive,
            add_elapsed,
        );
        assert_eq!(coefficients.alpha, vec![0.85, 0.6, 0.85]);
    }
}
