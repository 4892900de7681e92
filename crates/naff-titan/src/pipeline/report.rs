//! The paper's tables in its layout with side-by-side paper values, `report.md` and
//! `summary.json`.

use super::{PipelineOutput, TermResult, Variable, VariableResult};
use crate::paper_results::{self, PaperTable, PaperTerm, SeriesForm};
use naff::identify::{Combination, ModeSet, NameStyle};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Relative amplitude difference above which a term is listed (5%).
pub const AMPLITUDE_THRESHOLD: f64 = 0.05;

/// A paper row and the run term matched to it.
#[derive(Debug, Clone)]
pub struct RowMatch<'a> {
    /// The paper's row.
    pub paper: &'a PaperTerm,
    /// The index of the matched run term, if any.
    pub run_index: Option<usize>,
    /// How the run's label compares with the paper's (None when the paper says unknown
    /// or no term was matched).
    pub agreement: Option<Agreement>,
}

/// How a run label compares with the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Agreement {
    /// The run's best combination is the paper's (up to sign for a real series).
    Same,
    /// The term is ambiguous and the paper's combination is one of the equally good.
    AmbiguousIncludesPaper,
    /// The paper's combination is also accepted, but ranks lower (higher order or more
    /// modes) than the run's best.
    PaperFitsLowerRank,
    /// The paper's combination is within the run's resolution floor of the term but not
    /// within 3σ, where the run's is: the two lines are closer than the run resolves, and
    /// the measured frequency favours the run's.
    PaperWithinResolutionOnly,
    /// The paper's combination is not accepted within the tolerance.
    Different,
}

impl Agreement {
    /// Counts as agreement.
    pub fn agrees(self) -> bool {
        matches!(self, Agreement::Same | Agreement::AmbiguousIncludesPaper)
    }
    fn text(self) -> &'static str {
        match self {
            Agreement::Same => "yes",
            Agreement::AmbiguousIncludesPaper => "yes (ambiguous)",
            Agreement::PaperFitsLowerRank => "**no** (paper's fits, ranks lower)",
            Agreement::PaperWithinResolutionOnly => {
                "**no** (paper's within the resolution, not 3σ)"
            }
            Agreement::Different => "**no**",
        }
    }
}

fn frequency_of(term: &PaperTerm, real: bool) -> f64 {
    let f = TAU / term.period_years();
    if real {
        f.abs()
    } else {
        f
    }
}

/// Matches each paper row of `table` to a run term: the constant to the run's ν ≈ 0
/// term; a short period (printed in days) to the recovered short period of nearest
/// amplitude (the printed days come from the paper's k1 typo, so not by period); any
/// other row to the nearest frequency within max(0.3%, 0.3 resolution).
pub fn match_rows<'a>(
    table: &'a PaperTable,
    variable: &VariableResult,
    modes: &ModeSet,
) -> Vec<RowMatch<'a>> {
    let real = table.form != SeriesForm::Complex;
    let resolution = variable.decompositions[1].resolution();
    let mut used = vec![false; variable.terms.len()];
    let mut out = Vec::new();
    for row in table.terms {
        let candidates = variable.terms.iter().enumerate().filter(|(i, _)| !used[*i]);
        let found = if row.label == "constant" {
            candidates
                .filter(|(_, t)| t.frequency.abs() < 0.5 * resolution)
                .map(|(i, _)| i)
                .next()
        } else if row.period_in_days {
            candidates
                .filter(|(_, t)| t.short_period.is_some())
                .min_by(|a, b| {
                    let da = (a.1.amplitude / row.amplitude).ln().abs();
                    let db = (b.1.amplitude / row.amplitude).ln().abs();
                    da.total_cmp(&db)
                })
                .filter(|(_, t)| (t.amplitude / row.amplitude).ln().abs() < 0.7)
                .map(|(i, _)| i)
        } else {
            let f = frequency_of(row, real);
            let tol = (3e-3 * f.abs()).max(0.3 * resolution);
            candidates
                .filter(|(_, t)| t.short_period.is_none())
                .map(|(i, t)| (i, (t.frequency - f).abs()))
                .filter(|(_, d)| *d <= tol)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| i)
        };
        if let Some(i) = found {
            used[i] = true;
        }
        let agreement = found.and_then(|i| {
            if row.label == "unknown" {
                return None;
            }
            let run = &variable.terms[i].identification;
            if row.label == "constant" {
                return Some(if run.label == "constant" {
                    Agreement::Same
                } else {
                    Agreement::Different
                });
            }
            let paper = Combination::parse(row.label, modes).ok()?;
            let paper_map = paper.coefficients_by_name(modes, NameStyle::Unicode);
            let negated = paper
                .negated()
                .coefficients_by_name(modes, NameStyle::Unicode);
            let same = |c: &BTreeMap<String, i64>| *c == paper_map || (real && *c == negated);
            Some(if same(&run.coefficients) {
                Agreement::Same
            } else if run
                .alternatives
                .iter()
                .any(|a| a.same_class && same(&a.coefficients))
            {
                Agreement::AmbiguousIncludesPaper
            } else if run
                .alternatives
                .iter()
                .any(|a| same(&a.coefficients) && a.within_sigma)
            {
                Agreement::PaperFitsLowerRank
            } else if run.alternatives.iter().any(|a| same(&a.coefficients)) {
                Agreement::PaperWithinResolutionOnly
            } else {
                Agreement::Different
            })
        });
        out.push(RowMatch {
            paper: row,
            run_index: found,
            agreement,
        });
    }
    out
}

