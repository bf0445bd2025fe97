//! The processes one run is shared among (MPI ranks): which particles each
//! evaluates in the pair passes, and how each pass's results reach the
//! others.
//!
//! Every process holds every particle (replicated data). The particles are
//! cut, in their order (the initial arrangement's Morton order, which the
//! particles leave as they move), into one contiguous segment per process,
//! balanced by the pairs each particle interacts with. A process
//! evaluates the density and force passes of its own segment only, then
//! sends that segment's results to every other; on individual time steps,
//! each tick's active particles are cut so, by their rows' lengths.
//! Everything else of a step (the neighbour list, the
//! leapfrog, the EOS, the effects' own passes, the time step, the totals
//! and the fault checks) is computed by every process from the same
//! numbers, in the same order, so that it gives the same bits on each: the
//! run's results do not depend on the number of processes.
//!
//! What this costs, and what it does not scale to: each process holds the
//! whole run, and receives every other process's results at each pass; the
//! replicated parts of a step are not shared.

use std::fmt::Debug;
use std::ops::Range;

#[cfg(feature = "mpi")]
pub mod mpi;

/// The processes of one run, and the collective operations between them.
/// Every process calls each operation, in the same order.
pub trait Ranks: Send + Sync + Debug {
    /// This process's number, 0 to `size() − 1`.
    fn rank(&self) -> usize;

    /// The number of processes.
    fn size(&self) -> usize;

    /// Sends each process's segment of `bytes` (process k's is
    /// `cuts[k]..cuts[k + 1]`) to every other, so that afterwards every
    /// process holds the same bytes.
    fn share_bytes(&self, bytes: &mut [u8], cuts: &[usize]);

    /// Every process's `values` combined element by element with `reduce`:
    /// integers, so that the result does not depend on the order.
    fn combine(&self, values: &mut [u64], reduce: Reduce);

    /// Stops every process of the run with exit code `code`, from any one
    /// of them.
    fn abort(&self, code: i32) -> ! {
        std::process::exit(code)
    }
}

/// How `Ranks::combine` combines the processes' values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    /// The sum.
    Sum,
    /// The least value.
    Min,
    /// The greatest value.
    Max,
}

/// A run on one process: nothing is sent.
#[derive(Clone, Copy, Debug, Default)]
pub struct Alone;

impl Ranks for Alone {
    fn rank(&self) -> usize {
        0
    }

    fn size(&self) -> usize {
        1
    }

    fn share_bytes(&self, _bytes: &mut [u8], _cuts: &[usize]) {}

    fn combine(&self, _values: &mut [u64], _reduce: Reduce) {}
}

/// The processes' segments of the particles: process k evaluates
/// `cuts[k]..cuts[k + 1]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segments {
    cuts: Vec<usize>,
}

/// A particle's work as the cut counts it: at least 1, so that particles
/// without pairs are shared out too.
fn weight(work: u64) -> u64 {
    work.max(1)
}

impl Segments {
    /// `n` particles cut into `parts` contiguous segments of about equal
    /// work (`work[i]` for particle i, `weight`).
    pub fn balanced(work: &[u64], parts: usize) -> Self {
        let total: u64 = work.iter().map(|&w| weight(w)).sum();
        let mut cuts = vec![0; parts + 1];
        let (mut done, mut part) = (0u64, 1);
        for (i, &w) in work.iter().enumerate() {
            // particle i closes each segment whose share it reaches
            done += weight(w);
            while part < parts && done * parts as u64 >= total * part as u64 {
                cuts[part] = i + 1;
                part += 1;
            }
        }
        for cut in &mut cuts[part..] {
            *cut = work.len();
        }
        Self { cuts }
    }

    /// Process `rank`'s particles.
    pub fn of(&self, rank: usize) -> Range<usize> {
        self.cuts[rank]..self.cuts[rank + 1]
    }

    /// The segments' ends, in particles: 0, then each segment's end.
    pub fn cuts(&self) -> &[usize] {
        &self.cuts
    }

