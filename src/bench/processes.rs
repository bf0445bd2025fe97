//! One scene's `study bench` under `mpirun -np P` at several process
//! counts, one thread each (a build with MPI), and the model of a step on
//! many processes that those measurements give.

use super::{process_error, BenchError};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::process::Command;

/// The interconnect the model assumes between nodes: 100 Gb/s InfiniBand
/// EDR, 12.5 GB/s a link.
pub const NETWORK_BYTES_PER_SECOND: f64 = 12.5e9;
/// The latency of one message over it, about 1 µs (EDR's MPI ping-pong).
pub const NETWORK_LATENCY: f64 = 1e-6;
/// The process counts the model is read at: 1, 2, 4, … 1024.
pub const MODEL_PROCESSES: [usize; 11] = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024];
/// The messages of one exchange in the halo form: one to each of the 26
/// neighbours of a process's cube.
const HALO_MESSAGES: f64 = 26.0;

/// What one process count measured: the first process's bench.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProcessesRun {
    pub processes: usize,
    pub particles: usize,
    pub seconds_per_step: f64,
    /// The share of the stepping spent in the exchanges, waiting included.
    pub exchange_share: f64,
    /// Exchanges per step.
    pub exchanges_per_step: f64,
    /// Bytes received per step.
    pub received_per_step: f64,
    /// The real particles of other segments that its rows name.
    pub halo: u64,
    pub imbalance: f64,
}

impl ProcessesRun {
    /// Reads a bench's printed step rate.
    fn of(processes: usize, rate: &serde_json::Value) -> Result<Self, String> {
        let number = |value: &serde_json::Value, key: &str| {
            value[key]
                .as_f64()
                .ok_or_else(|| format!("the bench on {processes} printed no `{key}`"))
        };
        let steps = number(rate, "steps")?.max(1.0);
        let seconds = number(rate, "seconds")?;
        let cut = &rate["decomposition"];
        let (exchange_seconds, exchanges, received, halo, imbalance) = if cut.is_null() {
            (0.0, 0.0, 0.0, 0.0, 1.0)
        } else {
            (
                number(cut, "exchange_seconds")?,
                number(cut, "exchanges")?,
                number(cut, "bytes_received")?,
                number(cut, "halo")?,
                number(cut, "imbalance")?,
            )
        };
        Ok(Self {
            processes,
            particles: number(rate, "particles")? as usize,
            seconds_per_step: seconds / steps,
            exchange_share: exchange_seconds / seconds.max(f64::MIN_POSITIVE),
            exchanges_per_step: exchanges / steps,
            received_per_step: received / steps,
            halo: halo as u64,
            imbalance,
        })
    }
}

/// `study bench SCENE bench_args` of `exe` under `mpirun --oversubscribe
/// -np P` for each P of `counts`, one thread per process.
pub fn over_processes(
    exe: &Path,
    scene: &Path,
    bench_args: &[String],
    counts: &[usize],
) -> Result<Vec<ProcessesRun>, BenchError> {
    let mut runs = Vec::new();
    for &processes in counts {
        let fail =
            |reason: String| process_error(scene, format!("on {processes} processes: {reason}"));
        let output = Command::new("mpirun")
            .args(["--oversubscribe", "-np", &processes.to_string()])
            .arg(exe)
            .arg("bench")
            .arg(scene)
            .args(bench_args)
            .args(["--threads", "1"])
            .output()
            .map_err(|e| {
                fail(format!(
                    "`mpirun` could not be started (is OpenMPI installed?): {e}"
                ))
            })?;
        if !output.status.success() {
            let stderr = String::from_utf8_lossy(&output.stderr);
            return Err(fail(format!("{}: {}", output.status, stderr.trim())));
        }
        let rate: serde_json::Value = serde_json::from_slice(&output.stdout)
            .map_err(|e| fail(format!("its output is not JSON: {e}")))?;
        runs.push(ProcessesRun::of(processes, &rate).map_err(fail)?);
    }
    Ok(runs)
}

/// A step of a 3D run on P processes, fitted to the runs on one and two
/// processes of one machine: T(P) = T_pairs / P + T_replicated + T_exchange.
/// T_pairs is the pair passes' work, which the processes share;
/// T_replicated the work each process does for every particle (the list's
/// grid, the leapfrog: the form as it is holds every particle on every
/// process); T_exchange the results each receives of the others' segments,
/// over the assumed interconnect, and a latency per level of each
/// all-gather's tree. The halo form shares all the work, T(1) / P, and
/// receives the halo's results in 26 messages an exchange, with one
/// reduction (the time step) a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalingModel {
    /// The particles measured.
    pub particles: f64,
    /// The pair passes' seconds per step on one process.
    pub pairs_seconds: f64,
    /// The seconds per step every process spends on every particle.
    pub replicated_seconds: f64,
    /// The bytes received per step per particle of other segments.
    pub bytes_per_particle: f64,
    /// Exchanges per step.
    pub exchanges_per_step: f64,
    /// The layers of particles beyond a cut face that a segment's rows
    /// name (the halo of a half over its two faces of N^(2/3) particles).
    pub halo_layers: f64,
}

/// The form of a run shared among processes the model is read for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Form {
    /// As the code runs now: every process holds every particle and
    /// receives every result.
    Replicated,
    /// Each process holds its own particles (a cube of them) and receives
    /// its halo only; the time step's reduction costs a latency per tree
    /// level.
    Halo,
}

