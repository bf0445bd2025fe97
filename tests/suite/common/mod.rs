//! Helpers shared by the integration tests.

use blastsph::density::DensityEstimate;
use blastsph::domain::{Boundary, Domain};
use blastsph::effects::smoothing::AdaptiveSmoothingSpec;
use blastsph::effects::{Context, EffectsSpec, Registered};
use blastsph::exact::riemann::Primitive;
use blastsph::geometry::Geometry;
use blastsph::kernel::{Kernel, KernelKind};
use blastsph::materials::{Eos, IdealGas, MaterialSpec, Materials};
use blastsph::particles::Particles;
use blastsph::scene::Scene;
use blastsph::solver::{SolverConfig, StepMode, TimeStepControl};
use blastsph::space::Vector;
use std::path::{Path, PathBuf};

pub fn studies() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("studies")
}

/// A scene from studies/, with its particle count replaced.
pub fn scene(name: &str, particles: usize) -> Scene {
    let mut scene = Scene::load(&studies().join(name)).expect("the shipped scenes are valid");
    scene.particles.count = particles;
    scene
}

/// The text of a scene from studies/.
pub fn scene_text(name: &str) -> String {
    std::fs::read_to_string(studies().join(name)).expect("the shipped scenes exist")
}

/// The set-up of an open 1D line [0, length] of `materials`: cubic
/// kernel, η = 1.2, the usual time-step factors.
pub fn open_line(length: f64, materials: Materials) -> SolverConfig<1> {
    SolverConfig::<1> {
        domain: Domain {
            lower: Vector([0.0]),
            upper: Vector([length]),
            boundary: [Boundary::Open],
        },
        kernel: Kernel::new(KernelKind::Cubic),
        eta: 1.2,
        materials,
        time_step: TimeStepControl {
            courant: 0.3,
            force: 0.25,
            energy: 0.3,
            max_steps: None,
            max_wall_seconds: None,
            energy_tolerance: None,
            mode: StepMode::Global,
        },
        geometry: Geometry::Planar,
        density: DensityEstimate::Mass,
        ranks: std::sync::Arc::new(blastsph::ranks::Alone),
    }
}

/// A uniform 1D line of 200 gas particles at ρ = 1, e = 1, at rest, whose
/// smoothing lengths all start at `h_start`: the solver's set-up and its
/// particles, to be changed before `Solver::new` solves the densities.
pub fn gas_line(h_start: f64) -> (SolverConfig<1>, Registered, Particles<1>) {
    let n = 200;
    let dx = 1.0 / n as f64;
    let config = open_line(1.0, ideal_gas(1.4));
    let particles = Particles::new(
        (0..n).map(|i| Vector([(i as f64 + 0.5) * dx])).collect(),
        vec![Vector::zero(); n],
        vec![dx; n],
        vec![1.0; n],
        vec![h_start; n],
    );
    let effects = EffectsSpec {
        adaptive_h: Some(AdaptiveSmoothingSpec { tolerance: 1e-8 }),
        ..EffectsSpec::default()
    }
    .build(&Context {
        dim: 1,
        geometry: Geometry::Planar,
        materials: &config.materials,
    });
    (config, effects, particles)
}

/// One ideal-gas material.
pub fn ideal_gas(gamma: f64) -> Materials {
    Materials::new(&[MaterialSpec {
        name: "gas".into(),
        eos: Eos::IdealGas(IdealGas { gamma, cv: None }),
    }])
    .expect("a valid gas")
}

/// Sod's left and right states (ρ, v, p), γ = 1.4.
pub fn sod_states() -> (Primitive, Primitive) {
    let state = |rho, p| Primitive { rho, v: 0.0, p };
    (state(1.0, 1.0), state(0.125, 0.1))
}

/// A uniform gas (γ = 1.4, ρ = 1, p = 1, at rest) on a 1D line [0, 1] in
/// `geometry` with `count` particles and an outer end `boundary`, run to
/// `end_time`; `region` adds keys to its one region.
pub fn uniform_line(
    geometry: &str,
    boundary: &str,
    (count, end_time): (usize, f64),
    region: &str,
) -> Scene {
    let text = format!(
        r#"
name = "uniform_{geometry}"
dim = 1
geometry = "{geometry}"
end_time = {end_time}

[domain]
lower = [0.0]
upper = [1.0]
boundary = ["{boundary}"]

[particles]
count = {count}

[kernel]
kind = "cubic"
eta = 1.2

[[materials]]
name = "gas"
eos = {{ kind = "ideal_gas", gamma = 1.4 }}

[effects.viscosity]
alpha = 1.0
beta = 2.0

[effects.adaptive_h]
tolerance = 1e-8

[time_step]
courant = 0.3

[[regions]]
lower = [0.0]
upper = [1.0]
rho = 1.0
p = 1.0
{region}
"#
    );
    Scene::parse(&text, Path::new("uniform.toml")).expect("a valid scene")
}
