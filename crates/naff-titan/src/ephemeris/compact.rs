//! `compact`: a built-in truncation of Titan's TASS1.7 series, so that the Titan commands
//! work on a fresh clone.
//!
//! Source: TASS1.7 (Vienne & Duriez 1995, A&A 297, 588; Duriez & Vienne 1997, A&A 324,
//! 366, as distributed by IMCCE), Titan's terms with amplitude ≥ 1e-5 excluding dn. The arguments are phase + frequency·t: the
//! multipliers of the other satellites' long-period longitudes are dropped (their effect
//! on these terms is below 1e-7). The dn series is replaced by its constant term.

use super::series::{SeriesEphemeris, SeriesTerm};
use super::KM_PER_AU;
use naff::identify::JULIAN_YEAR_DAYS;

/// λ0, rad (TASS1.7, Titan's `lambda0_rad`).
pub const LAMBDA0_RAD: f64 = 4.936792168079816;
/// Mean motion n = dλ/dt, rad/yr (TASS1.7; the paper's Table 1 value).
pub const MEAN_MOTION_RAD_PER_YEAR: f64 = 143.9240478491399;
/// The constant dn applied to n0 for the semi-major axis (TASS1.7 dn term 1: amplitude
/// 1.348089930929860e-4 at phase π; trailing zero dropped).
pub const DN: f64 = -1.34808993092986e-4;
/// Reference mean motion n0 for the semi-major axis, rad/day (TASS1.7).
pub const N0_RAD_PER_DAY: f64 = 0.394042567691;
/// Gauss' constant GK, AU^1.5/day (TASS1.7 header, `tass17_constants.csv`).
pub const GAUSS_K: f64 = 0.01720209895;
/// M_Sun/M_Saturn (TASS1.7 header `TAS`).
pub const SUN_OVER_SATURN_MASS: f64 = 3498.790;
/// M_Saturn/m_Titan (TASS1.7, `tass17_satellites.csv`).
pub const SATURN_OVER_TITAN_MASS: f64 = 4225.86397789;

/// (amplitude, phase rad, frequency rad/yr) of λ − λ0 − n t = Σ A sin(φ + ν t).
pub const LAMBDA_TERMS: [(f64, f64, f64); 8] = [
    (1.489184840960493e-03, 4.482905304402765, 0.0019255435925),
    (6.277976937099409e-04, 0.164170306930971, 0.0089312395953),
    (2.064532509871716e-04, 2.875895084979086, 0.4265982401557),
    (1.839936992682087e-04, 4.432539236156053, 0.2132991200779),
    (3.205222547434483e-05, 2.421050292728566, 0.0068679937842),
    (2.910646188137447e-05, 4.133511734209461, 0.6398973602336),
    (2.782832942434251e-05, 2.085876834041031, 0.0178677285925),
    (1.208825245395646e-05, 1.284546431278216, 364.0852728872593),
];

/// z = e·exp(iϖ) = Σ A exp(i(φ + ν t)).
pub const Z_TERMS: [(f64, f64, f64); 8] = [
    (2.892653650392732e-02, 2.687601928257754, 0.0089338642962),
    (1.921261556124706e-04, 0.604978519822608, -0.0089338642962),
    (7.446564554937326e-05, 3.484557927409254, 0.4176643758595),
    (2.429402127836536e-05, 4.497027349870592, 0.0070083207037),
    (2.391668026442592e-05, 4.004671318127588, 0.0108594078888),
    (1.720731211496869e-05, 3.423177098527374, 0.0019746908259),
    (6.687871156591785e-05, 4.936792307996836, 143.9240472855692),
    (1.01008461628473e-05, 6.221338739275052, 508.0093201728285),
];

/// ζ = sin(I/2)·exp(iΩ) = Σ A exp(i(φ + ν t)).
pub const ZETA_TERMS: [(f64, f64, f64); 8] = [
    (5.602364095311453e-03, 3.221498291239513, 0.0000000000000),
    (2.789942947721349e-03, 6.204694901726296, -0.0089312395953),
    (1.312363309291625e-04, 5.044269214427242, -0.0019255435925),
    (1.12567079040643e-04, 6.084205141557698, 0.4265982401557),
    (1.916668518784865e-05, 5.094974746907165, -0.2132991200779),
    (1.497943297409488e-05, 1.070503341744811, 0.6398973602336),
    (1.144622908335464e-05, 4.298020835227772, 0.2132991200779),
    (1.105889373330841e-05, 3.817225181469991, -0.0068311878363),
];

/// GM_Saturn·(1 + m_Titan/M_Saturn), AU³/yr² (GM_Saturn = GK²·D²/TAS with D the days per Julian year, data README).
pub fn gm_au3_per_year2() -> f64 {
    GAUSS_K * GAUSS_K * JULIAN_YEAR_DAYS * JULIAN_YEAR_DAYS / SUN_OVER_SATURN_MASS
        * (1.0 + 1.0 / SATURN_OVER_TITAN_MASS)
}

/// The `compact` ephemeris of Titan.
pub fn compact() -> SeriesEphemeris {
    let n0 = N0_RAD_PER_DAY * JULIAN_YEAR_DAYS;
    let to_terms = |t: &[(f64, f64, f64)]| -> Vec<SeriesTerm> {
        t.iter()
            .map(|&(a, p, f)| SeriesTerm::plain(a, p, f))
            .collect()
    };
    SeriesEphemeris {
        name: "compact".into(),
        satellite: 6,
        lambda0_rad: LAMBDA0_RAD,
        lambda_rate_rad_per_year: MEAN_MOTION_RAD_PER_YEAR,
        reference_semi_major_axis_km: (gm_au3_per_year2() / (n0 * n0)).cbrt() * KM_PER_AU,
        dn: vec![SeriesTerm::plain(DN, 0.0, 0.0)],
        lambda: to_terms(&LAMBDA_TERMS),
        z: to_terms(&Z_TERMS),
        zeta: to_terms(&ZETA_TERMS),
        delta_lambda: Default::default(),
    }
}
