//! Series against time, one panel per series, stacked with a shared time axis.

use super::{decimate, PlotError, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One stacked panel.
#[derive(Debug, Clone, Copy)]
pub struct TracePanel<'a> {
    /// Name of the series (the panel's vertical label).
    pub name: &'a str,
    /// Times, ascending.
    pub time: &'a [f64],
    /// Values, one per time.
    pub values: &'a [f64],
}

const TRACE: RGBColor = RGBColor(31, 119, 180);

/// Draws the panels stacked top to bottom; the time axis label is `time_label`.
pub fn draw_time_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[TracePanel<'_>],
    title: &str,
    time_label: &str,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    if panels.is_empty() {
        return Err(PlotError::Empty("no series to plot".into()));
    }
    let (areas, text) = stacked_areas(root, title, panels.len())?;
    let w = root.dim_in_pixel().0;
    for (i, (area, p)) in areas.iter().zip(panels).enumerate() {
        if p.time.len() != p.values.len() || p.time.len() < 2 {
            return Err(PlotError::Empty(format!(
                "series {} has {} times and {} values",
                p.name,
                p.time.len(),
                p.values.len()
            )));
        }
        let (t_lo, t_hi) = (p.time[0], p.time[p.time.len() - 1]);
        let (mut y_lo, mut y_hi) = p
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if !(y_lo.is_finite() && y_hi.is_finite()) {
            return Err(PlotError::Empty(format!("series {} is not finite", p.name)));
        }
        let pad = if y_hi > y_lo {
            0.05 * (y_hi - y_lo)
        } else {
            0.5 * y_lo.abs().max(1.0)
        };
        y_lo -= pad;
        y_hi += pad;
        let last = i + 1 == panels.len();
        let mut chart = panel_chart(area, text, last, 6.0, t_lo..t_hi, y_lo..y_hi)?;
        let mut mesh = chart.configure_mesh();
        mesh.y_desc(p.name)
            .label_style((FONT, text))
            .axis_desc_style((FONT, text * 1.1))
            .light_line_style(RGBColor(235, 235, 235));
        if last {
            mesh.x_desc(time_label);
        }
        mesh.draw()?;
        let points: Vec<(f64, f64)> = p
            .time
            .iter()
            .copied()
            .zip(p.values.iter().copied())
            .collect();
        draw_trace(&mut chart, &points, w)?;
    }
    Ok(())
}

/// The layout of a stacked-panel figure: the titled root, white, split into `count`
/// panels top to bottom; also the text size (px) that scales with the image.
pub fn stacked_areas<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    count: usize,
) -> Result<(Vec<DrawingArea<DB, Shift>>, f64), PlotError>
where
    DB::ErrorType: 'static,
{
    super::register_fonts()?;
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let text = (w.min(h * 2) as f64 / 60.0).clamp(12.0, 40.0);
    let root = root.titled(title, (FONT, text * 1.3))?;
    Ok((root.split_evenly((count, 1)), text))
}

/// The chart of one stacked panel: the x labels only under the `last` panel, and room for
/// y labels `y_label_width` text sizes wide.
pub fn panel_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    text: f64,
    last: bool,
    y_label_width: f64,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<PanelChart<'a, DB>, PlotError>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .margin((text * 0.6) as u32)
        .x_label_area_size(if last {
            (text * 3.0) as u32
        } else {
            (text * 1.5) as u32
        })
        .y_label_area_size((text * y_label_width) as u32)
        .build_cartesian_2d(x, y)?)
}

/// A stacked panel's chart (see [`panel_chart`]).
pub type PanelChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws a trace, decimated to twice the image's width in pixels.
pub fn draw_trace<DB: DrawingBackend>(
    chart: &mut PanelChart<'_, DB>,
    points: &[(f64, f64)],
    width_px: u32,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let points = decimate(points, 2 * width_px as usize, |x| x);
    chart.draw_series(LineSeries::new(points, TRACE.stroke_width(1)))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stacked_panels_draw_traces_and_labels() {
        let t: Vec<f64> = (0..5000).map(|k| k as f64 * 0.1).collect();
        let x: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let y: Vec<f64> = t.iter().map(|t| 1e-6 * (3.0 * t).cos()).collect();
        let (w, h) = (640u32, 480u32);
        let mut buffer = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
            let panels = [
                TracePanel {
                    name: "x",
                    time: &t,
                    values: &x,
                },
                TracePanel {
                    name: "y",
                    time: &t,
                    values: &y,
                },
            ];
            draw_time_series(&root, &panels, "two series", "time (days)").unwrap();
            root.present().unwrap();
        }
        let blue = buffer
            .chunks(3)
            .filter(|p| p[2] > 150 && p[0] < 100)
            .count();
        let dark = buffer
            .chunks(3)
            .filter(|p| p.iter().all(|&c| c < 100))
            .count();
        assert!(blue > 1000, "{blue} trace pixels");
        assert!(dark > 1000, "{dark} text and axis pixels");
        // Both halves hold a trace.
        let half = (w * h / 2 * 3) as usize;
        let blue_in = |b: &[u8]| b.chunks(3).filter(|p| p[2] > 150 && p[0] < 100).count();
        assert!(blue_in(&buffer[..half]) > 300 && blue_in(&buffer[half..]) > 300);
    }
}
