//! Snapshots for ParaView and VisIt: a VTK XML unstructured grid of points
//! (`.vtu`) per output time, with every field of the run, and a `.pvd`
//! collection that opens them as one time series.
//!
//! The `.vtu` is VTK's XML format with inline binary data: each data array
//! base64-encoded, headed by its length in bytes as a 64-bit integer
//! (`header_type="UInt64"`), little-endian. Points and velocities have three
//! components (padded with zeros below 3D); every particle is a vertex cell.

use crate::io::{write_atomic, WriteError};
use crate::snapshot::Snapshot;
use base64::Engine;
use std::fmt::Write;
use std::path::Path;

/// The collection file of a run's snapshots, beside them in its folder.
pub const SERIES_FILE: &str = "series.pvd";

/// The file of the `k`-th output time.
pub fn snapshot_file(k: usize) -> String {
    format!("snapshot-{k:02}.vtu")
}

/// Why a VTK snapshot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Writes one `.vtu` per snapshot and the `.pvd` series naming them with
/// their times into `folder`, each file atomically.
pub fn write_series(folder: &Path, snapshots: &[Snapshot]) -> Result<(), VtkError> {
    let mut series = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (k, snapshot) in snapshots.iter().enumerate() {
        write_atomic(&folder.join(snapshot_file(k)), grid(snapshot).as_bytes())?;
        // times in their shortest exact form, as in the CSV files
        let _ = writeln!(
            series,
            "    <DataSet timestep=\"{}\" file=\"{}\"/>",
            snapshot.time,
            snapshot_file(k)
        );
    }
    series.push_str("  </Collection>\n</VTKFile>\n");
    Ok(write_atomic(&folder.join(SERIES_FILE), series.as_bytes())?)
}

/// One data array: its type and components, its values base64-encoded
/// after their length in bytes.
fn data_array<T: Copy>(
    out: &mut String,
    name: &str,
    kind: &str,
    components: usize,
    values: &[T],
    bytes: impl Fn(T) -> Vec<u8>,
) {
    let data: Vec<u8> = values.iter().flat_map(|&v| bytes(v)).collect();
    let mut block = (data.len() as u64).to_le_bytes().to_vec();
    block.extend(data);
    let name = if name.is_empty() {
        String::new()
    } else {
        format!(" Name=\"{}\"", escape(name))
    };
    let _ = writeln!(
        out,
        "        <DataArray type=\"{kind}\"{name} NumberOfComponents=\"{components}\" format=\"binary\">\n          {}\n        </DataArray>",
        base64::engine::general_purpose::STANDARD.encode(block)
    );
}

/// `text` safe inside an XML attribute.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The particles as vertex cells, with every field as point data.
fn grid(snapshot: &Snapshot) -> String {
    let n = snapshot.len();
    let padded = |axes: &[Vec<f64>]| -> Vec<f64> {
        (0..n)
            .flat_map(|i| (0..3).map(move |k| axes.get(k).map_or(0.0, |axis| axis[i])))
            .collect()
    };
    let float = |v: f64| v.to_le_bytes().to_vec();
    let int = |v: u64| v.to_le_bytes().to_vec();
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n",
    );
    let _ = writeln!(
        out,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n      <PointData>"
    );
    data_array(
        &mut out,
        "velocity",
        "Float64",
        3,
        &padded(&snapshot.v),
        float,
    );
    let scalars = [
        ("m", &snapshot.m),
        ("rho", &snapshot.rho),
        ("p", &snapshot.p),
        ("e", &snapshot.e),
        ("h", &snapshot.h),
    ];
    let extra = snapshot
        .extra
        .iter()
        .map(|(name, values)| (name.as_str(), values));
    for (name, values) in scalars.into_iter().chain(extra) {
        data_array(&mut out, name, "Float64", 1, values, float);
    }
    out.push_str("      </PointData>\n      <Points>\n");
    data_array(&mut out, "", "Float64", 3, &padded(&snapshot.x), float);
    out.push_str("      </Points>\n      <Cells>\n");
    let vertices: Vec<u64> = (0..n as u64).collect();
    let offsets: Vec<u64> = (1..=n as u64).collect();
    data_array(&mut out, "connectivity", "UInt64", 1, &vertices, int);
    data_array(&mut out, "offsets", "UInt64", 1, &offsets, int);
    // VTK_VERTEX
    data_array(&mut out, "types", "UInt8", 1, &vec![1u8; n], |v| vec![v]);
    out.push_str("      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    out
}
