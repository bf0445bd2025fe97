//! The `[exact]` table as the scene holds it: the kind of reference and
//! its keys. The reference of that kind reads and checks them (`exact`),
//! as the harness loads a scene; the scene itself only carries them.

use serde::{Deserialize, Serialize};

/// `[exact]`: `kind = "..."` and the keys the reference of that kind reads.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExactTable {
    /// The kind of reference (`riemann`, `sedov`, …).
    pub kind: String,
    /// The table's other keys, read by the reference of its kind.
    #[serde(flatten)]
    pub keys: toml::Table,
}
