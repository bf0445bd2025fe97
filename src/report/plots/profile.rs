//! The profile figures: ρ, v and p against the profile coordinate, the
//! particles over the exact solution, at one or several times (small
//! multiples), or every variant at one time.

use super::*;

pub(super) struct ProfileFigure<'a> {
    pub(super) profiles: &'a [Profile],
    /// One name per profile (variants at one time), or none (one run's profiles over time).
    pub(super) names: &'a [String],
    pub(super) label: &'a PlotLabel,
}

impl ProfileFigure<'_> {
    /// Profile i's colour: a variant's series colour, else its place in time.
    pub(super) fn colour(&self, i: usize) -> RGBColor {
        if self.names.is_empty() {
            time_colour(i, self.profiles.len())
        } else {
            SERIES_COLOURS[i % SERIES_COLOURS.len()]
        }
    }

    pub(super) fn title(&self) -> String {
        let mut times: Vec<String> = self.profiles.iter().map(|p| number(p.time)).collect();
        times.dedup();
        let times = match times.as_slice() {
            [first, .., last] if times.len() > 4 => {
                format!("t = {first} … {last} ({} times)", times.len())
            }
            _ => format!("t = {}", times.join(", ")),
        };
        run_title(self.label, &times)
    }

    /// Each reference level once, however many profiles repeat it.
    pub(super) fn levels(&self) -> Vec<&Level> {
        let mut levels: Vec<&Level> = Vec::new();
        for level in self.profiles.iter().flat_map(|p| &p.levels) {
            if !levels.contains(&level) {
                levels.push(level);
            }
        }
        levels
    }

    /// Levels that share a name (one state across the three panels) share a colour.
    pub(super) fn level_colour(&self, level: &Level) -> RGBColor {
        let mut names: Vec<&str> = Vec::new();
        for other in self.levels() {
            if !names.contains(&other.name.as_str()) {
                names.push(&other.name);
            }
        }
        let index = names.iter().position(|&name| name == level.name);
        LEVEL_COLOURS[index.unwrap_or(0) % LEVEL_COLOURS.len()]
    }

    pub(super) fn key(&self) -> Vec<KeyEntry> {
        let n = self.profiles.len();
        let mut key: Vec<KeyEntry> = if !self.names.is_empty() {
            self.names
                .iter()
                .enumerate()
                .map(|(i, name)| KeyEntry::new(Mark::Dot(self.colour(i)), name))
                .collect()
        } else if n == 1 {
            vec![KeyEntry::new(Mark::Dot(BLACK), "SPH particles")]
        } else {
            self.profiles
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    KeyEntry::new(Mark::Dot(self.colour(i)), format!("t = {}", number(p.time)))
                })
                .collect()
        };
        if self.profiles.iter().any(|p| !p.exact.is_empty()) {
            key.push(KeyEntry::new(Mark::Line(EXACT), "exact"));
        }
        for level in self.levels() {
            if !key.iter().any(|entry| entry.text == level.name) {
                key.push(KeyEntry::new(
                    Mark::Dashed(self.level_colour(level)),
                    &level.name,
                ));
            }
        }
        key
    }

    /// The profiles each row of panels shows: a time series is split into
    /// rows of a few times each (small multiples), so that no panel is crowded.
    pub(super) fn rows(&self) -> Vec<Range<usize>> {
        let n = self.profiles.len();
        let rows = n.div_ceil(TIMES_PER_ROW).max(1);
        let per_row = n.div_ceil(rows);
        (0..rows)
            .map(|r| r * per_row..((r + 1) * per_row).min(n))
            .collect()
    }

    pub(super) fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: usize,
        shown: Range<usize>,
        x_range: Range<f64>,
    ) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        // Rows are (coordinate, ρ, v, p), so panel k plots column k + 1.
        let column = panel + 1;
        // several profiles: the particles over thin exact lines, so both stay legible
        let crowded = self.profiles.len() > 1;
        let exact = EXACT.stroke_width(if crowded { 1 } else { 2 });
        let content = Panel {
            caption: self.label.axis(PANELS[panel], PANEL_SYMBOLS[panel]),
            x_desc: self
                .label
                .axis(self.profiles[0].coordinate, self.profiles[0].coordinate),
            dots: shown
                .clone()
                .map(|i| {
                    (
                        finite(&self.profiles[i].particles, column).collect(),
                        self.colour(i),
                    )
                })
                .collect(),
            lines: shown
                .map(|i| (finite(&self.profiles[i].exact, column).collect(), exact))
                .collect(),
            levels: self
                .levels()
                .into_iter()
                .filter(|l| l.panel == panel)
                .map(|l| (l.value, self.level_colour(l)))
                .collect(),
            dots_on_top: crowded,
        };
        draw_panel(area, &content, x_range)
    }
}

