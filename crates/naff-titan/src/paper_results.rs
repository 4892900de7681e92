//! The paper's printed results of Sects. 4.2 and 5 (Noyelles, Lemaître & Vienne 2008,
//! A&A 478, 959), as `const` data: the comparison values of `naff titan run`'s report.
//! They are never fed back as results.
//!
//! Amplitudes carry the table's scale factor already applied (Table 12 \[tab:R\] prints
//! "Amp. ×10⁵", so 9.17912502 is stored as 9.17912502e-5). Periods are in years, or in
//! days where the paper prints days ([`PaperTerm::period_in_days`]). Labels use the
//! notation of [`naff::identify::Combination::parse`]; the paper's "unknown" is kept.

use naff::identify::JULIAN_YEAR_DAYS;

/// How a table's series is written: `Cos` (`Σ A cos(ν t + φ)`), `Sin` (`Σ A sin(ν t + φ)`)
/// or `Exp` (`Σ A exp(i(ν t + φ))`).
pub use naff::SeriesForm;

/// One printed row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTerm {
    /// The table's N°.
    pub number: u32,
    /// Amplitude, scale factor applied.
    pub amplitude: f64,
    /// Phase, degrees, at J1980 (Table 9 \[tab:Ptits1\]: at the start of the analysis).
    pub phase_deg: f64,
    /// Period, years (or days when `period_in_days`).
    pub period: f64,
    /// The period is printed in days.
    pub period_in_days: bool,
    /// Identification, e.g. `φv − Φ6`, `constant` or `unknown`.
    pub label: &'static str,
    /// The "Cause" column.
    pub cause: &'static str,
}

/// One printed table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTable {
    /// The LaTeX label, e.g. `tab:R` (with `(h1)` or `(h2)` for the halves of Table 9).
    pub key: &'static str,
    /// The printed table number, e.g. 12 for `tab:R`.
    pub number: u32,
    /// The caption (shortened).
    pub caption: &'static str,
    /// The scale factor of the printed amplitude column (1e5 for "Amp. ×10⁵").
    pub printed_scale: f64,
    /// Cosine, sine or complex series.
    pub form: SeriesForm,
    /// The rows.
    pub terms: &'static [PaperTerm],
}

impl PaperTable {
    /// How the report cites the table: its printed number and LaTeX label, e.g.
    /// "Table 12 \[tab:R\]" or "Table 9 \[tab:Ptits1\] (h1)".
    pub fn citation(&self) -> String {
        match self.key.split_once(' ') {
            Some((label, half)) => format!("Table {} [{label}] {half}", self.number),
            None => format!("Table {} [{}]", self.number, self.key),
        }
    }
}

impl PaperTerm {
    /// The period in years (days converted with [`JULIAN_YEAR_DAYS`] d/yr).
    pub fn period_years(&self) -> f64 {
        if self.period_in_days {
            self.period / JULIAN_YEAR_DAYS
        } else {
            self.period
        }
    }
}

const fn t(
    number: u32,
    amplitude: f64,
    phase_deg: f64,
    period: f64,
    label: &'static str,
    cause: &'static str,
) -> PaperTerm {
    PaperTerm {
        number,
        amplitude,
        phase_deg,
        period,
        period_in_days: false,
        label,
        cause,
    }
}

const fn d(
    number: u32,
    amplitude: f64,
    phase_deg: f64,
    period_days: f64,
    label: &'static str,
) -> PaperTerm {
    PaperTerm {
        number,
        amplitude,
        phase_deg,
        period: period_days,
        period_in_days: true,
        label,
        cause: "",
    }
}

/// Table 9 \[tab:Ptits1\], "Decomposition of the solution for P with the two timesteps",
/// left half: h1 = 49.55712 days (848 steps). Phases at the start of the analysis
/// (4499.99344 yr before J1980). Term 3 is aliased (T printed 1.25952 y).
pub const PTITS1_H1: PaperTable = PaperTable {
    key: "tab:Ptits1 (h1)",
    number: 9,
    caption: "Decomposition of the solution for P with the two timesteps, h1 = 49.55712 days",
    printed_scale: 1.0,
    form: SeriesForm::Cos,
    terms: &[
        t(1, 1.000000002, -4.57e-8, 3.50e13, "constant", ""),
        t(2, 0.000099514, 0.76, 2.09773, "φu", ""),
        t(3, 0.000025104, 144.00, 1.25952, "unknown", ""),
    ],
};

