//! Profile and convergence plots, each written as a PNG (to look at) and an SVG (for the report).
//!
//! A figure is drawn by one generic `Figure::draw` over the plotters backend, called once for
//! the bitmap and once for the SVG, so both files always show the same picture.

use std::collections::HashSet;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod pictures;

use super::{PlotLabel, Series};
use crate::exact::reference::Level;
use crate::io::{write_atomic, WriteError};
use crate::snapshot::Snapshot;
use crate::study::{PeakHistory, Profile};
use pictures::{FieldFigure, PeakFigure};

/// Why a plot could not be written: the plot or file and the reason.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    #[error("{stem}: no profiles to plot")]
    NoProfiles { stem: String },
    #[error("{stem}: no positive (x, y) to plot on log axes")]
    NothingToPlot { stem: String },
    #[error("{}: cannot create the folder: {cause}", path.display())]
    Folder {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error("{}: cannot draw: {reason}", path.display())]
    Draw { path: PathBuf, reason: String },
    #[error("{}: cannot rename into place: {cause}", path.display())]
    Rename {
        path: PathBuf,
        cause: std::io::Error,
    },
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// What plotters reported while drawing (its error type is generic over the
/// backend, so it is kept as text until the file it was for is known).
#[derive(Debug)]
struct DrawFailure(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawFailure {
    fn from(error: DrawingAreaErrorKind<E>) -> Self {
        DrawFailure(error.to_string())
    }
}

type Drawn<T> = std::result::Result<T, DrawFailure>;

/// The family the vendored DejaVu Sans is registered under; there are no system fonts to fall back on.
const FONT: &str = "sans-serif";
const PROFILE_SIZE: (u32, u32) = (1200, 450);
const LOGLOG_SIZE: (u32, u32) = (800, 600);
const PANELS: [&str; 3] = ["density ρ", "velocity v", "pressure p"];
/// The quantity each of `PANELS` shows, for its unit.
const PANEL_SYMBOLS: [&str; 3] = ["rho", "v", "p"];
/// The most times one row of profile panels shows.
const TIMES_PER_ROW: usize = 4;
/// A row's height in a figure of several rows of panels.
const ROW_HEIGHT: u32 = 330;
const EXACT: RGBColor = RGBColor(220, 0, 0);
/// Okabe–Ito colours, told apart with colour blindness too.
const SERIES_COLOURS: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];
/// Reference levels stay clear of the red exact line and of the violet–green time ramp.
const LEVEL_COLOURS: [RGBColor; 4] = [
    RGBColor(90, 90, 90),
    RGBColor(230, 159, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
];
const GRID: RGBColor = RGBColor(220, 220, 220);
const FINE_GRID: RGBColor = RGBColor(242, 242, 242);
const PARTICLE_RADIUS: i32 = 2;
const MARKER_RADIUS: i32 = 4;
const KEY_FONT: f64 = 15.0;
const SWATCH_WIDTH: i32 = 28;
const KEY_PADDING: i32 = 8;

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: ρ, v and p against the profile coordinate in
/// three panels side by side, particles as dots and the exact solution as a red line (Fig. 1 of
/// the paper). All `profiles` share the panels: one profile has black dots, several are coloured
/// from violet (earliest) to green (latest). Their `levels` are dashed horizontal lines. The key
/// sits in a strip to the right, so it never hides data.
pub fn profile_plot(
    dir: &Path,
    stem: &str,
    profiles: &[Profile],
    label: &PlotLabel,
) -> Result<(), PlotError> {
    if profiles.is_empty() {
        return Err(PlotError::NoProfiles { stem: stem.into() });
    }
    write_figure(
        dir,
        stem,
        &ProfileFigure {
            profiles,
            names: &[],
            label,
        },
    )
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg` like [`profile_plot`], one profile per
/// variant (named in the key, each in its own colour) over the exact solution.
pub fn variant_profile_plot(
    dir: &Path,
    stem: &str,
    variants: &[(String, Profile)],
    label: &PlotLabel,
) -> Result<(), PlotError> {
    if variants.is_empty() {
        return Err(PlotError::NoProfiles { stem: stem.into() });
    }
    let (names, profiles): (Vec<String>, Vec<Profile>) = variants.iter().cloned().unzip();
    write_figure(
        dir,
        stem,
        &ProfileFigure {
            profiles: &profiles,
            names: &names,
            label,
        },
    )
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: log–log axes, each series as markers joined
/// by a line, its fit (if any) as a dashed line over the series' x range with the order in the
/// key. Points that are not positive cannot be shown on log axes and are left out. The key goes
/// into the corner where it covers the least of the data.
pub fn loglog_plot(
    dir: &Path,
    stem: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    label: &PlotLabel,
) -> Result<(), PlotError> {
    let figure = LogLogFigure {
        title,
        x_label,
        y_label,
        series,
        label,
    };
    if figure.points().iter().all(|points| points.is_empty()) {
        return Err(PlotError::NothingToPlot { stem: stem.into() });
    }
    write_figure(dir, stem, &figure)
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: the pressure and the reacted fraction λ of
/// one profile against its coordinate (for a detonation, the distance behind its front), in two
/// panels, particles as black dots and the exact solution as a red line, with the profile's
/// pressure levels dashed. Refused when the profile carries no reacted fraction.
pub fn reaction_plot(
    dir: &Path,
    stem: &str,
    profile: &Profile,
    label: &PlotLabel,
) -> Result<(), PlotError> {
    if profile.reacted.is_empty() {
        return Err(PlotError::NoProfiles { stem: stem.into() });
    }
    write_figure(dir, stem, &ReactionFigure { profile, label })
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: each series' y (linear) against x (log),
/// as markers joined by a line, and a dashed horizontal level, e.g. a detonation's measured speed
/// against the resolution, and the exact speed.
pub fn level_plot(
    dir: &Path,
    stem: &str,
    text: [&str; 3],
    series: &[Series],
    level: (&str, f64),
    label: &PlotLabel,
) -> Result<(), PlotError> {
    let [title, x_label, y_label] = text;
    let figure = LevelFigure {
        title,
        x_label,
        y_label,
        series,
        level,
        label,
    };
    if figure.points().iter().all(|points| points.is_empty()) {
        return Err(PlotError::NothingToPlot { stem: stem.into() });
    }
    write_figure(dir, stem, &figure)
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: a 2D blast's particles (a slice through
/// the middle of a 3D one) coloured by density with a colour bar, beside the radial density
/// `profile` against the exact solution.
pub fn field_plot(
    dir: &Path,
    stem: &str,
    snapshot: &Snapshot,
    profile: &Profile,
    label: &PlotLabel,
) -> Result<(), PlotError> {
    if snapshot.dim < 2 || snapshot.is_empty() {
        return Err(PlotError::NoProfiles { stem: stem.into() });
    }
    write_figure(
        dir,
        stem,
        &FieldFigure {
            snapshot,
            profile,
            label,
        },
    )
}

/// Writes `<dir>/<stem>.png` and `<dir>/<stem>.svg`: the largest ρ, |v| and p of each case
/// against time, a line per particle count, with `levels` (e.g. the CJ state) dashed.
pub fn peak_plot(
    dir: &Path,
    stem: &str,
    peaks: &[PeakHistory],
    levels: &[Level],
    label: &PlotLabel,
) -> Result<(), PlotError> {
    if peaks.is_empty() {
        return Err(PlotError::NoProfiles { stem: stem.into() });
    }
    write_figure(
        dir,
        stem,
        &PeakFigure {
            peaks,
            levels,
            label,
        },
    )
}

/// A picture that can be drawn on any plotters backend.
trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static;
}

fn write_figure<F: Figure>(dir: &Path, stem: &str, figure: &F) -> Result<(), PlotError> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|cause| PlotError::Folder {
        path: dir.to_path_buf(),
        cause,
    })?;

    // BitMapBackend picks the encoder from the extension, so the temporary name ends in .png.
    let png = dir.join(format!("{stem}.png"));
    let temporary = dir.join(format!(".{stem}.{}.tmp.png", std::process::id()));
    let written = paint(BitMapBackend::new(&temporary, figure.size()), figure)
        .map_err(|DrawFailure(reason)| PlotError::Draw {
            path: png.clone(),
            reason,
        })
        .and_then(|()| {
            std::fs::rename(&temporary, &png).map_err(|cause| PlotError::Rename {
                path: png.clone(),
                cause,
            })
        });
    if written.is_err() {
        // Best effort: the error that matters is the one returned below.
        let _ = std::fs::remove_file(&temporary);
    }
    written?;

    let svg_path = dir.join(format!("{stem}.svg"));
    let mut svg = String::new();
    paint(SVGBackend::with_string(&mut svg, figure.size()), figure).map_err(
        |DrawFailure(reason)| PlotError::Draw {
            path: svg_path.clone(),
            reason,
        },
    )?;
    Ok(write_atomic(&svg_path, svg.as_bytes())?)
}

fn paint<DB: DrawingBackend>(backend: DB, figure: &impl Figure) -> Drawn<()>
where
    DB::ErrorType: 'static,
{
    let root = backend.into_drawing_area();
    root.fill(&WHITE)?;
    figure.draw(&root)?;
    root.present()?;
    Ok(())
}

fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        let registered = plotters::style::register_font(
            FONT,
            FontStyle::Normal,
            include_bytes!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/assets/fonts/DejaVuSans.ttf"
            )),
        );
        // The font is compiled in, so this can only fail on a corrupted checkout.
        assert!(
            registered.is_ok(),
            "assets/fonts/DejaVuSans.ttf is not a usable font"
        );
    });
}

struct ProfileFigure<'a> {
    profiles: &'a [Profile],
    /// One name per profile (variants at one time), or none (one run's profiles over time).
    names: &'a [String],
    label: &'a PlotLabel,
}

impl ProfileFigure<'_> {
    /// Profile i's colour: a variant's series colour, else its place in time.
    fn colour(&self, i: usize) -> RGBColor {
        if self.names.is_empty() {
            time_colour(i, self.profiles.len())
        } else {
            SERIES_COLOURS[i % SERIES_COLOURS.len()]
        }
    }

    fn title(&self) -> String {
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
    fn levels(&self) -> Vec<&Level> {
        let mut levels: Vec<&Level> = Vec::new();
        for level in self.profiles.iter().flat_map(|p| &p.levels) {
            if !levels.contains(&level) {
                levels.push(level);
            }
        }
        levels
    }

    /// Levels that share a name (one state across the three panels) share a colour.
    fn level_colour(&self, level: &Level) -> RGBColor {
        let mut names: Vec<&str> = Vec::new();
        for other in self.levels() {
            if !names.contains(&other.name.as_str()) {
                names.push(&other.name);
            }
        }
        let index = names.iter().position(|&name| name == level.name);
        LEVEL_COLOURS[index.unwrap_or(0) % LEVEL_COLOURS.len()]
    }

    fn key(&self) -> Vec<KeyEntry> {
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
    fn rows(&self) -> Vec<Range<usize>> {
        let n = self.profiles.len();
        let rows = n.div_ceil(TIMES_PER_ROW).max(1);
        let per_row = n.div_ceil(rows);
        (0..rows)
            .map(|r| r * per_row..((r + 1) * per_row).min(n))
            .collect()
    }

    fn draw_panel<DB: DrawingBackend>(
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
struct Panel {
    caption: String,
    x_desc: String,
    dots: Vec<(Vec<(f64, f64)>, RGBColor)>,
    lines: Vec<(Vec<(f64, f64)>, ShapeStyle)>,
    levels: Vec<(f64, RGBColor)>,
    dots_on_top: bool,
}

fn draw_panel<DB: DrawingBackend>(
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

struct LogLogFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series],
    label: &'a PlotLabel,
}

impl LogLogFigure<'_> {
    /// Per series, the points a log axis can show.
    fn points(&self) -> Vec<Vec<(f64, f64)>> {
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
    fn fit_lines(&self, points: &[Vec<(f64, f64)>]) -> Vec<Option<[(f64, f64); 2]>> {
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

    fn key(&self) -> Vec<KeyEntry> {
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

/// The area under a plot's title and the subtitle naming the run.
/// The title of a figure of one run: scene, kernel, N, the `times` shown, revision.
fn run_title(label: &PlotLabel, times: &str) -> String {
    let PlotLabel {
        scene,
        kernel,
        particles,
        revision,
        ..
    } = label;
    format!("{scene} · {kernel} kernel · N = {particles} · {times} · rev {revision}")
}

fn titled_with_label<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    label: &PlotLabel,
) -> Drawn<DrawingArea<DB, Shift>>
where
    DB::ErrorType: 'static,
{
    let PlotLabel {
        scene,
        kernel,
        particles,
        revision,
        ..
    } = label;
    let subtitle = format!("{scene} · {kernel} kernel · N ≤ {particles} · rev {revision}");
    Ok(root
        .titled(title, (FONT, fitting_font(root, title, 22.0)?))?
        .titled(&subtitle, (FONT, fitting_font(root, &subtitle, 15.0)?))?)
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

struct ReactionFigure<'a> {
    profile: &'a Profile,
    label: &'a PlotLabel,
}

impl Figure for ReactionFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 450)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Drawn<()>
    where
        DB::ErrorType: 'static,
    {
        let profile = self.profile;
        let title = run_title(self.label, &format!("t = {}", number(profile.time)));
        let body = root.titled(&title, (FONT, fitting_font(root, &title, 20.0)?))?;
        let mut names: Vec<&str> = Vec::new();
        for level in profile.levels.iter().filter(|l| l.panel == 2) {
            if !names.contains(&level.name.as_str()) {
                names.push(&level.name);
            }
        }
        let colour = |name: &str| {
            let index = names.iter().position(|&n| n == name).unwrap_or(0);
            LEVEL_COLOURS[index % LEVEL_COLOURS.len()]
        };
        let mut key = vec![
            KeyEntry::new(Mark::Dot(BLACK), "SPH particles"),
            KeyEntry::new(Mark::Line(EXACT), "exact"),
        ];
        key.extend(
            names
                .iter()
                .map(|&name| KeyEntry::new(Mark::Dashed(colour(name)), name)),
        );
        let (body_width, _) = body.dim_in_pixel();
        let (key_width, _) = key_size(&body, &key, KEY_FONT)?;
        let (panels, strip) = body.split_horizontally(body_width as i32 - key_width - 10);
        let x_range = linear_range(
            profile
                .particles
                .iter()
                .chain(&profile.exact)
                .map(|row| row[0]),
        );
        let pairs = |rows: &[[f64; 2]]| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|r| (r[0], r[1]))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect()
        };
        let contents = [
            Panel {
                caption: self.label.axis(PANELS[2], PANEL_SYMBOLS[2]),
                x_desc: self.label.axis(profile.coordinate, profile.coordinate),
                dots: vec![(finite(&profile.particles, 3).collect(), BLACK)],
                lines: vec![(finite(&profile.exact, 3).collect(), EXACT.stroke_width(2))],
                levels: profile
                    .levels
                    .iter()
                    .filter(|l| l.panel == 2)
                    .map(|l| (l.value, colour(&l.name)))
                    .collect(),
                dots_on_top: false,
            },
            Panel {
                caption: "reacted fraction λ".into(),
                x_desc: self.label.axis(profile.coordinate, profile.coordinate),
                dots: vec![(pairs(&profile.reacted), BLACK)],
                lines: vec![(pairs(&profile.reacted_exact), EXACT.stroke_width(2))],
                levels: Vec::new(),
                dots_on_top: false,
            },
        ];
        for (area, content) in panels.split_evenly((1, 2)).iter().zip(&contents) {
            draw_panel(area, content, x_range.clone())?;
        }
        draw_key(&strip, &key, KEY_FONT, (0, 36), false)
    }
}

struct LevelFigure<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series],
    level: (&'a str, f64),
    label: &'a PlotLabel,
}

impl LevelFigure<'_> {
    /// Per series, the points a log x axis can show.
    fn points(&self) -> Vec<Vec<(f64, f64)>> {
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

/// How a key entry's sample is drawn.
#[derive(Clone, Copy)]
enum Mark {
    Dot(RGBColor),
    Line(RGBColor),
    Dashed(RGBColor),
    LineWithMarker(RGBColor),
}

struct KeyEntry {
    mark: Mark,
    text: String,
}

impl KeyEntry {
    fn new(mark: Mark, text: impl Into<String>) -> Self {
        Self {
            mark,
            text: text.into(),
        }
    }
}

/// The largest size up to `preferred` at which `text` fits across `area`, so that a long
/// revision cannot run off the edge.
fn fitting_font<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    preferred: f64,
) -> Drawn<f64>
where
    DB::ErrorType: 'static,
{
    let (width, _) = area.estimate_text_size(text, &TextStyle::from((FONT, preferred)))?;
    let available = f64::from(area.dim_in_pixel().0) - 2.0 * f64::from(KEY_PADDING);
    Ok(preferred.min(preferred * available / f64::from(width.max(1))))
}

fn row_height(font: f64) -> i32 {
    (font * 1.5).round() as i32
}

/// Width and height of the key drawn by [`draw_key`], padding included.
fn key_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    key: &[KeyEntry],
    font: f64,
) -> Drawn<(i32, i32)>
where
    DB::ErrorType: 'static,
{
    let style = TextStyle::from((FONT, font));
    let mut text_width = 0;
    for entry in key {
        text_width = text_width.max(area.estimate_text_size(&entry.text, &style)?.0 as i32);
    }
    Ok((
        2 * KEY_PADDING + SWATCH_WIDTH + KEY_PADDING + text_width,
        2 * KEY_PADDING + row_height(font) * key.len() as i32,
    ))
}

/// Draws the key with its top-left corner at `origin`, on a framed white box if `boxed`.
fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    key: &[KeyEntry],
    font: f64,
    (x, y): (i32, i32),
    boxed: bool,
) -> Drawn<()>
where
    DB::ErrorType: 'static,
{
    if boxed {
        let (width, height) = key_size(area, key, font)?;
        let corners = [(x, y), (x + width, y + height)];
        area.draw(&Rectangle::new(corners, WHITE.mix(0.9).filled()))?;
        area.draw(&Rectangle::new(corners, BLACK.mix(0.4)))?;
    }
    let style = TextStyle::from((FONT, font)).pos(Pos::new(HPos::Left, VPos::Center));
    let row = row_height(font);
    let left = x + KEY_PADDING;
    let right = left + SWATCH_WIDTH;
    for (i, entry) in key.iter().enumerate() {
        let middle = y + KEY_PADDING + row * i as i32 + row / 2;
        let line = [(left, middle), (right, middle)];
        let centre = ((left + right) / 2, middle);
        match entry.mark {
            Mark::Dot(colour) => area.draw(&Circle::new(centre, 3, colour.filled()))?,
            Mark::Line(colour) => area.draw(&PathElement::new(line, colour.stroke_width(2)))?,
            Mark::Dashed(colour) => {
                area.draw(&DashedPathElement::new(line, 6, 4, colour.stroke_width(2)))?
            }
            Mark::LineWithMarker(colour) => {
                area.draw(&PathElement::new(line, colour.stroke_width(1)))?;
                area.draw(&Circle::new(centre, MARKER_RADIUS, colour.filled()))?;
            }
        }
        area.draw_text(&entry.text, &style, (right + KEY_PADDING, middle))?;
    }
    Ok(())
}

/// Top-left corner, inside the plot, where a key of `size` covers the fewest `drawn` pixels;
/// ties go to the upper right, then upper left.
fn quietest_corner(
    (xs, ys): (Range<i32>, Range<i32>),
    (width, height): (i32, i32),
    drawn: &[(i32, i32)],
) -> (i32, i32) {
    let inset = 8;
    let (left, right) = (xs.start + inset, xs.end - inset - width);
    let (top, bottom) = (ys.start + inset, ys.end - inset - height);
    // Markers reach MARKER_RADIUS past their centre.
    let reach = MARKER_RADIUS + 2;
    let covered = |&(x, y): &(i32, i32)| {
        drawn
            .iter()
            .filter(|&&(px, py)| {
                (x - reach..x + width + reach).contains(&px)
                    && (y - reach..y + height + reach).contains(&py)
            })
            .count()
    };
    [(right, top), (left, top), (left, bottom), (right, bottom)]
        .into_iter()
        .min_by_key(covered)
        .expect("four candidate corners")
}

/// Draws a polyline in pieces, split where on screen it turns back by more than a right angle:
/// plotters widens a thick line by mitring every corner, and where a line doubles back (up a
/// jump and straight down again, like the exact solution at a detonation front) the mitre
/// becomes a spike right across the plot.
fn draw_lines<DB, X, Y>(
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

fn draw_line<DB, X, Y>(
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
fn trace(path: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut pixels = path.to_vec();
    for pair in path.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        let steps = (x1 - x0).abs().max((y1 - y0).abs()) / 4 + 1;
        pixels.extend((1..steps).map(|k| (x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps)));
    }
    pixels
}

/// (coordinate, column) of each row that can be drawn: NaN or ∞ has no pixel.
fn finite(rows: &[[f64; 4]], column: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
    rows.iter()
        .map(move |row| (row[0], row[column]))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
}

fn loggable(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

/// Dot colour of profile `i` of `n`: black for a single time (the paper's style), otherwise
/// a violet–blue–green ramp (the darker part of viridis) in time order.
fn time_colour(i: usize, n: usize) -> RGBColor {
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

fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |range, v| match range {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// The finite data plus 5 % either side. A constant (v = 0 everywhere at t = 0, say) gets a
/// band around it instead of an empty axis.
fn linear_range(values: impl Iterator<Item = f64>) -> Range<f64> {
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
fn log_range(values: impl Iterator<Item = f64>) -> Range<f64> {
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
fn log_ticks(range: &Range<f64>, pixels: f64, min_gap: f64) -> (Vec<f64>, Vec<f64>) {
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
fn snap_to_zero(value: f64, span: f64) -> f64 {
    if value.abs() < 1e-9 * span {
        0.0
    } else {
        value
    }
}

/// At most four significant digits without trailing zeros, in scientific notation outside
/// [10⁻³, 10⁵) so that SI values (p ~ 10¹⁰ Pa, t ~ 10⁻⁵ s) stay short.
fn number(value: f64) -> String {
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

fn trim_zeros(text: &str) -> &str {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(0.2), "0.2");
        assert_eq!(number(0.1 + 0.2), "0.3");
        assert_eq!(number(1234.56), "1235");
        assert_eq!(number(800.0), "800");
        assert_eq!(number(0.001), "0.001");
        assert_eq!(number(2.5e-6), "2.5e-6");
        assert_eq!(number(-1.25e10), "-1.25e10");
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(linear_range([0.0, 0.0].into_iter()), -1.0..1.0);
        let r = linear_range([2.0, 2.0].into_iter());
        assert!(r.start < 2.0 && r.end > 2.0);
        let r = log_range([-1.0, 0.0, 5.0, 5.0, f64::NAN].into_iter());
        assert!(r.start > 0.0 && r.start < 5.0 && r.end > 5.0);
        assert_eq!(log_range([0.0, -3.0].into_iter()), 1.0..10.0);
    }

    #[test]
    fn narrow_log_ranges_still_get_labels() {
        let (labels, _) = log_ticks(&(0.021..0.09), 450.0, 30.0);
        assert!(labels.len() >= 3, "{labels:?}");
        let (labels, _) = log_ticks(&(80.0..500.0), 700.0, 60.0);
        assert_eq!(labels.len(), 4, "{labels:?}");
        let (labels, fine) = log_ticks(&(1e-12..1e12), 700.0, 60.0);
        assert!((2..=9).contains(&labels.len()), "{labels:?}");
        assert!(fine.is_empty());
    }

    #[test]
    fn key_avoids_the_data() {
        // Data along the top edge: the key belongs at the bottom.
        let drawn: Vec<_> = (0..100).map(|x| (x * 8, 20)).collect();
        let corner = quietest_corner((0..800, 0..600), (200, 100), &drawn);
        assert!(corner.1 > 300, "{corner:?}");
    }
}
