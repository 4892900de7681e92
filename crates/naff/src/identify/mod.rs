//! Naming terms as integer combinations `k·ν` of named fundamental frequencies ("proper
//! modes"), as in Noyelles, Lemaître & Vienne (2008), Sect. 4.2, Tables P to K.
//!
//! # Search
//! A term of frequency `ν_t` (standard error `σ_t`) is matched against integer vectors `k`
//! with total order `|k|₁ ≤ K_max` (by default 8) and at most `M` non-zero entries (by
//! default 3). Rather than scanning all `(2K_max+1)^13` vectors, the search enumerates the
//! supports (sets of at most `M` modes), loops over the coefficients of all modes of a
//! support but the fastest one, and solves for the last coefficient directly: the
//! admissible values form the integer interval `[(r − T)/ν_last, (r + T)/ν_last]`, where `r`
//! is what is left of `ν_t`. Branches whose remaining order budget cannot bring `r` back
//! within the tolerance are pruned.
//!
//! # Acceptance and ranking
//! A combination is accepted when
//! `|k·ν − ν_t| ≤ max(n_σ·√(σ_t² + Σ (k_i σ_i)²), floor)`, where `σ_i` is the (optional)
//! uncertainty of mode `i` and `floor = max(tolerance, relative_tolerance·|ν_t|)` is the
//! user's floor. With `σ_i = 0` this is the plain `max(n_σ·σ_t, floor)`. Accepted
//! combinations are ranked by total order, then by number of modes, then by residual over
//! tolerance. When several combinations share the best order and number of modes, the term
//! is **ambiguous**: all of them are reported (the best-fitting first), none is forced.
//! Nothing accepted means **unidentified**.
//!
//! For a real series (cosines of `ν ≥ 0`), `k` and `−k` are the same line; the sign is
//! chosen so that `k·ν > 0` (the paper writes `−Φ6` for 703.5 y, since `Φ6 < 0`, but in
//! its Table ρ also `2Φ6` for `+351.76 y`; both conventions denote the same line).
//!
//! # Plausibility (d'Alembert)
//! Each mode may carry a *cause*: the small parameter its amplitude is proportional to
//! (`e6`, `γ6`, `√V`, …) or the body it comes from (`Titan`, `Sun`). A combination's
//! cause is `Π cause_i^|k_i|` over the small parameters, e.g. `√V·γ6²·γ8`, following the
//! "Cause" column of the paper's tables; with numeric values of the small parameters it is
//! also a number, the plausibility score. It is shown, never used to accept or rank.

mod label;
pub use label::{AlternativeLabel, TermLabel};

use crate::error::{Error, Result};
use crate::term::{Decomposition, SignalKind};
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Days per Julian year (IAU: 365.25 days of 86400 s SI), for converting between rad/yr
/// and rad/day.
pub const JULIAN_YEAR_DAYS: f64 = 365.25;

/// The time unit of the data the modes are applied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum TimeUnit {
    /// Julian years (365.25 days).
    Years,
    /// Days.
    Days,
}

impl TimeUnit {
    fn per_year(self) -> f64 {
        match self {
            TimeUnit::Years => 1.0,
            TimeUnit::Days => 1.0 / JULIAN_YEAR_DAYS,
        }
    }
    fn per_day(self) -> f64 {
        match self {
            TimeUnit::Years => JULIAN_YEAR_DAYS,
            TimeUnit::Days => 1.0,
        }
    }
}

/// How a mode's frequency is written in a modes file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrequencyUnit {
    /// `rad/yr`.
    RadPerYear,
    /// `rad/d`.
    RadPerDay,
    /// `rad`: rad per time unit of the data.
    RadPerTimeUnit,
    /// `cycles/yr`.
    CyclesPerYear,
    /// `cycles/d`.
    CyclesPerDay,
    /// `cycles`: cycles per time unit of the data.
    CyclesPerTimeUnit,
    /// `yr`: a (signed) period in years.
    PeriodYears,
    /// `d`: a (signed) period in days.
    PeriodDays,
    /// `period`: a (signed) period in time units of the data.
    PeriodTimeUnits,
}

impl FrequencyUnit {
    /// Parses a unit name (case-insensitive): `rad/yr` (`rad/y`, `rad/year`), `rad/d`
    /// (`rad/day`), `rad` (`rad/unit`), `cycles/yr`, `cycles/d`, `cycles` (`cycles/unit`),
    /// `yr` (`y`, `years`, `period/yr`), `d` (`days`, `period/d`), `period`.
    pub fn parse(s: &str) -> Option<Self> {
        use FrequencyUnit::*;
        Some(match s.trim().to_ascii_lowercase().as_str() {
            "rad/yr" | "rad/y" | "rad/year" | "rad.y^-1" => RadPerYear,
            "rad/d" | "rad/day" => RadPerDay,
            "rad" | "rad/unit" => RadPerTimeUnit,
            "cycles/yr" | "cycles/y" | "cycles/year" => CyclesPerYear,
            "cycles/d" | "cycles/day" => CyclesPerDay,
            "cycles" | "cycles/unit" => CyclesPerTimeUnit,
            "yr" | "y" | "years" | "period/yr" => PeriodYears,
            "d" | "days" | "period/d" => PeriodDays,
            "period" | "period/unit" => PeriodTimeUnits,
            _ => return None,
        })
    }

    /// Converts `(value, sigma)` in this unit to rad per time unit of the data.
    pub fn to_rad_per_time_unit(self, value: f64, sigma: f64, time: TimeUnit) -> (f64, f64) {
        use FrequencyUnit::*;
        let rate = |scale: f64| (value * scale, sigma * scale);
        // A period T (in time units) is ν = 2π/T, σ_ν = 2π·σ_T/T².
        let period = |t: f64, s: f64| (TAU / t, TAU * s / (t * t));
        match self {
            RadPerYear => rate(time.per_year()),
            RadPerDay => rate(time.per_day()),
            RadPerTimeUnit => rate(1.0),
            CyclesPerYear => rate(TAU * time.per_year()),
            CyclesPerDay => rate(TAU * time.per_day()),
            CyclesPerTimeUnit => rate(TAU),
            PeriodYears => period(value / time.per_year(), sigma / time.per_year()),
            PeriodDays => period(value / time.per_day(), sigma / time.per_day()),
            PeriodTimeUnits => period(value, sigma),
        }
    }
}

/// What a mode's amplitude comes from, for the d'Alembert "Cause" column.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Cause {
    /// Symbol, e.g. `γ6`, `√V`, `Titan`.
    pub symbol: String,
    /// A small parameter (raised to `|k|` in a combination) rather than a body name.
    pub small: bool,
    /// Numeric value of the small parameter, if known.
    pub value: Option<f64>,
}

/// One named fundamental frequency.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ProperMode {
    /// Display name (Unicode allowed), e.g. `Φ6`.
    pub name: String,
    /// ASCII name, e.g. `Phi_6`.
    pub ascii_name: String,
    /// Angular frequency, rad per time unit of the data (signed).
    pub frequency: f64,
    /// Standard error of `frequency`, rad per time unit (0 if unknown).
    pub sigma: f64,
    /// What the mode's amplitude comes from, if known.
    pub cause: Option<Cause>,
}

