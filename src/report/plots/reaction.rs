//! The reaction zone: pressure and reacted fraction behind a front.

use super::*;

pub(super) struct ReactionFigure<'a> {
    pub(super) profile: &'a Profile,
    pub(super) label: &'a PlotLabel,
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
