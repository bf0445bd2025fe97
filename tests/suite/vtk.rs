//! VTK snapshots read back as ParaView reads them: the series' times, each
//! file's point count and every field of the run with its values.

use crate::common;

use blastsph::scene::Scene;
use blastsph::simulation;
use blastsph::snapshot::Snapshot;
use blastsph::vtk;
use std::path::Path;
use std::process::Command;
use vtkio::model::{Attribute, DataSet, Piece, UnstructuredGridPiece, Vtk};

/// The series file's (time, file) entries, in order.
fn series(folder: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(folder.join(vtk::SERIES_FILE)).unwrap();
    assert!(text.contains("<VTKFile type=\"Collection\""));
    text.lines()
        .filter(|line| line.trim_start().starts_with("<DataSet"))
        .map(|line| {
            let value = |key: &str| {
                let start = line.find(&format!("{key}=\"")).unwrap() + key.len() + 2;
                line[start..].split('"').next().unwrap().to_string()
            };
            (value("timestep").parse().unwrap(), value("file"))
        })
        .collect()
}

fn piece(path: &Path) -> UnstructuredGridPiece {
    let vtk = Vtk::import(path).unwrap();
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("{}: not an unstructured grid", path.display());
    };
    let [Piece::Inline(piece)] = <[_; 1]>::try_from(pieces).ok().unwrap() else {
        panic!("{}: not one inline piece", path.display());
    };
    *piece
}

/// The named point field's values.
fn field(piece: &UnstructuredGridPiece, name: &str) -> Vec<f64> {
    piece
        .data
        .point
        .iter()
        .find_map(|attribute| match attribute {
            Attribute::DataArray(array) if array.name == name => {
                Some(array.data.clone().cast_into::<f64>().unwrap())
            }
            _ => None,
        })
        .unwrap_or_else(|| panic!("no point field `{name}`"))
}

fn check_against(piece: &UnstructuredGridPiece, snapshot: &Snapshot) {
    let n = snapshot.len();
    assert_eq!(piece.num_points(), n);
    assert_eq!(piece.cells.types.len(), n, "one vertex cell per particle");
    let points = piece.points.clone().cast_into::<f64>().unwrap();
    let velocity = field(piece, "velocity");
    for i in 0..n {
        for k in 0..3 {
            let (x, v) = match k < snapshot.dim {
                true => (snapshot.x[k][i], snapshot.v[k][i]),
                false => (0.0, 0.0),
            };
            assert_eq!(points[3 * i + k], x);
            assert_eq!(velocity[3 * i + k], v);
        }
    }
    for (name, values) in [
        ("m", &snapshot.m),
        ("rho", &snapshot.rho),
        ("p", &snapshot.p),
        ("e", &snapshot.e),
        ("h", &snapshot.h),
    ] {
        assert_eq!(&field(piece, name), values, "{name}");
    }
    for (name, values) in &snapshot.extra {
        assert_eq!(&field(piece, name), values, "{name}");
    }
}

/// TNT against air: two materials, the burn's field, three output times.
#[test]
fn a_series_holds_every_output_time_and_every_field() {
    let mut scene = Scene::load(&common::studies().join("hard/products_air.toml")).unwrap();
    scene.set_particle_count(300);
    scene.output_times = vec![scene.end_time / 3.0, 2.0 * scene.end_time / 3.0];
    let outcome = simulation::run(&scene, &mut |_, _| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    vtk::write_series(dir.path(), &outcome.snapshots).unwrap();

    let entries = series(dir.path());
    let times: Vec<f64> = entries.iter().map(|(t, _)| *t).collect();
    assert_eq!(times, scene.snapshot_times());
    let last = outcome.snapshots.last().unwrap();
    let names: Vec<&str> = last.extra.iter().map(|(n, _)| n.as_str()).collect();
    assert!(names.contains(&"material"), "{names:?}");
    for ((_, file), snapshot) in entries.iter().zip(&outcome.snapshots) {
        check_against(&piece(&dir.path().join(file)), snapshot);
    }
    let materials = field(&piece(&dir.path().join(&entries[0].1)), "material");
    assert!(materials.contains(&0.0) && materials.contains(&1.0));
}

#[test]
fn study_run_writes_the_series_unless_told_not_to() {
    let scene = common::studies().join("sedov.toml");
    let dir = tempfile::tempdir().unwrap();
    for (folder, extra) in [("with", None), ("without", Some("--no-vtk"))] {
        let out = dir.path().join(folder);
        let mut command = Command::new(env!("CARGO_BIN_EXE_study"));
        command
            .args(["run", scene.to_str().unwrap(), "--particles", "400"])
            .args(["--out", out.to_str().unwrap(), "--threads", "2"])
            .args(extra);
        let output = command.output().unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert!(out.join("final.csv").exists());
        assert_eq!(out.join(vtk::SERIES_FILE).exists(), extra.is_none());
    }
    let out = dir.path().join("with");
    let entries = series(&out);
    assert_eq!(entries.len(), 1, "sedov.toml has one output time, its end");
    let last = blastsph::output::read_snapshot_csv(&out.join("final.csv"), entries[0].0).unwrap();
    let piece = piece(&out.join(&entries[0].1));
    assert_eq!(piece.num_points(), 400);
    check_against(&piece, &last);
}
