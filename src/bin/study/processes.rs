//! The processes a `study run` is shared among: this one alone, or, in a
//! build with `--features mpi` started by `mpirun -np P`, the P processes
//! of the MPI job (`blastsph::ranks`).

use anyhow::{bail, Result};
use blastsph::ranks::Ranks;
use std::sync::Arc;
use std::time::Duration;

/// How long a process whose run failed waits for the first process to
/// report the failure and stop the job, before it stops on its own.
const REPORT_WAIT: Duration = Duration::from_secs(60);

/// The processes the launcher started this one among, as its environment
/// says (OpenMPI's, or the PMI variable of MPICH and Slurm).
fn launched_among() -> usize {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE"]
        .iter()
        .find_map(|name| std::env::var(name).ok()?.parse().ok())
        .unwrap_or(1)
}

/// Refuses a command that runs on one process only when a launcher
/// started several: each copy would write the same files.
pub fn refuse_many() -> Result<()> {
    let size = launched_among();
    if size > 1 {
        bail!(
            "started as {size} processes: under mpirun, only `study run` shares a run among processes; every other command runs on one"
        );
    }
    Ok(())
}

/// The processes of a run: the MPI job's in a build with MPI, else this
/// one, refusing a launch of several.
#[cfg(feature = "mpi")]
pub fn start() -> Result<Arc<dyn Ranks>> {
    let world = blastsph::ranks::mpi::World::init().map_err(anyhow::Error::msg)?;
    Ok(Arc::new(world))
}

/// The processes of a run: the MPI job's in a build with MPI, else this
/// one, refusing a launch of several.
#[cfg(not(feature = "mpi"))]
pub fn start() -> Result<Arc<dyn Ranks>> {
    if launched_among() > 1 {
        bail!(
            "started as {} processes, but this build has no MPI: build it with `cargo build --release --features mpi`",
            launched_among()
        );
    }
    Ok(Arc::new(blastsph::ranks::Alone))
}

/// How a shared run ends: as it is on one process; on several, the first
/// process reports a failure (every process meets the same one: they
/// compute the same numbers) and stops every other, which waits for that.
pub fn end(result: Result<()>, ranks: &dyn Ranks) -> Result<()> {
    match result {
        Err(error) if ranks.size() > 1 => {
            if ranks.rank() == 0 {
                eprintln!("error: {error:#}");
                ranks.abort(1);
            }
            std::thread::sleep(REPORT_WAIT);
            std::process::exit(1)
        }
        result => result,
    }
}
