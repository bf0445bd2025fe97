//! What the studies show: plots (plotters, PNG and SVG) and the Markdown report.

pub mod markdown;
pub mod pair_ceiling;
pub mod performance;
pub mod plots;

use crate::metrics::PowerLawFit;
use crate::scene::Units;

/// One line of a log–log plot: measured points and, optionally, their fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub fit: Option<PowerLawFit>,
}

/// What every plot states about where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotLabel {
    pub scene: String,
    pub kernel: String,
    pub particles: usize,
    pub revision: String,
    /// The scene's units, shown on the axes; none: dimensionless.
    pub units: Option<Units>,
}

impl PlotLabel {
    /// An axis' `text` with the unit of the quantity `symbol` (`rho`, `x`,
    /// …) in brackets, where the scene has units.
    pub fn axis(&self, text: &str, symbol: &str) -> String {
        match self.units.map(|units| units.of(symbol)) {
            Some(unit) if !unit.is_empty() => format!("{text} [{unit}]"),
            _ => text.to_string(),
        }
    }
}
