//! The full TASS1.7 theory, read from a directory in the CSV layout of
//! `shared/data/tass17/` (files `tass17_terms.csv`, `tass17_satellites.csv`,
//! `tass17_constants.csv` and, for Hyperion only, `tass17_hyperion_terms.csv`).
//!
//! Source: Vienne, A. & Duriez, L. (1995), A&A 297, 588 (TASS1.6); Duriez, L. & Vienne, A.
//! (1997), A&A 324, 366 (Hyperion; together TASS1.7), as distributed by IMCCE. The
//! evaluation follows the data README exactly: Δλ_s from the long-period λ terms, the
//! multipliers added to every argument, n = n0(1 + dn), a from Kepler's third law with
//! GM_Saturn = GK²·D²/TAS (D days per Julian year), and the TASS form of Kepler's equation.

use naff::identify::JULIAN_YEAR_DAYS;
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::precise::reduced_angle;
use super::series::{SeriesEphemeris, SeriesTerm};
use super::{EphemerisError, KM_PER_AU};

/// Days per Julian year (README, `JULIAN_YEAR`).
/// Hyperion's time origin JD 2451545.0 minus the J1980 origin JD 2444240.0, days.
const HYPERION_EPOCH_OFFSET_DAYS: f64 = 7305.0;

/// One row of `tass17_satellites.csv`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SatelliteRow {
    inv_mass_ratio: f64,
    n0_rad_per_day: f64,
    lambda0_rad: f64,
    lambda_rate: f64,
    dn_constant: f64,
}

/// A parsed term with its `long_period` flag.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    element: usize,
    long_period: bool,
    term: SeriesTerm,
}

/// All of TASS1.7 as read from disk.
#[derive(Debug, Clone, PartialEq)]
pub struct TassTheory {
    dir: PathBuf,
    gm_saturn_au3_per_year2: f64,
    saturn_equator_inclination_deg: f64,
    saturn_equator_node_deg: f64,
    satellites: HashMap<u8, SatelliteRow>,
    /// Terms of satellites 1–6 and 8, by satellite.
    terms: HashMap<u8, Vec<Row>>,
    /// Hyperion's terms (τ in days), if the file is present: (element, amplitude, phase,
    /// frequency per day).
    hyperion: Option<Vec<(usize, f64, f64, f64)>>,
}

struct Table {
    path: String,
    columns: HashMap<String, usize>,
    rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    fn read(path: &Path) -> Result<Table, EphemerisError> {
        let display = path.display().to_string();
        let text = fs::read_to_string(path).map_err(|e| EphemerisError::Io {
            path: display.clone(),
            reason: e.to_string(),
        })?;
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or_else(|| EphemerisError::Io {
            path: display.clone(),
            reason: "empty file".into(),
        })?;
        let columns = header
            .split(',')
            .enumerate()
            .map(|(i, c)| (c.trim().to_string(), i))
            .collect();
        let rows = lines
            .map(|(i, l)| (i + 1, l.split(',').map(|f| f.trim().to_string()).collect()))
            .collect();
        Ok(Table {
            path: display,
            columns,
            rows,
        })
    }

    /// Fails on the first required column absent from the header.
    fn require(&self, names: &[&str]) -> Result<(), EphemerisError> {
        names.iter().try_for_each(|n| self.column(n).map(|_| ()))
    }

    fn column(&self, name: &str) -> Result<usize, EphemerisError> {
        self.columns
            .get(name)
            .copied()
            .ok_or_else(|| EphemerisError::MissingColumn {
                path: self.path.clone(),
                column: name.into(),
            })
    }