impl ProperMode {
    /// A mode with no uncertainty and no cause; the ASCII name is transliterated.
    pub fn new(name: &str, frequency: f64) -> Self {
        Self {
            name: name.to_string(),
            ascii_name: ascii_fallback(name),
            frequency,
            sigma: 0.0,
            cause: None,
        }
    }
}

/// ASCII transliteration of a mode name: Greek letters spelled out, a `_` before the
/// subscript (`φv` → `phi_v`, `Φ6` → `Phi_6`, `λ9` → `lambda_9`).
pub fn ascii_fallback(name: &str) -> String {
    const GREEK: &[(char, &str)] = &[
        ('α', "alpha"),
        ('β', "beta"),
        ('γ', "gamma"),
        ('δ', "delta"),
        ('ε', "epsilon"),
        ('η', "eta"),
        ('θ', "theta"),
        ('κ', "kappa"),
        ('λ', "lambda"),
        ('μ', "mu"),
        ('ν', "nu"),
        ('ξ', "xi"),
        ('π', "pi"),
        ('ρ', "rho"),
        ('σ', "sigma"),
        ('τ', "tau"),
        ('φ', "phi"),
        ('ϕ', "phi"),
        ('χ', "chi"),
        ('ψ', "psi"),
        ('ω', "omega"),
        ('Γ', "Gamma"),
        ('Δ', "Delta"),
        ('Θ', "Theta"),
        ('Λ', "Lambda"),
        ('Ξ', "Xi"),
        ('Π', "Pi"),
        ('Σ', "Sigma"),
        ('Φ', "Phi"),
        ('Ψ', "Psi"),
        ('Ω', "Omega"),
    ];
    if name.is_ascii() {
        return name.to_string();
    }
    let mut out = String::new();
    let mut chars = name.chars().peekable();
    while let Some(c) = chars.next() {
        if let Some((_, s)) = GREEK.iter().find(|(g, _)| *g == c) {
            out.push_str(s);
            if chars.peek().is_some_and(|n| n.is_ascii_alphanumeric()) {
                out.push('_');
            }
        } else if c.is_ascii() {
            out.push(c);
        } else {
            out.push('?');
        }
    }
    out
}

/// A validated set of proper modes.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeSet {
    modes: Vec<ProperMode>,
}

fn modes_error(reason: impl Into<String>) -> Error {
    Error::Modes {
        reason: reason.into(),
    }
}

impl ModeSet {
    /// Validates a set: at least one mode, unique names (Unicode and ASCII), finite
    /// non-zero frequencies, finite `σ ≥ 0`.
    pub fn new(modes: Vec<ProperMode>) -> Result<Self> {
        if modes.is_empty() {
            return Err(modes_error("the set is empty"));
        }
        for (i, m) in modes.iter().enumerate() {
            if m.name.trim().is_empty() || m.ascii_name.trim().is_empty() {
                return Err(modes_error(format!("mode {i}: empty name")));
            }
            if !(m.frequency.is_finite() && m.frequency != 0.0) {
                return Err(modes_error(format!(
                    "mode {} ({i}): frequency {} must be finite and non-zero",
                    m.name, m.frequency
                )));
            }
            if !(m.sigma.is_finite() && m.sigma >= 0.0) {
                return Err(modes_error(format!(
                    "mode {} ({i}): sigma {} must be finite and ≥ 0",
                    m.name, m.sigma
                )));
            }
            for (j, o) in modes[..i].iter().enumerate() {
                let names = [&o.name, &o.ascii_name];
                if names.contains(&&m.name) || names.contains(&&m.ascii_name) {
                    return Err(modes_error(format!(
                        "mode {i} ({}/{}) repeats the name of mode {j} ({}/{})",
                        m.name, m.ascii_name, o.name, o.ascii_name
                    )));
                }
            }
        }
        Ok(Self { modes })
    }

    /// The Titan set of the paper's Table "Proper modes of the system" (Noyelles,
    /// Lemaître & Vienne 2008, Sect. 4.2), in rad per `time` unit, taken as exact (σ = 0):
    /// the basis is defined by the printed values, and only the terms' uncertainties and
    /// the user's floor set the tolerance (see [`titan_with_printed_sigma`](Self::titan_with_printed_sigma)
    /// for the table's own precision).
    ///
    /// λ5…λ9 and the secular modes φ5…Φ8 are the printed frequencies (8 decimals, rad/yr,
    /// from Vienne & Duriez 1995); the free librations φu, φv, φw are taken from their
    /// printed periods (2.09773, 167.4883, 306.3360 yr), which carry more digits than the
    /// printed frequencies (2.995, 0.0375, 0.0205 rad/yr, consistent after rounding).
    pub fn titan(time: TimeUnit) -> Self {
        let mut set = Self::titan_with_printed_sigma(time);
        for m in &mut set.modes {
            m.sigma = 0.0;
        }
        set
    }

    /// [`titan`](Self::titan) with each mode's σ set to half a unit of the last printed
    /// digit of the column used (5e-9 rad/yr for the frequencies; for the periods of φu,
    /// φv, φw, 5e-6, 5e-5 and 5e-5 yr, i.e. 7.1e-6, 1.1e-8 and 3.3e-9 rad/yr). With it,
    /// φu + 2Φ6 and φu − 2φ6 (2.6e-6 rad/yr apart) are, honestly, ambiguous.
    pub fn titan_with_printed_sigma(time: TimeUnit) -> Self {
        let modes = TITAN_MODES
            .iter()
            .map(|r| {
                let (frequency, sigma) = r.unit.to_rad_per_time_unit(r.value, r.sigma, time);
                ProperMode {
                    name: r.name.to_string(),
                    ascii_name: r.ascii.to_string(),
                    frequency,
                    sigma,
                    cause: Some(Cause {
                        symbol: r.cause.to_string(),
                        small: r.small,
                        value: None,
                    }),
                }
            })
            .collect();
        Self::new(modes).expect("the built-in Titan set is valid")
    }