/// Table 9 \[tab:Ptits1\], right half: h2 = 50.49216 days (864 steps). Term 3 aliased to
/// 0.83097 y.
pub const PTITS1_H2: PaperTable = PaperTable {
    key: "tab:Ptits1 (h2)",
    number: 9,
    caption: "Decomposition of the solution for P with the two timesteps, h2 = 50.49216 days",
    printed_scale: 1.0,
    form: SeriesForm::Cos,
    terms: &[
        t(1, 1.000000002, 8.95e-8, -1.82e13, "constant", ""),
        t(2, 0.000099514, 0.77, 2.09773, "φu", ""),
        t(3, 0.000025104, 144.00, 0.83097, "unknown", ""),
    ],
};

/// Table 11 \[tab:P\], "Quasiperiodic decomposition of the variable P" (cosine, J1980).
pub const TABLE_P: PaperTable = PaperTable {
    key: "tab:P",
    number: 11,
    caption: "Quasiperiodic decomposition of the variable P",
    printed_scale: 1.0,
    form: SeriesForm::Cos,
    terms: &[
        t(1, 1.000000002, 4.89e-10, -1.82e13, "constant", ""),
        t(2, 0.000099514, 63.00, 2.09773, "φu", "√U"),
        d(3, 0.000025104, 35.44, 15.6612, "unknown"),
    ],
};

/// Table 12 \[tab:R\], "Quasiperiodic decomposition of the variable R" (cosine, Amp. ×10⁵).
pub const TABLE_R: PaperTable = PaperTable {
    key: "tab:R",
    number: 12,
    caption: "Quasiperiodic decomposition of the variable R",
    printed_scale: 1e5,
    form: SeriesForm::Cos,
    terms: &[
        t(1, 9.17912502e-5, 2.07e-6, 6.12e10, "constant", ""),
        t(2, 8.22242693e-5, -170.93, 703.50790, "−Φ6", "γ6"),
        t(3, 2.28952572e-5, 174.72, 167.48834, "φv", "√V"),
        t(4, 1.49857669e-5, -143.60, 219.82166, "Φ6 + φv", "√V·γ6"),
        t(5, 0.30469561e-5, -107.54, 3252.81, "Φ8", "γ8"),
        t(6, 0.22920477e-5, -61.85, 899.49195, "Φ8 − Φ6", "γ6·γ8"),
        t(7, 0.05732146e-5, -80.14, 176.5406, "Φ8 + φv", "√V·γ8"),
        t(8, 0.01907471e-5, 163.85, 14.72857, "2λ9", "Sun"),
    ],
};

/// Table 13 \[tab:etaxi\], "Quasiperiodic decomposition of the complex variable ηq + iξq"
/// (Amp. ×10⁴).
pub const TABLE_ETAXI: PaperTable = PaperTable {
    key: "tab:etaxi",
    number: 13,
    caption: "Quasiperiodic decomposition of the complex variable ηq + iξq",
    printed_scale: 1e4,
    form: SeriesForm::Exp,
    terms: &[
        t(1, 9.12391728e-4, -51.69, 306.33602, "φw", "√W"),
        t(2, 6.01688587e-4, 51.69, -306.33605, "−φw", "√W"),
        t(3, 5.73033451e-4, 158.48, 351.70284, "φ6 − Φ6", "e6·γ6"),
        t(4, 3.83212940e-4, -158.48, -351.70284, "Φ6 − φ6", "e6·γ6"),
        t(5, 0.63642954e-4, -35.86, 135.27368, "φv − Φ6", "√V·γ6"),
        t(6, 0.38395548e-4, 35.86, -135.27368, "Φ6 − φv", "√V·γ6"),
    ],
};