    /// The particles covered, all segments together.
    pub fn len(&self) -> usize {
        *self.cuts.last().expect("at least one segment")
    }

    /// Whether no particle is covered.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The largest segment's work over the mean segment's (1: balanced).
    pub fn imbalance(&self, work: &[u64]) -> f64 {
        let parts = self.cuts.len() - 1;
        let of = |k: usize| -> u64 { work[self.of(k)].iter().map(|&w| weight(w)).sum() };
        let loads: Vec<u64> = (0..parts).map(of).collect();
        let total: u64 = loads.iter().sum();
        let largest = loads.iter().copied().max().unwrap_or(0);
        if total == 0 {
            1.0
        } else {
            largest as f64 * parts as f64 / total as f64
        }
    }

    /// Sends each process's segment of every field of `fields` to every
    /// other, in one exchange. A field holds one value per particle, as
    /// bytes (`bytes_of`). Each process's part of the exchange holds its
    /// segment of each field in turn. Returns the bytes this process
    /// received.
    pub fn share(&self, ranks: &dyn Ranks, fields: &mut [&mut [u8]]) -> usize {
        let n = self.len();
        if ranks.size() == 1 || n == 0 {
            return 0;
        }
        let sizes: Vec<usize> = fields.iter().map(|field| field.len() / n).collect();
        let record: usize = sizes.iter().sum();
        let mut packed = vec![0; n * record];
        // process k's segment of each field, in turn, from k's part's start
        let parts = |k: usize| {
            let segment = self.of(k);
            let mut at = segment.start * record;
            sizes.iter().map(move |&size| {
                let part = (at, segment.start * size..segment.end * size);
                at += segment.len() * size;
                part
            })
        };
        let me = ranks.rank();
        for (field, (at, range)) in fields.iter().zip(parts(me)) {
            packed[at..at + range.len()].copy_from_slice(&field[range]);
        }
        let cuts: Vec<usize> = self.cuts.iter().map(|&cut| cut * record).collect();
        ranks.share_bytes(&mut packed, &cuts);
        for k in (0..ranks.size()).filter(|&k| k != me) {
            for (field, (at, range)) in fields.iter_mut().zip(parts(k)) {
                let length = range.len();
                field[range].copy_from_slice(&packed[at..at + length]);
            }
        }
        (n - self.of(me).len()) * record
    }
}

/// The first `n` values of `values` as bytes, a field for `Segments::share`.
pub fn bytes_of<T: bytemuck::Pod>(values: &mut [T], n: usize) -> &mut [u8] {
    bytemuck::cast_slice_mut(&mut values[..n])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_balance_the_work_and_cover_every_particle_once() {
        // the work of a blast: a few particles at the shock with many pairs
        let work: Vec<u64> = (0..1000)
            .map(|i| if i % 97 == 0 { 400 } else { 20 })
            .collect();
        for parts in 1..=5 {
            let segments = Segments::balanced(&work, parts);
            assert_eq!(segments.cuts()[0], 0);
            assert_eq!(segments.len(), work.len());
            assert!(segments.cuts().windows(2).all(|w| w[0] <= w[1]));
            // no segment exceeds its share by more than one particle's work
            let total: u64 = work.iter().sum();
            for k in 0..parts {
                let load: u64 = work[segments.of(k)].iter().sum();
                assert!(
                    load <= total / parts as u64 + 400,
                    "{parts} parts, segment {k}: {load}"
                );
            }
            let bound = 1.0 + 400.0 * parts as f64 / total as f64;
            assert!(segments.imbalance(&work) <= bound, "{parts} parts");
        }
    }

    #[test]
    fn more_segments_than_particles_leave_some_empty() {
        let segments = Segments::balanced(&[5, 5], 4);
        assert_eq!(segments.len(), 2);
        let sizes: Vec<usize> = (0..4).map(|k| segments.of(k).len()).collect();
        assert_eq!(sizes.iter().sum::<usize>(), 2);
        assert!(Segments::balanced(&[], 3).is_empty());
    }
}
