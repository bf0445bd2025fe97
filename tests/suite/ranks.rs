//! A run shared among processes (`blastsph::ranks`) gives the bits of the
//! run on one, for any number of them. Here the processes are threads of
//! this test, each with its own solver, exchanging through shared memory
//! what MPI exchanges between processes (tests/mpi.rs runs the same under
//! mpirun).

use crate::common::scene;
use blastsph::output;
use blastsph::ranks::{Ranks, Reduce};
use blastsph::scene::Scene;
use blastsph::simulation;
use blastsph::solver::{DecompositionReport, StepMode};
use std::collections::BTreeMap;
use std::sync::{Arc, Barrier, Mutex};

/// What the threads of one run exchange through.
#[derive(Debug)]
struct Exchange {
    size: usize,
    barrier: Barrier,
    bytes: Mutex<Vec<u8>>,
    values: Mutex<Vec<u64>>,
}

/// One thread's place among the run's.
#[derive(Debug)]
struct ThreadRank {
    rank: usize,
    exchange: Arc<Exchange>,
}

impl Ranks for ThreadRank {
    fn rank(&self) -> usize {
        self.rank
    }

    fn size(&self) -> usize {
        self.exchange.size
    }

    fn share_bytes(&self, bytes: &mut [u8], cuts: &[usize]) {
        let exchange = &*self.exchange;
        let own = cuts[self.rank]..cuts[self.rank + 1];
        exchange.barrier.wait();
        if self.rank == 0 {
            *exchange.bytes.lock().unwrap() = vec![0; bytes.len()];
        }
        exchange.barrier.wait();
        exchange.bytes.lock().unwrap()[own.clone()].copy_from_slice(&bytes[own]);
        exchange.barrier.wait();
        bytes.copy_from_slice(&exchange.bytes.lock().unwrap());
        exchange.barrier.wait();
    }

    fn combine(&self, values: &mut [u64], reduce: Reduce) {
        let exchange = &*self.exchange;
        exchange.barrier.wait();
        if self.rank == 0 {
            *exchange.values.lock().unwrap() = values.to_vec();
        }
        exchange.barrier.wait();
        if self.rank > 0 {
            let mut all = exchange.values.lock().unwrap();
            for (all, &value) in all.iter_mut().zip(values.iter()) {
                *all = match reduce {
                    Reduce::Sum => *all + value,
                    Reduce::Min => (*all).min(value),
                    Reduce::Max => (*all).max(value),
                };
            }
        }
        exchange.barrier.wait();
        values.copy_from_slice(&exchange.values.lock().unwrap());
        exchange.barrier.wait();
    }
}

/// What one process of a shared run ends with.
struct SharedRun {
    /// The final snapshot, as CSV.
    csv: Vec<u8>,
    energy_error: f64,
    steps: u64,
    /// How often each effect's code ran (summed over the processes).
    counters: BTreeMap<String, u64>,
    cut: DecompositionReport,
}

/// `scene` shared among `size` threads, one each, as every thread ended it.
fn shared_run(scene: &Scene, size: usize) -> Vec<SharedRun> {
    let exchange = Arc::new(Exchange {
        size,
        barrier: Barrier::new(size),
        bytes: Mutex::new(Vec::new()),
        values: Mutex::new(Vec::new()),
    });
    std::thread::scope(|threads| {
        let runs: Vec<_> = (0..size)
            .map(|rank| {
                let ranks: Arc<dyn Ranks> = Arc::new(ThreadRank {
                    rank,
                    exchange: Arc::clone(&exchange),
                });
                threads.spawn(move || {
                    let outcome = simulation::with_threads(Some(1), || {
                        simulation::run_shared(scene, ranks, &mut |_, _| {})
                    })
                    .expect("a pool of one thread")
                    .expect("the scene runs");
                    let decomposition = outcome.summary.decomposition.clone();
                    let decomposition = decomposition.expect("a shared run reports its cut");
                    assert_eq!(decomposition.ranks, size);
                    assert!(decomposition.imbalance <= 1.05, "{decomposition:?}");
                    let last = outcome.snapshots.last().expect("the end time");
                    let csv = output::snapshot_csv(last).expect("a snapshot writes");
                    SharedRun {
                        csv,
                        energy_error: outcome.summary.energy_error,
                        steps: outcome.summary.steps,
                        counters: outcome.summary.effects,
                        cut: decomposition,
                    }
                })
            })
            .collect();
        runs.into_iter().map(|run| run.join().unwrap()).collect()
    })
}

