//! A rate evaluation as the effects see it: its time, the particles it
//! evaluates and how long since each one's previous evaluation, and after
//! the density pass the particles it does not evaluate but reads. With a
//! global step every particle is evaluated at once; with individual steps
//! only those whose step ends now, each after its own step.

use crate::particles;
use crate::ranks::{Ranks, Reduce};
use std::ops::Range;
use std::time::Instant;

/// When and for whom the rates are evaluated.
#[derive(Clone, Copy)]
pub struct Evaluation<'a> {
    /// The time of the evaluation.
    pub t: f64,
    since: Since<'a>,
    /// When the run's wall-time limit is reached, if it has one: an effect
    /// whose pass is long (the kinetics' substeps) skips its remaining work
    /// after it, and the solver then stops the run.
    deadline: Option<Instant>,
    /// Where the evaluation is shared among processes: the particles this
    /// process owns, and the processes.
    shared: Option<(usize, usize, &'a dyn Ranks)>,
}

#[derive(Clone, Copy, Debug)]
enum Since<'a> {
    /// Every particle, evaluated before at this time (`None`: this is the first).
    All(Option<f64>),
    /// The particles marked active, each evaluated before at its own time.
    Each {
        active: &'a [bool],
        evaluated_at: &'a [f64],
        evaluated: usize,
        /// The inactive particles the force pass reads, predicted to `t`
        /// (known after the density pass; empty before it).
        read_inactive: &'a [usize],
    },
}

impl<'a> Evaluation<'a> {
    /// Every particle at `t`, the previous evaluation at `previous`.
    pub fn all(t: f64, previous: Option<f64>) -> Self {
        Self {
            t,
            since: Since::All(previous),
            deadline: None,
            shared: None,
        }
    }

    /// The `evaluated` particles marked `active` at `t`, particle i
    /// evaluated before at `evaluated_at[i]`.
    pub fn each(t: f64, (active, evaluated): (&'a [bool], usize), evaluated_at: &'a [f64]) -> Self {
        Self {
            t,
            since: Since::Each {
                active,
                evaluated_at,
                evaluated,
                read_inactive: &[],
            },
            deadline: None,
            shared: None,
        }
    }

    /// The same evaluation after its density pass, which predicted to `t`
    /// the inactive particles `read_inactive` that the force pass reads.
    pub fn reading(mut self, read_inactive: &'a [usize]) -> Self {
        if let Since::Each {
            read_inactive: read,
            ..
        } = &mut self.since
        {
            *read = read_inactive;
        }
        self
    }

    /// Whether the evaluation evaluates particle i.
    #[inline]
    pub fn evaluates(&self, i: usize) -> bool {
        match self.since {
            Since::All(_) => true,
            Since::Each { active, .. } => active[i],
        }
    }

    /// The particles the force pass reads but the evaluation does not
    /// evaluate (none on one global step), once the density pass is done.
    pub fn read_inactive(&self) -> &'a [usize] {
        match self.since {
            Since::All(_) => &[],
            Since::Each { read_inactive, .. } => read_inactive,
        }
    }

    /// The evaluation shared among the processes of `ranks`, this one
    /// owning the particles `own`.
    pub fn shared_among(self, own: Range<usize>, ranks: &'a dyn Ranks) -> Self {
        Self {
            shared: Some((own.start, own.end, ranks)),
            ..self
        }
    }

    /// Whether this process owns particle i: every particle, unless the
    /// evaluation is shared among processes. An effect whose pass before
    /// the density pass advances only the particles it owns names the
    /// fields it advances (`Effect::shared_fields`), which the solver then
    /// sends to the other processes.
    #[inline]
    pub fn owns(&self, i: usize) -> bool {
        self.shared
            .is_none_or(|(start, end, _)| (start..end).contains(&i))
    }

    /// Sums `counts` of the particles each process owns over the processes
    /// that share the evaluation, so that every process holds the totals.
    pub fn sum_over_processes(&self, counts: &mut [u64]) {
        if let Some((_, _, ranks)) = self.shared {
            ranks.combine(counts, Reduce::Sum);
        }
    }

    /// The evaluation with the run's wall-time limit.
    pub fn with_deadline(self, deadline: Option<Instant>) -> Self {
        Self { deadline, ..self }
    }

    /// Whether the run's wall-time limit has passed.
    pub fn past_deadline(&self) -> bool {
        self.deadline
            .is_some_and(|deadline| Instant::now() >= deadline)
    }

    /// The time since particle i's previous evaluation, if this one
    /// evaluates it and it was evaluated before.
    #[inline]
    pub fn elapsed(&self, i: usize) -> Option<f64> {
        match self.since {
            Since::All(previous) => previous.map(|previous| self.t - previous),
            Since::Each {
                active,
                evaluated_at,
                ..
            } => active[i].then(|| self.t - evaluated_at[i]),
        }
    }

    /// Of `n` particles, how many a parallel task of a pass over the
    /// evaluated ones takes (`particles::particles_per_task`).
    pub fn particles_per_task(&self, n: usize) -> usize {
        match self.since {
            Since::All(_) => particles::particles_per_task(n, n),
            Since::Each { evaluated, .. } => particles::particles_per_task(n, evaluated),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_particle_counts_from_its_own_previous_evaluation() {
        let all = Evaluation::all(0.75, Some(0.25));
        assert_eq!((all.elapsed(0), all.elapsed(7)), (Some(0.5), Some(0.5)));
        assert_eq!(Evaluation::all(0.0, None).elapsed(0), None);
        let each = Evaluation::each(1.0, (&[true, false, true], 2), &[0.5, 0.75, 0.875]);
        let elapsed: Vec<_> = (0..3).map(|i| each.elapsed(i)).collect();
        assert_eq!(elapsed, [Some(0.5), None, Some(0.125)]);
    }
}
