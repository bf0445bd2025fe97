//! `study bench --ranks 1,2,4`: the bench of one scene under `mpirun` at
//! each process count (one thread each), side by side: the time per step,
//! the speed-up, the exchanges' share and bytes, the halo and the
//! imbalance each count measured.

use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::process::Command;

/// What one process count measured: the first process's bench.
struct Measured {
    processes: usize,
    seconds_per_step: f64,
    exchange_share: f64,
    received_per_step: f64,
    halo: u64,
    imbalance: f64,
}

impl Measured {
    /// Reads a bench's printed step rate.
    fn of(processes: usize, rate: &Value) -> Result<Self> {
        let number = |value: &Value, key: &str| {
            value[key]
                .as_f64()
                .with_context(|| format!("the bench on {processes} printed no `{key}`"))
        };
        let steps = number(rate, "steps")?.max(1.0);
        let seconds = number(rate, "seconds")?;
        let cut = &rate["decomposition"];
        let (exchange_seconds, received, halo, imbalance) = if cut.is_null() {
            (0.0, 0.0, 0, 1.0)
        } else {
            (
                number(cut, "exchange_seconds")?,
                number(cut, "bytes_received")?,
                number(cut, "halo")? as u64,
                number(cut, "imbalance")?,
            )
        };
        Ok(Self {
            processes,
            seconds_per_step: seconds / steps,
            exchange_share: exchange_seconds / seconds.max(f64::MIN_POSITIVE),
            received_per_step: received / steps,
            halo,
            imbalance,
        })
    }
}

/// Runs `study bench` with `bench_args` under `mpirun -np P` for each P
/// of `counts`, one thread per process, and prints what each measured.
pub fn bench_over(counts: &[usize], bench_args: &[String]) -> Result<()> {
    if !cfg!(feature = "mpi") {
        bail!("--ranks: launches this binary under mpirun, which needs the build with `--features mpi`");
    }
    if let Some(zero) = counts.iter().find(|&&count| count == 0) {
        bail!("--ranks: `{zero}` processes: give counts of at least 1, e.g. 1,2,4");
    }
    let exe = std::env::current_exe().context("--ranks: this binary's path")?;
    let mut measured = Vec::new();
    for &processes in counts {
        eprintln!("bench on {processes} process(es)…");
        let output = Command::new("mpirun")
            .args(["--oversubscribe", "-np", &processes.to_string()])
            .arg(&exe)
            .arg("bench")
            .args(bench_args)
            .args(["--threads", "1"])
            .output()
            .context("--ranks: `mpirun` could not be started (is OpenMPI installed?)")?;
        if !output.status.success() {
            bail!(
                "--ranks: the bench on {processes} processes failed ({}):\n{}",
                output.status,
                String::from_utf8_lossy(&output.stderr).trim()
            );
        }
        let rate: Value = serde_json::from_slice(&output.stdout)
            .with_context(|| format!("--ranks: the bench on {processes} printed no step rate"))?;
        measured.push(Measured::of(processes, &rate)?);
    }
    println!("{}", table(&measured));
    Ok(())
}

/// The measurements as a Markdown table, the speed-up against the first.
fn table(measured: &[Measured]) -> String {
    let base = measured.first().map_or(f64::NAN, |m| m.seconds_per_step);
    let mut table = String::from(
        "| processes | s per step | speed-up | exchanges | received per step | halo | imbalance |\n|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for m in measured {
        table += &format!(
            "| {} | {:.4} | {:.2} | {:.1} % | {:.1} MB | {} | {:.4} |\n",
            m.processes,
            m.seconds_per_step,
            base / m.seconds_per_step,
            100.0 * m.exchange_share,
            m.received_per_step / 1e6,
            m.halo,
            m.imbalance,
        );
    }
    table
}
