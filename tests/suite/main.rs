//! The integration tests, one binary: one link and one process start instead
//! of one per file.

mod common;

mod bad_inputs;
mod blast_scaling;
mod cj_exact;
mod cli;
mod density_estimate;
mod effect_contract;
mod equilibrium;
mod finite_volume;
mod fuzz_scene;
mod gate;
mod gauges;
mod geometry;
mod glass;
mod grading;
mod hard_cases;
mod individual_steps;
mod invariants;
mod jwl;
mod kernels;
mod kinetics;
mod kingery_bulmash;
mod layers;
mod materials;
mod neighbors;
mod noh_exact;
mod performance;
mod plots;
mod ranks;
mod riemann_exact;
mod scene_format;
mod scenes;
mod sedov;
mod sedov_exact;
mod shards;
mod sod;
mod stiff;
mod studies;
mod switches;
mod tnt;
mod vtk;
mod znd;
mod znd_exact;