/// What one linear panel shows: dots per series in their colours, lines
/// (the exact solution, a series' trend) and dashed horizontal levels. Lines
/// go over the dots (where they agree the line stays visible) unless
/// `dots_on_top`, for crowded panels where the particles are what is looked at.
pub(super) struct Panel {
    pub(super) caption: String,
    pub(super) x_desc: String,
    pub(super) dots: Vec<(Vec<(f64, f64)>, RGBColor)>,
    pub(super) lines: Vec<(Vec<(f64, f64)>, ShapeStyle)>,
    pub(super) levels: Vec<(f64, RGBColor)>,
    pub(super) dots_on_top: bool,
}

pub(super) fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_range: Range<f64>,
) -> Drawn<()>
where
    DB::ErrorType: 'static,
{
    let y_range = linear_range(
        panel
            .dots
            .iter()
            .flat_map(|(dots, _)| dots)
            .chain(panel.lines.iter().flat_map(|(line, _)| line))
            .map(|xy| xy.1)
            .chain(panel.levels.iter().map(|l| l.0)),
    );
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, (FONT, 18))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(62)
        .build_cartesian_2d(x_range.clone(), y_range)?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_desc)
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 14))
        .x_labels(6)
        .y_labels(7)
        .max_light_lines(4)
        .x_label_formatter(&|x| number(snap_to_zero(*x, x_span)))
        .y_label_formatter(&|y| number(snap_to_zero(*y, y_span)))
        .bold_line_style(GRID)
        .light_line_style(FINE_GRID)
        .draw()?;

    if panel.dots_on_top {
        draw_lines(&mut chart, &panel.lines)?;
    }
    for (dots, colour) in &panel.dots {
        // Dots on the same pixel look like one, so each is drawn once: that changes nothing
        // on screen and keeps the SVG of a million-particle run small.
        let mut seen = HashSet::new();
        let dots: Vec<_> = dots
            .iter()
            .copied()
            .filter(|xy| seen.insert(chart.backend_coord(xy)))
            .collect();
        let style = colour.filled();
        chart.draw_series(
            dots.into_iter()
                .map(|xy| Circle::new(xy, PARTICLE_RADIUS, style)),
        )?;
    }
    if !panel.dots_on_top {
        draw_lines(&mut chart, &panel.lines)?;
    }
    for &(value, colour) in &panel.levels {
        chart.draw_series(DashedLineSeries::new(
            [(x_range.start, value), (x_range.end, value)],
            8,
            5,
            colour.stroke_width(2),
        ))?;
    }
    Ok(())
}

impl Figure for ProfileFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (width, height) = PROFILE_SIZE;
        match self.rows().len() as u32 {
            1 => (width, height),
            rows => (width, 60 + rows * ROW_HEIGHT),
        }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let title = self.title();
        let body = root.titled(&title, (FONT, fitting_font(root, &title, 20.0)?))?;
        let key = self.key();
        let (body_width, body_height) = body.dim_in_pixel();
        // Level with the top of the panels' plots, below their captions.
        let key_top = 36;
        // Shrink the key's font only when a long series of times would not fit the strip.
        let rows = f64::from(body_height) - f64::from(key_top + 2 * KEY_PADDING);
        let font = KEY_FONT.min(rows / key.len() as f64 / 1.5);
        let (key_width, _) = key_size(&body, &key, font)?;
        let (panels, strip) = body.split_horizontally(body_width as i32 - key_width - 10);

        let x_range = linear_range(
            self.profiles
                .iter()
                .flat_map(|p| p.particles.iter().chain(&p.exact))
                .map(|row| row[0]),
        );
        let rows = self.rows();
        let areas = panels.split_evenly((rows.len(), 3));
        for (k, area) in areas.iter().enumerate() {
            let (row, panel) = (k / 3, k % 3);
            self.draw_panel(area, panel, rows[row].clone(), x_range.clone())?;
        }
        draw_key(&strip, &key, font, (0, key_top), false)
    }
}
