//! The figures: Fig. "Numerical simulation of Titan's obliquity over 9000 years" (panels
//! P and σ, ρ, J, K against time; Fig. titdr with C/MR² = 0.35) and one amplitude spectrum
//! per decomposed variable with the identified lines labelled.

use super::{PipelineError, PipelineOutput, Variable};
use crate::celestial::rotation::run::Column;
use crate::plot::{
    amplitude_spectrum, draw_spectrum, draw_time_series, render_png, LineMarker, SpectrumFigure,
    SpectrumPanel, TracePanel, XAxis,
};
use std::path::{Path, PathBuf};

/// Figure size, pixels: large enough to read the labels, small enough to stay fast.
const SIZE: (u32, u32) = (1400, 900);

/// Lines labelled per spectrum (the strongest ones).
const MAX_LABELS: usize = 12;

fn plot_error(path: &Path) -> impl Fn(crate::plot::PlotError) -> PipelineError + '_ {
    move |source| PipelineError::Plot {
        path: path.display().to_string(),
        source,
    }
}

/// Draws every figure into `dir` (in parallel), returning the files written.
pub fn draw_all(output: &PipelineOutput, dir: &Path) -> Result<Vec<PathBuf>, PipelineError> {
    use rayon::prelude::*;
    std::fs::create_dir_all(dir).map_err(|e| PipelineError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    let tag = if (output.settings.c_over_mr2 - 0.31).abs() < 1e-12 {
        "tithr".to_string()
    } else {
        format!("titan_c{:.0}", output.settings.c_over_mr2 * 100.0)
    };
    let mut jobs: Vec<Option<Variable>> = vec![None];
    jobs.extend(Variable::ALL.iter().map(|&v| Some(v)));
    jobs.par_iter()
        .map(|job| match job {
            None => {
                let path = dir.join(format!("fig_{tag}_obliquity.png"));
                obliquity_figure(output, &path)?;
                Ok(path)
            }
            Some(v) => {
                let path = dir.join(format!("spectrum_{}.png", v.key()));
                spectrum_figure(output, *v, &path)?;
                Ok(path)
            }
        })
        .collect()
}

/// Panels P and σ, ρ, J, K against time, from the 864-step sample.
pub fn obliquity_figure(output: &PipelineOutput, path: &Path) -> Result<(), PipelineError> {
    let s = &output.run.series[1];
    let time = s.column(Column::T);
    let columns = [
        ("P", s.column(Column::BigP)),
        ("σ (rad)", s.column(Column::Sigma)),
        ("ρ (rad)", s.column(Column::Rho)),
        ("J (rad)", s.column(Column::J)),
        ("K (rad)", s.column(Column::K)),
    ];
    let panels: Vec<TracePanel<'_>> = columns
        .iter()
        .map(|(name, values)| TracePanel {
            name,
            time: &time,
            values,
        })
        .collect();
    let title = format!(
        "Numerical simulation of Titan's obliquity over {:.0} years (C/MR² = {}, {})",
        time.last().copied().unwrap_or(0.0) - time.first().copied().unwrap_or(0.0),
        output.settings.c_over_mr2,
        output.run.ephemeris
    );
    render_png(path, SIZE.0, SIZE.1, |root| {
        draw_time_series(root, &panels, &title, "time (years from J1980)")
    })
    .map_err(plot_error(path))
}

/// The amplitude spectrum of one variable (864-step sample) with its extracted lines,
/// labelled with their identification (short periods at their aliased frequency, labelled
/// with the recovered period).
pub fn spectrum_figure(
    output: &PipelineOutput,
    variable: Variable,
    path: &Path,
) -> Result<(), PipelineError> {
    let result = output
        .variables
        .iter()
        .find(|v| v.variable == variable)
        .ok_or_else(|| PipelineError::Io {
            path: path.display().to_string(),
            message: format!("no result for {}", variable.key()),
        })?;
    let series =
        variable
            .series(&output.run.series[1])
            .map_err(|source| PipelineError::Engine {
                stage: "figure series",
                variable: variable.key(),
                source,
            })?;
    let spectrum = amplitude_spectrum(&series, 1, 1);
    let lines: Vec<LineMarker> = result.decompositions[1]
        .terms
        .iter()
        .zip(&result.terms)
        .enumerate()
        .filter(|(_, (t, _))| t.frequency.abs() > 0.5 * result.decompositions[1].resolution())
        // Only the first (strongest) lines are labelled, so that the labels stay legible.
        .map(|(i, (t, r))| LineMarker {
            frequency: t.frequency,
            amplitude: t.amplitude,
            label: (i < MAX_LABELS).then(|| match &r.short_period {
                Some(sp) => format!("{} ({:.3} d)", r.identification.label, sp.period_days),
                None => r.identification.label.clone(),
            }),
        })
        .collect();
    let figure = SpectrumFigure {
        panels: vec![SpectrumPanel {
            title: format!(
                "Amplitude spectrum of {} (h2 = {:.5} d) with the extracted lines",
                variable.name(),
                output.run.series[1].dt_years * 365.25
            ),
            spectrum: &spectrum,
            lines: &lines,
        }],
        x_axis: XAxis::Period,
        log_x: true,
        time_unit: "years".into(),
        decades: 8.0,
    };
    render_png(path, SIZE.0, SIZE.1, |root| draw_spectrum(root, &figure)).map_err(plot_error(path))
}
