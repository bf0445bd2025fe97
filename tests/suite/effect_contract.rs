//! The effect contract is open: an effect written outside the crate runs
//! through the solver's stages without any change to the solver, in a set
//! of effects made with `effect_set!` beside the registered ones.

use crate::common;

use blastsph::domain::Boundary;
use blastsph::effects::{Effect, Pair, PairForce, Registered, Source};
use blastsph::particles::Particles;
use blastsph::solver::Solver;
use blastsph::space::Vector;

/// A uniform heating source, de/dt = q, on every particle.
struct Heating {
    q: f64,
}

impl Effect for Heating {
    type PairSum = ();

    fn has_source(&self) -> bool {
        true
    }

    fn source<const D: usize>(&self, _i: usize, _t: f64, _particles: &Particles<D>) -> Source<D> {
        Source {
            acceleration: Vector::zero(),
            heating: self.q,
        }
    }
}

/// A uniform body force, dv/dt = g along x.
struct Gravity {
    g: f64,
}

impl Effect for Gravity {
    type PairSum = ();

    fn has_source(&self) -> bool {
        true
    }

    fn source<const D: usize>(&self, _i: usize, _t: f64, _particles: &Particles<D>) -> Source<D> {
        let mut acceleration = Vector::zero();
        acceleration[0] = self.g;
        Source {
            acceleration,
            heating: 0.0,
        }
    }
}

blastsph::effect_set! {
    /// The registered effects and the two sources of this file.
    struct WithSources / WithSourcesSums {
        registered: Registered,
        heating: Heating,
        gravity: Gravity,
    }
}

blastsph::effect_set! {
    /// The registered effects and the mirror counter of this file.
    struct WithMirrorPairs / WithMirrorPairsSums {
        registered: Registered,
        mirror_pairs: MirrorPairs,
    }
}

#[test]
fn a_heating_source_from_outside_adds_q_t_to_the_energy() {
    let (q, t_end) = (2.5, 0.05);
    let (mut config, registered, particles) = common::gas_line(1.2 / 200.0);
    // periodic, so that the gas stays uniform and only the source changes e
    config.domain.boundary = [Boundary::Periodic];
    let n = particles.len();
    let mass: f64 = particles.m.iter().sum();
    let effects = WithSources {
        registered: Some(registered),
        heating: Some(Heating { q }),
        gravity: None,
    };
    let mut solver = Solver::new(config, effects, particles).expect("a line of gas sets up");
    let energy_start = solver.particles().total_energy(n);
    solver.advance_to(t_end, |_| {}).expect("heating runs");
    let added = solver.particles().total_energy(n) - energy_start;
    assert!(solver.steps() > 10, "{} steps", solver.steps());
    assert!(
        (added - q * t_end * mass).abs() <= 1e-12 * q * t_end * mass,
        "added {added}, q t M = {}",
        q * t_end * mass
    );
    // the ledger booked what the source added, to round-off
    let booked = solver.ledger().source_energy;
    assert!(
        (booked - added).abs() <= 1e-12 * added,
        "booked {booked}, added {added}"
    );
    // every particle got its share, and the registered effects still ran
    for &e in &solver.particles().e {
        assert!((e - (1.0 + q * t_end)).abs() <= 1e-12, "e = {e}");
    }
    assert!(solver.counters()["adaptive_h"] > 0);
}

#[test]
fn a_body_force_from_outside_is_booked_in_the_momentum_and_energy_ledgers() {
    let (g, t_end) = (-3.0, 0.05);
    let (mut config, registered, particles) = common::gas_line(1.2 / 200.0);
    config.domain.boundary = [Boundary::Periodic];
    let n = particles.len();
    let mass: f64 = particles.m.iter().sum();
    let effects = WithSources {
        registered: Some(registered),
        heating: None,
        gravity: Some(Gravity { g }),
    };
    let mut solver = Solver::new(config, effects, particles).expect("a line of gas sets up");
    let energy_start = solver.particles().total_energy(n);
    solver.advance_to(t_end, |_| {}).expect("the gas falls");
    let p = solver.particles();
    let ledger = solver.ledger();
    // the whole line falls together: P = M g t, booked as the source's impulse
    let momentum = p.total_momentum(n)[0];
    assert!(
        (momentum - mass * g * t_end).abs() <= 1e-12 * (mass * g * t_end).abs(),
        "P = {momentum}, M g t = {}",
        mass * g * t_end
    );
    assert!((ledger.source_impulse[0] - momentum).abs() <= 1e-12 * momentum.abs());
    // and the energy it gained is the work the ledger booked, ½ M (g t)²
    let gained = p.total_energy(n) - energy_start;
    assert!(
        (ledger.source_energy - gained).abs() <= 1e-9 * gained,
        "booked {}, gained {gained}",
        ledger.source_energy
    );
    let work = 0.5 * mass * (g * t_end).powi(2);
    assert!(
        (gained - work).abs() <= 1e-9 * work,
        "gained {gained}, ½ M (g t)² = {work}"
    );
}

/// Counts the pairs whose j is a wall's mirror, each checked to copy a real
/// particle at the mirror image of its position.
#[derive(Default)]
struct MirrorPairs {
    count: u64,
}

impl Effect for MirrorPairs {
    type PairSum = u64;

    fn pair<const D: usize>(&self, pair: &Pair<D>, _force: &mut PairForce, sum: &mut u64) {
        let source = pair.source_j;
        if source != pair.j {
            let p = pair.particles;
            assert!(source < pair.j, "mirror {} names particle {source}", pair.j);
            // a wall at 0 or 1 reflects x to −x or 2 − x
            let (x, image) = (p.x[source][0], p.x[pair.j][0]);
            assert!((image + x).abs() < 1e-12 || (image - (2.0 - x)).abs() < 1e-12);
            assert_eq!(p.rho[pair.j], p.rho[source]);
            *sum += 1;
        }
    }

    fn record_pairs(&mut self, _i: usize, sum: u64) {
        self.count += sum;
    }

    fn counters(&self, out: &mut Vec<(&'static str, u64)>) {
        out.push(("mirror_pairs", self.count));
    }
}

#[test]
fn a_pair_term_finds_the_particle_behind_a_wall_mirror() {
    let (mut config, registered, particles) = common::gas_line(1.2 / 200.0);
    config.domain.boundary = [Boundary::Wall];
    let effects = WithMirrorPairs {
        registered: Some(registered),
        mirror_pairs: Some(MirrorPairs::default()),
    };
    let solver =
        Solver::new(config, effects, particles).expect("a line of gas between walls sets up");
    // each end's particles within a support of the wall meet mirrors
    assert!(
        solver.counters()["mirror_pairs"] > 4,
        "{:?}",
        solver.counters()
    );
}