    /// Reads a set from CSV text: a header naming the columns `name`, `frequency`, `unit`
    /// (required) and `ascii`, `sigma` (same unit as `frequency`), `cause`, `small`
    /// (`true`/`false`, default true), `cause_value` (optional); `#` starts a comment line.
    /// Fields may not contain commas.
    pub fn from_csv_str(text: &str, time: TimeUnit) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, header) = lines
            .next()
            .ok_or_else(|| modes_error("the modes file has no header line"))?;
        let columns: Vec<String> = header
            .split(',')
            .map(|c| c.trim().to_ascii_lowercase())
            .collect();
        let col = |name: &str| columns.iter().position(|c| c == name);
        let required = |name: &str| {
            col(name).ok_or_else(|| {
                modes_error(format!(
                    "the header `{header}` lacks the column `{name}` (need name, frequency, unit)"
                ))
            })
        };
        let (c_name, c_freq, c_unit) =
            (required("name")?, required("frequency")?, required("unit")?);
        let mut modes = Vec::new();
        for (line_no, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != columns.len() {
                return Err(modes_error(format!(
                    "line {line_no}: {} fields, the header has {}",
                    fields.len(),
                    columns.len()
                )));
            }
            let get = |c: Option<usize>| c.map(|c| fields[c]).filter(|s| !s.is_empty());
            let record = RawMode {
                name: fields[c_name].to_string(),
                ascii: get(col("ascii")).map(str::to_string),
                frequency: parse_number(fields[c_freq], line_no, "frequency")?,
                unit: fields[c_unit].to_string(),
                sigma: get(col("sigma"))
                    .map(|s| parse_number(s, line_no, "sigma"))
                    .transpose()?,
                cause: get(col("cause")).map(str::to_string),
                small: get(col("small"))
                    .map(|s| parse_bool(s, line_no, "small"))
                    .transpose()?,
                cause_value: get(col("cause_value"))
                    .map(|s| parse_number(s, line_no, "cause_value"))
                    .transpose()?,
            };
            modes.push(record.into_mode(&format!("line {line_no}"), time)?);
        }
        Self::new(modes)
    }

    /// Reads a set from TOML text: an array of tables `[[mode]]` with the keys of the CSV
    /// columns (`name`, `frequency`, `unit`, and optionally `ascii`, `sigma`, `cause`,
    /// `small`, `cause_value`). Needs the `toml` feature.
    #[cfg(feature = "toml")]
    pub fn from_toml_str(text: &str, time: TimeUnit) -> Result<Self> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| modes_error(format!("TOML: {}", e.message())))?;
        let entries = table
            .get("mode")
            .and_then(|v| v.as_array())
            .ok_or_else(|| modes_error("TOML: no [[mode]] array"))?;
        let mut modes = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            let at = format!("[[mode]] {}", i + 1);
            let t = e
                .as_table()
                .ok_or_else(|| modes_error(format!("{at}: not a table")))?;
            let string = |k: &str| t.get(k).and_then(|v| v.as_str()).map(str::to_string);
            let number = |k: &str| {
                t.get(k).map(|v| {
                    v.as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .ok_or_else(|| modes_error(format!("{at}: `{k}` = {v} is not a number")))
                })
            };
            let record = RawMode {
                name: string("name")
                    .ok_or_else(|| modes_error(format!("{at}: missing string `name`")))?,
                ascii: string("ascii"),
                frequency: number("frequency")
                    .ok_or_else(|| modes_error(format!("{at}: missing `frequency`")))??,
                unit: string("unit")
                    .ok_or_else(|| modes_error(format!("{at}: missing string `unit`")))?,
                sigma: number("sigma").transpose()?,
                cause: string("cause"),
                small: t.get("small").and_then(|v| v.as_bool()),
                cause_value: number("cause_value").transpose()?,
            };
            modes.push(record.into_mode(&at, time)?);
        }
        Self::new(modes)
    }

    /// Reads a set from a `.csv` or `.toml` file (by extension), or `titan` for the
    /// built-in set.
    pub fn from_path(path: &std::path::Path, time: TimeUnit) -> Result<Self> {
        if path.as_os_str() == "titan" {
            return Ok(Self::titan(time));
        }
        let text = std::fs::read_to_string(path)
            .map_err(|e| modes_error(format!("{}: {e}", path.display())))?;
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let with_path = |e: Error| match e {
            Error::Modes { reason } => modes_error(format!("{}: {reason}", path.display())),
            other => other,
        };
        match ext.as_str() {
            "csv" => Self::from_csv_str(&text, time).map_err(with_path),
            #[cfg(feature = "toml")]
            "toml" => Self::from_toml_str(&text, time).map_err(with_path),
            _ => Err(modes_error(format!(
                "{}: unknown modes file type `{ext}` (expected .csv or .toml)",
                path.display()
            ))),
        }
    }

    /// The modes.
    pub fn modes(&self) -> &[ProperMode] {
        &self.modes
    }
    /// Number of modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }
    /// Always false: a validated set has at least one mode.
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }
    /// Index of the mode with this Unicode or ASCII name.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.modes
            .iter()
            .position(|m| m.name == name || m.ascii_name == name)
    }
    /// A copy with mode `name`'s σ replaced.
    pub fn with_sigma(mut self, name: &str, sigma: f64) -> Result<Self> {
        let i = self
            .find(name)
            .ok_or_else(|| modes_error(format!("no mode named `{name}`")))?;
        self.modes[i].sigma = sigma;
        Self::new(self.modes)
    }
}

fn parse_number(s: &str, line: usize, column: &str) -> Result<f64> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| {
            modes_error(format!(
                "line {line}, column {column}: `{s}` is not a finite number"
            ))
        })
}

fn parse_bool(s: &str, line: usize, column: &str) -> Result<bool> {
    match s.to_ascii_lowercase().as_str() {
        "true" | "yes" | "1" => Ok(true),
        "false" | "no" | "0" => Ok(false),
        _ => Err(modes_error(format!(
            "line {line}, column {column}: `{s}` is not true/false"
        ))),
    }
}

struct RawMode {
    name: String,
    ascii: Option<String>,
    frequency: f64,
    unit: String,
    sigma: Option<f64>,
    cause: Option<String>,
    small: Option<bool>,
    cause_value: Option<f64>,
}

impl RawMode {
    fn into_mode(self, at: &str, time: TimeUnit) -> Result<ProperMode> {
        let unit = FrequencyUnit::parse(&self.unit).ok_or_else(|| {
            modes_error(format!(
                "{at}, mode {}: unknown unit `{}` (rad/yr, rad/d, rad, cycles/yr, cycles/d, cycles, yr, d, period)",
                self.name, self.unit
            ))
        })?;
        if self.frequency == 0.0 {
            return Err(modes_error(format!(
                "{at}, mode {}: frequency (or period) is zero",
                self.name
            )));
        }
        let sigma = self.sigma.unwrap_or(0.0);
        if sigma < 0.0 {
            return Err(modes_error(format!(
                "{at}, mode {}: sigma {sigma} is negative",
                self.name
            )));
        }
        let (frequency, sigma) = unit.to_rad_per_time_unit(self.frequency, sigma, time);
        Ok(ProperMode {
            ascii_name: self.ascii.unwrap_or_else(|| ascii_fallback(&self.name)),
            name: self.name,
            frequency,
            sigma: sigma.abs(),
            cause: self.cause.map(|symbol| Cause {
                symbol,
                small: self.small.unwrap_or(true),
                value: self.cause_value,
            }),
        })
    }
}

/// One row of the built-in Titan table.
struct TitanRow {
    name: &'static str,
    ascii: &'static str,
    value: f64,
    sigma: f64,
    unit: FrequencyUnit,
    cause: &'static str,
    small: bool,
}

