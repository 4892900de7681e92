//! The amplitude spectrum of the windowed, zero-padded FFT, drawn with the extracted lines.

use super::{decimate, PlotError, FONT};
use naff::series::{Samples, Series};
use naff::term::Decomposition;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::TAU;

pub use naff::spectrum::AmplitudeSpectrum;

/// The spectrum of `series` under the engine's Hann^p window, zero-padded to the power of
/// two at or above `padding·N` (a `padding` of 0 counts as 1): the spectrum in which the
/// engine finds its peaks ([`naff::spectrum::amplitude_spectrum`]).
/// Fails with [`naff::Error::WindowTooLong`] if the series has fewer than `2p + 2` samples.
pub fn amplitude_spectrum(
    series: &Series,
    window_order: u32,
    padding: usize,
) -> naff::Result<AmplitudeSpectrum> {
    naff::spectrum::amplitude_spectrum(series, window_order, padding.max(1))
}

/// The series minus the decomposition's terms, sample by sample.
pub fn residual_series(series: &Series, decomposition: &Decomposition) -> Series {
    let t = |n: usize| series.time(n);
    let result = match series.samples() {
        Samples::Real(x) => Series::real(
            x.iter()
                .enumerate()
                .map(|(n, x)| x - decomposition.evaluate(t(n)).re)
                .collect(),
            series.dt(),
            series.t0(),
        ),
        Samples::Complex(z) => Series::complex(
            z.iter()
                .enumerate()
                .map(|(n, z)| z - decomposition.evaluate(t(n)))
                .collect(),
            series.dt(),
            series.t0(),
        ),
    };
    result.expect("a residual of a valid series with finite terms is valid")
}

/// What the horizontal axis shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum XAxis {
    /// Angular frequency, rad per time unit (signed for complex input on a linear axis).
    Frequency,
    /// Period `2π/|ν|`, time units.
    Period,
}

/// An extracted line, drawn as a marker at its frequency and amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct LineMarker {
    /// Frequency, rad per time unit.
    pub frequency: f64,
    /// Amplitude.
    pub amplitude: f64,
    /// Its identification, written next to it.
    pub label: Option<String>,
}

/// One panel of a spectrum figure.
#[derive(Debug, Clone)]
pub struct SpectrumPanel<'a> {
    /// Panel caption.
    pub title: String,
    /// The spectrum.
    pub spectrum: &'a AmplitudeSpectrum,
    /// Lines to mark.
    pub lines: &'a [LineMarker],
}

/// A spectrum figure: one panel, or two (the second usually the residual spectrum).
#[derive(Debug, Clone)]
pub struct SpectrumFigure<'a> {
    /// The panels, stacked top to bottom.
    pub panels: Vec<SpectrumPanel<'a>>,
    /// Frequency or period on the horizontal axis.
    pub x_axis: XAxis,
    /// Logarithmic horizontal axis.
    pub log_x: bool,
    /// Name of the time unit, for the axis label.
    pub time_unit: String,
    /// Decades of amplitude shown below the highest peak. By default (in the CLI), 12.
    pub decades: f64,
}

const POSITIVE: RGBColor = RGBColor(31, 119, 180);
const NEGATIVE: RGBColor = RGBColor(255, 127, 14);
const MARKER: RGBColor = RGBColor(214, 39, 40);

/// Draws the figure into `root`.
pub fn draw_spectrum<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &SpectrumFigure<'_>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    super::register_fonts()?;
    if figure.panels.is_empty() {
        return Err(PlotError::Empty("no spectrum to draw".into()));
    }
    root.fill(&WHITE)?;
    let areas = root.split_evenly((figure.panels.len(), 1));
    // Every panel shares the amplitude range of the first, so the residual compares.
    let peak = figure.panels[0]
        .spectrum
        .amplitude
        .iter()
        .chain(figure.panels[0].lines.iter().map(|l| &l.amplitude))
        .fold(0.0f64, |a, &b| a.max(b));
    if !(peak > 0.0 && peak.is_finite()) {
        return Err(PlotError::Empty("the spectrum is zero everywhere".into()));
    }
    let y_hi = peak * 3.0;
    let y_lo = peak * 10f64.powf(-figure.decades.clamp(1.0, 300.0));
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let curves = curves(panel.spectrum, figure, y_lo);
        let markers = markers(panel, figure, panel.spectrum.complex);
        let xs = curves
            .iter()
            .flat_map(|c| c.1.iter().map(|p| p.0))
            .chain(markers.iter().map(|m| m.0));
        let (mut x_lo, mut x_hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if x_lo.partial_cmp(&x_hi) != Some(std::cmp::Ordering::Less) {
            return Err(PlotError::Empty("the frequency range is empty".into()));
        }
        if figure.log_x {
            x_lo = x_lo.max(x_hi * 1e-12);
        } else {
            let pad = 0.01 * (x_hi - x_lo);
            x_lo -= pad;
            x_hi += pad;
        }
        let y = (y_lo..y_hi).log_scale();
        if figure.log_x {
            draw_panel(
                area,
                (x_lo..x_hi).log_scale(),
                y,
                panel,
                figure,
                &curves,
                &markers,
            )?;
        } else {
            draw_panel(area, x_lo..x_hi, y, panel, figure, &curves, &markers)?;
        }
    }
    Ok(())
}

