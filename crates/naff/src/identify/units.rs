//! Time units of the data and the units a mode's frequency can be written in.

use std::f64::consts::TAU;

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
    pub(super) fn per_year(self) -> f64 {
        match self {
            TimeUnit::Years => 1.0,
            TimeUnit::Days => 1.0 / JULIAN_YEAR_DAYS,
        }
    }
    pub(super) fn per_day(self) -> f64 {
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
