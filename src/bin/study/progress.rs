//! What the driver shows while it works: on a terminal a bar per sweep
//! (case i of n, its simulated time and steps, the time left) or per run,
//! and everywhere a line per finished case. Quiet in CI.

use blastsph::study;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

/// A bar on a terminal outside CI, else a hidden one.
fn bar(template: &str) -> ProgressBar {
    let bar = if std::io::stderr().is_terminal() && std::env::var_os("CI").is_none() {
        ProgressBar::new(0)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(template)
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar
}

/// Ticks of the bar per case (or per run): the simulated time's share.
const PER_CASE: u64 = 1000;

/// Follows one run: simulated time, steps and the time left.
pub struct RunProgress {
    bar: ProgressBar,
    end: f64,
}

impl RunProgress {
    /// A bar for a run to `end`, labelled `label`.
    pub fn new(label: &str, end: f64) -> Self {
        let bar = bar("{prefix:>20} [{bar:30}] {msg}, {eta} left");
        bar.set_length(PER_CASE);
        bar.set_prefix(label.to_string());
        Self { bar, end }
    }

    /// The run has reached `time` after `steps` steps.
    pub fn show(&self, time: f64, steps: u64) {
        self.bar
            .set_position((PER_CASE as f64 * time / self.end) as u64);
        self.bar
            .set_message(format!("t = {time:.3e} / {:.3e}, {steps} steps", self.end));
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Follows a sweep's cases: on a terminal a bar (case i of n, its simulated
/// time and steps, the time left), and a line per finished case.
pub struct CaseProgress {
    bar: ProgressBar,
}

impl CaseProgress {
    /// A bar for the cases to come.
    pub fn new() -> Self {
        Self {
            bar: bar("{prefix:>28} [{bar:30}] {msg}, {eta} left"),
        }
    }

    /// Shows what a sweep reports of a case.
    pub fn show(&self, event: study::Progress) {
        match event {
            study::Progress::Running {
                case,
                cases,
                label,
                time,
                end,
                steps,
            } => {
                self.bar.set_length(cases as u64 * PER_CASE);
                self.bar.set_prefix(label.to_string());
                self.bar.set_position(
                    (case as u64 - 1) * PER_CASE + (PER_CASE as f64 * time / end) as u64,
                );
                self.bar.set_message(format!(
                    "case {case}/{cases}: t = {time:.3e} / {end:.3e}, {steps} steps"
                ));
            }
            study::Progress::Finished {
                case,
                cases,
                label,
                summary,
                reused,
            } => {
                let how = if reused {
                    "kept from an earlier run".to_string()
                } else {
                    format!("{:.1} s", summary.wall_seconds)
                };
                let error = summary
                    .l1
                    .map(|l1| format!(", L1(rho) {:.4e}", l1.rho))
                    .unwrap_or_default();
                let stopped = if summary.stopped.is_some() {
                    ", stopped"
                } else {
                    ""
                };
                self.bar.set_position(case as u64 * PER_CASE);
                let line = format!(
                    "[{case}/{cases}] {label}: {} steps, {how}{error}{stopped}",
                    summary.steps
                );
                // a hidden bar prints nothing: the line goes to stdout then
                if self.bar.is_hidden() {
                    println!("{line}");
                } else {
                    self.bar.println(line);
                }
            }
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
