//! The identification of one term as data: what every writer (table, CSV, JSON, the Titan
//! report) shows, built from an [`Identification`] in one place.

use super::{Candidate, Identification, IdentificationStatus, ModeSet, NameStyle};
use std::collections::BTreeMap;

/// The label of one term: the verdict, the best combination and the other accepted ones.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TermLabel {
    /// The verdict.
    pub status: IdentificationStatus,
    /// The best combination, such as `φv − 2Φ6 − Φ8` (`None` when unidentified).
    pub combination: Option<String>,
    /// Integer coefficient of every mode in the best combination, by mode name (empty when
    /// unidentified).
    pub coefficients: BTreeMap<String, i64>,
    /// `ν_term − k·ν`, rad per time unit (`None` when unidentified).
    pub residual: Option<f64>,
    /// The tolerance the best combination was accepted with, rad per time unit.
    pub tolerance: Option<f64>,
    /// The d'Alembert cause of the best combination, such as `√V·γ6²·γ8`.
    pub cause: Option<String>,
    /// Why the label is not simply the best by the identifier's ranking, when a caller
    /// overrides it (for instance a lower-order combination closer than the resolution).
    pub note: Option<String>,
    /// The other accepted combinations: first the equally good ones (`same_class`, present
    /// exactly when the status is ambiguous), then the runners-up in rank order.
    pub alternatives: Vec<AlternativeLabel>,
}

/// Another combination accepted for a term.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AlternativeLabel {
    /// The combination, such as `φ6 − Φ6`.
    pub combination: String,
    /// Its coefficients by mode name.
    pub coefficients: BTreeMap<String, i64>,
    /// `ν_term − k·ν`, rad per time unit.
    pub residual: f64,
    /// Same order and number of modes as the best: the term is ambiguous between them.
    pub same_class: bool,
    /// Accepted within the identifier's n·σ tolerance; `false` when a caller accepted it by
    /// another criterion (such as the resolution floor).
    pub within_sigma: bool,
}

impl TermLabel {
    /// The label of `identification`, with mode names and combinations in `style`.
    pub fn new(identification: &Identification, modes: &ModeSet, style: NameStyle) -> TermLabel {
        let text = |c: &Candidate| match style {
            NameStyle::Ascii => c.label_ascii.clone(),
            NameStyle::Unicode => c.label.clone(),
        };
        let best = identification
            .best
            .as_ref()
            .filter(|_| identification.status != IdentificationStatus::Unidentified);
        let alternatives = identification
            .equally_good
            .iter()
            .map(|c| (c, true))
            .chain(identification.runners_up.iter().map(|c| (c, false)))
            .map(|(c, same_class)| AlternativeLabel {
                combination: text(c),
                coefficients: c.combination.coefficients_by_name(modes, style),
                residual: c.residual,
                same_class,
                within_sigma: true,
            })
            .collect();
        TermLabel {
            status: identification.status,
            combination: best.map(text),
            coefficients: best
                .map(|b| b.combination.coefficients_by_name(modes, style))
                .unwrap_or_default(),
            residual: best.map(|b| b.residual),
            tolerance: best.map(|b| b.tolerance),
            cause: best.and_then(|b| b.cause.clone()),
            note: None,
            alternatives,
        }
    }

    /// The combinations as good as the best (non-empty exactly when ambiguous).
    pub fn equally_good(&self) -> impl Iterator<Item = &AlternativeLabel> {
        self.alternatives.iter().filter(|a| a.same_class)
    }

    /// The label of the conjugate line at `−ν`: every coefficient and residual negated.
    pub fn conjugate(&self) -> TermLabel {
        let negate = |c: &str| format!("−({c})");
        let negate_all =
            |m: &BTreeMap<String, i64>| m.iter().map(|(k, v)| (k.clone(), -v)).collect();
        TermLabel {
            status: self.status,
            combination: self.combination.as_deref().map(negate),
            coefficients: negate_all(&self.coefficients),
            residual: self.residual.map(|r| -r),
            tolerance: self.tolerance,
            cause: self.cause.clone(),
            note: self.note.clone(),
            alternatives: self
                .alternatives
                .iter()
                .map(|a| AlternativeLabel {
                    combination: negate(&a.combination),
                    coefficients: negate_all(&a.coefficients),
                    residual: -a.residual,
                    ..a.clone()
                })
                .collect(),
        }
    }

    /// What a table shows: the combination, marked when ambiguous, or `unidentified`.
    pub fn display(&self) -> String {
        match (self.status, &self.combination) {
            (IdentificationStatus::Unidentified, _) | (_, None) => "unidentified".to_string(),
            (IdentificationStatus::Identified, Some(c)) => c.clone(),
            (IdentificationStatus::Ambiguous, Some(c)) => {
                let also: Vec<&str> = self
                    .equally_good()
                    .map(|a| a.combination.as_str())
                    .collect();
                format!("{c} (ambiguous: also {})", also.join(", "))
            }
        }
    }
}
