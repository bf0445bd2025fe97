//! Figures of the flow itself: a 2D blast (or a slice of a 3D one) with the
//! particles coloured by density beside its radial profile, and the peaks of
//! a run against time with the states they should reach.

use super::{
    draw_key, draw_panel, finite, fitting_font, key_size, linear_range, number, run_title,
    snap_to_zero, titled_with_label, Drawn, Figure, KeyEntry, Mark, Panel, EXACT, FONT, KEY_FONT,
    LEVEL_COLOURS, PANELS, SERIES_COLOURS,
};
use crate::exact::reference::Level;
use crate::report::PlotLabel;
use crate::snapshot::Snapshot;
use crate::study::{PeakHistory, Profile};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;
use std::collections::HashMap;

/// Particles whose pixel cells (this many pixels a side) coincide are drawn
/// once, the densest on top: the picture is the same and its SVG stays small.
const CELL_PIXELS: i32 = 3;

/// The blast's particles in the plane, coloured by density, with a colour
/// bar, beside the radial density profile against the exact solution.
pub(super) struct FieldFigure<'a> {
    pub snapshot: &'a Snapshot,
    pub profile: &'a Profile,
    pub label: &'a PlotLabel,
}

impl FieldFigure<'_> {
    /// (x, y, ρ) of the particles shown, densest last, and what they are:
    /// in 3D the slice within half a mean smoothing length of the middle z.
    fn points(&self) -> (Vec<(f64, f64, f64)>, String) {
        let s = self.snapshot;
        let mut shown: Vec<usize> = (0..s.len()).collect();
        let mut caption = "density ρ of the particles".to_string();
        if s.dim == 3 {
            let z = &s.x[2];
            let (lo, hi) = z
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            let middle = 0.5 * (lo + hi);
            let half = 0.5 * s.h.iter().sum::<f64>() / s.len() as f64;
            shown.retain(|&i| (z[i] - middle).abs() < half);
            caption = format!(
                "density ρ, slice |z − {}| < {}",
                number(middle),
                number(half)
            );
        }
        let mut points: Vec<(f64, f64, f64)> = shown
            .iter()
            .map(|&i| (s.x[0][i], s.x[1][i], s.rho[i]))
            .collect();
        points.sort_by(|a, b| a.2.total_cmp(&b.2));
        (points, caption)
    }
}

impl Figure for FieldFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1300, 620)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let title = run_title(self.label, &format!("t = {}", number(self.snapshot.time)));
        let body = root.titled(&title, (FONT, fitting_font(root, &title, 20.0)?))?;
        let (width, _) = body.dim_in_pixel();
        let (picture, rest) = body.split_horizontally(width as i32 * 47 / 100);
        let (bar, profile) = rest.split_horizontally(110);

        let (points, caption) = self.points();
        let (x, y): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.0, p.1)).unzip();
        let (x_range, y_range) = (linear_range(x.into_iter()), linear_range(y.into_iter()));
        // one scale on both axes: a round blast stays round
        let half = 0.5 * (x_range.end - x_range.start).max(y_range.end - y_range.start);
        let centre = |r: &std::ops::Range<f64>| 0.5 * (r.start + r.end);
        let (cx, cy) = (centre(&x_range), centre(&y_range));
        let (rho_min, rho_max) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.2), hi.max(p.2))
            });
        let rho_max = if rho_max > rho_min {
            rho_max
        } else {
            rho_min + 1.0
        };
        let mut chart = ChartBuilder::on(&picture)
            .caption(&caption, (FONT, 18))
            .margin(10)
            .x_label_area_size(42)
            .y_label_area_size(52)
            .build_cartesian_2d(cx - half..cx + half, cy - half..cy + half)?;
        chart
            .configure_mesh()
            .x_desc(self.label.axis("x", "x"))
            .y_desc(self.label.axis("y", "y"))
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 14))
            .x_label_formatter(&|v| number(snap_to_zero(*v, 2.0 * half)))
            .y_label_formatter(&|v| number(snap_to_zero(*v, 2.0 * half)))
            .disable_mesh()
            .draw()?;
        let mut cells: HashMap<(i32, i32), (f64, f64, f64)> = HashMap::new();
        for &point in &points {
            let (px, py) = chart.backend_coord(&(point.0, point.1));
            cells.insert((px / CELL_PIXELS, py / CELL_PIXELS), point);
        }
        let mut kept: Vec<(f64, f64, f64)> = cells.into_values().collect();
        kept.sort_by(|a, b| a.2.total_cmp(&b.2));
        let radius = if points.len() > 20_000 { 1 } else { 2 };
        chart.draw_series(kept.iter().map(|&(px, py, rho)| {
            let colour = ViridisRGB::get_color_normalized(rho, rho_min, rho_max);
            Circle::new((px, py), radius, colour.filled())
        }))?;

        // the colour bar: the map from the lowest to the highest density shown
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(52)
            .margin_left(8)
            .y_label_area_size(58)
            .build_cartesian_2d(0.0..1.0, rho_min..rho_max)?;
        scale
            .configure_mesh()
            .disable_x_axis()
            .disable_mesh()
            .y_desc(self.label.axis("ρ", "rho"))
            .axis_desc_style((FONT, 16))
            .label_style((FONT, 14))
            .y_label_formatter(&|v| number(*v))
            .draw()?;
        const STEPS: usize = 100;
        let step = (rho_max - rho_min) / STEPS as f64;
        scale.draw_series((0..STEPS).map(|k| {
            let lo = rho_min + k as f64 * step;
            let colour = ViridisRGB::get_color_normalized(lo + 0.5 * step, rho_min, rho_max);
            Rectangle::new([(0.0, lo), (1.0, lo + step)], colour.filled())
        }))?;

        let content = Panel {
            caption: self.label.axis(PANELS[0], "rho"),
            x_desc: self
                .label
                .axis(self.profile.coordinate, self.profile.coordinate),
            dots: vec![(finite(&self.profile.particles, 1).collect(), BLACK)],
            lines: vec![(
                finite(&self.profile.exact, 1).collect(),
                EXACT.stroke_width(2),
            )],
            levels: Vec::new(),
            dots_on_top: false,
        };
        let x_range = linear_range(
            self.profile
                .particles
                .iter()
                .chain(&self.profile.exact)
                .map(|row| row[0]),
        );
        let key = [
            KeyEntry::new(Mark::Dot(BLACK), "SPH particles"),
            KeyEntry::new(Mark::Line(EXACT), "exact"),
        ];
        let (profile_width, _) = profile.dim_in_pixel();
        let (key_width, _) = key_size(&profile, &key, KEY_FONT)?;
        let (panel, strip) = profile.split_horizontally(profile_width as i32 - key_width - 10);
        draw_panel(&panel, &content, x_range)?;
        draw_key(&strip, &key, KEY_FONT, (0, 36), false)
    }
}

