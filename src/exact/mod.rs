//! Reference solutions the particles are measured against.
//!
//! Every kind of reference a scene's `[exact]` table can name is one file
//! behind one contract (`ExactKind`): its table (the serde type of
//! `[exact] kind = "..."`), the check that a scene is one it describes
//! (errors naming the scene's key), and its construction, a `Reference`
//! that the norms, figures and plots read. The `references!` line below
//! registers each; adding a reference is one file and one line there. The
//! closed-form and semi-analytic solutions they are built on (`riemann`,
//! `sedov`, `cj`, `znd`, `noh`, `godunov`) are files of their own, usable alone.

pub mod checks;
pub mod cj;
pub mod detonation;
mod dormand_prince;
pub mod finite_volume;
pub mod godunov;
pub mod kingery_bulmash;
pub mod lagrangian;
pub mod noh;
pub mod noh_implosion;
pub mod print;
pub mod reactor;
pub mod reference;
pub mod refined;
pub mod riemann;
pub mod riemann_eos;
pub mod sampled;
pub mod sedov;
pub mod sedov_blast;
pub mod shock_tube;
pub mod vortex;
pub mod znd;
pub mod znd_detonation;

use crate::materials::Materials;
use crate::scene::{ExactTable, Scene};
use crate::snapshot::Snapshot;
pub use reference::Reference;
pub use riemann::Primitive;
use serde::de::DeserializeOwned;

/// Why a scene's exact solution cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum ExactError {
    /// The scene lacks what the solution describes (checked scenes do not).
    #[error("the {solution} solution needs {what}")]
    Unsuited {
        /// The reference's kind.
        solution: &'static str,
        /// What the scene lacks.
        what: String,
    },
    /// The exact Riemann solution could not be found.
    #[error(transparent)]
    Riemann(#[from] riemann::RiemannError),
    /// The Sedov similarity solution could not be found.
    #[error(transparent)]
    Sedov(#[from] sedov::SedovError),
    /// The CJ state of the explosive could not be found.
    #[error(transparent)]
    Detonation(#[from] cj::CjError),
    /// The ZND solution could not be found.
    #[error(transparent)]
    Znd(#[from] znd::ZndError),
    /// The refined run could not be made.
    #[error("refined reference: {0}")]
    Refined(String),
    /// The finite-volume solution could not be advanced.
    #[error("finite-volume reference: {0}")]
    FiniteVolume(#[from] godunov::GodunovError),
}

/// What a reference that is itself a run of a scene (the refined run) asks
/// of the harness that runs scenes: that scene's snapshots at its output
/// times.
pub trait Runs {
    /// The snapshots of a run of `scene`, made now or kept from before.
    fn snapshots(&self, scene: &Scene) -> Result<Vec<Snapshot>, String>;
}

/// One kind of reference, as its `[exact]` table reads.
pub trait ExactKind: std::fmt::Debug {
    /// What the errors are measured against, in words.
    fn describe(&self) -> &'static str;

    /// Whether the scene is one the reference describes: the first rule it
    /// breaks, as (the scene's key, reason).
    fn check(&self, scene: &Scene, materials: &Materials) -> Result<(), (String, String)>;

    /// The reference of a checked scene; `runs` runs a scene it needs.
    fn build(&self, scene: &Scene, runs: &dyn Runs) -> Result<Box<dyn Reference>, ExactError>;

    /// The scenes `build` will run, each with the key that sizes it, so
    /// that the harness can estimate them before anything runs.
    fn runs(&self, _scene: &Scene) -> Vec<(Scene, &'static str)> {
        Vec::new()
    }
}

/// `references! { kind: Table, ... }`: the kinds an `[exact]` table may
/// name, each read into its table type.
macro_rules! references {
    ($($kind:ident: $table:ty),* $(,)?) => {
        /// The kinds an `[exact]` table may name, in the registry's order.
        pub const KINDS: &[&str] = &[$(stringify!($kind)),*];

        /// The reference kind an `[exact]` table names, read into its table;
        /// errors name the key (`exact.<key>`).
        pub fn kind_of(table: &ExactTable) -> Result<Box<dyn ExactKind>, (String, String)> {
            match table.kind.as_str() {
                $(stringify!($kind) => Ok(Box::new(read::<$table>(table)?)),)*
                other => Err((
                    "exact.kind".into(),
                    format!("unknown reference `{other}`: one of {}", KINDS.join(", ")),
                )),
            }
        }
    };
}

// The registry: one line per kind of reference a scene can name.
references! {
    riemann: shock_tube::ShockTubeSpec,
    sedov: sedov_blast::SedovSpec,
    noh: noh_implosion::NohSpec,
    vortex: vortex::VortexSpec,
    detonation: detonation::DetonationSpec,
    znd: znd_detonation::ZndSpec,
    reactor: reactor::ReactorSpec,
    refined: refined::RefinedSpec,
    finite_volume: finite_volume::FiniteVolumeSpec,
}

/// A table's keys (all but `kind`) read into the kind's table type.
fn read<T: DeserializeOwned>(table: &ExactTable) -> Result<T, (String, String)> {
    let value = toml::Value::Table(table.keys.clone());
    crate::table::from_value(value).map_err(|e| {
        let key = match e.key.as_str() {
            "" => "exact".to_string(),
            path => format!("exact.{path}"),
        };
        (key, e.reason)
    })
}

/// The reference kind a scene names, if any.
pub fn scene_kind(scene: &Scene) -> Result<Option<Box<dyn ExactKind>>, (String, String)> {
    scene.exact.as_ref().map(kind_of).transpose()
}

/// Whether the scene's `[exact]` table (if any) is well formed and
/// describes the scene: the first rule broken, as (key, reason).
pub fn check(scene: &Scene) -> Result<(), (String, String)> {
    match scene_kind(scene)? {
        Some(kind) => kind.check(scene, &scene.materials()),
        None => Ok(()),
    }
}

/// The scenes the scene's reference will run (see [`ExactKind::runs`]).
pub fn runs(scene: &Scene) -> Result<Vec<(Scene, &'static str)>, (String, String)> {
    Ok(scene_kind(scene)?.map_or_else(Vec::new, |kind| kind.runs(scene)))
}

/// What the scene's errors are measured against, in words ("" without an
/// `[exact]` table, or with one that does not read).
pub fn describe(scene: &Scene) -> &'static str {
    match scene_kind(scene) {
        Ok(Some(kind)) => kind.describe(),
        _ => "",
    }
}

/// The reference the scene names, if any; `runs` runs a scene it needs.
pub fn for_scene(scene: &Scene, runs: &dyn Runs) -> Result<Option<Box<dyn Reference>>, ExactError> {
    let kind = scene_kind(scene).map_err(|(key, reason)| ExactError::Unsuited {
        solution: "scene's",
        what: format!("a readable [exact] table ({key}: {reason})"),
    })?;
    kind.map(|kind| kind.build(scene, runs)).transpose()
}