/// Table "Proper modes of the system" of Noyelles, Lemaître & Vienne (2008), Sect. 4.2.
/// Frequencies in rad/yr (8 printed decimals, σ = 5e-9) for λ5…λ9 and φ5…Φ8; periods in
/// years for the free librations φu, φv, φw (σ = half a unit of the last printed digit).
/// Causes: the fourth column of the table.
const TITAN_MODES: &[TitanRow] = &[
    TitanRow {
        name: "λ5",
        ascii: "lambda_5",
        value: 508.00932017,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "Rhea",
        small: false,
    },
    TitanRow {
        name: "λ6",
        ascii: "lambda_6",
        value: 143.92404729,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "Titan",
        small: false,
    },
    TitanRow {
        name: "λ8",
        ascii: "lambda_8",
        value: 28.92852233,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "Iapetus",
        small: false,
    },
    TitanRow {
        name: "φ5",
        ascii: "phi_5",
        value: 0.17554922,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "e5",
        small: true,
    },
    TitanRow {
        name: "Φ5",
        ascii: "Phi_5",
        value: -0.17546762,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "γ5",
        small: true,
    },
    TitanRow {
        name: "φ6",
        ascii: "phi_6",
        value: 0.00893386,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "e6",
        small: true,
    },
    TitanRow {
        name: "Φ6",
        ascii: "Phi_6",
        value: -0.00893124,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "γ6",
        small: true,
    },
    TitanRow {
        name: "φ8",
        ascii: "phi_8",
        value: 0.00197469,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "e8",
        small: true,
    },
    TitanRow {
        name: "Φ8",
        ascii: "Phi_8",
        value: -0.00192554,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "γ8",
        small: true,
    },
    TitanRow {
        name: "λ9",
        ascii: "lambda_9",
        value: 0.21329912,
        sigma: 5e-9,
        unit: FrequencyUnit::RadPerYear,
        cause: "Sun",
        small: false,
    },
    TitanRow {
        name: "φu",
        ascii: "phi_u",
        value: 2.09773,
        sigma: 5e-6,
        unit: FrequencyUnit::PeriodYears,
        cause: "√U",
        small: true,
    },
    TitanRow {
        name: "φv",
        ascii: "phi_v",
        value: 167.4883,
        sigma: 5e-5,
        unit: FrequencyUnit::PeriodYears,
        cause: "√V",
        small: true,
    },
    TitanRow {
        name: "φw",
        ascii: "phi_w",
        value: 306.3360,
        sigma: 5e-5,
        unit: FrequencyUnit::PeriodYears,
        cause: "√W",
        small: true,
    },
];

/// How to write mode names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum NameStyle {
    /// `φv − 2Φ6 − Φ8`.
    Unicode,
    /// `phi_v - 2*Phi_6 - Phi_8`.
    Ascii,
}

/// An integer combination `Σ k_i·ν_i` of the modes of a [`ModeSet`] (sparse, by index).
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Combination {
    /// `(mode index, coefficient)`, sorted by index, no zero coefficient.
    pub coefficients: Vec<(usize, i32)>,
}

impl Combination {
    /// Builds a combination, dropping zeros and merging repeated indices.
    pub fn new(mut coefficients: Vec<(usize, i32)>) -> Self {
        coefficients.sort_by_key(|&(i, _)| i);
        let mut merged: Vec<(usize, i32)> = Vec::new();
        for (i, k) in coefficients {
            match merged.last_mut() {
                Some((j, c)) if *j == i => *c += k,
                _ => merged.push((i, k)),
            }
        }
        merged.retain(|&(_, k)| k != 0);
        Self {
            coefficients: merged,
        }
    }
    /// Total order `|k|₁`.
    pub fn order(&self) -> u32 {
        self.coefficients
            .iter()
            .map(|&(_, k)| k.unsigned_abs())
            .sum()
    }
    /// Number of modes involved.
    pub fn n_modes(&self) -> usize {
        self.coefficients.len()
    }
    /// The zero combination (a constant term).
    pub fn is_constant(&self) -> bool {
        self.coefficients.is_empty()
    }
    /// `−k`.
    pub fn negated(&self) -> Self {
        Self {
            coefficients: self.coefficients.iter().map(|&(i, k)| (i, -k)).collect(),
        }
    }
    /// `{mode name: coefficient}` with the Unicode or ASCII names (for JSON output).
    pub fn coefficients_by_name(
        &self,
        modes: &ModeSet,
        style: NameStyle,
    ) -> std::collections::BTreeMap<String, i64> {
        self.coefficients
            .iter()
            .map(|&(i, k)| {
                let m = &modes.modes[i];
                let name = match style {
                    NameStyle::Unicode => m.name.clone(),
                    NameStyle::Ascii => m.ascii_name.clone(),
                };
                (name, k as i64)
            })
            .collect()
    }
    /// `k·ν`, rad per time unit.
    pub fn frequency(&self, modes: &ModeSet) -> f64 {
        self.coefficients
            .iter()
            .map(|&(i, k)| k as f64 * modes.modes[i].frequency)
            .sum()
    }
    /// `√(Σ (k_i σ_i)²)`, rad per time unit.
    pub fn sigma(&self, modes: &ModeSet) -> f64 {
        self.coefficients
            .iter()
            .map(|&(i, k)| (k as f64 * modes.modes[i].sigma).powi(2))
            .sum::<f64>()
            .sqrt()
    }
    /// The coefficient of mode `index` (0 if absent).
    pub fn coefficient(&self, index: usize) -> i32 {
        self.coefficients
            .iter()
            .find(|&&(i, _)| i == index)
            .map_or(0, |&(_, k)| k)
    }

    /// The coefficients in label order: positive coefficients first, then each group by
    /// decreasing `|ν_i|` (`φv − 2Φ6 − Φ8`, `2λ9 + Φ6`, `−2Φ6 − Φ8`, as the paper writes).
    fn display_order(&self, modes: &ModeSet) -> Vec<(usize, i32)> {
        let mut parts = self.coefficients.clone();
        parts.sort_by(|a, b| {
            let fa = modes.modes[a.0].frequency.abs();
            let fb = modes.modes[b.0].frequency.abs();
            (a.1 < 0)
                .cmp(&(b.1 < 0))
                .then(fb.total_cmp(&fa))
                .then(a.0.cmp(&b.0))
        });
        parts
    }

    /// Writes the combination in label order: `φv − 2Φ6 − Φ8`, `−Φ6`,
    /// `constant`; ASCII: `phi_v - 2*Phi_6 - Phi_8`.
    pub fn format(&self, modes: &ModeSet, style: NameStyle) -> String {
        if self.is_constant() {
            return "constant".to_string();
        }
        let parts = self.display_order(modes);
        let (minus, times) = match style {
            NameStyle::Unicode => ("−", ""),
            NameStyle::Ascii => ("-", "*"),
        };
        let mut out = String::new();
        for (n, &(i, k)) in parts.iter().enumerate() {
            let name = match style {
                NameStyle::Unicode => &modes.modes[i].name,
                NameStyle::Ascii => &modes.modes[i].ascii_name,
            };
            match (n, k < 0) {
                (0, true) => out.push_str(minus),
                (0, false) => {}
                (_, true) => {
                    let _ = write!(out, " {minus} ");
                }
                (_, false) => out.push_str(" + "),
            }
            if k.unsigned_abs() != 1 {
                let _ = write!(out, "{}{times}", k.unsigned_abs());
            }
            out.push_str(name);
        }
        out
    }

