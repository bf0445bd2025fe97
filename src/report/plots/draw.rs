//! Drawing helpers the figures share: lines, ranges, ticks and numbers.

use super::*;

/// Draws a polyline in pieces, split where on screen it turns back by more than a right angle:
/// plotters widens a thick line by mitring every corner, and where a line doubles back (up a
/// jump and straight down again, like the exact solution at a detonation front) the mitre
/// becomes a spike right across the plot.
pub(super) fn draw_lines<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    lines: &[(Vec<(f64, f64)>, ShapeStyle)],
) -> Drawn<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (line, style) in lines {
        draw_line(chart, line, *style)?;
    }
    Ok(())
}

pub(super) fn draw_line<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    points: &[(f64, f64)],
    style: ShapeStyle,
) -> Drawn<()>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    // Consecutive points on one pixel draw nothing, so they go first.
    let mut path: Vec<((f64, f64), (i32, i32))> = Vec::new();
    for &point in points {
        let pixel = chart.backend_coord(&point);
        if path.last().is_none_or(|&(_, last)| last != pixel) {
            path.push((point, pixel));
        }
    }
    let mut runs = vec![Vec::new()];
    for (i, &(point, c)) in path.iter().enumerate() {
        if i >= 2 {
            let (a, b) = (path[i - 2].1, path[i - 1].1);
            if (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) < 0 {
                // Doubles back: end this run at the corner and start the next one there.
                runs.push(vec![path[i - 1].0]);
            }
        }
        runs.last_mut().expect("runs starts non-empty").push(point);
    }
    for run in runs.into_iter().filter(|run| run.len() > 1) {
        chart.draw_series(LineSeries::new(run, style))?;
    }
    Ok(())
}

/// Pixels along a polyline every few pixels, so a key box cannot fall between samples.
pub(super) fn trace(path: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut pixels = path.to_vec();
    for pair in path.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let steps = (x1 - x0).abs().max((y1 - y0).abs()) / 4 + 1;
        pixels.extend((1..steps).map(|k| (x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps)));
    }
    pixels
}

/// (coordinate, column) of each row that can be drawn: NaN or ∞ has no pixel.
pub(super) fn finite(rows: &[[f64; 4]], column: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
    rows.iter()
        .map(move |row| (row[0], row[column]))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

pub(super) fn loggable(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

/// Dot colour of profile `i` of `n`: black for a single time (the paper's style), otherwise
/// a violet–blue–green ramp (the darker part of viridis) in time order.
pub(super) fn time_colour(i: usize, n: usize) -> RGBColor {
    const RAMP: [RGBColor; 4] = [
        RGBColor(68, 1, 84),
        RGBColor(59, 82, 139),
        RGBColor(33, 145, 140),
        RGBColor(94, 201, 98),
    ];
    if n <= 1 {
        return BLACK;
    }
    let position = i as f64 / (n - 1) as f64 * (RAMP.len() - 1) as f64;
    let segment = (position.floor() as usize).min(RAMP.len() - 2);
    let t = position - segment as f64;
    let (a, b) = (RAMP[segment], RAMP[segment + 1]);
    let mix = |a: u8, b: u8| (f64::from(a) + t * (f64::from(b) - f64::from(a))).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

pub(super) fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |range, v| match range {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The finite data plus 5 % either side. A constant (v = 0 everywhere at t = 0, say) gets a
/// band around it instead of an empty axis.
pub(super) fn linear_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let Some((lo, hi)) = bounds(values.filter(|v| v.is_finite())) else {
        return 0.0..1.0;
    };
    let span = hi - lo;
    if span > 1e-9 * lo.abs().max(hi.abs()) {
        lo - 0.05 * span..hi + 0.05 * span
    } else {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo - half..hi + half
    }
}

/// The positive data widened by 5 % of its decades (at least a factor 1.25) either side, which
/// also keeps a single value or equal values off the frame.
pub(super) fn log_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let Some((lo, hi)) = bounds(values.filter(|&v| loggable(v))) else {
        return 1.0..10.0;
    };
    // In logarithms, so that a range of hundreds of decades cannot overflow.
    let factor = (0.05 * (hi.ln() - lo.ln())).exp().max(1.25);
    lo / factor..hi * factor
}

/// Labelled and grid-only ticks for a log axis about `pixels` long. plotters' own log ticks are
/// powers of ten only, so a range inside one decade would get no label at all: take the densest
/// of 1–9, 1–5, 1-2-5, 1-3 or 1 per decade whose labels stay `min_gap` pixels apart, else every
/// k-th power of ten.
pub(super) fn log_ticks(range: &Range<f64>, pixels: f64, min_gap: f64) -> (Vec<f64>, Vec<f64>) {
    let decades = range.start.log10().floor() as i32..=range.end.log10().ceil() as i32;
    let ticks = |mantissas: &[f64]| -> Vec<f64> {
        decades
            .clone()
            .flat_map(|d| mantissas.iter().map(move |m| m * 10f64.powi(d)))
            .filter(|v| range.contains(v))
            .collect()
    };
    let pixels_per_decade = pixels / (range.end / range.start).log10();
    let spaced = |ticks: &Vec<f64>| {
        ticks
            .windows(2)
            .all(|pair| (pair[1] / pair[0]).log10() * pixels_per_decade >= min_gap)
    };
    let all = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    let labelled = [&all[..], &all[..5], &[1.0, 2.0, 5.0], &[1.0, 3.0], &[1.0]]
        .into_iter()
        .map(ticks)
        .find(spaced)
        .unwrap_or_else(|| {
            let stride = (min_gap / pixels_per_decade).ceil() as usize;
            ticks(&[1.0]).into_iter().step_by(stride).collect()
        });
    // Squeezed closer, the 2…9 grid lines merge into stripes.
    let fine = if pixels_per_decade >= 50.0 {
        ticks(&all)
    } else {
        Vec::new()
    };
    (labelled, fine)
}

/// Tick values on a linear axis land near, not on, zero (5.6e-17); show those as 0.
pub(super) fn snap_to_zero(value: f64, span: f64) -> f64 {
    if value.abs() < 1e-9 * span {
        0.0
    } else {
        value
    }
}

/// At most four significant digits without trailing zeros, in scientific notation outside
/// [10⁻³, 10⁵) so that SI values (p ~ 10¹⁰ Pa, t ~ 10⁻⁵ s) stay short.
pub(super) fn number(value: f64) -> String {
    if value == 0.0 {
        return "0".to_owned(); // and not "-0"
    }
    if !value.is_finite() {
        return value.to_string();
    }
    let magnitude = value.abs();
    if (1e-3..1e5).contains(&magnitude) {
        let decimals = (3 - magnitude.log10().floor() as i32).max(0) as usize;
        trim_zeros(&format!("{value:.decimals$}")).to_owned()
    } else {
        let text = format!("{value:.3e}");
        let (mantissa, exponent) = text.split_once('e').expect("{:e} writes an exponent");
        format!("{}e{exponent}", trim_zeros(mantissa))
    }
}

pub(super) fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}