fn relative(run: f64, paper: f64) -> f64 {
    (run - paper) / paper.abs()
}

fn phase_difference_deg(run: f64, paper: f64) -> f64 {
    let mut d = (run - paper).rem_euclid(360.0);
    if d > 180.0 {
        d -= 360.0;
    }
    d
}

fn period_text(t: &TermResult) -> String {
    match &t.short_period {
        Some(s) => format!("{:.4} days", s.period_days),
        None if t.period_years.abs() > 1e6 => format!("{:.2e}", t.period_years),
        None => format!("{:.5}", t.period_years),
    }
}

/// One "paper" row under a decomposition table: number, amplitude (scaled as printed),
/// phase, period, label, then `tail` (the cause, or why the row is unmatched).
fn paper_row(s: &mut String, p: &PaperTerm, printed_scale: f64, tail: &str) {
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

fn paper_period_text(p: &PaperTerm) -> String {
    if p.period_in_days {
        format!("{} days", p.period)
    } else if p.period.abs() > 1e6 {
        format!("{:.2e}", p.period)
    } else {
        format!("{}", p.period)
    }
}

fn scale_text(scale: f64) -> String {
    if scale == 1.0 {
        String::new()
    } else {
        format!(" ×10^{}", scale.log10().round() as i32)
    }
}

/// The mode set the run identified with (rebuilt from its sources).
pub fn mode_set(output: &PipelineOutput) -> ModeSet {
    super::modes::mode_set(&output.modes)
        .unwrap_or_else(|_| ModeSet::titan(naff::identify::TimeUnit::Years))
}

fn variable(output: &PipelineOutput, v: Variable) -> &VariableResult {
    output
        .variables
        .iter()
        .find(|x| x.variable == v)
        .unwrap_or(&output.variables[0])
}

/// The tables in the paper's layout (phases at J1980), each row followed by the paper's.
pub fn tables_text(output: &PipelineOutput) -> String {
    let modes = mode_set(output);
    let mut s = String::new();
    // Table Ptits1: P in both samples, phases at the start of the analysis.
    let p = variable(output, Variable::BigP);
    let _ = writeln!(
        s,
        "Decomposition of the solution for P with the two timesteps, h1 = {:.5} days (left) and h2 = {:.5} days (right); phases at the start of the analysis, cosine",
        p.decompositions[0].dt * 365.25,
        p.decompositions[1].dt * 365.25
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
        "Proper modes of the system (this run; paper's Table propmodes)"
    );
    let _ = writeln!(
        s,
        "{:<4} {:>16} {:>16} {:>16} {:>16}  source",
        "mode", "ν (rad/yr)", "paper ν", "period", "paper period"
    );
    for (m, paper) in output.modes.iter().zip(paper_results::PROPER_MODES.iter()) {
        let period_years = TAU / m.frequency_rad_per_year.abs();
        let period = if paper.period_in_days {
            format!("{:.4} days", period_years * 365.25)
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
            SeriesForm::Cosine => "cosine",
            SeriesForm::Sine => "sine",
            SeriesForm::Complex => "complex exponential",
        };
        let _ = writeln!(
            s,
            "Quasiperiodic decomposition of {} ({form}, phases at J1980; amplitudes{}), paper's {} below each matched row",
            v.variable.name(),
            scale_text(table.printed_scale),
            table.key
        );
        let _ = writeln!(
            s,
            "{:>3} | {:>14} {:>10} {:>18} {:<28} {:<14}",
            "N°", "Amp.", "Phase (°)", "T (y)", "Ident.", "Cause"
        );
        let matches = match_rows(table, v, &modes);
        for (i, t) in v.terms.iter().enumerate() {
            let label = if t.identification.status == "ambiguous" {
                format!("{} (ambiguous)", t.identification.label)
            } else {
                t.identification.label.clone()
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

/// `report.md`: paper value / this run / difference for every printed number.
pub fn report_markdown(output: &PipelineOutput) -> String {
    let modes = mode_set(output);
    let mut s = String::new();
    let st = &output.settings;
    let _ = writeln!(
        s,
        "# Titan's rotation: Sects. 4.2 and 5 of Noyelles, Lemaître & Vienne (2008), regenerated\n"
    );
    let _ = writeln!(s, "## Run\n");
    let _ = writeln!(
        s,
        "- ephemeris: `{}`; C/MR² = {}; model variants: {:?}",
        output.run.ephemeris, st.c_over_mr2, output.run.variants
    );
    let _ = writeln!(
        s,
        "- integration: start {} yr, {} steps of {} yr, K0 = {:.10e} rad ({:?}); samples {} (dt {:.5} d) and {} (dt {:.5} d){}",
        output.run.settings.start_years,
        output.run.steps,
        output.run.settings.step_years,
        output.run.initial.k0_rad,
        output.run.settings.initial.obliquity_formula,
        output.run.series[0].samples.len(),
        output.run.series[0].dt_years * 365.25,
        output.run.series[1].samples.len(),
        output.run.series[1].dt_years * 365.25,
        st.from_dir
            .as_ref()
            .map_or(String::new(), |d| format!("; read from `{}`", d.display()))
    );
    let _ = writeln!(
        s,
        "- identification: long periods within 3σ (formal σ and window shift in quadrature, and the measured modes' uncertainties; floor {:e} rad/yr), lower-order combinations preferred within {} of the resolution; recovered short periods within {:e} rad/yr\n",
        st.identify_tolerance_rad_per_year, st.resolution_equivalence_fraction, st.short_period_tolerance_rad_per_year
    );

    // Comparison table.
    let c = &output.comparison;
    let paper = paper_results::comparison_for(st.c_over_mr2);
    let _ = writeln!(
        s,
        "## Comparison between the analytical and numerical results\n"
    );
    let _ = writeln!(
        s,
        "| Parameter | paper analytical | this run analytical (App. B printed / exact) | paper numerical | this run numerical | difference from paper numerical |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let names = ["T_u (y)", "T_v (y)", "T_w (y)"];
    let measured = [c.t_u_years, c.t_v_years, c.t_w_years];
    let _ = writeln!(
        s,
        "| K* (rad) | {} | {:.8e} | {} | {:.8e} | {} |",
        paper.map_or("-".into(), |p| format!("{:.7e}", p.k_star_analytical_rad)),
        c.k_star_analytical_rad,
        paper.map_or("-".into(), |p| format!("{:.8e}", p.k_star_numerical_rad)),
        c.k_star_rad,
        paper.map_or("-".into(), |p| format!(
            "{:+.3}%",
            100.0 * relative(c.k_star_rad, p.k_star_numerical_rad)
        ))
    );
    let _ = writeln!(
        s,
        "| ε (arcmin) | 0 | 0 | {} | {:.4} | {} |",
        paper.map_or("-".into(), |p| format!("{}", p.epsilon_numerical_arcmin)),
        c.epsilon_arcmin,
        paper.map_or("-".into(), |p| format!(
            "{:+.4}′",
            c.epsilon_arcmin - p.epsilon_numerical_arcmin
        ))
    );
    for i in 0..3 {
        let _ = writeln!(
            s,
            "| {} | {} | {:.6} / {:.6} | {} | {:.6} | {} |",
            names[i],
            paper.map_or("-".into(), |p| format!("{}", p.periods_analytical_years[i])),
            c.periods_paper_formulas_years[i],
            c.periods_exact_years[i],
            paper.map_or("-".into(), |p| format!("{}", p.periods_numerical_years[i])),
            measured[i],
            paper.map_or("-".into(), |p| format!(
                "{:+.4}%",
                100.0 * relative(measured[i], p.periods_numerical_years[i])
            ))
        );
    }
    let _ = writeln!(
        s,
        "\nMean inclination of Titan over the run: {:.6e} rad (paper: {} numerical, {:.5e} analytical).\n",
        c.mean_inclination_rad,
        paper
            .and_then(|p| p.mean_inclination_numerical_rad)
            .map_or("not printed".into(), |x| format!("{x:.5e}")),
        paper_results::COMPTIT.mean_inclination_analytical_rad
    );

    // The reliability test behind T_u, T_v, T_w.
    let _ = writeln!(
        s,
        "## Free modes: reliability under a change of window (Laskar 1993, 2003)\n"
    );
    let _ = writeln!(
        s,
        "Each free mode is measured from the member (the strongest term of each sign near the analytical frequency) whose frequency moves least when the series is decomposed again with a window of order {} instead of 1. The shift is the measurement's uncertainty; a member blended with an unresolved neighbour moves.\n",
        super::reliability::ALTERNATE_WINDOW_ORDER
    );
    let _ = writeln!(
        s,
        "| mode | variable | member | ν, p = 1 (rad/yr) | ν, p = {} (rad/yr) | shift (rad/yr) | T, p = 1 (yr) | T, p = {} (yr) | chosen |",
        super::reliability::ALTERNATE_WINDOW_ORDER,
        super::reliability::ALTERNATE_WINDOW_ORDER
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    let free_names = [("φu", "P"), ("φv", "ρ"), ("φw", "ηq + iξq")];
    for (m, (name, variable)) in output.free_modes.iter().zip(free_names) {
        for (j, member) in m.members.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {name} | {variable} | {} | {:.10} | {} | {} | {:.5} | {} | {} |",
                if member.frequency > 0.0 { "+" } else { "−" },
                member.frequency,
                member
                    .alternate_frequency
                    .map_or("no counterpart".into(), |f| format!("{f:.10}")),
                member
                    .window_shift
                    .map_or("-".into(), |x| format!("{x:.2e}")),
                TAU / member.frequency.abs(),
                member
                    .alternate_frequency
                    .map_or("-".into(), |f| format!("{:.5}", TAU / f.abs())),
                if j == m.chosen {
                    format!(
                        "**yes**: T = {:.5} yr ± {:.1e} yr",
                        TAU / m.frequency_rad_per_year,
                        TAU * m.uncertainty_rad_per_year / m.frequency_rad_per_year.powi(2)
                    )
                } else {
                    "no".into()
                }
            );
        }
    }
    s.push('\n');

    // Proper modes.
    let _ = writeln!(s, "## Proper modes\n");
    let _ = writeln!(
        s,
        "| mode | paper ν (rad/yr) | this run ν (rad/yr) | relative difference | source |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (m, p) in output.modes.iter().zip(paper_results::PROPER_MODES.iter()) {
        let paper_f = if p.name.starts_with('φ') && ["φu", "φv", "φw"].contains(&p.name) {
            TAU / p.period
        } else {
            p.frequency_rad_per_year
        };
        let _ = writeln!(
            s,
            "| {} | {:.8} | {:.8} | {:+.2e} | {}{} |",
            m.name,
            paper_f,
            m.frequency_rad_per_year,
            relative(m.frequency_rad_per_year, paper_f),
            m.source,
            if m.fallback { " (FALLBACK)" } else { "" }
        );
    }
    s.push('\n');

    // Side-by-side tables.
    let mut disagreements = Vec::new();
    let mut unknown_identified = Vec::new();
    let mut amplitude_outliers = Vec::new();
    let mut missing = Vec::new();
    let _ = writeln!(
        s,
        "## Tables P, R, ηq + iξq, σ, ρ, K side by side (phases at J1980)\n"
    );
    for v in &output.variables {
        let table = v.variable.paper_table();
        let _ = writeln!(
            s,
            "### {} ({}: {})\n",
            v.variable.name(),
            table.key,
            table.caption
        );
        let _ = writeln!(
            s,
            "| N° | paper amp. | run amp. | Δ amp. | paper phase (°) | run phase (°) | Δ phase (°) | paper T | run T | Δ T | paper ident. | run ident. | agree |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for m in match_rows(table, v, &modes) {
            let p = m.paper;
            let Some(i) = m.run_index else {
                let _ = writeln!(
                    s,
                    "| {} | {:.8e} | not found | | {:.2} | | | {} | | | {} | | |",
                    p.number,
                    p.amplitude,
                    p.phase_deg,
                    paper_period_text(p),
                    p.label
                );
                missing.push(format!(
                    "{} row {} ({}, T = {})",
                    table.key,
                    p.number,
                    p.label,
                    paper_period_text(p)
                ));
                continue;
            };
            let t = &v.terms[i];
            let d_amp = relative(t.amplitude, p.amplitude);
            let run_period_years = t.period_years;
            let d_t = if p.period_in_days {
                relative(
                    t.short_period.as_ref().map_or(f64::NAN, |x| x.period_days),
                    p.period,
                )
            } else {
                relative(run_period_years, p.period)
            };
            let agree = m.agreement.map_or("-", Agreement::text);
            let _ = writeln!(
                s,
                "| {} | {:.8e} | {:.8e} | {:+.2}% | {:.2} | {:.2} | {:+.2} | {} | {} | {:+.3e} | {} | {} | {} |",
                p.number,
                p.amplitude,
                t.amplitude,
                100.0 * d_amp,
                p.phase_deg,
                t.phase_deg,
                phase_difference_deg(t.phase_deg, p.phase_deg),
                paper_period_text(p),
                period_text(t),
                d_t,
                p.label,
                t.identification.label,
                agree
            );
            if m.agreement.is_some_and(|a| !a.agrees()) {
                disagreements.push(format!(
                    "{} row {} (T = {}): paper `{}`, this run `{}` ({}; residual {:.2e} rad/yr; {}{})",
                    table.key,
                    p.number,
                    paper_period_text(p),
                    p.label,
                    t.identification.label,
                    t.identification.status,
                    t.identification.residual_rad_per_year.unwrap_or(f64::NAN),
                    match m.agreement {
                        Some(Agreement::PaperFitsLowerRank) => "the paper's combination is also within tolerance but has a higher order or more modes",
                        Some(Agreement::PaperWithinResolutionOnly) => "the paper's combination lies within the run's resolution floor but not within 3σ of the measured frequency, where this run's does: the two lines are closer than 9000 years resolve, and the measured frequency favours this run's",
                        _ => "the paper's combination is not within tolerance",
                    },
                    if t.identification.alternatives.is_empty() {
                        String::new()
                    } else {
                        format!(
                            "; also accepted: {}",
                            t.identification
                                .alternatives
                                .iter()
                                .map(|a| format!("{} ({:.1e})", a.label, a.residual_rad_per_year))
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    }
                ));
            }
            if p.label == "unknown" && t.identification.label != "unknown" {
                let sp = t.short_period.as_ref().map_or(String::new(), |x| {
                    format!(
                        "; true period {:.5} d, k1 = {} (residual {:.1e}), k2 = {} (residual {:.1e})",
                        x.period_days, x.k1, x.k1_residual, x.k2, x.k2_residual
                    )
                });
                unknown_identified.push(format!(
                    "{} row {} (paper T = {}): `{}` ({}), combination residual {:.2e} rad/yr within {:.2e}{}",
                    table.key,
                    p.number,
                    paper_period_text(p),
                    t.identification.label,
                    t.identification.status,
                    t.identification.residual_rad_per_year.unwrap_or(f64::NAN),
                    t.identification.tolerance_rad_per_year.unwrap_or(f64::NAN),
                    sp
                ));
            }
            if d_amp.abs() > AMPLITUDE_THRESHOLD {
                amplitude_outliers.push(format!(
                    "{} row {} ({}): paper {:.6e}, run {:.6e} ({:+.1}%)",
                    table.key,
                    p.number,
                    p.label,
                    p.amplitude,
                    t.amplitude,
                    100.0 * d_amp
                ));
            }
        }
        s.push('\n');
    }

    let list = |s: &mut String, title: &str, items: &[String], none: &str| {
        let _ = writeln!(s, "## {title}\n");
        if items.is_empty() {
            let _ = writeln!(s, "{none}\n");
        }
        for item in items {
            let _ = writeln!(s, "- {item}");
        }
        s.push('\n');
    };
    list(
        &mut s,
        "Labels this run disagrees with",
        &disagreements,
        "None.",
    );
    list(
        &mut s,
        "Paper \"unknown\" terms this run identifies",
        &unknown_identified,
        "None.",
    );
    list(
        &mut s,
        "Amplitudes differing from the paper by more than 5%",
        &amplitude_outliers,
        "None.",
    );
    list(
        &mut s,
        "Paper rows not found in this run",
        &missing,
        "None.",
    );
    let notes: Vec<String> = output
        .variables
        .iter()
        .flat_map(|v| {
            v.terms.iter().enumerate().filter_map(move |(j, t)| {
                t.identification.note.as_ref().map(|n| {
                    format!(
                        "{} term {} (T = {:.5} y): `{}`: {n}",
                        v.variable.name(),
                        j + 1,
                        t.period_years,
                        t.identification.label
                    )
                })
            })
        })
        .collect();
    list(
        &mut s,
        "Labels chosen by the resolution rule rather than within 3σ",
        &notes,
        "None.",
    );

    // Short periods.
    let _ = writeln!(
        s,
        "## Recovered short periods (two samples, eqs. nu1–k1 with the k1 prefactor corrected)\n"
    );
    let _ = writeln!(s, "| variable | amp. | detected T h1 (y) | detected T h2 (y) | true T (days) | k1 | k2 | k1 residual | ident. |");
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for v in &output.variables {
        for t in &v.terms {
            if let Some(sp) = &t.short_period {
                let _ = writeln!(
                    s,
                    "| {} | {:.6e} | {:.5} | {:.5} | {:.5} | {} | {} | {:.1e} | {} |",
                    v.variable.name(),
                    t.amplitude,
                    sp.detected_period_h1_years,
                    sp.detected_period_h2_years,
                    sp.period_days,
                    sp.k1,
                    sp.k2,
                    sp.k1_residual,
                    t.identification.label
                );
            }
        }
    }
    s.push('\n');

    // Plain statements.
    let _ = writeln!(
        s,
        "## Where and why this reproduction differs from the paper\n"
    );
    let fallback: Vec<&str> = output
        .modes
        .iter()
        .filter(|m| m.fallback)
        .map(|m| m.name.as_str())
        .collect();
    let mut notes = vec![
        "Short periods: the paper's eq. (k1) has the prefactor h2 where h1 is right; this run uses the corrected form, so its true periods (e.g. 15.946 d = λ6) differ from the printed 15.6612 / 15.6602 / 55.1128 days, which come from the typo (see src/alias.rs).".to_string(),
        "Identification: the run identifies with its own measured φu, φv, φw and the ephemeris' own λ, φ, Φ frequencies, not the printed ones; close pairs (φ6 vs −Φ6, 703.30 vs 703.51 y) cannot be split as lines in 9000 years (paper eq. splitNAFF). Each term is identified within 3σ of its own uncertainty (formal σ and window shift), so the measured frequency chooses between such a pair where it is precise enough (then the paper's choice is listed as \"within the resolution, not 3σ\") and the term is ambiguous where it is not; lower-order combinations closer than the resolution floor are preferred. Where the uncertainty is large (the weak ρ lines beyond row 20, window shifts up to 4.5e-5 rad/yr), low-order combinations of fast modes (−λ9 − 2Φ5 = 0.13764 rad/yr against 2φv − 7Φ6 = 0.13766) fit too and rank first: the frequency alone cannot tell them apart, the paper chose by the physical cause.".to_string(),
        format!("The analytical column uses Appendix B as printed (the paper's numbers) and the exact Hessian route: T_u, T_v, T_w = {:.6}, {:.5}, {:.5} y (exact).", c.periods_exact_years[0], c.periods_exact_years[1], c.periods_exact_years[2]),
        "Free librations (φu, φv, φw and every combination containing them): their amplitudes and phases are set by the initial conditions (Table condini1, K0 from eq. hs with the factor I that eq. kzero lacks) and the start epoch, not by the dynamics, so they are expected to differ from the paper more than the forced terms (Φ6, Φ8, λ9 …), whose phases agree to a fraction of a degree. See the variant runs for how much each choice moves them.".to_string(),
        "Table ρ row 14 is printed as φv − 3Φ6, the same label as row 7; its period 61.714 y is 2φv − 3Φ6 (paper typo), so that row is listed as a disagreement.".to_string(),
        format!("Decomposition rules: the run decomposes with super-resolution (no two terms closer than {} bin, as the paper's NAFF; the engine's default is the window's main-lobe half-width), and with the engine's rules for real series at ν = 0: a line closer to 0 than half that separation is fitted as the constant it cannot be told from. That rule, with the exact data projection of a refinement that does not converge, moved K* (the constant of K) by −0.006 % and ε by −0.11 % (both towards the paper) against the engine that allowed slow lines down to 0.02 bin; T_u, T_v and T_w did not move.", super::MIN_SEPARATION_BINS),
    ];
    // The free-libration amplitudes set every term ∝ √U, √V, √W (d'Alembert): the ratio
    // run/paper of the dominant free term, and its square for the V-terms, is the evidence.
    let ratio = |v: Variable, label: &str| {
        let result = output.variables.iter().find(|x| x.variable == v)?;
        let table = v.paper_table();
        match_rows(table, result, &modes)
            .into_iter()
            .find(|m| m.paper.label == label)
            .and_then(|m| {
                m.run_index
                    .map(|i| result.terms[i].amplitude / m.paper.amplitude)
            })
    };
    if let (Some(rv), Some(rw), Some(ru)) = (
        ratio(Variable::Rho, "φv"),
        ratio(Variable::EtaXi, "φw"),
        ratio(Variable::Sigma, "φu"),
    ) {
        notes.push(format!(
            "Free-libration amplitudes, run/paper: φu in σ {ru:.3}, φv in ρ {rv:.3}, φw in ηq + iξq {rw:.3}. Terms ∝ V (2φv, 2φv − kΦ6) should then scale by ≈ {:.3} and terms ∝ √V by ≈ {rv:.3}: the amplitude differences of those rows listed above follow from the free amplitudes (initial conditions), not from the forced dynamics.",
            rv * rv
        ));
    }
    // A free mode measured next to another line closer than two Fourier frequencies
    // (paper eq. splitNAFF) is not reliably split from it; the reliability test says
    // how much that costs.
    for ((name, v, period), m) in [
        ("T_u", Variable::BigP, c.t_u_years),
        ("T_v", Variable::Rho, c.t_v_years),
        ("T_w", Variable::EtaXi, c.t_w_years),
    ]
    .into_iter()
    .zip(&output.free_modes)
    {
        let Some(result) = output.variables.iter().find(|x| x.variable == v) else {
            continue;
        };
        let f = m.member().frequency;
        let nu0 = result.decompositions[1].resolution();
        let neighbours: Vec<String> = result
            .terms
            .iter()
            .filter(|t| t.short_period.is_none())
            .filter(|t| {
                // Signed for the complex ηq + iξq (−φw is far from +φw), |ν| for the real ones.
                let (nu, target) = if v == Variable::EtaXi {
                    (t.frequency, f)
                } else {
                    (t.frequency.abs(), f.abs())
                };
                let d = (nu - target).abs();
                d > 1e-12 && d < 2.0 * nu0
            })
            .map(|t| {
                format!(
                    "{:.3} y ({}, amplitude {:.3e})",
                    t.period_years, t.identification.label, t.amplitude
                )
            })
            .collect();
        let u_years = TAU * m.uncertainty_rad_per_year / (f * f);
        let mut note = format!(
            "{name} = {period:.5} ± {u_years:.1e} y (window shift under p = 1 → {}, Laskar's reliability test)",
            super::reliability::ALTERNATE_WINDOW_ORDER
        );
        let strongest = m
            .members
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.amplitude.total_cmp(&b.1.amplitude))
            .map(|(j, _)| j);
        if let Some(j) = strongest.filter(|&j| j != m.chosen) {
            let o = &m.members[j];
            let _ = write!(
                note,
                "; taken from the {} member: the stronger {} member ({:.5} y) moves by {} rad/yr, a blend with unresolved neighbours",
                if f > 0.0 { "+" } else { "−" },
                if o.frequency > 0.0 { "+" } else { "−" },
                TAU / o.frequency.abs(),
                o.window_shift
                    .map_or("more than half a bin".to_string(), |x| format!("{x:.1e}"))
            );
        }
        if !neighbours.is_empty() {
            let _ = write!(
                note,
                "; lines closer than 2ν0 = {:.2e} rad/yr (paper eq. splitNAFF): {}",
                2.0 * nu0,
                neighbours.join(", ")
            );
        }
        note.push('.');
        notes.push(note);
    }
    if output.run.ephemeris == "compact" {
        notes.push("The `compact` ephemeris is a truncation of TASS1.7 (terms ≥ 1e-5): forced terms from the dropped orbital terms are missing or weaker, and the mean inclination and K* move with the orbit; run with `--ephemeris tass:DIR` for the full theory.".into());
    }
    if !fallback.is_empty() {
        notes.push(format!(
            "The modes {} have no term in this ephemeris' series; the identifier uses the built-in printed values for them (marked FALLBACK above).",
            fallback.join(", ")
        ));
    }
    if let Some(p) = paper {
        notes.push(format!(
            "K* differs from the paper's numerical value by {:+.2}% and the mean inclination by {:+.2}%; K* follows Titan's inclination (eq. hs), so the two move together.",
            100.0 * relative(c.k_star_rad, p.k_star_numerical_rad),
            p.mean_inclination_numerical_rad.map_or(f64::NAN, |x| 100.0 * relative(c.mean_inclination_rad, x))
        ));
    }
    let span = output.run.series[1].dt_years * output.run.series[1].samples.len() as f64;
    if span < 8000.0 {
        notes.push(format!(
            "This run covers only {span:.0} years (the paper: 9059.56): the frequency resolution is {:.1e} rad/yr and long-period figures (T_v, T_w, Φ8) are correspondingly less accurate.",
            TAU / span
        ));
    }
    for n in notes {
        let _ = writeln!(s, "- {n}");
    }
    s.push('\n');

    let t = &output.timings;
    let _ = writeln!(s, "## Timings (s)\n");
    let _ = writeln!(
        s,
        "analytic {:.2}, integrate {:.2}, decompose {:.2}, recover {:.3}, identify {:.2}, tables {:.3}, plot {:.2}",
        t.analytic, t.integrate, t.decompose, t.recover, t.identify, t.tables, t.plot
    );
    s
}

#[derive(serde::Serialize)]
struct JsonTerm<'a> {
    frequency: f64,
    frequency_sigma: f64,
    /// |ν(p = 1) − ν(p = 2)| (the reliability test); null when not confirmed.
    window_shift_rad_per_year: Option<f64>,
    period_years: f64,
    amplitude: f64,
    phase_deg: f64,
    combination: &'a str,
    status: &'a str,
    coefficients: &'a BTreeMap<String, i64>,
    residual_rad_per_year: Option<f64>,
    cause: &'a Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: &'a Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    period_days: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k1: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k2: Option<i64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k1_residual: Option<f64>,
}

/// `summary.json`.
pub fn summary_json(output: &PipelineOutput) -> String {
    let c = &output.comparison;
    let mut variables = serde_json::Map::new();
    for v in &output.variables {
        let terms: Vec<JsonTerm<'_>> = v
            .terms
            .iter()
            .map(|t| JsonTerm {
                frequency: t.frequency,
                frequency_sigma: t.frequency_sigma,
                window_shift_rad_per_year: t.window_shift_rad_per_year,
                period_years: t.period_years,
                amplitude: t.amplitude,
                phase_deg: t.phase_deg,
                combination: &t.identification.label,
                status: &t.identification.status,
                coefficients: &t.identification.coefficients,
                residual_rad_per_year: t.identification.residual_rad_per_year,
                cause: &t.identification.cause,
                note: &t.identification.note,
                period_days: t.short_period.as_ref().map(|s| s.period_days),
                k1: t.short_period.as_ref().map(|s| s.k1),
                k2: t.short_period.as_ref().map(|s| s.k2),
                k1_residual: t.short_period.as_ref().map(|s| s.k1_residual),
            })
            .collect();
        let form = match v.variable.paper_table().form {
            SeriesForm::Cosine => "cosine",
            SeriesForm::Sine => "sine",
            SeriesForm::Complex => "complex",
        };
        variables.insert(
            v.variable.key().to_string(),
            serde_json::json!({ "series": form, "terms": terms }),
        );
    }
    let value = serde_json::json!({
        "paper": "Noyelles, Lemaitre & Vienne (2008), A&A 478, 959, Sects. 4.2 and 5",
        "ephemeris": output.run.ephemeris,
        "c_over_mr2": output.settings.c_over_mr2,
        "variants": output.run.variants,
        "phase_origin_years": 0.0,
        "comparison": {
            "K_star_rad": c.k_star_rad,
            "epsilon_arcmin": c.epsilon_arcmin,
            "T_u_years": c.t_u_years,
            "T_v_years": c.t_v_years,
            "T_w_years": c.t_w_years,
            "mean_inclination_rad": c.mean_inclination_rad,
            "K_star_analytical_rad": c.k_star_analytical_rad,
            "periods_paper_formulas_years": c.periods_paper_formulas_years,
            "periods_exact_years": c.periods_exact_years,
        },
        "modes": output.modes,
        "free_mode_reliability": output.free_modes,
        "timings": output.timings,
        "variables": variables,
        "files": output.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
    });
    serde_json::to_string_pretty(&value).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}
