//! The figures' keys: what each line or mark is, in the quietest corner.

use super::*;

/// How a key entry's sample is drawn.
#[derive(Clone, Copy)]
pub(super) enum Mark {
    Dot(RGBColor),
    Line(RGBColor),
    Dashed(RGBColor),
    LineWithMarker(RGBColor),
}

pub(super) struct KeyEntry {
    pub(super) mark: Mark,
    pub(super) text: String,
}

impl KeyEntry {
    pub(super) fn new(mark: Mark, text: impl Into<String>) -> Self {
        Self {
            mark,
            text: text.into(),
        }
    }
}

/// The largest size up to `preferred` at which `text` fits across `area`, so that a long
/// revision cannot run off the edge.
pub(super) fn fitting_font<DB: DrawingBackend>(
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

pub(super) fn row_height(font: f64) -> i32 {
    (font * 1.5).round() as i32
}

/// Width and height of the key drawn by [`draw_key`], padding included.
pub(super) fn key_size<DB: DrawingBackend>(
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
pub(super) fn draw_key<DB: DrawingBackend>(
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
pub(super) fn quietest_corner(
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
