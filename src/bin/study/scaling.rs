//! `study bench --ranks 1,2,4`: the bench of one scene under `mpirun` at
//! each process count (one thread each), side by side: the time per step,
//! the speed-up, the exchanges' share and bytes, the halo and the
//! imbalance each count measured, then the model of many processes they
//! give (`blastsph::bench::processes`), as the report shows them.

use anyhow::{bail, Context, Result};
use blastsph::bench::processes::over_processes;
use blastsph::report::performance::processes_section;
use std::path::Path;

/// Runs `study bench SCENE bench_args` under `mpirun -np P` for each P of
/// `counts`, one thread per process, and prints what each measured.
pub fn bench_over(counts: &[usize], scene: &Path, bench_args: &[String]) -> Result<()> {
    if !cfg!(feature = "mpi") {
        bail!("--ranks: launches this binary under mpirun, which needs the build with `--features mpi`");
    }
    if let Some(zero) = counts.iter().find(|&&count| count == 0) {
        bail!("--ranks: `{zero}` processes: give counts of at least 1, e.g. 1,2,4");
    }
    let exe = std::env::current_exe().context("--ranks: this binary's path")?;
    let listed: Vec<String> = counts.iter().map(|count| count.to_string()).collect();
    eprintln!("bench on {} process(es) in turn…", listed.join(", "));
    let runs = over_processes(&exe, scene, bench_args, counts).context("--ranks")?;
    let mut page = String::new();
    processes_section(&mut page, &runs);
    print!("{page}");
    Ok(())
}