    /// Parses `φv − 2Φ6 − Φ8`, `2λ9 + Φ6`, `-Phi_6`, `phi_v - 2*Phi_6`, `constant`
    /// (Unicode or ASCII names, `−` or `-`, optional `*` or spaces after the coefficient).
    pub fn parse(text: &str, modes: &ModeSet) -> Result<Self> {
        let s = text.trim();
        if s.eq_ignore_ascii_case("constant") || s == "0" {
            return Ok(Self::default());
        }
        let s = s.replace('−', "-");
        let mut coefficients = Vec::new();
        let mut rest = s.as_str().trim_start();
        while !rest.is_empty() {
            let mut sign = 1;
            if let Some(r) = rest.strip_prefix('-') {
                sign = -1;
                rest = r.trim_start();
            } else if let Some(r) = rest.strip_prefix('+') {
                rest = r.trim_start();
            } else if !coefficients.is_empty() {
                return Err(modes_error(format!(
                    "combination `{text}`: expected + or − before `{rest}`"
                )));
            }
            let digits = rest.chars().take_while(char::is_ascii_digit).count();
            let k: i32 = if digits == 0 {
                1
            } else {
                rest[..digits]
                    .parse()
                    .map_err(|_| modes_error(format!("combination `{text}`: bad coefficient")))?
            };
            rest = rest[digits..].trim_start();
            rest = rest.strip_prefix('*').unwrap_or(rest).trim_start();
            let end = rest.find(['+', '-', ' ']).unwrap_or(rest.len());
            let name = &rest[..end];
            let i = modes.find(name).ok_or_else(|| {
                modes_error(format!("combination `{text}`: unknown mode `{name}`"))
            })?;
            coefficients.push((i, sign * k));
            rest = rest[end..].trim_start();
        }
        Ok(Self::new(coefficients))
    }

    /// The d'Alembert cause `Π cause_i^|k_i|` (`√V·γ6²·γ8`; `Sun, γ6` when a body is
    /// involved), and its numeric value when every small parameter has one.
    pub fn cause(&self, modes: &ModeSet) -> (Option<String>, Option<f64>) {
        let mut bodies = Vec::new();
        let mut small = Vec::new();
        let mut value = Some(1.0);
        let mut any = false;
        for (i, k) in self.display_order(modes) {
            let Some(c) = &modes.modes[i].cause else {
                value = None;
                continue;
            };
            any = true;
            if c.small {
                let p = k.unsigned_abs();
                small.push(if p == 1 {
                    c.symbol.clone()
                } else {
                    format!("{}{}", c.symbol, superscript(p))
                });
                value = value.zip(c.value).map(|(v, x)| v * x.powi(p as i32));
            } else if !bodies.contains(&c.symbol) {
                bodies.push(c.symbol.clone());
            }
        }
        if !any {
            return (None, None);
        }
        let mut parts = bodies;
        if !small.is_empty() {
            parts.push(small.join("·"));
        }
        (Some(parts.join(", ")), value)
    }
}

fn superscript(n: u32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    n.to_string()
        .chars()
        .map(|c| DIGITS[c.to_digit(10).unwrap_or(0) as usize])
        .collect()
}

/// Options of the identifier, validated by [`IdentifierBuilder::build`].
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    max_order: u32,
    max_modes: usize,
    n_sigma: f64,
    tolerance: f64,
    relative_tolerance: f64,
    max_runners_up: usize,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            max_order: 8,
            max_modes: 3,
            n_sigma: 3.0,
            tolerance: 0.0,
            relative_tolerance: 1e-10,
            max_runners_up: 5,
        }
    }
}

/// Builds an [`Identifier`].
#[derive(Debug, Clone)]
pub struct IdentifierBuilder {
    modes: ModeSet,
    options: IdentifyOptions,
}

impl IdentifierBuilder {
    /// Largest total order `|k|₁`. By default, 8. Must be in 1..=64.
    pub fn max_order(mut self, k: u32) -> Self {
        self.options.max_order = k;
        self
    }
    /// Largest number of non-zero coefficients. By default, 3. Must be in 1..=6.
    pub fn max_modes(mut self, m: usize) -> Self {
        self.options.max_modes = m;
        self
    }
    /// Number of standard errors accepted. By default, 3. Must be finite and > 0.
    pub fn n_sigma(mut self, n: f64) -> Self {
        self.options.n_sigma = n;
        self
    }
    /// Absolute floor of the tolerance, rad per time unit. By default, 0.
    /// Must be finite and ≥ 0.
    pub fn tolerance(mut self, rad_per_time_unit: f64) -> Self {
        self.options.tolerance = rad_per_time_unit;
        self
    }
    /// Floor of the tolerance relative to `|ν_term|`. By default, 1e-10 (round-off of the
    /// engine). Must be in [0, 1).
    pub fn relative_tolerance(mut self, r: f64) -> Self {
        self.options.relative_tolerance = r;
        self
    }
    /// Number of runners-up reported after the best class. By default, 5.
    pub fn max_runners_up(mut self, n: usize) -> Self {
        self.options.max_runners_up = n;
        self
    }

    /// Validates the options.
    pub fn build(self) -> Result<Identifier> {
        let o = &self.options;
        if !(1..=64).contains(&o.max_order) {
            return Err(modes_error(format!(
                "max_order = {} must be in 1..=64",
                o.max_order
            )));
        }
        if !(1..=6).contains(&o.max_modes) {
            return Err(modes_error(format!(
                "max_modes = {} must be in 1..=6",
                o.max_modes
            )));
        }
        if !(o.n_sigma.is_finite() && o.n_sigma > 0.0) {
            return Err(modes_error(format!(
                "n_sigma = {} must be finite and > 0",
                o.n_sigma
            )));
        }
        if !(o.tolerance.is_finite() && o.tolerance >= 0.0) {
            return Err(modes_error(format!(
                "tolerance = {} must be finite and ≥ 0",
                o.tolerance
            )));
        }
        if !(0.0..1.0).contains(&o.relative_tolerance) {
            return Err(modes_error(format!(
                "relative_tolerance = {} must be in [0, 1)",
                o.relative_tolerance
            )));
        }
        Ok(Identifier {
            modes: self.modes,
            options: self.options,
        })
    }
}

/// One accepted combination for a term.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Candidate {
    /// The combination, with the sign that matches the term.
    pub combination: Combination,
    /// `k·ν`, rad per time unit.
    pub frequency: f64,
    /// `ν_term − k·ν`, rad per time unit.
    pub residual: f64,
    /// The tolerance it was accepted with.
    pub tolerance: f64,
    /// Unicode label, e.g. `φv − 2Φ6 − Φ8`.
    pub label: String,
    /// ASCII label, e.g. `phi_v - 2*Phi_6 - Phi_8`.
    pub label_ascii: String,
    /// d'Alembert cause, e.g. `√V·γ6²·γ8` (shown, never used to rank).
    pub cause: Option<String>,
    /// Numeric plausibility `Π ε_i^|k_i|` when every small parameter has a value.
    pub plausibility: Option<f64>,
}

/// The verdict on one term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum IdentificationStatus {
    /// Exactly one combination in the best (order, number of modes) class.
    Identified,
    /// Several combinations share the best order and number of modes.
    Ambiguous,
    /// Nothing within tolerance.
    Unidentified,
}

impl std::fmt::Display for IdentificationStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            IdentificationStatus::Identified => "identified",
            IdentificationStatus::Ambiguous => "ambiguous",
            IdentificationStatus::Unidentified => "unidentified",
        })
    }
}

/// The identification of one term.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Identification {
    /// The term's frequency as searched, rad per time unit (`|ν|` for a real series).
    pub frequency: f64,
    /// The term's frequency standard error used.
    pub frequency_sigma: f64,
    /// The verdict.
    pub status: IdentificationStatus,
    /// The best candidate (lowest order, fewest modes, best fit), if any.
    pub best: Option<Candidate>,
    /// The other candidates of the best class (non-empty exactly when ambiguous).
    pub equally_good: Vec<Candidate>,
    /// The next candidates, in rank order.
    pub runners_up: Vec<Candidate>,
}

