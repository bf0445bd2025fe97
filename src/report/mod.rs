//! What the studies show: plots (plotters, PNG and SVG) and the Markdown report.

pub mod markdown;
pub mod pair_ceiling;
pub mod performance;
pub mod plots;

use crate::metrics::PowerLawFit;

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
}
