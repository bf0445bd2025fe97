//! blastsph: a dimension-generic SPH solver for explosions and the
//! verification harness that measures it against exact solutions.
//!
//! A scene file (TOML) says what to simulate: the domain, the particles,
//! the kernel, the materials and their equations of state, the effects the
//! scene needs (viscosity, conduction, a burn, kinetics, …), the initial
//! regions and the exact solution to measure against. Load one, run it, and
//! read the L1 errors the run measured against that solution:
//!
//! ```
//! use blastsph::scene::Scene;
//! use blastsph::simulation;
//! use std::path::Path;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let mut scene = Scene::load(Path::new("studies/sod.toml"))?;
//! scene.set_particle_count(200);
//! let outcome = simulation::run(&scene, &mut |_time, _steps| {})?;
//! let l1 = outcome.summary.l1.expect("sod.toml names its exact solution");
//! println!("L1(rho) = {:.3e}, energy error {:.1e}", l1.rho, outcome.summary.energy_error);
//! assert!(l1.rho < 0.05 && outcome.summary.energy_error < 1e-3);
//!
//! // the particles at the end time, one column per field
//! let last = outcome.snapshots.last().expect("the end time is a snapshot");
//! assert_eq!(last.len(), 200);
//! # Ok(())
//! # }
//! ```
//!
//! The exact solutions can be used on their own:
//!
//! ```
//! use blastsph::exact::sedov::{Geometry, SedovSolution};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // the 2D blast of the report: γ = 5/3, E = 1, ρ0 = 1, at t = 0.1
//! let sedov = SedovSolution::new(5.0 / 3.0, Geometry::Cylindrical, 1.0, 1.0)?;
//! let shock = sedov.shock_radius(0.1);
//! assert!((0.3..0.5).contains(&shock));
//! # Ok(())
//! # }
//! ```
//!
//! A study (`study::Study`) sweeps a scene's particle count and fits the
//! convergence order; `study::sweep` runs it, `study::report` assembles it
//! from the cases that processes sharing the cases' folder have finished.
//! The `study` binary is the command line over all of this.

// Validation writes `!(x > 0.0)` on purpose: NaN must fail the check too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod bench;
#[deny(missing_docs)]
pub mod density;
#[deny(missing_docs)]
pub mod domain;
#[deny(missing_docs)]
pub mod effects;
pub mod exact;
pub mod gauges;
#[deny(missing_docs)]
pub mod geometry;
pub mod init;
#[deny(missing_docs)]
pub mod io;
pub mod jobs;
#[deny(missing_docs)]
pub mod kernel;
#[deny(missing_docs)]
pub mod materials;
#[deny(missing_docs)]
pub mod memory;
pub mod metrics;
#[deny(missing_docs)]
pub mod neighbor_list;
#[deny(missing_docs)]
pub mod neighbors;
pub mod output;
#[deny(missing_docs)]
pub mod particles;
#[deny(missing_docs)]
pub mod ranks;
pub mod report;
pub mod scene;
pub mod simulation;
#[deny(missing_docs)]
pub mod snapshot;
#[deny(missing_docs)]
pub mod solver;
#[deny(missing_docs)]
pub mod space;
pub mod study;
#[deny(missing_docs)]
pub mod table;
pub mod vtk;
