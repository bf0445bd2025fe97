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
        let count = |k: usize| i32::try_from(cuts[k + 1] - cuts[k]).expect("a segment under 2 GiB");
        let counts: Vec<i32> = (0..self.size()).map(count).collect();
        let displacements: Vec<i32> = cuts[..self.size()]
            .iter()
            .map(|&cut| i32::try_from(cut).expect("a pass's results under 2 GiB"))
            .collect();
        let own = bytes[cuts[self.rank()]..cuts[self.rank() + 1]].to_vec();
        let mut all = PartitionMut::new(bytes, counts, &displacements[..]);
        self.world.all_gather_varcount_into(&own[..], &mut all);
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
