//! The processes of an MPI job (`mpirun -np P study run …`), over the
//! system's MPI library (rsmpi).

use super::{Ranks, Reduce};
use mpi::collective::SystemOperation;
use mpi::datatype::PartitionMut;
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use mpi::Threading;
use std::fmt;

/// The world of an MPI job. It is made once, on the main thread; the
/// solver's collectives are called from one thread at a time (the thread
/// that steps the run), which MPI's serialized threading level allows.
pub struct World {
    world: SimpleCommunicator,
    // finalises MPI when the world is dropped
    _universe: Universe,
}

// SAFETY: MPI was initialised at the serialized level (checked in
// `World::init`): any thread may call it, one at a time. The run calls
// every collective from the one thread that steps it.
unsafe impl Send for World {}
unsafe impl Sync for World {}

impl fmt::Debug for World {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "MPI rank {} of {}", self.world.rank(), self.world.size())
    }
}

impl World {
    /// Initialises MPI, or says why it cannot be.
    pub fn init() -> Result<Self, String> {
        let (universe, threading) = mpi::initialize_with_threading(Threading::Serialized)
            .ok_or_else(|| "MPI was initialised already".to_string())?;
        if threading < Threading::Serialized {
            return Err(format!(
                "the MPI library offers the threading level {threading:?}, and a run needs Serialized"
            ));
        }
        // a process that panics stops the job, rather than leave the
        // others waiting for it in an exchange
        let report = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |panic| {
            report(panic);
            SimpleCommunicator::world().abort(101);
        }));
        Ok(Self {
            world: universe.world(),
            _universe: universe,
        })
    }
}

impl Ranks for World {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn size(&self) -> usize {
        self.world.size() as usize
    }

    fn share_bytes(&self, bytes: &mut [u8], cuts: &[usize]) {
        let count = |bytes: usize| i32::try_from(bytes).ok();
        let counts: Option<Vec<i32>> = cuts.windows(2).map(|cut| count(cut[1] - cut[0])).collect();
        let displacements: Option<Vec<i32>> =
            cuts[..self.size()].iter().map(|&cut| count(cut)).collect();
        if let (Some(counts), Some(displacements), Some(_)) =
            (counts, displacements, count(bytes.len()))
        {
            let own = bytes[cuts[self.rank()]..cuts[self.rank() + 1]].to_vec();
            let mut all = PartitionMut::new(bytes, counts, &displacements[..]);
            self.world.all_gather_varcount_into(&own[..], &mut all);
            return;
        }
        // MPI counts bytes, and places them, in an i32: past that, each
        // round sends at most `round` bytes of each segment, the rounds
        // together all
        let round = i32::MAX as usize / self.size();
        let lengths: Vec<usize> = cuts.windows(2).map(|cut| cut[1] - cut[0]).collect();
        let longest = lengths.iter().copied().max().unwrap_or(0);
        for start in (0..longest).step_by(round) {
            let part = |k: usize| start.min(lengths[k])..(start + round).min(lengths[k]);
            let counts: Vec<i32> = (0..self.size()).map(|k| part(k).len() as i32).collect();
            let displacements: Vec<i32> = counts
                .iter()
                .scan(0, |at, &count| Some(std::mem::replace(at, *at + count)))
                .collect();
            let total = counts.iter().map(|&count| count as usize).sum();
            let own = part(self.rank());
            let sent = &bytes[cuts[self.rank()]..][own];
            let mut received = vec![0; total];
            let mut all = PartitionMut::new(&mut received[..], &counts[..], &displacements[..]);
            self.world.all_gather_varcount_into(sent, &mut all);
            for k in 0..self.size() {
                let part = part(k);
                let from = displacements[k] as usize;
                bytes[cuts[k]..][part.clone()].copy_from_slice(&received[from..from + part.len()]);
            }
        }
    }

    fn combine(&self, values: &mut [u64], reduce: Reduce) {
        let operation = match reduce {
            Reduce::Sum => SystemOperation::sum(),
            Reduce::Min => SystemOperation::min(),
            Reduce::Max => SystemOperation::max(),
        };
        let own = values.to_vec();
        self.world.all_reduce_into(&own[..], values, operation);
    }

    fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }
}