/// Table 14 \[tab:sig\], "Quasiperiodic decomposition of the variable σ" (sine, Amp. ×10³).
pub const TABLE_SIGMA: PaperTable = PaperTable {
    key: "tab:sig",
    number: 14,
    caption: "Quasiperiodic decomposition of the variable σ",
    printed_scale: 1e3,
    form: SeriesForm::Sin,
    terms: &[
        t(1, 4.78176461e-3, 63.00, 2.09773, "φu", "√U"),
        d(2, 0.02510524e-3, 35.43, 15.6612, "unknown"),
        t(3, 0.01147635e-3, -5.61, 167.47831, "φv", "√V"),
        t(4, 0.01014094e-3, 8.48, 703.51797, "−Φ6", "γ6"),
        d(5, 0.00961527e-3, -74.09, 55.1128, "unknown"),
        t(6, 0.00896290e-3, -56.74, 2.11032, "φu + 2Φ6", "√U·γ6²"),
        t(7, 0.00891238e-3, 2.47, 2.08529, "φu − 2Φ6", "√U·γ6²"),
        d(8, 0.00744233e-3, 137.13, 15.6602, "unknown"),
        t(9, 0.00566630e-3, 165.69, 219.75766, "φv + Φ6", "√V·γ6"),
    ],
};

/// Table 15 \[tab:rho\], "Quasiperiodic decomposition of the variable ρ" (sine).
///
/// Paper typo kept as printed: rows 7 and 14 are both labelled φv − 3Φ6; row 14's
/// period 61.71406 y is 2φv − 3Φ6 (2π/(2·0.0375145 + 3·0.0089312) = 61.707 y). The report
/// compares the labels as printed and lists this row as a disagreement with its reason.
pub const TABLE_RHO: PaperTable = PaperTable {
    key: "tab:rho",
    number: 15,
    caption: "Quasiperiodic decomposition of the variable ρ",
    printed_scale: 1.0,
    form: SeriesForm::Sin,
    terms: &[
        t(1, 0.18089837, 175.64, 167.49723, "φv", "√V"),
        t(2, 0.15667339, -170.90, 703.52446, "−Φ6", "γ6"),
        t(3, 0.11829380, -175.17, 135.28724, "φv − Φ6", "√V·γ6"),
        t(4, 0.09023900, -161.91, 351.75789, "2Φ6", "γ6²"),
        t(5, 0.07735641, -166.02, 113.46712, "φv − 2Φ6", "√V·γ6²"),
        t(6, 0.05226443, -152.60, 234.50407, "−3Φ6", "γ6³"),
        t(7, 0.05058400, -156.89, 97.70793, "φv − 3Φ6", "√V·γ6³"),
        t(8, 0.03311443, -147.68, 85.79329, "φv − 4Φ6", "√V·γ6⁴"),
        t(9, 0.03060799, -143.30, 175.88361, "−4Φ6", "γ6⁴"),
        t(10, 0.02165111, -138.40, 76.46679, "φv − 5Φ6", "√V·γ6⁵"),
        t(11, 0.02035272, -173.58, 74.84659, "2φv − Φ6", "V·γ6"),
        t(12, 0.02027563, -167.25, 67.64828, "2φv − 2Φ6", "V·γ6²"),
        t(13, 0.01799820, -132.60, 140.70722, "−5Φ6", "γ6⁵"),
        t(14, 0.01785634, -158.19, 61.71406, "φv − 3Φ6", "√V·γ6³"),
        t(15, 0.01739585, 163.87, 14.72858, "2λ9", "Sun"),
        t(16, 0.01498249, -176.87, 83.76245, "2φv", "V"),
        t(17, 0.01472909, -149.81, 56.73966, "2φv − 4Φ6", "V·γ6⁴"),
        t(18, 0.01417957, -128.79, 68.97041, "φv − 6Φ6", "√V·γ6⁶"),
        t(19, 0.01152268, -140.62, 52.50108, "2φv − 5Φ6", "V·γ6⁵"),
        t(20, 0.01065513, -121.56, 117.25730, "−6Φ6", "γ6⁶"),
        t(21, 0.00929051, -148.93, 62.81242, "unknown", ""),
        t(22, 0.00899501, 154.97, 15.04352, "2λ9 + Φ6", "Sun, γ6"),
        t(23, 0.00881939, -131.88, 48.85511, "2φv − 6Φ6", "V·γ6⁶"),
        t(24, 0.00657942, -122.55, 45.68121, "2φv − 7Φ6", "V·γ6⁷"),
        t(25, 0.00635299, -110.18, 100.50834, "−7Φ6", "γ6⁷"),
        t(26, 0.00609640, -109.01, 57.66387, "unknown", ""),
        t(
            27,
            0.00584381,
            -87.12,
            109.64279,
            "φv − 2Φ6 − Φ8",
            "√V·γ6²·γ8",
        ),
        t(
            28,
            0.00584403,
            -95.53,
            129.88963,
            "φv − Φ6 − Φ8",
            "√V·γ6·γ8",
        ),
        t(29, 0.00531164, -19.68, 29.44635, "λ9", "Sun"),
        t(30, 0.00513296, -81.36, 317.28640, "−2Φ6 − Φ8", "γ6²·γ8"),
    ],
};