    fn field<'a>(
        &self,
        row: &'a (usize, Vec<String>),
        column: &str,
    ) -> Result<&'a str, EphemerisError> {
        let i = self.column(column)?;
        row.1
            .get(i)
            .map(|s| s.as_str())
            .ok_or_else(|| EphemerisError::BadValue {
                path: self.path.clone(),
                row: row.0,
                column: column.into(),
                value: String::new(),
                reason: "missing field",
            })
    }

    fn number(&self, row: &(usize, Vec<String>), column: &str) -> Result<f64, EphemerisError> {
        let s = self.field(row, column)?;
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.bad(row.0, column, s, "not a finite number")),
        }
    }

    fn integer(&self, row: &(usize, Vec<String>), column: &str) -> Result<i64, EphemerisError> {
        let s = self.field(row, column)?;
        s.parse::<i64>()
            .map_err(|_| self.bad(row.0, column, s, "not an integer"))
    }

    fn bad(&self, row: usize, column: &str, value: &str, reason: &'static str) -> EphemerisError {
        EphemerisError::BadValue {
            path: self.path.clone(),
            row,
            column: column.into(),
            value: value.into(),
            reason,
        }
    }
}

impl TassTheory {
    /// Reads the TASS1.7 CSV files from `dir`.
    pub fn load(dir: impl AsRef<Path>) -> Result<TassTheory, EphemerisError> {
        let dir = dir.as_ref().to_path_buf();
        let constants = Table::read(&dir.join("tass17_constants.csv"))?;
        constants.require(&["name", "value"])?;
        let mut named = HashMap::new();
        for row in &constants.rows {
            let name = constants.field(row, "name")?;
            named.insert(name.to_string(), constants.number(row, "value")?);
        }
        let constant = |name: &str| -> Result<f64, EphemerisError> {
            named
                .get(name)
                .copied()
                .ok_or_else(|| EphemerisError::BadValue {
                    path: constants.path.clone(),
                    row: 0,
                    column: "name".into(),
                    value: name.into(),
                    reason: "required constant not found",
                })
        };
        let gk = constant("GK")?;
        let tas = constant("TAS")?;
        // README, "Time, frame, units": GM_Saturn = GK²·D²/TAS, D days per Julian year, AU³/yr².
        let gm_saturn_au3_per_year2 = gk * gk * JULIAN_YEAR_DAYS * JULIAN_YEAR_DAYS / tas;
        let saturn_equator_inclination_deg = constant("AIA")?;
        let saturn_equator_node_deg = constant("OMA")?;

        let sats = Table::read(&dir.join("tass17_satellites.csv"))?;
        sats.require(&[
            "sat",
            "inv_mass_ratio",
            "n0_rad_per_day",
            "lambda0_rad",
            "lambda_rate",
        ])?;
        let mut satellites = HashMap::new();
        for row in &sats.rows {
            let sat = sats.integer(row, "sat")?;
            if !(1..=9).contains(&sat) {
                return Err(sats.bad(row.0, "sat", &sat.to_string(), "satellite must be 1..=9"));
            }
            if sat == 9 {
                continue; // the Sun row carries no elements
            }
            let parse_or_zero = |c: &str| -> Result<f64, EphemerisError> {
                if sats.field(row, c)?.is_empty() {
                    Ok(0.0)
                } else {
                    sats.number(row, c)
                }
            };
            satellites.insert(
                sat as u8,
                SatelliteRow {
                    inv_mass_ratio: sats.number(row, "inv_mass_ratio")?,
                    n0_rad_per_day: sats.number(row, "n0_rad_per_day")?,
                    lambda0_rad: sats.number(row, "lambda0_rad")?,
                    lambda_rate: sats.number(row, "lambda_rate")?,
                    dn_constant: parse_or_zero("dn_constant")?,
                },
            );
        }

        let table = Table::read(&dir.join("tass17_terms.csv"))?;
        let mult_names = ["m1", "m2", "m3", "m4", "m5", "m6", "m7", "m8"];
        table.require(&[
            "sat",
            "elem",
            "long_period",
            "amplitude",
            "phase_rad",
            "freq_rad_per_yr",
        ])?;
        table.require(&mult_names)?;
        let mut terms: HashMap<u8, Vec<Row>> = HashMap::new();
        for row in &table.rows {
            let sat = table.integer(row, "sat")?;
            if !(1..=8).contains(&sat) || sat == 7 {
                return Err(table.bad(row.0, "sat", &sat.to_string(), "expected 1..=6 or 8"));
            }
            let element = table.integer(row, "elem")?;
            if !(1..=4).contains(&element) {
                return Err(table.bad(row.0, "elem", &element.to_string(), "expected 1..=4"));
            }
            let long_period = match table.integer(row, "long_period")? {
                0 => false,
                1 => true,
                v => {
                    return Err(table.bad(row.0, "long_period", &v.to_string(), "expected 0 or 1"))
                }
            };
            let mut multipliers = [0i8; 8];
            for (k, name) in mult_names.iter().enumerate() {
                let m = table.integer(row, name)?;
                multipliers[k] = i8::try_from(m).map_err(|_| {
                    table.bad(row.0, name, &m.to_string(), "multiplier out of range")
                })?;
            }
            terms.entry(sat as u8).or_default().push(Row {
                element: element as usize,
                long_period,
                term: SeriesTerm {
                    amplitude: table.number(row, "amplitude")?,
                    phase_rad: table.number(row, "phase_rad")?,
                    frequency_rad_per_year: table.number(row, "freq_rad_per_yr")?,
                    multipliers,
                },
            });
        }

        let hyperion_path = dir.join("tass17_hyperion_terms.csv");
        let hyperion = if hyperion_path.exists() {
            let t = Table::read(&hyperion_path)?;
            t.require(&["elem_name", "amplitude", "phase_rad", "freq_rad_per_day"])?;
            let mut v = Vec::with_capacity(t.rows.len());
            for row in &t.rows {
                let name = t.field(row, "elem_name")?;
                let element = match name {
                    "dn" => 1,
                    "lambda" => 2,
                    "z" => 3,
                    "zeta" => 4,
                    _ => {
                        return Err(t.bad(
                            row.0,
                            "elem_name",
                            name,
                            "expected dn, lambda, z or zeta",
                        ))
                    }
                };
                v.push((
                    element,
                    t.number(row, "amplitude")?,
                    t.number(row, "phase_rad")?,
                    t.number(row, "freq_rad_per_day")?,
                ));
            }
            Some(v)
        } else {
            None
        };

        Ok(TassTheory {
            dir,
            gm_saturn_au3_per_year2,
            saturn_equator_inclination_deg,
            saturn_equator_node_deg,
            satellites,
            terms,
            hyperion,
        })
    }

