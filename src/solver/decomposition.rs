//! The run's particles shared among processes (`crate::ranks`): each
//! evaluates the pair passes of its own segment, cut in the particles'
//! order and balanced by the pairs each particle interacts with, or on
//! individual time steps its part of each tick's active particles.

use super::time_bins::TimeBins;
use super::{evaluation_of, Solver, StepMode};
use crate::effects::Effect;
use crate::ranks::{bytes_of, Ranks, Reduce, Segments};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::ops::Range;
use std::time::Instant;

/// A cut whose largest segment carries more than this over the mean work
/// is cut again at the next neighbour-list build.
const REBALANCE: f64 = 1.02;

/// The segments of a run shared among processes, and how well they were
/// balanced.
#[derive(Clone, Debug)]
pub(super) struct Decomposition {
    pub(super) segments: Segments,
    report: DecompositionReport,
}

/// How a run's pair passes were shared among its processes, for its summary.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DecompositionReport {
    /// The processes.
    pub ranks: usize,
    /// The times the particles were cut anew.
    pub rebalances: u64,
    /// The largest segment's pairs over the mean segment's, at the latest
    /// neighbour-list build on global steps (after re-cutting, if it
    /// re-cut); on individual steps, the set-up's.
    pub imbalance: f64,
    /// The largest such imbalance the run stepped with.
    pub worst_imbalance: f64,
    /// The real particles of other segments that this process's rows name,
    /// at the latest neighbour-list build: the halo a process holding its
    /// own particles alone would receive copies of.
    pub halo: u64,
    /// The largest such halo, over the run.
    pub largest_halo: u64,
    /// The passes' results this process received from the others.
    pub bytes_received: u64,
    /// The exchanges: one per density sweep and one per force pass (their
    /// results), one per neighbour-list build on global steps (its rows'
    /// lengths), and one per evaluation whose effects share the fields they
    /// advance.
    pub exchanges: u64,
    /// The seconds this process spent in them, waiting for the slowest
    /// segment included.
    pub exchange_seconds: f64,
}

impl DecompositionReport {
    /// The exchanges since `earlier` (the cut as it is now).
    pub fn since(&self, earlier: &Self) -> Self {
        Self {
            rebalances: self.rebalances - earlier.rebalances,
            bytes_received: self.bytes_received - earlier.bytes_received,
            exchanges: self.exchanges - earlier.exchanges,
            exchange_seconds: self.exchange_seconds - earlier.exchange_seconds,
            ..self.clone()
        }
    }
}

impl Decomposition {
    /// `n` particles of equal work among `ranks` processes.
    pub(super) fn new(n: usize, ranks: usize) -> Self {
        let segments = Segments::balanced(&vec![1; n], ranks);
        Self {
            segments,
            report: DecompositionReport {
                ranks,
                imbalance: 1.0,
                worst_imbalance: 1.0,
                ..DecompositionReport::default()
            },
        }
    }

    /// Sends each process's segment of every field of `fields` to every
    /// other (`Segments::share`), and books the exchange: the bytes
    /// received, and how long it took.
    pub(super) fn share(&mut self, ranks: &dyn Ranks, fields: &mut [&mut [u8]]) {
        let started = Instant::now();
        let received = self.segments.share(ranks, fields);
        self.book(started, received);
    }

