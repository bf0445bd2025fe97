//! Snapshots for ParaView and VisIt: a VTK XML unstructured grid of points
//! (`.vtu`) per output time, with every field of the run, and a `.pvd`
//! collection that opens them as one time series.

use crate::io::{write_atomic, WriteError};
use crate::snapshot::Snapshot;
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};

/// The collection file of a run's snapshots, beside them in its folder.
pub const SERIES_FILE: &str = "series.pvd";

/// The file of the `k`-th output time.
pub fn snapshot_file(k: usize) -> String {
    format!("snapshot-{k:02}.vtu")
}

/// Why a VTK snapshot could not be written.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    #[error("{}: cannot encode the VTK file: {cause}", path.display())]
    Encode { path: PathBuf, cause: vtkio::Error },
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
        let path = folder.join(snapshot_file(k));
        let mut bytes = Vec::new();
        grid(snapshot)
            .write_xml(&mut bytes)
            .map_err(|cause| VtkError::Encode {
                path: path.clone(),
                cause,
            })?;
        write_atomic(&path, &bytes)?;
        // times in their shortest exact form, as in the CSV files
        series.push_str(&format!(
            "    <DataSet timestep=\"{}\" file=\"{}\"/>\n",
            snapshot.time,
            snapshot_file(k)
        ));
    }
    series.push_str("  </Collection>\n</VTKFile>\n");
    Ok(write_atomic(&folder.join(SERIES_FILE), series.as_bytes())?)
}

/// The particles as vertex cells; positions and velocities padded to three
/// components, as VTK wants them.
fn grid(snapshot: &Snapshot) -> Vtk {
    let n = snapshot.len();
    let padded = |axes: &[Vec<f64>]| -> Vec<f64> {
        (0..n)
            .flat_map(|i| (0..3).map(move |k| axes.get(k).map_or(0.0, |axis| axis[i])))
            .collect()
    };
    let mut point = vec![Attribute::vectors("velocity").with_data(padded(&snapshot.v))];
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
        point.push(Attribute::scalars(name, 1).with_data(values.clone()));
    }
    let vertices = (0..n as u64).collect::<Vec<_>>();
    Vtk {
        version: Version::new_xml(1, 0),
        byte_order: ByteOrder::LittleEndian,
        title: String::new(),
        file_path: None,
        data: DataSet::inline(UnstructuredGridPiece {
            points: padded(&snapshot.x).into(),
            cells: Cells {
                cell_verts: VertexNumbers::XML {
                    offsets: vertices.iter().map(|k| k + 1).collect(),
                    connectivity: vertices,
                },
                types: vec![CellType::Vertex; n],
            },
            data: Attributes {
                point,
                cell: Vec::new(),
            },
        }),
    }
}
