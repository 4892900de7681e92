//! CSV: `#` comment lines with each decomposition's metadata, one header
//! ([`CSV_COLUMNS`], with a leading `series` column for several decompositions), one row
//! per term in the chosen form.

use crate::error::IoError;
use crate::report::{kind_name, Report};
use std::io::Write;

/// The CSV columns, in order (a leading `series` column is added for several reports).
pub const CSV_COLUMNS: [&str; 16] = [
    "index",
    "frequency",
    "frequency_cycles",
    "period",
    "amplitude",
    "phase",
    "phase_deg",
    "re",
    "im",
    "frequency_sigma",
    "amplitude_sigma",
    "phase_sigma",
    "frequency_stability",
    "amplitude_stability",
    "unresolved_neighbours",
    "combination",
];

/// Writes reports as CSV: `#` comment lines with the metadata, one header, one row per
/// term. Numbers are written with 17 significant digits, so they read back exactly.
pub fn write_csv<W: Write>(mut out: W, reports: &[Report<'_>]) -> Result<(), IoError> {
    let several = reports.len() > 1;
    for r in reports {
        let d = r.decomposition;
        writeln!(
            out,
            "# series {}: {} input, {} form, n_samples {}, dt {:e}, t0 {:e}, window_order {}, \
             phase_origin {:e}, time_unit {}",
            r.name.as_deref().unwrap_or("-"),
            kind_name(d.kind),
            r.form.name(),
            d.n_samples,
            d.dt,
            d.t0,
            d.window_order,
            d.phase_origin,
            r.unit()
        )?;
        writeln!(
            out,
            "# stop: {}; refinement: {} after {} iterations; stability: {}",
            d.stop_reason, d.refinement.stop, d.refinement.iterations, d.stability
        )?;
    }
    let mut w = csv::WriterBuilder::new().from_writer(out);
    let csv_err = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(io) => IoError::Write(io),
        other => IoError::Write(std::io::Error::other(format!("{other:?}"))),
    };
    let mut header: Vec<&str> = Vec::new();
    if several {
        header.push("series");
    }
    header.extend(CSV_COLUMNS);
    w.write_record(&header).map_err(csv_err)?;
    let num = |x: f64| {
        if x.is_finite() {
            format!("{x:.16e}")
        } else {
            String::new()
        }
    };
    for r in reports {
        for row in r.rows() {
            let t = row.term;
            let c = t.complex_amplitude();
            let mut record = Vec::with_capacity(14);
            if several {
                record.push(r.name.clone().unwrap_or_default());
            }
            record.push(row.index.to_string());
            for x in [
                t.frequency,
                t.frequency_cycles(),
                t.period(),
                t.amplitude,
                t.phase,
                t.phase.to_degrees(),
                c.re,
                c.im,
                t.frequency_sigma,
                t.amplitude_sigma,
                t.phase_sigma,
                t.frequency_stability.unwrap_or(f64::NAN),
                t.amplitude_stability.unwrap_or(f64::NAN),
            ] {
                record.push(num(x));
            }
            record.push(t.unresolved_neighbours.to_string());
            record.push(row.label.map(|l| l.display()).unwrap_or_default());
            w.write_record(&record).map_err(csv_err)?;
        }
    }
    w.flush()?;
    Ok(())
}
