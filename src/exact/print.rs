//! The exact solutions as the `study exact` commands print them: a profile
//! as CSV at evenly spaced points, or a summary as JSON. Every argument is
//! checked first (a positive, finite time, 2 to `MAX_POINTS` points, a
//! finite interval), and every number printed is finite, or the command fails
//! naming what made it so.

use super::cj::{plateau_summary, TaylorWave};
use super::kingery_bulmash::FreeAirBlast;
use super::riemann_eos::EosRiemannProblem;
use super::sedov::SedovSolution;
use super::znd::ZndSolution;
use std::io::Write;

/// Why a solution could not be printed.
#[derive(Debug, thiserror::Error)]
pub enum PrintError {
    /// An argument out of range, named as the command line writes it.
    #[error("{argument}: {reason}")]
    Argument {
        /// The argument, e.g. `--time`.
        argument: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A value the solution gives is not finite.
    #[error("the solution's {quantity} is not finite ({value}) at these arguments")]
    NotFinite {
        /// Which value.
        quantity: String,
        /// The value.
        value: f64,
    },
    /// The output could not be written.
    #[error("cannot write the output: {0}")]
    Output(String),
}

fn argument(argument: &'static str, reason: impl Into<String>) -> PrintError {
    PrintError::Argument {
        argument,
        reason: reason.into(),
    }
}

/// The most points a profile prints: ten million rows of CSV are about a
/// gigabyte, beyond any plot or comparison.
pub const MAX_POINTS: usize = 10_000_000;

/// A profile's time must be positive and finite.
pub fn check_profile(time: f64, points: usize) -> Result<(), PrintError> {
    if !(time > 0.0 && time.is_finite()) {
        return Err(argument(
            "--time",
            format!("must be positive and finite (got {time})"),
        ));
    }
    check_points(points)
}

/// A profile's points lie in [2, MAX_POINTS].
fn check_points(points: usize) -> Result<(), PrintError> {
    if !(2..=MAX_POINTS).contains(&points) {
        return Err(argument(
            "--points",
            format!("must lie in [2, {MAX_POINTS}] (got {points})"),
        ));
    }
    Ok(())
}

/// Every value finite, or the first that is not, by its name.
fn finite<'a>(values: impl IntoIterator<Item = (&'a str, f64)>) -> Result<(), PrintError> {
    match values.into_iter().find(|(_, value)| !value.is_finite()) {
        Some((quantity, value)) => Err(PrintError::NotFinite {
            quantity: quantity.to_string(),
            value,
        }),
        None => Ok(()),
    }
}

