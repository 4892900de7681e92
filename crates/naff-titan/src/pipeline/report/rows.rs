//! The matching of the paper's rows to the run's terms, shared by the three outputs.

use crate::paper_results::{PaperTable, PaperTerm, SeriesForm};
use crate::pipeline::results::combination_text;
use crate::pipeline::results::{PipelineOutput, VariableResult};
use crate::pipeline::settings::Variable;
use naff::identify::{Combination, ModeSet, NameStyle};
use std::collections::BTreeMap;
use std::f64::consts::TAU;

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
    /// The report's "agree" column.
    pub(super) fn text(self) -> &'static str {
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
    let real = table.form != SeriesForm::Exp;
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
                return Some(if combination_text(run) == "constant" {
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

/// The mode set the run identified with (rebuilt from its sources).
pub fn mode_set(output: &PipelineOutput) -> ModeSet {
    crate::pipeline::modes::mode_set(&output.modes)
        .unwrap_or_else(|_| crate::modes::titan_mode_set(naff::identify::TimeUnit::Years))
}

/// The result of `v` (the first variable if `v` is missing).
pub(super) fn variable(output: &PipelineOutput, v: Variable) -> &VariableResult {
    output
        .variables
        .iter()
        .find(|x| x.variable == v)
        .unwrap_or(&output.variables[0])
}
