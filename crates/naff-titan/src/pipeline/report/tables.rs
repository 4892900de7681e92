//! `tables.txt`: the tables in the paper's layout, each row followed by the paper's.

use super::format::{paper_row, period_text, scale_text};
use super::rows::{match_rows, mode_set, variable};
use crate::paper_results::{self, SeriesForm};
use crate::pipeline::results::combination_text;
use crate::pipeline::results::PipelineOutput;
use crate::pipeline::settings::Variable;
use naff::identify::JULIAN_YEAR_DAYS;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// The tables in the paper's layout (phases at J1980), each row followed by the paper's.
pub fn tables_text(output: &PipelineOutput) -> String {
    let modes = mode_set(output);
    let mut s = String::new();
    // Table 9 [tab:Ptits1]: P in both samples, phases at the start of the analysis.
    let p = variable(output, Variable::BigP);
    let _ = writeln!(
        s,
        "Decomposition of the solution for P with the two timesteps, h1 = {:.5} days (left) and h2 = {:.5} days (right); phases at the start of the analysis, cosine",
        p.decompositions[0].dt * JULIAN_YEAR_DAYS,
        p.decompositions[1].dt * JULIAN_YEAR_DAYS
    );
    let _ = writeln!(
        s,
        "{:>3} | {:>14} {:>12} {:>12} | {:>14} {:>12} {:>12}",
        "N°", "Amp.", "Phase (°)", "T (y)", "Amp.", "Phase (°)", "T (y)"
    );
    let d1 = p.decompositions[0].with_phase_origin(p.decompositions[0].t0);
    let d2 = p.decompositions[1].with_phase_origin(p.decompositions[1].t0);
    for i in 0..d1.terms.len().min(d2.terms.len()).min(6) {
        let (a, b) = (&d1.terms[i], &d2.terms[i]);
        let _ = writeln!(
            s,
            "{:>3} | {:>14.9} {:>12.4} {:>12.5e} | {:>14.9} {:>12.4} {:>12.5e}",
            i + 1,
            a.amplitude,
            a.phase.to_degrees(),
            a.period(),
            b.amplitude,
            b.phase.to_degrees(),
            b.period()
        );
    }
    for (h, table) in [
        (1, &paper_results::PTITS1_H1),
        (2, &paper_results::PTITS1_H2),
    ] {
        for row in table.terms {
            let _ = writeln!(
                s,
                "    paper h{h} row {}: {:.9} {:.2}° {} y",
                row.number, row.amplitude, row.phase_deg, row.period
            );
        }
    }
    s.push('\n');

    // Proper modes.
    let _ = writeln!(
        s,
        "Proper modes of the system (this run; paper's Table 10 [tab:propmodes])"
    );
    let _ = writeln!(
        s,
        "{:<4} {:>16} {:>16} {:>16} {:>16}  source",
        "mode", "ν (rad/yr)", "paper ν", "period", "paper period"
    );
    for (m, paper) in output.modes.iter().zip(paper_results::PROPER_MODES.iter()) {
        let period_years = TAU / m.frequency_rad_per_year.abs();
        let period = if paper.period_in_days {
            format!("{:.4} days", period_years * JULIAN_YEAR_DAYS)
        } else {
            format!("{period_years:.5} years")
        };
        let unit = if paper.period_in_days {
            "days"
        } else {
            "years"
        };
        let _ = writeln!(
            s,
            "{:<4} {:>16.8} {:>16.8} {:>16} {:>16}  {}",
            m.name,
            m.frequency_rad_per_year,
            paper.frequency_rad_per_year,
            period,
            format!("{} {unit}", paper.period),
            m.source
        );
    }
    s.push('\n');

    for v in &output.variables {
        let table = v.variable.paper_table();
        let form = match table.form {
            SeriesForm::Cos => "cosine",
            SeriesForm::Sin => "sine",
            SeriesForm::Exp => "complex exponential",
        };
        let _ = writeln!(
            s,
            "Quasiperiodic decomposition of {} ({form}, phases at J1980; amplitudes{}), paper's {} below each matched row",
            v.variable.name(),
            scale_text(table.printed_scale),
            table.citation()
        );
        let _ = writeln!(
            s,
            "{:>3} | {:>14} {:>10} {:>18} {:<28} {:<14}",
            "N°", "Amp.", "Phase (°)", "T (y)", "Ident.", "Cause"
        );
        let matches = match_rows(table, v, &modes);
        for (i, t) in v.terms.iter().enumerate() {
            let label =
                if t.identification.status == naff::identify::IdentificationStatus::Ambiguous {
                    format!("{} (ambiguous)", combination_text(&t.identification))
                } else {
                    combination_text(&t.identification).to_string()
                };
            let _ = writeln!(
                s,
                "{:>3} | {:>14.8} {:>10.2} {:>18} {:<28} {:<14}",
                i + 1,
                t.amplitude * table.printed_scale,
                t.phase_deg,
                period_text(t),
                label,
                t.identification.cause.clone().unwrap_or_default()
            );
            for m in matches.iter().filter(|m| m.run_index == Some(i)) {
                paper_row(&mut s, m.paper, table.printed_scale, m.paper.cause);
            }
        }
        for m in matches.iter().filter(|m| m.run_index.is_none()) {
            paper_row(
                &mut s,
                m.paper,
                table.printed_scale,
                "(not found in this run)",
            );
        }
        s.push('\n');
    }

    let c = &output.comparison;
    let paper = paper_results::comparison_for(output.settings.c_over_mr2);
    let _ = writeln!(
        s,
        "Comparison between our analytical and numerical results (C/MR² = {})",
        output.settings.c_over_mr2
    );
    let _ = writeln!(
        s,
        "{:<16} {:>16} {:>16} {:>12} | {:>16} {:>16}",
        "Parameter", "Analytical", "Numerical", "Difference", "paper analytical", "paper numerical"
    );
    let rows = [
        (
            "K* (rad)",
            c.k_star_analytical_rad,
            c.k_star_rad,
            paper.map(|p| (p.k_star_analytical_rad, p.k_star_numerical_rad)),
        ),
        (
            "ε (arcmin)",
            0.0,
            c.epsilon_arcmin,
            paper.map(|p| (0.0, p.epsilon_numerical_arcmin)),
        ),
        (
            "T_u (y)",
            c.periods_paper_formulas_years[0],
            c.t_u_years,
            paper.map(|p| (p.periods_analytical_years[0], p.periods_numerical_years[0])),
        ),
        (
            "T_v (y)",
            c.periods_paper_formulas_years[1],
            c.t_v_years,
            paper.map(|p| (p.periods_analytical_years[1], p.periods_numerical_years[1])),
        ),
        (
            "T_w (y)",
            c.periods_paper_formulas_years[2],
            c.t_w_years,
            paper.map(|p| (p.periods_analytical_years[2], p.periods_numerical_years[2])),
        ),
    ];
    for (name, a, n, p) in rows {
        let diff = if a != 0.0 {
            format!("{:.3}%", 100.0 * (n - a).abs() / a.abs())
        } else {
            "(…)".into()
        };
        let (pa, pn) = p.map_or(("-".into(), "-".into()), |(x, y)| {
            (format!("{x:.8e}"), format!("{y:.8e}"))
        });
        let _ = writeln!(
            s,
            "{name:<16} {a:>16.8e} {n:>16.8e} {diff:>12} | {pa:>16} {pn:>16}"
        );
    }
    let _ = writeln!(
        s,
        "Mean inclination of Titan over the run: {:.6e} rad (paper: {:.5e} numerical, {:.5e} analytical)",
        c.mean_inclination_rad,
        paper
            .and_then(|p| p.mean_inclination_numerical_rad)
            .unwrap_or(f64::NAN),
        paper_results::COMPTIT.mean_inclination_analytical_rad
    );
    s
}
