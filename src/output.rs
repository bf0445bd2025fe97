//! The particle CSV the runs write and the sweeps read back.

use crate::io::{write_atomic, WriteError};
use crate::snapshot::Snapshot;
use std::path::{Path, PathBuf};

/// Why a snapshot CSV could not be written or read back.
#[derive(Debug, thiserror::Error)]
pub enum SnapshotError {
    #[error("snapshot CSV: cannot encode: {0}")]
    Encode(csv::Error),
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{}: cannot open: {cause}", path.display())]
    Open { path: PathBuf, cause: csv::Error },
    #[error("{}: row {row}: {cause}", path.display())]
    Row {
        path: PathBuf,
        row: usize,
        cause: csv::Error,
    },
    #[error("{}: row {row}: `{field}` is not a number", path.display())]
    NotANumber {
        path: PathBuf,
        row: usize,
        field: String,
    },
    #[error("{}: missing columns: expected x[,y,z], vx[,vy,vz], m, rho, p, e, h", path.display())]
    MissingColumns { path: PathBuf },
}

/// The snapshot as CSV, one row per particle: `x[,y,z], vx[,vy,vz]`, m, rho,
/// p, e, h, then the switched-on effects' fields. Numbers are written in
/// their shortest exact form, so equal files mean bit-identical results.
pub fn snapshot_csv(snapshot: &Snapshot) -> Result<Vec<u8>, SnapshotError> {
    let axes = ["x", "y", "z"];
    let mut header: Vec<String> = axes[..snapshot.dim].iter().map(|a| a.to_string()).collect();
    header.extend(axes[..snapshot.dim].iter().map(|a| format!("v{a}")));
    header.extend(["m", "rho", "p", "e", "h"].map(String::from));
    header.extend(snapshot.extra.iter().map(|(name, _)| name.clone()));
    let mut columns: Vec<&[f64]> = snapshot
        .x
        .iter()
        .chain(&snapshot.v)
        .map(Vec::as_slice)
        .collect();
    columns.extend(
        [
            &snapshot.m,
            &snapshot.rho,
            &snapshot.p,
            &snapshot.e,
            &snapshot.h,
        ]
        .map(Vec::as_slice),
    );
    columns.extend(snapshot.extra.iter().map(|(_, values)| values.as_slice()));
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer
        .write_record(&header)
        .map_err(SnapshotError::Encode)?;
    for i in 0..snapshot.len() {
        writer
            .write_record(columns.iter().map(|column| column[i].to_string()))
            .map_err(SnapshotError::Encode)?;
    }
    writer
        .into_inner()
        .map_err(|e| SnapshotError::Encode(e.into_error().into()))
}

/// The snapshot as CSV (see `snapshot_csv`), written atomically to `path`.
pub fn write_snapshot_csv(path: &Path, snapshot: &Snapshot) -> Result<(), SnapshotError> {
    Ok(write_atomic(path, &snapshot_csv(snapshot)?)?)
}

/// Reads back a snapshot written by `snapshot_csv`; the columns after h are
/// the effects' fields, by their header names.
pub fn read_snapshot_csv(path: &Path, time: f64) -> Result<Snapshot, SnapshotError> {
    let mut reader = csv::Reader::from_path(path).map_err(|cause| SnapshotError::Open {
        path: path.to_path_buf(),
        cause,
    })?;
    let header: Vec<String> = reader
        .headers()
        .map_err(|cause| SnapshotError::Row {
            path: path.to_path_buf(),
            row: 1,
            cause,
        })?
        .iter()
        .map(String::from)
        .collect();
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
    for (line, record) in reader.records().enumerate() {
        let row = line + 2;
        let record = record.map_err(|cause| SnapshotError::Row {
            path: path.to_path_buf(),
            row,
            cause,
        })?;
        for (column, field) in columns.iter_mut().zip(record.iter()) {
            let value = field.parse().map_err(|_| SnapshotError::NotANumber {
                path: path.to_path_buf(),
                row,
                field: field.to_string(),
            })?;
            column.push(value);
        }
    }
    let dim = header
        .iter()
        .take_while(|name| ["x", "y", "z"].contains(&name.as_str()))
        .count();
    if header.len() < 2 * dim + 5 {
        return Err(SnapshotError::MissingColumns {
            path: path.to_path_buf(),
        });
    }
    let mut named = header.into_iter().zip(columns);
    let mut take =
        |count: usize| -> Vec<(String, Vec<f64>)> { named.by_ref().take(count).collect() };
    let values =
        |pairs: Vec<(String, Vec<f64>)>| pairs.into_iter().map(|(_, v)| v).collect::<Vec<_>>();
    let x = values(take(dim));
    let v = values(take(dim));
    let [m, rho, p, e, h]: [Vec<f64>; 5] = values(take(5))
        .try_into()
        .expect("the header has 2 dim + 5 columns at least");
    let extra = take(usize::MAX);
    Ok(Snapshot {
        time,
        dim,
        x,
        v,
        m,
        rho,
        p,
        e,
        h,
        extra,
    })
}
