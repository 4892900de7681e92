//! Number and row formatting shared by the tables and `report.md`.

use crate::paper_results::PaperTerm;
use crate::pipeline::results::TermResult;
use std::fmt::Write as _;

pub(super) fn relative(run: f64, paper: f64) -> f64 {
    (run - paper) / paper.abs()
}

pub(super) fn phase_difference_deg(run: f64, paper: f64) -> f64 {
    let mut d = (run - paper).rem_euclid(360.0);
    if d > 180.0 {
        d -= 360.0;
    }
    d
}

pub(super) fn period_text(t: &TermResult) -> String {
    match &t.short_period {
        Some(s) => format!("{:.4} days", s.period_days),
        None if t.period_years.abs() > 1e6 => format!("{:.2e}", t.period_years),
        None => format!("{:.5}", t.period_years),
    }
}

/// One "paper" row under a decomposition table: number, amplitude (scaled as printed),
/// phase, period, label, then `tail` (the cause, or why the row is unmatched).
pub(super) fn paper_row(s: &mut String, p: &PaperTerm, printed_scale: f64, tail: &str) {
    let _ = writeln!(
        s,
        "    paper {:>2} {:>14.8} {:>10.2} {:>18} {:<28} {}",
        p.number,
        p.amplitude * printed_scale,
        p.phase_deg,
        paper_period_text(p),
        p.label,
        tail
    );
}

pub(super) fn paper_period_text(p: &PaperTerm) -> String {
    if p.period_in_days {
        format!("{} days", p.period)
    } else if p.period.abs() > 1e6 {
        format!("{:.2e}", p.period)
    } else {
        format!("{}", p.period)
    }
}

pub(super) fn scale_text(scale: f64) -> String {
    if scale == 1.0 {
        String::new()
    } else {
        format!(" ×10^{}", scale.log10().round() as i32)
    }
}