    /// GM_Saturn = GK²·D²/TAS (D = [`JULIAN_YEAR_DAYS`]), AU³/yr².
    pub fn gm_saturn_au3_per_year2(&self) -> f64 {
        self.gm_saturn_au3_per_year2
    }

    /// The TASS-frame vector rotated to the ecliptic and equinox J2000:
    /// `Rz(OMA)·Rx(AIA)·r` (README, "Time, frame, units").
    pub fn tass_to_ecliptic_j2000(&self, r: [f64; 3]) -> [f64; 3] {
        let (si, ci) = self.saturn_equator_inclination_deg.to_radians().sin_cos();
        let (so, co) = self.saturn_equator_node_deg.to_radians().sin_cos();
        let x = r[0];
        let y = ci * r[1] - si * r[2];
        let z = si * r[1] + ci * r[2];
        [co * x - so * y, so * x + co * y, z]
    }

    /// Titan's full TASS1.7 ephemeris (named `tass`).
    pub fn titan(&self) -> Result<SeriesEphemeris, EphemerisError> {
        self.satellite(6)
    }

    /// Any satellite's full ephemeris (1 Mimas … 8 Iapetus; 7 needs the Hyperion file).
    pub fn satellite(&self, satellite: u8) -> Result<SeriesEphemeris, EphemerisError> {
        if !(1..=8).contains(&satellite) {
            return Err(EphemerisError::UnknownSatellite { satellite });
        }
        let row = self.satellites.get(&satellite).copied().ok_or_else(|| {
            EphemerisError::MissingSatellite {
                path: self.dir.join("tass17_satellites.csv").display().to_string(),
                satellite,
            }
        })?;
        let n0_rad_per_year = row.n0_rad_per_day * JULIAN_YEAR_DAYS;
        // README step 5: a = [GM_Saturn (1 + 1/inv_mass_ratio)/n²]^(1/3).
        let gm = self.gm_saturn_au3_per_year2 * (1.0 + 1.0 / row.inv_mass_ratio);
        let reference_semi_major_axis_km =
            (gm / (n0_rad_per_year * n0_rad_per_year)).cbrt() * KM_PER_AU;
        let name = if satellite == 6 {
            "tass".to_string()
        } else {
            format!("tass-sat{satellite}")
        };
        let mut eph = SeriesEphemeris {
            name,
            satellite,
            lambda0_rad: row.lambda0_rad,
            lambda_rate_rad_per_year: row.lambda_rate,
            reference_semi_major_axis_km,
            dn: Vec::new(),
            lambda: Vec::new(),
            z: Vec::new(),
            zeta: Vec::new(),
            delta_lambda: Default::default(),
        };
        if satellite == 7 {
            self.fill_hyperion(&mut eph, row)?;
            return Ok(eph);
        }
        let rows = self
            .terms
            .get(&satellite)
            .ok_or_else(|| EphemerisError::MissingSatellite {
                path: self.dir.join("tass17_terms.csv").display().to_string(),
                satellite,
            })?;
        let mut used = [false; 8];
        for r in rows {
            for (k, &m) in r.term.multipliers.iter().enumerate() {
                used[k] |= m != 0;
            }
            match r.element {
                1 => eph.dn.push(r.term),
                2 => eph.lambda.push(r.term),
                3 => eph.z.push(r.term),
                _ => eph.zeta.push(r.term),
            }
        }
        // README step 2: Δλ_k = Σ A sin(φ + ν t) over satellite k's long-period λ rows;
        // Δλ_7 = 0.
        for (k, needed) in used.iter().enumerate() {
            let sat_k = (k + 1) as u8;
            if !needed || sat_k == 7 {
                continue;
            }
            let rows_k =
                self.terms
                    .get(&sat_k)
                    .ok_or_else(|| EphemerisError::MissingSatellite {
                        path: self.dir.join("tass17_terms.csv").display().to_string(),
                        satellite: sat_k,
                    })?;
            eph.delta_lambda[k] = rows_k
                .iter()
                .filter(|r| r.element == 2 && r.long_period)
                .map(|r| r.term)
                .collect();
        }
        Ok(eph)
    }

