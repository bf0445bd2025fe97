//! blastsph: a dimension-generic SPH solver for explosions and the
//! verification harness that measures it against exact solutions.

// Validation writes `!(x > 0.0)` on purpose: NaN must fail the check too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod density;
pub mod domain;
pub mod effects;
pub mod exact;
pub mod init;
pub mod io;
pub mod kernel;
pub mod materials;
pub mod memory;
pub mod metrics;
pub mod neighbor_list;
pub mod neighbors;
pub mod output;
pub mod particles;
pub mod report;
pub mod scene;
pub mod simulation;
pub mod snapshot;
pub mod solver;
pub mod space;
pub mod study;