    /// Sends each process's part of the active particles' values of
    /// `fields` to every other, as `share` does for every particle: each
    /// field the bytes of the first `n` particles' values, process k's part
    /// the range `cut.of(k)` of `actives`.
    pub(super) fn share_actives(
        &mut self,
        ranks: &dyn Ranks,
        (cut, actives): (&Segments, &[usize]),
        n: usize,
        fields: &mut [&mut [u8]],
    ) {
        let started = Instant::now();
        let mut packed: Vec<Vec<u8>> = fields
            .iter()
            .map(|field| {
                let size = field.len() / n;
                let value = |i: usize| &field[i * size..(i + 1) * size];
                actives.iter().flat_map(|&i| value(i)).copied().collect()
            })
            .collect();
        let mut views: Vec<&mut [u8]> = packed.iter_mut().map(Vec::as_mut_slice).collect();
        let received = cut.share(ranks, &mut views);
        for (field, packed) in fields.iter_mut().zip(&packed) {
            let size = field.len() / n;
            // a field of no bytes (an effect set without pair sums) has nothing to scatter
            for (value, &i) in packed.chunks_exact(size.max(1)).zip(actives) {
                field[i * size..(i + 1) * size].copy_from_slice(value);
            }
        }
        self.book(started, received);
    }

    /// Books an exchange begun at `started` that received `received` bytes.
    fn book(&mut self, started: Instant, received: usize) {
        let report = &mut self.report;
        report.bytes_received += received as u64;
        report.exchanges += 1;
        report.exchange_seconds += started.elapsed().as_secs_f64();
    }
}

impl<const D: usize, E: Effect> Solver<D, E> {
    /// Whether this evaluation's pair passes are shared among processes by
    /// segments: on one global step, with more than one process. Individual
    /// steps share each tick's active particles instead (`active_cut`).
    pub(super) fn shared(&self) -> bool {
        self.config.ranks.size() > 1 && self.bins.is_none()
    }

    /// On individual steps shared among processes: the active particles
    /// (`bins.actives`) cut into one range of them per process, balanced by
    /// their rows' lengths in the whole list, which every process holds.
    /// Each process evaluates its range in the pair passes and sends what
    /// they gave to every other.
    pub(super) fn active_cut(&self) -> Option<Segments> {
        let bins = self
            .bins
            .as_ref()
            .filter(|_| self.config.ranks.size() > 1)?;
        let list = self
            .neighbors
            .as_ref()
            .expect("built before the pair passes");
        let work: Vec<u64> = (bins.actives.iter())
            .map(|&i| list.candidates(i).len() as u64)
            .collect();
        Some(Segments::balanced(&work, self.config.ranks.size()))
    }

    /// The particles of the first `n` this process evaluates.
    pub(super) fn own(&self, n: usize) -> Range<usize> {
        if self.shared() {
            self.decomposition.segments.of(self.config.ranks.rank())
        } else {
            0..n
        }
    }

    /// Whether this process builds the neighbour-list rows of its own
    /// segment alone: where every evaluation is shared by segments (with
    /// global steps; individual steps cut the active particles of each tick,
    /// and every process holds the whole list, from the set-up's on).
    pub(super) fn rows_per_segment(&self) -> bool {
        self.shared() && self.config.time_step.mode == StepMode::Global
    }

    /// The neighbour-list rows this process builds, of `len` particles the
    /// first `n` of which are real: its own segment's if per segment (a
    /// segment cut anew by count if the real particles are not those it
    /// was cut for), else every particle's.
    pub(super) fn rows(&mut self, n: usize, len: usize) -> Range<usize> {
        if !self.rows_per_segment() {
            return 0..len;
        }
        if self.decomposition.segments.len() != n {
            self.decomposition.segments = Segments::balanced(&vec![1; n], self.config.ranks.size());
        }
        self.own(n)
    }