/// Names terms as integer combinations of a [`ModeSet`].
#[derive(Debug, Clone)]
pub struct Identifier {
    modes: ModeSet,
    options: IdentifyOptions,
}

struct Search<'a> {
    modes: &'a ModeSet,
    target: f64,
    sigma_term: f64,
    n_sigma: f64,
    floor: f64,
    /// Upper bound of every candidate's tolerance.
    bound: f64,
    max_order: u32,
    found: Vec<(Combination, f64, f64)>,
}

impl Search<'_> {
    fn tolerance(&self, c: &Combination) -> f64 {
        (self.n_sigma * self.sigma_term.hypot(c.sigma(self.modes))).max(self.floor)
    }

    fn consider(&mut self, c: Combination) {
        let f = c.frequency(self.modes);
        let tol = self.tolerance(&c);
        if (self.target - f).abs() <= tol {
            self.found.push((c, f, tol));
        }
    }

    /// Coefficients for `support[depth..]`, with `partial` the sum so far and `budget` the
    /// order left. The last mode of the support is solved for, not enumerated.
    fn recurse(
        &mut self,
        support: &[usize],
        depth: usize,
        coeffs: &mut Vec<i32>,
        partial: f64,
        budget: u32,
    ) {
        let rest = &support[depth..];
        let r = self.target - partial;
        // Pruning: the remaining modes cannot move the sum by more than budget·max|ν|.
        let reach = budget as f64
            * rest
                .iter()
                .map(|&i| self.modes.modes[i].frequency.abs())
                .fold(0.0, f64::max);
        if r.abs() - reach > self.bound {
            return;
        }
        if rest.len() == 1 {
            let nu = self.modes.modes[rest[0]].frequency;
            let (a, b) = ((r - self.bound) / nu, (r + self.bound) / nu);
            let lo = a.min(b).ceil().max(-(budget as f64));
            let hi = a.max(b).floor().min(budget as f64);
            let mut k = lo;
            while k <= hi {
                if k != 0.0 {
                    coeffs.push(k as i32);
                    let c = Combination::new(
                        support
                            .iter()
                            .copied()
                            .zip(coeffs.iter().copied())
                            .collect(),
                    );
                    coeffs.pop();
                    self.consider(c);
                }
                k += 1.0;
            }
            return;
        }
        // Every later mode needs |k| ≥ 1.
        let reserve = (rest.len() - 1) as i32;
        let kmax = budget as i32 - reserve;
        let nu = self.modes.modes[rest[0]].frequency;
        for k in -kmax..=kmax {
            if k == 0 {
                continue;
            }
            coeffs.push(k);
            self.recurse(
                support,
                depth + 1,
                coeffs,
                partial + k as f64 * nu,
                budget - k.unsigned_abs(),
            );
            coeffs.pop();
        }
    }
}

/// All subsets of `0..n` of size `size`, in lexicographic order.
fn subsets(n: usize, size: usize, out: &mut Vec<Vec<usize>>) {
    fn go(start: usize, n: usize, size: usize, cur: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if cur.len() == size {
            out.push(cur.clone());
            return;
        }
        for i in start..n {
            cur.push(i);
            go(i + 1, n, size, cur, out);
            cur.pop();
        }
    }
    go(0, n, size, &mut Vec::new(), out);
}

impl Identifier {
    /// A builder over `modes` with every option at its default.
    pub fn builder(modes: ModeSet) -> IdentifierBuilder {
        IdentifierBuilder {
            modes,
            options: IdentifyOptions::default(),
        }
    }

    /// The modes.
    pub fn modes(&self) -> &ModeSet {
        &self.modes
    }

    /// The options.
    pub fn options(&self) -> &IdentifyOptions {
        &self.options
    }

    fn candidate(&self, c: Combination, f: f64, tol: f64, target: f64) -> Candidate {
        let (cause, plausibility) = c.cause(&self.modes);
        Candidate {
            label: c.format(&self.modes, NameStyle::Unicode),
            label_ascii: c.format(&self.modes, NameStyle::Ascii),
            combination: c,
            frequency: f,
            residual: target - f,
            tolerance: tol,
            cause,
            plausibility,
        }
    }

    /// Identifies one frequency `ν` (rad per time unit) with standard error `sigma`. For a
    /// real series (`real = true`) `|ν|` is matched and `k·ν > 0` is returned.
    ///
    /// Errors ([`Error::Modes`]) when `ν` or `σ` is not finite or `σ < 0`.
    pub fn identify_frequency(
        &self,
        frequency: f64,
        sigma: f64,
        real: bool,
    ) -> Result<Identification> {
        if !(frequency.is_finite() && sigma.is_finite() && sigma >= 0.0) {
            return Err(modes_error(format!(
                "term frequency {frequency} or sigma {sigma} is not finite and ≥ 0"
            )));
        }
        let target = if real { frequency.abs() } else { frequency };
        let o = &self.options;
        let floor = o.tolerance.max(o.relative_tolerance * target.abs());
        let max_mode_sigma = self.modes.modes.iter().map(|m| m.sigma).fold(0.0, f64::max);
        let bound = (o.n_sigma * sigma.hypot(o.max_order as f64 * max_mode_sigma)).max(floor);
        let mut search = Search {
            modes: &self.modes,
            target,
            sigma_term: sigma,
            n_sigma: o.n_sigma,
            floor,
            bound,
            max_order: o.max_order,
            found: Vec::new(),
        };
        search.consider(Combination::default());
        let mut supports = Vec::new();
        for size in 1..=o.max_modes.min(self.modes.len()) {
            supports.clear();
            subsets(self.modes.len(), size, &mut supports);
            for s in &supports {
                // Solve for the fastest mode of the support: the narrowest interval.
                let mut s = s.clone();
                let fastest = (0..s.len())
                    .max_by(|&a, &b| {
                        let fa = self.modes.modes[s[a]].frequency.abs();
                        let fb = self.modes.modes[s[b]].frequency.abs();
                        fa.total_cmp(&fb)
                    })
                    .unwrap_or(0);
                let last = s.len() - 1;
                s.swap(fastest, last);
                search.recurse(&s, 0, &mut Vec::new(), 0.0, search.max_order);
            }
        }
        let mut found = search.found;
        let key = |c: &(Combination, f64, f64)| (c.0.order(), c.0.n_modes());
        found.sort_by(|a, b| {
            key(a)
                .cmp(&key(b))
                .then(((target - a.1).abs() / a.2).total_cmp(&((target - b.1).abs() / b.2)))
        });
        found.dedup_by(|a, b| a.0 == b.0);
        let mut ranked = found
            .into_iter()
            .map(|(c, f, t)| self.candidate(c, f, t, target));
        let Some(best) = ranked.next() else {
            return Ok(Identification {
                frequency: target,
                frequency_sigma: sigma,
                status: IdentificationStatus::Unidentified,
                best: None,
                equally_good: Vec::new(),
                runners_up: Vec::new(),
            });
        };
        let class = (best.combination.order(), best.combination.n_modes());
        let rest: Vec<Candidate> = ranked.collect();
        let (equally_good, others): (Vec<_>, Vec<_>) = rest
            .into_iter()
            .partition(|c| (c.combination.order(), c.combination.n_modes()) == class);
        Ok(Identification {
            frequency: target,
            frequency_sigma: sigma,
            status: if equally_good.is_empty() {
                IdentificationStatus::Identified
            } else {
                IdentificationStatus::Ambiguous
            },
            best: Some(best),
            equally_good,
            runners_up: others.into_iter().take(o.max_runners_up).collect(),
        })
    }

