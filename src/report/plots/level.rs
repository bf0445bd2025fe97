//! A quantity against a resolution beside a level it should reach.

use super::*;

pub(super) struct LevelFigure<'a> {
    pub(super) title: &'a str,
    pub(super) x_label: &'a str,
    pub(super) y_label: &'a str,
    pub(super) series: &'a [Series],
    pub(super) level: (&'a str, f64),
    pub(super) label: &'a PlotLabel,
}

impl LevelFigure<'_> {
    /// Per series, the points a log x axis can show.
    pub(super) fn points(&self) -> Vec<Vec<(f64, f64)>> {
        self.series
            .iter()
            .map(|s| {
                s.x.iter()
                    .zip(&s.y)
                    .map(|(&x, &y)| (x, y))
                    .filter(|&(x, y)| loggable(x) && y.is_finite())
                    .collect()
            })
            .collect()
    }
}

impl Figure for LevelFigure<'_> {
    fn size(&self) -> (u32, u32) {
        LOGLOG_SIZE
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let body = titled_with_label(root, self.title, self.label)?;
        let points = self.points();
        let x_range = log_range(points.iter().flatten().map(|p| p.0));
        let y_range = linear_range(points.iter().flatten().map(|p| p.1).chain([self.level.1]));
        let y_span = y_range.end - y_range.start;
        let (margin, x_label_area, y_label_area) = (15, 50, 70);
        let (width, _) = body.dim_in_pixel();
        let x_pixels = f64::from(width - y_label_area - 2 * margin);
        let (x_ticks, x_fine) = log_ticks(&x_range, x_pixels, 60.0);
        let mut chart = ChartBuilder::on(&body)
            .margin(margin)
            .x_label_area_size(x_label_area)
            .y_label_area_size(y_label_area)
            .build_cartesian_2d(
                x_range
                    .clone()
                    .log_scale()
                    .with_key_points(x_ticks)
                    .with_light_points(x_fine),
                y_range,
            )?;
        chart
            .configure_mesh()
            .x_desc(self.x_label)
            .y_desc(self.y_label)
            .axis_desc_style((FONT, 17))
            .label_style((FONT, 15))
            .y_labels(7)
            .x_label_formatter(&|x| number(*x))
            .y_label_formatter(&|y| number(snap_to_zero(*y, y_span)))
            .bold_line_style(GRID)
            .light_line_style(FINE_GRID)
            .draw()?;
        let level_colour = LEVEL_COLOURS[0];
        chart.draw_series(DashedLineSeries::new(
            [(x_range.start, self.level.1), (x_range.end, self.level.1)],
            8,
            5,
            level_colour.stroke_width(2),
        ))?;
        let mut drawn = Vec::new();
        let level_pixels: Vec<_> = [(x_range.start, self.level.1), (x_range.end, self.level.1)]
            .iter()
            .map(|p| chart.backend_coord(p))
            .collect();
        drawn.extend(trace(&level_pixels));
        let mut key = Vec::new();
        for ((points, s), colour) in points
            .iter()
            .zip(self.series)
            .zip(SERIES_COLOURS.iter().cycle())
        {
            draw_line(&mut chart, points, colour.stroke_width(1))?;
            chart.draw_series(
                points
                    .iter()
                    .map(|&xy| Circle::new(xy, MARKER_RADIUS, colour.filled())),
            )?;
            let pixels: Vec<_> = points.iter().map(|p| chart.backend_coord(p)).collect();
            drawn.extend(trace(&pixels));
            key.push(KeyEntry::new(Mark::LineWithMarker(*colour), &s.name));
        }
        key.push(KeyEntry::new(Mark::Dashed(level_colour), self.level.0));
        let size = key_size(root, &key, KEY_FONT)?;
        let corner = quietest_corner(chart.plotting_area().get_pixel_range(), size, &drawn);
        draw_key(root, &key, KEY_FONT, corner, true)
    }
}