/// `scene` on one process, then shared among 2, 3 and 4: every process of
/// every run ends with the same bits.
fn same_bits_on_any_count(scene: &Scene) {
    let alone = simulation::with_threads(Some(2), || simulation::run(scene, &mut |_, _| {}))
        .unwrap()
        .expect("the scene runs");
    let expected = output::snapshot_csv(alone.snapshots.last().unwrap()).unwrap();
    for size in 2..=4 {
        for (rank, run) in shared_run(scene, size).into_iter().enumerate() {
            assert!(
                run.csv == expected,
                "{}: rank {rank} of {size} ends with other numbers than one process",
                scene.name
            );
            assert_eq!(run.energy_error, alone.summary.energy_error);
            assert_eq!(run.counters, alone.summary.effects, "rank {rank} of {size}");
        }
    }
}

#[test]
fn a_2d_blast_gives_the_same_bits_on_any_number_of_processes() {
    same_bits_on_any_count(&scene("sedov.toml", 2000));
}

#[test]
fn a_walled_tube_gives_the_same_bits_on_any_number_of_processes() {
    same_bits_on_any_count(&scene("sod.toml", 400));
}

#[test]
fn a_slab_with_kinetics_gives_the_same_bits_on_any_number_of_processes() {
    same_bits_on_any_count(&scene("tnt_kinetics.toml", 500));
}

#[test]
fn a_periodic_3d_box_gives_the_same_bits_on_any_number_of_processes() {
    let mut box3d = scene("bench_box3d.toml", 4096);
    box3d.end_time = 0.05;
    same_bits_on_any_count(&box3d);
}

#[test]
fn a_segments_halo_is_the_layers_its_rows_reach_across_the_cut() {
    // 16³ particles of a periodic box in two half-boxes: each segment's
    // rows reach the two or three layers of the other half beyond each
    // of its two faces (a support of 2.4 spacings and its skin)
    let mut box3d = scene("bench_box3d.toml", 4096);
    box3d.end_time = 1e-3;
    for (rank, SharedRun { cut, .. }) in shared_run(&box3d, 2).into_iter().enumerate() {
        let layer = 16 * 16;
        assert!(
            (4 * layer..=6 * layer).contains(&(cut.halo as usize)),
            "rank {rank}: halo of {} particles",
            cut.halo
        );
        assert!(cut.largest_halo >= cut.halo);
    }
}

#[test]
fn a_spherical_blast_gives_the_same_bits_on_any_number_of_processes() {
    // the centre's mirrors and the hoop terms, over the blast's first steps
    let mut blast = scene("sedov_spherical.toml", 200);
    blast.end_time = 0.01;
    same_bits_on_any_count(&blast);
}

#[test]
fn individual_steps_give_the_same_bits_on_any_number_of_processes() {
    // each tick's active particles cut among the processes
    let blast = scene("sedov_individual.toml", 2000);
    same_bits_on_any_count(&blast);
    // with walls: the whole list, the mirrors' rows in it
    let mut tube = scene("sod.toml", 400);
    tube.time_step.mode = StepMode::Individual;
    same_bits_on_any_count(&tube);
    // the passes were shared: each tick's density sweep and force pass
    // received the other process's results
    for SharedRun { cut, steps, .. } in shared_run(&tube, 2) {
        assert!(cut.exchanges >= 2 * steps, "{steps} ticks: {cut:?}");
    }
}
