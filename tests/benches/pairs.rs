//! Timings of the pair loop: the bare loop of pressure forces and
//! viscosity over a precomputed list of interacting pairs, scalar and laid
//! out for the vector units (the ceiling), and the solver's own density and
//! force passes on the 2D Sedov blast halfway to its end time. Throughput
//! is in pairs per second (criterion's "elements").
//!
//! `cargo bench --bench pairs` (add `-- --quick` for a short run).

use blastsph::bench::pair_ceiling::{interacting_pairs, PairProblem, Rates};
use blastsph::scene::Scene;
use blastsph::simulation;
use blastsph::solver::Pass;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::path::Path;

fn sedov(particles: usize) -> Scene {
    let mut scene = Scene::load(Path::new("studies/sedov.toml")).unwrap();
    scene.set_particle_count(particles);
    scene
}

fn bare_loop(c: &mut Criterion) {
    let problem = PairProblem::from_scene(&sedov(32_000)).unwrap();
    let mut rates = vec![Rates::default(); problem.len()];
    let mut group = c.benchmark_group("bare pair loop, 32000 particles");
    group.throughput(Throughput::Elements(problem.pairs() as u64));
    group.bench_function("scalar", |b| b.iter(|| problem.scalar(&mut rates)));
    group.bench_function("vectorised", |b| b.iter(|| problem.vectorised(&mut rates)));
    group.finish();
}

fn solver_passes(c: &mut Criterion) {
    let scene = sedov(8000);
    let mut solver = simulation::set_up::<2>(&scene).unwrap();
    solver.advance_to(0.5 * scene.end_time, |_| {}).unwrap();
    let pairs = interacting_pairs(solver.particles(), &solver.config().domain);
    let mut group = c.benchmark_group("Sedov passes, 8000 particles at t = 0.05");
    group.throughput(Throughput::Elements(pairs as u64));
    for (name, pass) in [("density", Pass::Density), ("forces", Pass::Forces)] {
        group.bench_function(name, |b| b.iter(|| solver.rerun(pass).unwrap()));
    }
    group.finish();
}

criterion_group!(benches, bare_loop, solver_passes);
criterion_main!(benches);