type Curve = (&'static str, Vec<(f64, f64)>, RGBColor);

/// The spectrum as one curve (linear frequency axis) or two (`ν > 0` and `ν < 0` against
/// `|ν|` or the period, for complex input), in plot coordinates, decimated.
fn curves(s: &AmplitudeSpectrum, figure: &SpectrumFigure<'_>, y_floor: f64) -> Vec<Curve> {
    let signed = figure.x_axis == XAxis::Frequency && !figure.log_x;
    let x_of = |nu: f64| match figure.x_axis {
        XAxis::Frequency => {
            if signed {
                nu
            } else {
                nu.abs()
            }
        }
        XAxis::Period => TAU / nu.abs(),
    };
    let mut positive = Vec::with_capacity(s.frequency.len());
    let mut negative = Vec::new();
    for (&nu, &a) in s.frequency.iter().zip(&s.amplitude) {
        if nu == 0.0 && !signed {
            continue; // no place at zero on a log or period axis
        }
        let p = (x_of(nu), a.max(y_floor));
        if nu < 0.0 && !signed {
            negative.push(p);
        } else {
            positive.push(p);
        }
    }
    let key: fn(f64) -> f64 = if figure.log_x { f64::ln } else { |x| x };
    let mut out = Vec::new();
    for (name, mut points, color) in [
        (
            if s.complex && !signed {
                "ν > 0"
            } else {
                "spectrum"
            },
            positive,
            POSITIVE,
        ),
        ("ν < 0", negative, NEGATIVE),
    ] {
        if points.is_empty() {
            continue;
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        out.push((name, decimate(&points, 2000, key), color));
    }
    out
}

fn markers(
    panel: &SpectrumPanel<'_>,
    figure: &SpectrumFigure<'_>,
    complex: bool,
) -> Vec<(f64, f64, Option<String>)> {
    let signed = figure.x_axis == XAxis::Frequency && !figure.log_x;
    panel
        .lines
        .iter()
        .filter(|l| l.frequency != 0.0 || signed)
        .filter(|l| l.amplitude > 0.0)
        .map(|l| {
            let x = match figure.x_axis {
                XAxis::Frequency if signed => l.frequency,
                XAxis::Frequency => l.frequency.abs(),
                XAxis::Period => TAU / l.frequency.abs(),
            };
            let label = match (&l.label, complex && !signed && l.frequency < 0.0) {
                (Some(s), true) => Some(format!("{s} (ν<0)")),
                (label, _) => label.clone(),
            };
            (x, l.amplitude, label)
        })
        .collect()
}

fn draw_panel<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    x: X,
    y: Y,
    panel: &SpectrumPanel<'_>,
    figure: &SpectrumFigure<'_>,
    curves: &[Curve],
    markers: &[(f64, f64, Option<String>)],
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    DB::ErrorType: 'static,
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let (w, h) = area.dim_in_pixel();
    let text = (w.min(h * 2) as f64 / 60.0).clamp(12.0, 40.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, text * 1.3))
        .margin((text * 0.8) as u32)
        .x_label_area_size((text * 3.0) as u32)
        .y_label_area_size((text * 5.5) as u32)
        .build_cartesian_2d(x, y)?;
    let unit = &figure.time_unit;
    let x_desc = match figure.x_axis {
        XAxis::Frequency => format!("frequency (rad/{unit})"),
        XAxis::Period => format!("period ({unit})"),
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("amplitude")
        .label_style((FONT, text))
        .axis_desc_style((FONT, text * 1.1))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    for (name, points, color) in curves {
        let color = *color;
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                color.stroke_width(1),
            ))?
            .label(*name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(3))
            });
    }
    if !markers.is_empty() {
        let radius = (text * 0.35) as i32;
        chart
            .draw_series(
                markers
                    .iter()
                    .map(|&(x, a, _)| Circle::new((x, a), radius, MARKER.stroke_width(2))),
            )?
            .label("extracted lines")
            .legend(move |(x, y)| Circle::new((x + 10, y), radius, MARKER.stroke_width(2)));
        let style = TextStyle::from((FONT, text * 0.9).into_font()).color(&BLACK);
        chart.draw_series(markers.iter().filter_map(|(x, a, label)| {
            label.as_ref().map(|l| {
                EmptyElement::at((*x, *a))
                    + Text::new(
                        l.clone(),
                        (radius + 2, -(text as i32) - radius),
                        style.clone(),
                    )
            })
        }))?;
    }
    chart
        .configure_series_labels()
        .label_font((FONT, text))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use naff::Complex64;
    use std::f64::consts::PI;

    /// Index and height of the highest bin.
    fn peak(s: &AmplitudeSpectrum) -> (usize, f64) {
        let (i, &a) = s
            .amplitude
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        (i, a)
    }

    #[test]
    fn spectrum_peaks_at_the_line_with_its_amplitude() {
        // x = 0.7·cos(0.9 t + 0.3) with dt = 0.5: the one-sided peak sits at 0.9 rad/unit,
        // with height 0.7 to within the grid's scalloping (< 1e-2 at padding 8 with Hann).
        let n = 1024;
        let x: Vec<f64> = (0..n)
            .map(|k| 0.7 * (0.9 * 0.5 * k as f64 + 0.3).cos())
            .collect();
        let s = amplitude_spectrum(&Series::real(x, 0.5, 0.0).unwrap(), 1, 8).unwrap();
        let (i, a) = peak(&s);
        let grid = s.frequency[1] - s.frequency[0];
        assert!((s.frequency[i] - 0.9).abs() <= grid, "{}", s.frequency[i]);
        assert!((a - 0.7).abs() < 7e-3, "{a}");
        assert!(!s.complex);
        assert!((s.frequency.last().unwrap() - PI / 0.5).abs() < 1e-12);
    }

    #[test]
    fn complex_spectrum_is_signed_and_ascending() {
        let n = 512;
        let z: Vec<Complex64> = (0..n)
            .map(|k| Complex64::from_polar(2.0, -1.3 * k as f64))
            .collect();
        let s = amplitude_spectrum(&Series::complex(z, 1.0, 0.0).unwrap(), 2, 4).unwrap();
        assert!(s.frequency.windows(2).all(|w| w[0] < w[1]));
        let (i, a) = peak(&s);
        assert!((s.frequency[i] + 1.3).abs() < s.frequency[1] - s.frequency[0]);
        assert!((a - 2.0).abs() < 0.05, "{a}");
    }

    fn render(figure: &SpectrumFigure<'_>, w: u32, h: u32) -> Vec<u8> {
        let mut buffer = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buffer, (w, h)).into_drawing_area();
            draw_spectrum(&root, figure).unwrap();
            root.present().unwrap();
        }
        buffer
    }

    #[test]
    fn draws_both_panels_with_labels_on_every_axis_kind() {
        let n = 2048;
        let x: Vec<f64> = (0..n)
            .map(|k| (0.9 * k as f64).cos() + 1e-3 * (2.1 * k as f64).cos())
            .collect();
        let series = Series::real(x, 1.0, 0.0).unwrap();
        let s = amplitude_spectrum(&series, 1, 4).unwrap();
        let lines = [
            LineMarker {
                frequency: 0.9,
                amplitude: 1.0,
                label: Some("λ9".into()),
            },
            LineMarker {
                frequency: 2.1,
                amplitude: 1e-3,
                label: None,
            },
        ];
        for (x_axis, log_x) in [
            (XAxis::Frequency, false),
            (XAxis::Frequency, true),
            (XAxis::Period, true),
            (XAxis::Period, false),
        ] {
            let figure = SpectrumFigure {
                panels: vec![
                    SpectrumPanel {
                        title: "x".into(),
                        spectrum: &s,
                        lines: &lines,
                    },
                    SpectrumPanel {
                        title: "residual".into(),
                        spectrum: &s,
                        lines: &[],
                    },
                ],
                x_axis,
                log_x,
                time_unit: "days".into(),
                decades: 8.0,
            };
            let (w, h) = (800, 600);
            let buffer = render(&figure, w, h);
            assert_eq!(buffer.len(), (w * h * 3) as usize);
            let dark = buffer
                .chunks(3)
                .filter(|p| p.iter().all(|&c| c < 100))
                .count();
            let red = buffer
                .chunks(3)
                .filter(|p| p[0] > 180 && p[1] < 80 && p[2] < 80)
                .count();
            // Axis labels, ticks and captions are black text; markers are red.
            assert!(dark > 2000, "{x_axis:?} {log_x}: {dark} dark pixels");
            assert!(red > 20, "{x_axis:?} {log_x}: {red} marker pixels");
        }
    }

    #[test]
    fn residual_of_exact_terms_is_zero() {
        use naff::term::{SignalKind, Term};
        let x: Vec<f64> = (0..64)
            .map(|k| 2.0 * (0.4 * k as f64 + 0.1).cos())
            .collect();
        let series = Series::real(x, 1.0, 0.0).unwrap();
        let d = Decomposition::from_terms(
            SignalKind::Real,
            vec![Term {
                frequency: 0.4,
                amplitude: 2.0,
                phase: 0.1,
                frequency_sigma: 0.0,
                amplitude_sigma: 0.0,
                phase_sigma: 0.0,
                ..Default::default()
            }],
            1.0,
            0.0,
            64,
        );
        let r = residual_series(&series, &d);
        let Samples::Real(r) = r.samples() else {
            panic!()
        };
        assert!(r.iter().all(|v| v.abs() < 1e-12));
    }
}