/// Table 16 \[tab:K\], "Quasiperiodic decomposition of K" (cosine, Amp. ×10² rad).
pub const TABLE_K: PaperTable = PaperTable {
    key: "tab:K",
    number: 16,
    caption: "Quasiperiodic decomposition of K",
    printed_scale: 1e2,
    form: SeriesForm::Cos,
    terms: &[
        t(1, 1.25481164e-2, 8.68e-10, -2.65e13, "constant", ""),
        t(2, 0.68465799e-2, -170.92, 703.51272, "−Φ6", "γ6"),
        t(3, 0.17842225e-2, 175.02, 167.49146, "φv", "√V"),
        t(4, 0.10246867e-2, -161.88, 351.76856, "−2Φ6", "γ6²"),
        t(5, 0.07264971e-2, -15.67, 219.80041, "φv + Φ6", "√V·γ6"),
    ],
};

/// One row of Table 10 \[tab:propmodes\], "Proper modes of the system".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperMode {
    /// Name, e.g. `Φ6`.
    pub name: &'static str,
    /// Frequency, rad/yr.
    pub frequency_rad_per_year: f64,
    /// Printed period.
    pub period: f64,
    /// The period is printed in days.
    pub period_in_days: bool,
    /// The "Cause" column.
    pub cause: &'static str,
}

const fn m(name: &'static str, f: f64, period: f64, days: bool, cause: &'static str) -> PaperMode {
    PaperMode {
        name,
        frequency_rad_per_year: f,
        period,
        period_in_days: days,
        cause,
    }
}

/// Table 10 \[tab:propmodes\] (λ5…λ9 from Vienne & Duriez 1995; φu, φv, φw from the
/// paper's own numerical integration).
pub const PROPER_MODES: [PaperMode; 13] = [
    m("λ5", 508.00932017, 4.52, true, "Rhea"),
    m("λ6", 143.92404729, 15.95, true, "Titan"),
    m("λ8", 28.92852233, 79.33, true, "Iapetus"),
    m("φ5", 0.17554922, 35.79, false, "e5"),
    m("Φ5", -0.17546762, 35.81, false, "γ5"),
    m("φ6", 0.00893386, 703.30, false, "e6"),
    m("Φ6", -0.00893124, 703.51, false, "γ6"),
    m("φ8", 0.00197469, 3181.86, false, "e8"),
    m("Φ8", -0.00192554, 3263.07, false, "γ8"),
    m("λ9", 0.21329912, 29.46, false, "Sun"),
    m("φu", 2.995, 2.09773, false, "√U"),
    m("φv", 0.0375, 167.4883, false, "√V"),
    m("φw", 0.0205, 306.3360, false, "√W"),
];