    /// Identifies every term of a decomposition (in its order), using each term's
    /// `frequency_sigma`.
    pub fn identify(&self, decomposition: &Decomposition) -> Result<Vec<Identification>> {
        let real = decomposition.kind == SignalKind::Real;
        decomposition
            .terms
            .iter()
            .enumerate()
            .map(|(i, t)| {
                self.identify_frequency(t.frequency, t.frequency_sigma, real)
                    .map_err(|e| match e {
                        Error::Modes { reason } => modes_error(format!("term {i}: {reason}")),
                        other => other,
                    })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn titan() -> ModeSet {
        ModeSet::titan(TimeUnit::Years)
    }

    fn label(id: &Identification) -> &str {
        &id.best.as_ref().expect("identified").label
    }

    #[test]
    fn exact_combinations_are_found_with_their_labels() {
        let m = titan();
        let id = Identifier::builder(m.clone())
            .tolerance(1e-12)
            .build()
            .unwrap();
        for text in ["φv − 2Φ6 − Φ8", "2λ9 + Φ6", "−Φ6", "λ6", "3λ6 − λ5"] {
            let c = Combination::parse(text, &m).unwrap();
            let r = id.identify_frequency(c.frequency(&m), 0.0, false).unwrap();
            assert_eq!(r.status, IdentificationStatus::Identified, "{text}: {r:#?}");
            assert_eq!(r.best.as_ref().unwrap().combination, c, "{text}");
        }
        // φu's period is printed to 1e-5 yr (σ = 7e-6 rad/yr), more than Φ6 + φ6 =
        // 2.6e-6 rad/yr: φu + 2Φ6 and φu − 2φ6 cannot be told apart. Honestly ambiguous.
        let c = Combination::parse("φu + 2Φ6", &m).unwrap();
        let r = id.identify_frequency(c.frequency(&m), 0.0, false).unwrap();
        assert_eq!(r.status, IdentificationStatus::Identified);
        let printed = Identifier::builder(ModeSet::titan_with_printed_sigma(TimeUnit::Years))
            .tolerance(1e-12)
            .build()
            .unwrap();
        let r = printed
            .identify_frequency(c.frequency(&m), 0.0, false)
            .unwrap();
        assert_eq!(r.status, IdentificationStatus::Ambiguous);
        assert_eq!(r.best.as_ref().unwrap().combination, c);
        assert!(
            r.equally_good.iter().any(|c| c.label == "φu − 2φ6"),
            "{r:#?}"
        );
        let c = Combination::parse("φv − 2Φ6 − Φ8", &m).unwrap();
        assert_eq!(c.format(&m, NameStyle::Unicode), "φv − 2Φ6 − Φ8");
        assert_eq!(c.format(&m, NameStyle::Ascii), "phi_v - 2*Phi_6 - Phi_8");
        assert_eq!(
            Combination::parse("phi_v - 2*Phi_6 - Phi_8", &m).unwrap(),
            c
        );
        assert_eq!(c.cause(&m).0.as_deref(), Some("√V·γ6²·γ8"));
        let sun = Combination::parse("2lambda_9 + Phi_6", &m).unwrap();
        assert_eq!(sun.format(&m, NameStyle::Unicode), "2λ9 + Φ6");
        assert_eq!(sun.cause(&m).0.as_deref(), Some("Sun, γ6"));
    }

    #[test]
    fn real_series_takes_the_positive_sign() {
        let m = titan();
        let id = Identifier::builder(m.clone())
            .tolerance(1e-12)
            .build()
            .unwrap();
        let r = id.identify_frequency(0.00893124, 0.0, true).unwrap();
        assert_eq!(label(&r), "−Φ6");
        let r = id.identify_frequency(-0.00893124, 0.0, true).unwrap();
        assert_eq!(label(&r), "−Φ6");
        let r = id.identify_frequency(-0.00893124, 0.0, false).unwrap();
        assert_eq!(label(&r), "Φ6");
    }

    #[test]
    fn constant_and_unidentified() {
        let id = Identifier::builder(titan())
            .tolerance(1e-9)
            .build()
            .unwrap();
        let r = id.identify_frequency(1e-12, 0.0, true).unwrap();
        assert_eq!(label(&r), "constant");
        // Between combinations: order ≤ 8 with 3 modes does not reach it within 1e-9.
        let r = id.identify_frequency(1.234_567_891, 0.0, true).unwrap();
        assert_eq!(r.status, IdentificationStatus::Unidentified, "{r:#?}");
        assert!(r.best.is_none());
    }

    #[test]
    fn prefers_lower_order_then_fewer_modes() {
        // Two modes with a = 2b exactly: ν = 2b is both `a` (order 1) and `2b` (order 2).
        let m = ModeSet::new(vec![
            ProperMode::new("a", 2.0),
            ProperMode::new("b", 1.0),
            ProperMode::new("c", 0.5),
        ])
        .unwrap();
        let id = Identifier::builder(m).tolerance(1e-12).build().unwrap();
        let r = id.identify_frequency(2.0, 0.0, false).unwrap();
        assert_eq!(label(&r), "a");
        assert_eq!(r.status, IdentificationStatus::Identified);
        // 2b (order 2, 1 mode) beats b + 2c (order 3) and 4c; listed as runners-up.
        assert!(r.runners_up.iter().any(|c| c.label == "2b"));
        assert!(r.runners_up.iter().any(|c| c.label == "b + 2c"));
    }

    #[test]
    fn equal_candidates_are_ambiguous() {
        // 3 = a + b = c with c order 1: not ambiguous; but x = a + c = b + d at order 2.
        let m = ModeSet::new(vec![
            ProperMode::new("a", 1.0),
            ProperMode::new("b", 1.5),
            ProperMode::new("c", 1.7),
            ProperMode::new("d", 1.2),
        ])
        .unwrap();
        let id = Identifier::builder(m).tolerance(1e-9).build().unwrap();
        let r = id.identify_frequency(2.7, 0.0, false).unwrap();
        assert_eq!(r.status, IdentificationStatus::Ambiguous, "{r:#?}");
        let mut labels: Vec<_> = std::iter::once(label(&r).to_string())
            .chain(r.equally_good.iter().map(|c| c.label.clone()))
            .collect();
        labels.sort();
        assert_eq!(labels, vec!["b + d".to_string(), "c + a".to_string()]);
    }

    #[test]
    fn search_matches_brute_force() {
        // Oracle: every vector of the Titan set with |k|₁ ≤ 4 and ≤ 2 non-zeros.
        let m = titan();
        let id = Identifier::builder(m.clone())
            .max_order(4)
            .max_modes(2)
            .tolerance(2e-4)
            .max_runners_up(10_000)
            .build()
            .unwrap();
        for target in [0.0465, 0.0179, 2.9863, 0.4176] {
            let r = id.identify_frequency(target, 0.0, false).unwrap();
            let mut ours: Vec<Combination> = r
                .best
                .iter()
                .chain(&r.equally_good)
                .chain(&r.runners_up)
                .map(|c| c.combination.clone())
                .collect();
            let mut brute = Vec::new();
            let n = m.len();
            for i in 0..n {
                for j in i..n {
                    for ki in -4i32..=4 {
                        for kj in -4i32..=4 {
                            let c = if i == j {
                                Combination::new(vec![(i, ki)])
                            } else {
                                Combination::new(vec![(i, ki), (j, kj)])
                            };
                            if i == j && kj != 0 {
                                continue;
                            }
                            if c.order() > 4 || c.is_constant() && (ki != 0 || kj != 0) {
                                continue;
                            }
                            if (c.frequency(&m) - target).abs() <= 2e-4 && !brute.contains(&c) {
                                brute.push(c);
                            }
                        }
                    }
                }
            }
            let key = |c: &Combination| format!("{:?}", c.coefficients);
            ours.sort_by_key(key);
            brute.sort_by_key(key);
            assert_eq!(ours, brute, "target {target}");
        }
    }

    #[test]
    fn plausibility_is_the_product_of_small_parameters() {
        let csv = "name,frequency,unit,cause,small,cause_value\n\
                   Φ6,-0.00893124,rad/yr,γ6,true,0.003\n\
                   φv,167.4883,yr,√V,true,0.1\n\
                   λ9,0.21329912,rad/yr,Sun,false,\n";
        let m = ModeSet::from_csv_str(csv, TimeUnit::Years).unwrap();
        let c = Combination::parse("φv − 2Φ6", &m).unwrap();
        let (cause, value) = c.cause(&m);
        assert_eq!(cause.as_deref(), Some("√V·γ6²"));
        assert!((value.unwrap() - 0.1 * 0.003f64.powi(2)).abs() < 1e-18);
        let c = Combination::parse("2λ9 + Φ6", &m).unwrap();
        let (cause, value) = c.cause(&m);
        assert_eq!(cause.as_deref(), Some("Sun, γ6"));
        assert!((value.unwrap() - 0.003).abs() < 1e-15);
        // Shown, not used to rank: the identifier still prefers the lower order.
        let id = Identifier::builder(m.clone())
            .tolerance(1e-12)
            .build()
            .unwrap();
        let r = id.identify_frequency(c.frequency(&m), 0.0, false).unwrap();
        assert_eq!(r.best.unwrap().plausibility, value);
    }

    proptest::proptest! {
        /// Any combination of an incommensurate basis (|k|₁ ≤ 6, ≤ 3 modes) comes back as
        /// itself, from its exact frequency.
        #[test]
        fn random_combinations_round_trip(
            freqs in proptest::collection::vec(0.01f64..10.0, 5),
            signs in proptest::collection::vec(proptest::bool::ANY, 5),
            picks in proptest::collection::vec((0usize..5, -3i32..=3), 1..=3),
        ) {
            let modes: Vec<ProperMode> = freqs
                .iter()
                .zip(&signs)
                .enumerate()
                .map(|(i, (&f, &s))| ProperMode::new(&format!("m{i}"), if s { f } else { -f }))
                .collect();
            let set = ModeSet::new(modes).unwrap();
            let c = Combination::new(picks);
            proptest::prop_assume!(!c.is_constant() && c.order() <= 6);
            let id = Identifier::builder(set.clone()).max_order(6).build().unwrap();
            let r = id.identify_frequency(c.frequency(&set), 0.0, false).unwrap();
            let class: Vec<Combination> = r
                .best
                .iter()
                .chain(&r.equally_good)
                .map(|b| b.combination.clone())
                .collect();
            proptest::prop_assert!(class.contains(&c), "{:?} not in {:?}", c, class);
        }
    }

    #[test]
    fn units_convert() {
        let csv = "name,frequency,unit,sigma\n\
                   # comment\n\
                   a,1.0,rad/yr,0\n\
                   b,365.25,rad/d,0\n\
                   c,-2.0,yr,0.01\n\
                   d,1.0,cycles/yr,0\n";
        let m = ModeSet::from_csv_str(csv, TimeUnit::Days).unwrap();
        assert!((m.modes()[0].frequency - 1.0 / 365.25).abs() < 1e-15);
        assert!((m.modes()[1].frequency - 365.25).abs() < 1e-12);
        assert!((m.modes()[2].frequency + TAU / (2.0 * 365.25)).abs() < 1e-15);
        assert!(
            (m.modes()[2].sigma - TAU * 0.01 * 365.25 / (2.0f64 * 365.25).powi(2)).abs() < 1e-15
        );
        assert!((m.modes()[3].frequency - TAU / 365.25).abs() < 1e-15);
        assert_eq!(m.modes()[2].ascii_name, "c");
        assert_eq!(ascii_fallback("φv"), "phi_v");
        assert_eq!(ascii_fallback("Φ6"), "Phi_6");
        assert_eq!(ascii_fallback("λ9"), "lambda_9");
    }

    #[test]
    fn bad_mode_files_give_located_errors() {
        let e =
            ModeSet::from_csv_str("name,frequency,unit\na,x,rad\n", TimeUnit::Years).unwrap_err();
        assert!(
            e.to_string().contains("line 2, column frequency: `x`"),
            "{e}"
        );
        let e = ModeSet::from_csv_str("name,frequency,unit\na,1,furlongs\n", TimeUnit::Years)
            .unwrap_err();
        assert!(e.to_string().contains("unknown unit `furlongs`"), "{e}");
        let e = ModeSet::from_csv_str("name,frequency\na,1\n", TimeUnit::Years).unwrap_err();
        assert!(e.to_string().contains("lacks the column `unit`"), "{e}");
        let e = ModeSet::from_csv_str("name,frequency,unit\na,1,rad\na,2,rad\n", TimeUnit::Years)
            .unwrap_err();
        assert!(e.to_string().contains("repeats the name"), "{e}");
        let e =
            ModeSet::from_csv_str("name,frequency,unit\na,1,rad,5\n", TimeUnit::Years).unwrap_err();
        assert!(e.to_string().contains("line 2: 4 fields"), "{e}");
        assert!(Combination::parse("φv + nope", &titan()).is_err());
        assert!(Identifier::builder(titan()).max_order(0).build().is_err());
    }

    #[cfg(feature = "toml")]
    #[test]
    fn toml_modes() {
        let text = r#"
[[mode]]
name = "φv"
frequency = 167.4883
unit = "yr"
cause = "√V"

[[mode]]
name = "Φ6"
ascii = "Phi_6"
frequency = -0.00893124
unit = "rad/yr"
"#;
        let m = ModeSet::from_toml_str(text, TimeUnit::Years).unwrap();
        assert_eq!(m.find("phi_v"), Some(0));
        assert_eq!(m.find("Phi_6"), Some(1));
        assert!((m.modes()[0].frequency - TAU / 167.4883).abs() < 1e-15);
        let e = ModeSet::from_toml_str("[[mode]]\nname = \"a\"\nunit = \"rad\"\n", TimeUnit::Years)
            .unwrap_err();
        assert!(
            e.to_string().contains("[[mode]] 1: missing `frequency`"),
            "{e}"
        );
    }
}
