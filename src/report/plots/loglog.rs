//! The log–log figures: errors against spacing, seconds or tolerance,
//! one line per variant with its fit.

use super::*;

pub(super) struct LogLogFigure<'a> {
    pub(super) title: &'a str,
    pub(super) x_label: &'a str,
    pub(super) y_label: &'a str,
    pub(super) series: &'a [Series],
    pub(super) label: &'a PlotLabel,
}

impl LogLogFigure<'_> {
    /// Per series, the points a log axis can show.
    pub(super) fn points(&self) -> Vec<Vec<(f64, f64)>> {
        self.series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .map(|(&x, &y)| (x, y))
                    .filter(|&(x, y)| loggable(x) && loggable(y))
                    .collect()
            })
            .collect()
    }

    /// Per series, the ends of its fit over the series' x range (a power law is straight here).
    pub(super) fn fit_lines(&self, points: &[Vec<(f64, f64)>]) -> Vec<Option<[(f64, f64); 2]>> {
        self.series
            .iter()
            .zip(points)
            .map(|(s, points)| {
                let fit = s.fit.as_ref()?;
                let (lo, hi) = bounds(points.iter().map(|p| p.0))?;
                let ends = [(lo, fit.predict(lo)), (hi, fit.predict(hi))];
                ends.iter().all(|&(_, y)| loggable(y)).then_some(ends)
            })
            .collect()
    }

    pub(super) fn key(&self) -> Vec<KeyEntry> {
        let mut key = Vec::new();
        for (s, colour) in self.series.iter().zip(SERIES_COLOURS.iter().cycle()) {
            key.push(KeyEntry::new(Mark::LineWithMarker(*colour), &s.name));
            if let Some(fit) = &s.fit {
                // With two points the fit is exact and has no standard error to quote.
                let text = if fit.order_stderr > 0.0 {
                    format!(
                        "{}: order {:.2} ± {:.2}",
                        s.name, fit.order, fit.order_stderr
                    )
                } else {
                    format!("{}: order {:.2}", s.name, fit.order)
                };
                key.push(KeyEntry::new(Mark::Dashed(*colour), text));
            }
        }
        key
    }
}

impl Figure for LogLogFigure<'_> {
    fn size(&self) -> (u32, u32) {
        LOGLOG_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let body = titled_with_label(root, self.title, self.label)?;

        let points = self.points();
        let fits = self.fit_lines(&points);
        let x_range = log_range(points.iter().flatten().map(|p| p.0));
        let y_range = log_range(
            points
                .iter()
                .flatten()
                .chain(fits.iter().flatten().flatten())
                .map(|p| p.1),
        );
        // Tick spacing is judged on the plot's size in pixels, known once the margins are.
        let (margin, x_label_area, y_label_area) = (15, 50, 70);
        let (width, height) = body.dim_in_pixel();
        let x_pixels = f64::from(width - y_label_area - 2 * margin);
        let y_pixels = f64::from(height - x_label_area - 2 * margin);
        // A label along x needs room for its width, along y only for its height.
        let (x_ticks, x_fine) = log_ticks(&x_range, x_pixels, 60.0);
        let (y_ticks, y_fine) = log_ticks(&y_range, y_pixels, 30.0);
        let mut chart = ChartBuilder::on(&body)
            .margin(margin)
            .x_label_area_size(x_label_area)
            .y_label_area_size(y_label_area)
            .build_cartesian_2d(
                x_range
                    .log_scale()
                    .with_key_points(x_ticks)
                    .with_light_points(x_fine),
                y_range
                    .log_scale()
                    .with_key_points(y_ticks)
                    .with_light_points(y_fine),
            )?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .axis_desc_style((FONT, 17))
            .label_style((FONT, 15))
            .x_label_formatter(&|x| number(*x))
            .y_label_formatter(&|y| number(*y))
            .bold_line_style(GRID)
            .light_line_style(FINE_GRID)
            .draw()?;

        let mut drawn = Vec::new();
        for ((points, fit), colour) in points.iter().zip(&fits).zip(SERIES_COLOURS.iter().cycle()) {
            draw_line(&mut chart, points, colour.stroke_width(1))?;
            chart.draw_series(
                points
                    .iter()
                    .map(|&xy| Circle::new(xy, MARKER_RADIUS, colour.filled())),
            )?;
            let pixels: Vec<_> = points.iter().map(|p| chart.backend_coord(p)).collect();
            drawn.extend(trace(&pixels));
            if let Some(ends) = fit {
                chart.draw_series(DashedLineSeries::new(
                    ends.iter().copied(),
                    8,
                    5,
                    colour.stroke_width(2),
                ))?;
                let pixels: Vec<_> = ends.iter().map(|p| chart.backend_coord(p)).collect();
                drawn.extend(trace(&pixels));
            }
        }

        let key = self.key();
        let size = key_size(root, &key, KEY_FONT)?;
        let corner = quietest_corner(chart.plotting_area().get_pixel_range(), size, &drawn);
        draw_key(root, &key, KEY_FONT, corner, true)
    }
}
