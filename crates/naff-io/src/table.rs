//! The paper-style table: one header line per decomposition, then N°, amplitude, phase
//! (°), frequency, period, σ(frequency), and the model-error estimate, blend marks and
//! identification when present.

use crate::error::IoError;
use crate::report::{kind_name, Report};
use naff::Stability;
use std::io::Write;

/// Writes reports as a table laid out like the paper's tables: N°, amplitude, phase (°),
/// frequency, period, σ(frequency) and the identification when present.
pub fn write_table<W: Write>(mut out: W, reports: &[Report<'_>]) -> Result<(), IoError> {
    for (k, r) in reports.iter().enumerate() {
        if k > 0 {
            writeln!(out)?;
        }
        let d = r.decomposition;
        let unit = r.unit().to_string();
        let (period_unit, period_scale) = match &r.period_unit {
            Some((name, scale)) => (name.clone(), *scale),
            None => (unit.clone(), 1.0),
        };
        writeln!(
            out,
            "# {}{} input, {} series: N = {}, dt = {} {unit}, t0 = {}, window p = {}, \
             phases at t = {}",
            r.name.as_ref().map_or(String::new(), |n| format!("{n}: ")),
            kind_name(d.kind),
            r.form.name(),
            d.n_samples,
            d.dt,
            d.t0,
            d.window_order,
            d.phase_origin
        )?;
        writeln!(
            out,
            "# stop: {}; refinement: {} after {} iterations{}; residual rms {:.3e} of {:.3e}",
            d.stop_reason,
            d.refinement.stop,
            d.refinement.iterations,
            if d.polished { ", polished" } else { "" },
            d.residual_rms,
            d.signal_rms
        )?;
        let rows = r.rows();
        let identified = rows.iter().any(|row| row.label.is_some());
        let with_stability = d.stability != Stability::Off;
        let blends = rows.iter().any(|row| row.term.is_blend());
        if with_stability {
            writeln!(
                out,
                "# stab(freq): the frequency's model-error estimate, its shift {}",
                match d.stability {
                    Stability::Halves => "between the two halves of the record",
                    _ => "when the window order goes from p to p + 1",
                }
            )?;
        }
        if blends {
            writeln!(
                out,
                "# blend ×n: n peaks closer than the resolution rule were merged into the term"
            )?;
        }
        let frequency_header = format!("frequency (rad/{unit})");
        let period_header = format!("period ({period_unit})");
        write!(
            out,
            "{:>4}  {:>22}  {:>16}  {:>24}  {:>16}  {:>10}",
            "N°", "amplitude", "phase (°)", frequency_header, period_header, "σ(freq)"
        )?;
        if with_stability {
            write!(out, "  {:>10}", "stab(freq)")?;
        }
        if blends {
            write!(out, "  {:>8}", "blend")?;
        }
        if identified {
            write!(out, "  identification")?;
        }
        writeln!(out)?;
        for row in &rows {
            let t = row.term;
            write!(
                out,
                "{:>4}  {:>22}  {:>16.10}  {:>24}  {:>16}  {:>10}",
                row.index,
                sci(t.amplitude, 15),
                t.phase.to_degrees(),
                sci(t.frequency, 16),
                sci(t.period() * period_scale, 9),
                sci(t.frequency_sigma, 2)
            )?;
            if with_stability {
                write!(
                    out,
                    "  {:>10}",
                    t.frequency_stability
                        .map_or_else(|| "-".to_string(), |x| sci(x, 2))
                )?;
            }
            if blends {
                let mark = if t.is_blend() {
                    format!("×{}", t.unresolved_neighbours)
                } else {
                    String::new()
                };
                write!(out, "  {mark:>8}")?;
            }
            if identified {
                let label = row.label.as_ref().map_or_else(String::new, |l| l.display());
                write!(out, "  {label}")?;
            }
            writeln!(out)?;
        }
    }
    Ok(())
}

/// Scientific notation with a signed two-digit exponent, as in Fortran and C
/// (`1.500e-03`); non-finite values print as `inf`, `-inf` or `NaN`.
fn sci(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    let text = format!("{x:.digits$e}");
    let (mantissa, exponent) = text.split_once('e').expect("`e` format has an exponent");
    let exponent: i32 = exponent.parse().expect("an integer exponent");
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::tests::{label, report, sample};
    use naff::identify::IdentificationStatus;
    use naff::SeriesForm;

    #[test]
    fn scientific_notation_has_signed_exponents() {
        assert_eq!(sci(1.5e-3, 3), "1.500e-03");
        assert_eq!(sci(-2.0, 1), "-2.0e+00");
        assert_eq!(sci(6.02e123, 2), "6.02e+123");
        assert_eq!(sci(f64::INFINITY, 2), "inf");
    }

    #[test]
    fn table_has_paper_columns_and_unit() {
        let d = sample();
        let mut r = report(&d, SeriesForm::Sin);
        let labels = [
            Some(label(IdentificationStatus::Identified, Some("φv − 2Φ6"))),
            Some(label(IdentificationStatus::Unidentified, None)),
        ];
        r.labels = Some(&labels);
        let mut buf = Vec::new();
        write_table(&mut buf, &[r]).unwrap();
        let text = String::from_utf8(buf).unwrap();
        let header = text.lines().nth(2).unwrap();
        for col in [
            "N°",
            "amplitude",
            "phase (°)",
            "frequency (rad/days)",
            "period (days)",
            "σ(freq)",
            "identification",
        ] {
            assert!(header.contains(col), "{header}");
        }
        let first = text.lines().nth(3).unwrap();
        assert!(first.ends_with("φv − 2Φ6"), "{first}");
        // Sine phase = cosine phase + 90°.
        assert!(
            first.contains(&format!("{:.10}", 0.5f64.to_degrees() + 90.0)),
            "{first}"
        );
        assert!(text.lines().nth(4).unwrap().ends_with("unidentified"));
    }
}