    /// After a neighbour-list build: the first `n` particles (the real
    /// ones) cut again by the pairs each now interacts with, where the cut
    /// in place is out of balance. Every process cuts alike, from the
    /// lengths of every row, which each process sends of its own. Returns
    /// whether it cut anew (the rows built are then another segment's).
    pub(super) fn balance(&mut self, n: usize) -> bool {
        if !self.shared() {
            return false;
        }
        let list = self.neighbors.as_ref().expect("just built");
        let (ranks, decomposition) = (&*self.config.ranks, &mut self.decomposition);
        let mut lengths = vec![0u32; n];
        // the real particles' rows (a whole list has the mirrors' too)
        let real = list.rows().start..list.rows().end.min(n);
        for (i, length) in real.clone().zip(&mut lengths[real]) {
            *length = list.candidates(i).len() as u32;
        }
        decomposition.share(ranks, &mut [bytes_of(&mut lengths, n)]);
        let work: Vec<u64> = lengths.into_iter().map(u64::from).collect();
        let mut imbalance = decomposition.segments.imbalance(&work);
        let cut = imbalance > REBALANCE;
        if cut {
            decomposition.segments = Segments::balanced(&work, ranks.size());
            decomposition.report.rebalances += 1;
            imbalance = decomposition.segments.imbalance(&work);
        }
        let report = &mut decomposition.report;
        report.imbalance = imbalance;
        report.worst_imbalance = report.worst_imbalance.max(imbalance);
        cut
    }

    /// Books the halo of the rows just built: the distinct real particles
    /// beyond this process's segment that they name.
    pub(super) fn measure_halo(&mut self, n: usize) {
        let list = self.neighbors.as_ref().expect("just built");
        let own = list.rows();
        let mut named = vec![false; n];
        for i in own.clone() {
            for j in list.candidates(i).iter().map(|&j| j as usize) {
                if j < n && !own.contains(&j) {
                    named[j] = true;
                }
            }
        }
        let report = &mut self.decomposition.report;
        report.halo = named.iter().filter(|&&named| named).count() as u64;
        report.largest_halo = report.largest_halo.max(report.halo);
    }

    /// The effects' pass before the density pass of the evaluation at `t`,
    /// shared among processes where the evaluation's passes are: each
    /// advances the particles it owns, then sends the fields the effects
    /// name (`Effect::shared_fields`) to every other. Returns whether the
    /// wall-clock limit passed in it, on this process.
    pub(super) fn effects_before_density(&mut self, t: f64) -> bool {
        let mut evaluation =
            evaluation_of(self.bins.as_ref(), t, self.rates_time).with_deadline(self.deadline());
        let n = self.particles.len();
        let shared = self.shared() && self.decomposition.segments.len() == n;
        if shared {
            let own = self.decomposition.segments.of(self.config.ranks.rank());
            evaluation = evaluation.shared_among(own, &*self.config.ranks);
        }
        self.effects.before_density(&evaluation, &self.particles);
        let past_deadline = evaluation.past_deadline();
        let mut fields = Vec::new();
        if shared {
            self.effects.shared_fields(&mut fields);
        }
        if !fields.is_empty() {
            self.decomposition.share(&*self.config.ranks, &mut fields);
        }
        past_deadline
    }

    /// Whether the wall-clock limit is `past` on any process (each reads
    /// its own clock), so that all stop together.
    pub(super) fn agreed(&self, past: bool) -> bool {
        if self.config.ranks.size() == 1 || self.config.time_step.max_wall_seconds.is_none() {
            return past;
        }
        let mut any = [past as u64];
        self.config.ranks.combine(&mut any, Reduce::Max);
        any[0] > 0
    }

    /// How the run's pair passes were shared among processes (none on one).
    pub fn decomposition(&self) -> Option<DecompositionReport> {
        (self.config.ranks.size() > 1).then(|| self.decomposition.report.clone())
    }
}

/// Which of the first `n` particles this process evaluates on individual
/// steps (`bins`): the active ones, or where they are shared among
/// processes (`active_cut`), its (`rank`'s) part of them.
pub(super) fn evaluated_here<'a>(
    bins: &'a TimeBins,
    n: usize,
    (active_cut, rank): (Option<&Segments>, usize),
) -> Cow<'a, [bool]> {
    let Some(cut) = active_cut else {
        return Cow::Borrowed(&bins.active);
    };
    let mut mine = vec![false; n];
    for &i in &bins.actives[cut.of(rank)] {
        mine[i] = true;
    }
    Cow::Owned(mine)
}