impl ScalingModel {
    /// The model of the runs on one and two processes, if both are there.
    pub fn of(runs: &[ProcessesRun]) -> Option<Self> {
        let one = runs.iter().find(|run| run.processes == 1)?;
        let two = runs.iter().find(|run| run.processes == 2)?;
        let (t1, t2) = (one.seconds_per_step, two.seconds_per_step);
        let exchange = two.exchange_share * t2;
        // T(2) − T_exchange = T_pairs / 2 + T_replicated, T(1) = T_pairs + T_replicated
        let replicated_seconds = (2.0 * (t2 - exchange) - t1).clamp(0.0, t1);
        let particles = one.particles as f64;
        Some(Self {
            particles,
            pairs_seconds: t1 - replicated_seconds,
            replicated_seconds,
            bytes_per_particle: two.received_per_step / (0.5 * particles),
            exchanges_per_step: two.exchanges_per_step,
            halo_layers: two.halo as f64 / (2.0 * particles.powf(2.0 / 3.0)),
        })
    }

    /// The seconds of a step of `particles` on `processes` in `form`.
    pub fn step_seconds(&self, form: Form, particles: f64, processes: usize) -> f64 {
        let p = processes as f64;
        let per_particle = (self.pairs_seconds + self.replicated_seconds) / self.particles;
        let pairs = self.pairs_seconds / self.particles * particles;
        if processes == 1 {
            return per_particle * particles;
        }
        let levels = p.log2().ceil();
        match form {
            Form::Replicated => {
                let replicated = self.replicated_seconds / self.particles * particles;
                let received = self.bytes_per_particle * particles * (p - 1.0) / p;
                pairs / p
                    + replicated
                    + received / NETWORK_BYTES_PER_SECOND
                    + self.exchanges_per_step * levels * NETWORK_LATENCY
            }
            Form::Halo => {
                let own = particles / p;
                // a cube's six faces, `halo_layers` deep
                let halo = 6.0 * self.halo_layers * own.powf(2.0 / 3.0);
                let received = self.bytes_per_particle * halo / NETWORK_BYTES_PER_SECOND;
                let messages = self.exchanges_per_step * HALO_MESSAGES * NETWORK_LATENCY;
                per_particle * own + received + messages + levels * NETWORK_LATENCY
            }
        }
    }

    /// T(1) / (P T(P)) for the measured particles shared among P.
    pub fn strong_efficiency(&self, form: Form, processes: usize) -> f64 {
        let one = self.step_seconds(form, self.particles, 1);
        one / (processes as f64 * self.step_seconds(form, self.particles, processes))
    }

    /// T(1) / T(P) for the measured particles on each of P processes.
    pub fn weak_efficiency(&self, form: Form, processes: usize) -> f64 {
        let one = self.step_seconds(form, self.particles, 1);
        one / self.step_seconds(form, self.particles * processes as f64, processes)
    }

    /// The fewest processes of `MODEL_PROCESSES` at which `efficiency`
    /// falls below one half, if any does.
    pub fn half_efficiency_at(&self, efficiency: impl Fn(usize) -> f64) -> Option<usize> {
        MODEL_PROCESSES.into_iter().find(|&p| efficiency(p) < 0.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(processes: usize, seconds_per_step: f64, exchange_share: f64) -> ProcessesRun {
        ProcessesRun {
            processes,
            particles: 1_000_000,
            seconds_per_step,
            exchange_share,
            exchanges_per_step: 3.0,
            received_per_step: 136e6,
            halo: 40_000,
            imbalance: 1.0,
        }
    }

    #[test]
    fn the_model_splits_a_step_into_shared_replicated_and_exchanged_work() {
        // 2 s on one; on two, 0.2 s of exchange and 1.1 s of the rest:
        // 1.1 = T_pairs / 2 + T_rep and 2 = T_pairs + T_rep give T_rep = 0.2
        let model = ScalingModel::of(&[run(1, 2.0, 0.0), run(2, 1.3, 0.2 / 1.3)]).unwrap();
        assert!((model.replicated_seconds - 0.2).abs() < 1e-12, "{model:?}");
        assert!((model.pairs_seconds - 1.8).abs() < 1e-12);
        assert!((model.bytes_per_particle - 272.0).abs() < 1e-9);
        assert!((model.halo_layers - 2.0).abs() < 1e-9);
        for form in [Form::Replicated, Form::Halo] {
            assert_eq!(model.strong_efficiency(form, 1), 1.0);
            // efficiency falls with the processes, the replicated form's soonest
            let strong: Vec<f64> = MODEL_PROCESSES
                .iter()
                .map(|&p| model.strong_efficiency(form, p))
                .collect();
            assert!(
                strong.windows(2).all(|w| w[1] < w[0]),
                "{form:?}: {strong:?}"
            );
        }
        let replicated = model.half_efficiency_at(|p| model.strong_efficiency(Form::Replicated, p));
        let halo = model.half_efficiency_at(|p| model.strong_efficiency(Form::Halo, p));
        // 1.8 + 0.2 P + 0.0218 (P − 1) > 4: below one half past P = 10
        assert_eq!(replicated, Some(16));
        assert!(halo.is_none_or(|p| p > 16), "{halo:?}");
        // one process's weak scaling is its own run
        assert_eq!(model.weak_efficiency(Form::Halo, 1), 1.0);
        assert!(ScalingModel::of(&[run(2, 1.3, 0.1)]).is_none());
    }
}