/// CSV with `header` and one row per sample, every value finite.
fn write_rows(
    out: &mut dyn Write,
    header: &[&str],
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<(), PrintError> {
    let output = |e: csv::Error| PrintError::Output(e.to_string());
    let mut writer = csv::Writer::from_writer(out);
    writer.write_record(header).map_err(output)?;
    for row in rows {
        finite(header.iter().copied().zip(row.iter().copied()))?;
        writer
            .write_record(row.iter().map(|v| v.to_string()))
            .map_err(output)?;
    }
    writer
        .flush()
        .map_err(|e| PrintError::Output(e.to_string()))
}

/// JSON of `value`, pretty.
fn write_json(out: &mut dyn Write, value: &serde_json::Value) -> Result<(), PrintError> {
    let text =
        serde_json::to_string_pretty(value).map_err(|e| PrintError::Output(e.to_string()))?;
    writeln!(out, "{text}").map_err(|e| PrintError::Output(e.to_string()))
}

/// CSV `coordinate,rho,v,p` at `points` evenly spaced coordinates in [from, to].
pub fn profile(
    out: &mut dyn Write,
    coordinate: &str,
    (from, to): (f64, f64),
    points: usize,
    state: impl Fn(f64) -> (f64, f64, f64),
) -> Result<(), PrintError> {
    let rows = (0..points).map(|k| {
        let s = from + (to - from) * k as f64 / (points - 1) as f64;
        let (rho, v, p) = state(s);
        vec![s, rho, v, p]
    });
    write_rows(out, &[coordinate, "rho", "v", "p"], rows)
}

/// The Riemann problem's profile at `time` over [xmin, xmax].
pub fn riemann(
    out: &mut dyn Write,
    problem: &EosRiemannProblem,
    time: f64,
    (xmin, xmax): (f64, f64),
    points: usize,
) -> Result<(), PrintError> {
    check_profile(time, points)?;
    if !(xmin.is_finite() && xmax.is_finite()) {
        return Err(argument("--xmin", "--xmin and --xmax must be finite"));
    }
    if !(xmin < xmax) {
        return Err(argument("--xmin", "must be below --xmax"));
    }
    profile(out, "x", (xmin, xmax), points, |x| {
        let s = problem.sample(x, time);
        (s.rho, s.v, s.p)
    })
}

/// The Sedov solution from the centre to the shock at `time` (the last row
/// the post-shock state), or with `summary` its JSON.
pub fn sedov(
    out: &mut dyn Write,
    solution: &SedovSolution,
    time: f64,
    points: usize,
    summary: bool,
) -> Result<(), PrintError> {
    check_profile(time, points)?;
    let r_shock = solution.shock_radius(time);
    let (rho2, v2, p2) = solution.post_shock(time);
    let fields = [
        ("alpha", solution.alpha()),
        ("r_shock", r_shock),
        ("rho2", rho2),
        ("v2", v2),
        ("p2", p2),
    ];
    finite(fields)?;
    if summary {
        let json: serde_json::Map<String, serde_json::Value> = fields
            .iter()
            .map(|(k, v)| (k.to_string(), (*v).into()))
            .collect();
        return write_json(out, &json.into());
    }
    // the last row is the post-shock state, not the ambient one at r_shock
    profile(out, "r", (0.0, r_shock), points, |r| {
        if r < r_shock {
            solution.state(r, time)
        } else {
            (rho2, v2, p2)
        }
    })
}

/// The Kingery–Bulmash figures of a free-air burst, one per line with its
/// SI unit, or as JSON (SI) with `summary`.
pub fn kingery_bulmash(
    out: &mut dyn Write,
    blast: &FreeAirBlast,
    summary: bool,
) -> Result<(), PrintError> {
    if summary {
        let json = serde_json::to_value(blast).map_err(|e| PrintError::Output(e.to_string()))?;
        return write_json(out, &json);
    }
    let lines = [
        ("scaled distance Z", blast.scaled_distance, "m/kg^(1/3)"),
        ("peak incident overpressure", blast.overpressure, "Pa"),
        ("positive-phase impulse", blast.impulse, "Pa s"),
        ("arrival time", blast.arrival, "s"),
        ("positive-phase duration", blast.duration, "s"),
    ];
    let text: String = lines
        .iter()
        .map(|(name, value, unit)| format!("{name:<28} {value:.6e} {unit}\n"))
        .collect();
    out.write_all(text.as_bytes())
        .map_err(|e| PrintError::Output(e.to_string()))
}

/// The CJ state and the plateau behind the Taylor wave, as JSON.
pub fn cj(out: &mut dyn Write, wave: &TaylorWave) -> Result<(), PrintError> {
    let cj = wave.cj();
    finite([
        ("D", cj.detonation_speed),
        ("p", cj.p),
        ("rho", cj.rho),
        ("u", cj.u),
    ])?;
    let mut json =
        serde_json::json!({ "D": cj.detonation_speed, "p": cj.p, "rho": cj.rho, "u": cj.u });
    if let (Some(fields), serde_json::Value::Object(plateau)) =
        (json.as_object_mut(), plateau_summary(wave))
    {
        fields.extend(plateau);
    }
    write_json(out, &json)
}

/// The detonation profile from x = 0 over `length` at `time`.
pub fn taylor(
    out: &mut dyn Write,
    wave: &TaylorWave,
    time: f64,
    length: f64,
    points: usize,
) -> Result<(), PrintError> {
    check_profile(time, points)?;
    if !(length > 0.0 && length.is_finite()) {
        return Err(argument(
            "--length",
            format!("must be positive and finite (got {length})"),
        ));
    }
    profile(out, "x", (0.0, length), points, |x| wave.state(x, time))
}

/// The ZND profile behind the shock (x, λ, ρ, u, p), or with `summary` its
/// JSON.
pub fn znd(
    out: &mut dyn Write,
    solution: &ZndSolution,
    points: usize,
    summary: bool,
) -> Result<(), PrintError> {
    if summary {
        let json = serde_json::to_value(solution.summary())
            .map_err(|e| PrintError::Output(e.to_string()))?;
        if let serde_json::Value::Object(fields) = &json {
            finite(
                fields
                    .iter()
                    .map(|(k, v)| (k.as_str(), v.as_f64().unwrap_or(f64::NAN))),
            )?;
        }
        return write_json(out, &json);
    }
    check_points(points)?;
    let rows = solution
        .profile(points, None)
        .into_iter()
        .map(|(x, s)| vec![x, s.lambda, s.rho, s.u, s.p]);
    write_rows(out, &["x", "lambda", "rho", "u", "p"], rows)
}