/// Table 17 \[tab:comptit\] (C/MR² = 0.31) or Table 19 \[tab:comptitdr\] (0.35): "Comparison between our
/// analytical and numerical results".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperComparison {
    /// The C/MR² of the table.
    pub c_over_mr2: f64,
    /// K* analytical, rad.
    pub k_star_analytical_rad: f64,
    /// K* numerical, rad.
    pub k_star_numerical_rad: f64,
    /// ε numerical, arcmin (analytical: 0).
    pub epsilon_numerical_arcmin: f64,
    /// T_u, T_v, T_w analytical, years.
    pub periods_analytical_years: [f64; 3],
    /// T_u, T_v, T_w numerical, years.
    pub periods_numerical_years: [f64; 3],
    /// Mean inclination of Titan in the numerical model, rad (Sect. 5.1 text; only
    /// printed for 0.31).
    pub mean_inclination_numerical_rad: Option<f64>,
    /// Mean inclination in the analytical model, rad (Sect. 5.1 text).
    pub mean_inclination_analytical_rad: f64,
}

/// Table 17 \[tab:comptit\] and the mean inclinations of Sect. 5.1 (1.12049e-2 analytical,
/// 1.18985e-2 numerical).
pub const COMPTIT: PaperComparison = PaperComparison {
    c_over_mr2: 0.31,
    k_star_analytical_rad: 1.1204859e-2,
    k_star_numerical_rad: 1.25481164e-2,
    epsilon_numerical_arcmin: 2.233,
    periods_analytical_years: [2.094508, 167.36642, 306.62399],
    periods_numerical_years: [2.09773, 167.49723, 306.33602],
    mean_inclination_numerical_rad: Some(1.18985e-2),
    mean_inclination_analytical_rad: 1.12049e-2,
};

/// Table 19 \[tab:comptitdr\] (C/MR² = 0.35); the analytical periods are Table 18 \[tab:frekdr\].
/// The printed analytical K* equals the 0.31 value (1.1204859e-2), which is the mean
/// inclination, not K* for 0.35: kept as printed.
pub const COMPTITDR: PaperComparison = PaperComparison {
    c_over_mr2: 0.35,
    k_star_analytical_rad: 1.1204859e-2,
    k_star_numerical_rad: 1.272996e-2,
    epsilon_numerical_arcmin: 2.858,
    periods_analytical_years: [2.225839, 188.987571, 346.236493],
    periods_numerical_years: [2.22896, 189.10854, 348.49661],
    mean_inclination_numerical_rad: None,
    mean_inclination_analytical_rad: 1.12049e-2,
};

/// The comparison table for a C/MR², if the paper prints one.
pub fn comparison_for(c_over_mr2: f64) -> Option<&'static PaperComparison> {
    [&COMPTIT, &COMPTITDR]
        .into_iter()
        .find(|c| (c.c_over_mr2 - c_over_mr2).abs() < 1e-9)
}

/// The six decomposition tables of Sect. 4.2 in the paper's order.
pub const DECOMPOSITION_TABLES: [&PaperTable; 6] = [
    &TABLE_P,
    &TABLE_R,
    &TABLE_ETAXI,
    &TABLE_SIGMA,
    &TABLE_RHO,
    &TABLE_K,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn printed_periods_match_printed_frequencies_of_proper_modes() {
        // The table's own consistency: 2π/ν against the printed period, to the printed digits.
        for mode in &PROPER_MODES[..10] {
            let mut period = std::f64::consts::TAU / mode.frequency_rad_per_year.abs();
            if mode.period_in_days {
                period *= JULIAN_YEAR_DAYS;
            }
            assert!(
                (period - mode.period).abs() < 0.006 * mode.period.max(1.0),
                "{}: {period} vs {}",
                mode.name,
                mode.period
            );
        }
    }

    #[test]
    fn rho_has_thirty_rows_and_amplitudes_decrease_mostly() {
        assert_eq!(TABLE_RHO.terms.len(), 30);
        assert!(TABLE_RHO.terms[0].amplitude > TABLE_RHO.terms[29].amplitude);
        assert!((TABLE_R.terms[0].amplitude - 9.17912502e-5).abs() < 1e-14);
    }
}
