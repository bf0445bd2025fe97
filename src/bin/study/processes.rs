//! The processes a `study run` is shared among: this one alone, or, in a
//! build with `--features mpi` started by `mpirun -np P`, the P processes
//! of the MPI job (`blastsph::ranks`).

use anyhow::{bail, Result};
use blastsph::ranks::Ranks;
use std::sync::Arc;
use std::time::Duration;

/// How long a process whose run failed waits for the first process to
/// report the failure and stop the job, before it reports its own.
const REPORT_WAIT: Duration = Duration::from_secs(10);

/// The first of the launcher's variables `names` that holds a number.
fn launcher_says(names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|name| std::env::var(name).ok()?.parse().ok())
}

/// The processes the launcher started this one among, as its environment
/// says (OpenMPI's, PMIx's or the PMI variable of MPICH and Slurm).
fn launched_among() -> usize {
    launcher_says(&["OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"]).unwrap_or(1)
}

/// This process's place among them (0 when alone).
pub fn launched_as() -> usize {
    launcher_says(&["OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"]).unwrap_or(0)
}

/// Refuses a command that runs on one process only when a launcher
/// started several: each copy would write the same files.
pub fn refuse_many() -> Result<()> {
    let size = launched_among();
    if size > 1 {
        bail!(
            "started as {size} processes: under mpirun, only `study run`, `study bench` and `study sweep` with --case or --shard share their runs among processes; every other command runs on one"
        );
    }
    Ok(())
}

/// The processes of a run: the MPI job's in a build with MPI, else this
/// one, refusing a launch of several.
pub fn start() -> Result<Arc<dyn Ranks>> {
    #[cfg(feature = "mpi")]
    {
        let world = blastsph::ranks::mpi::World::init().map_err(anyhow::Error::msg)?;
        Ok(Arc::new(world))
    }
    #[cfg(not(feature = "mpi"))]
    {
        let size = launched_among();
        if size > 1 {
            bail!(
                "started as {size} processes, but this build has no MPI: build it with `cargo build --release --features mpi`"
            );
        }
        Ok(Arc::new(blastsph::ranks::Alone))
    }
}

/// How a shared run ends: as it is on one process; on several, the first
/// process reports a failure and stops every other. A failure the others
/// meet too (they compute the same numbers: a bad scene, a breakdown) is
/// reported once, by the first; one that the first does not meet (a
/// missing file on one node) is reported by its process, after it has
/// waited for the first in vain.
pub fn end(result: Result<()>, ranks: &dyn Ranks) -> Result<()> {
    match result {
        Err(error) if ranks.size() > 1 => {
            if ranks.rank() > 0 {
                std::thread::sleep(REPORT_WAIT);
                eprint!("process {} of {}: ", ranks.rank(), ranks.size());
            }
            eprintln!("error: {error:#}");
            ranks.abort(1)
        }
        result => result,
    }
}