/// The largest ρ, |v| and p of each case against time, a line per particle
/// count, with the levels (a detonation's CJ state) they should reach.
pub(super) struct PeakFigure<'a> {
    pub peaks: &'a [PeakHistory],
    pub levels: &'a [Level],
    pub label: &'a PlotLabel,
}

impl Figure for PeakFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1300, 460)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let body = titled_with_label(
            root,
            "Largest ρ, |v| and p over the particles against time",
            self.label,
        )?;
        let colour = |k: usize| SERIES_COLOURS[k % SERIES_COLOURS.len()];
        let level_colour = |k: usize| LEVEL_COLOURS[k % LEVEL_COLOURS.len()];
        let mut names: Vec<&str> = Vec::new();
        for level in self.levels {
            if !names.contains(&level.name.as_str()) {
                names.push(&level.name);
            }
        }
        let mut key: Vec<KeyEntry> = self
            .peaks
            .iter()
            .enumerate()
            .map(|(k, h)| {
                KeyEntry::new(
                    Mark::LineWithMarker(colour(k)),
                    format!("N = {}", h.particles),
                )
            })
            .collect();
        key.extend(
            names
                .iter()
                .enumerate()
                .map(|(k, name)| KeyEntry::new(Mark::Dashed(level_colour(k)), *name)),
        );
        let (width, _) = body.dim_in_pixel();
        let (key_width, _) = key_size(&body, &key, KEY_FONT)?;
        let (panels, strip) = body.split_horizontally(width as i32 - key_width - 10);
        let t_range = linear_range(self.peaks.iter().flat_map(|h| h.rows.iter().map(|r| r[0])));
        let captions = [
            ("largest density ρ", "rho"),
            ("largest speed |v|", "v"),
            ("largest pressure p", "p"),
        ];
        for (panel, area) in panels.split_evenly((1, 3)).iter().enumerate() {
            let series = |h: &PeakHistory| -> Vec<(f64, f64)> {
                h.rows
                    .iter()
                    .map(|r| (r[0], r[panel + 1]))
                    .filter(|p| p.1.is_finite())
                    .collect()
            };
            let content = Panel {
                caption: self.label.axis(captions[panel].0, captions[panel].1),
                x_desc: self.label.axis("t", "t"),
                dots: self
                    .peaks
                    .iter()
                    .enumerate()
                    .map(|(k, h)| (series(h), colour(k)))
                    .collect(),
                lines: self
                    .peaks
                    .iter()
                    .enumerate()
                    .map(|(k, h)| (series(h), colour(k).stroke_width(1)))
                    .collect(),
                levels: self
                    .levels
                    .iter()
                    .filter(|l| l.panel == panel)
                    .map(|l| {
                        let k = names.iter().position(|&n| n == l.name).unwrap_or(0);
                        (l.value, level_colour(k))
                    })
                    .collect(),
                dots_on_top: false,
            };
            draw_panel(area, &content, t_range.clone())?;
        }
        draw_key(&strip, &key, KEY_FONT, (0, 36), false)
    }
}