    /// Hyperion (README, last section): τ = JD − 2451545 in days, no multipliers; the
    /// series are re-expressed in t years exactly: φ + ν τ = (φ − 7305 ν) + D ν t (D = [`JULIAN_YEAR_DAYS`]).
    fn fill_hyperion(
        &self,
        eph: &mut SeriesEphemeris,
        row: SatelliteRow,
    ) -> Result<(), EphemerisError> {
        let terms = self.hyperion.as_ref().ok_or_else(|| EphemerisError::Io {
            path: self
                .dir
                .join("tass17_hyperion_terms.csv")
                .display()
                .to_string(),
            reason: "file not found (needed for Hyperion only)".into(),
        })?;
        let convert = |amplitude: f64, phase: f64, freq_per_day: f64| SeriesTerm {
            amplitude,
            phase_rad: reduced_angle(phase, freq_per_day, -HYPERION_EPOCH_OFFSET_DAYS, 0.0),
            frequency_rad_per_year: freq_per_day * JULIAN_YEAR_DAYS,
            multipliers: [0; 8],
        };
        eph.lambda0_rad = reduced_angle(
            row.lambda0_rad,
            row.lambda_rate,
            -HYPERION_EPOCH_OFFSET_DAYS,
            0.0,
        );
        eph.lambda_rate_rad_per_year = row.lambda_rate * JULIAN_YEAR_DAYS;
        eph.dn.push(SeriesTerm::plain(row.dn_constant, 0.0, 0.0));
        for &(element, a, p, f) in terms {
            let t = convert(a, p, f);
            match element {
                1 => eph.dn.push(t),
                2 => eph.lambda.push(t),
                3 => eph.z.push(t),
                _ => eph.zeta.push(t),
            }
        }
        Ok(())
    }
}
