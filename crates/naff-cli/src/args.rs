//! Options shared by `decompose`, `spectrum` and `plot`: which file and columns, the time
//! axis, and the engine's settings; and loading the selected series.

use crate::error::CliError;
use naff::{Complex64, NaffBuilder, Polish, Series};
use naff_io::{read_columns, ColumnRef, Columns, CsvOptions, Delimiter, Source};
use std::path::PathBuf;

/// Where the samples come from.
#[derive(clap::Args, Debug, Clone)]
pub struct InputArgs {
    /// Input CSV/TSV/whitespace table, or `-` for standard input.
    #[arg(value_name = "INPUT")]
    pub input: String,
    /// A real series: column header name or 1-based column number.
    #[arg(short = 'c', long = "column", value_name = "NAME|INDEX")]
    pub columns: Vec<String>,
    /// Real part of a complex series (with --im).
    #[arg(long, value_name = "COL", requires = "im", conflicts_with_all = ["columns", "polar"])]
    pub re: Option<String>,
    /// Imaginary part of a complex series (with --re). A leading minus negates the column:
    /// `--re x --im -px` analyses z = x − i·px, the accelerator convention of nafflib,
    /// PyNAFF and harpy, in which a betatron oscillation has a positive tune; `--im px`
    /// gives z = x + i·px, whose tune is the negative of that.
    #[arg(
        long,
        value_name = "[-]COL",
        requires = "re",
        allow_hyphen_values = true
    )]
    pub im: Option<String>,
    /// A complex series in polar form, `AMP_COL,ANGLE_COL` (angle in rad, or degrees with
    /// --degrees).
    #[arg(long, value_name = "AMP,ANGLE", conflicts_with_all = ["columns", "re", "im"])]
    pub polar: Option<String>,
    /// The --polar angle column is in degrees.
    #[arg(long, requires = "polar")]
    pub degrees: bool,
    /// Time column; it must be uniformly spaced (see --time-tolerance). By default, the
    /// samples are at t = t0 + n·dt with --dt and --t0.
    #[arg(long, value_name = "COL", conflicts_with = "dt")]
    pub time: Option<String>,
    /// Time step, when there is no --time column. By default, 1 (one time unit per
    /// sample).
    #[arg(long, value_name = "DT", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Time of the first sample, with --dt. By default, 0.
    #[arg(
        long,
        value_name = "T0",
        allow_negative_numbers = true,
        conflicts_with = "time"
    )]
    pub t0: Option<f64>,
    /// Largest relative deviation of a time step from dt = (t_last − t_first)/(N − 1).
    #[arg(long, value_name = "REL", default_value_t = 1e-4)]
    pub time_tolerance: f64,
    /// The first line is data, not column names. By default, the first line is a header
    /// when any of its fields is not a number.
    #[arg(long)]
    pub no_header: bool,
    /// Field separator: `,` `;` `tab` or `space` (runs of blanks). By default, tab for
    /// `.tsv` files, otherwise guessed from the first line.
    #[arg(long, value_name = "SEP")]
    pub delimiter: Option<String>,
    /// Name of the time unit of the input (such as `days` or `years`), shown in headers
    /// and axis labels.
    #[arg(long, value_name = "UNIT")]
    pub time_unit: Option<String>,
}

/// One loaded series, with the name it is reported under.
pub struct NamedSeries {
    pub name: String,
    pub series: Series,
}

/// The selected columns as read, and the series built from them.
pub struct Loaded {
    /// File name for messages.
    pub file: String,
    /// The raw selected columns (time column first when there is one).
    pub columns: Columns,
    /// Whether `columns` starts with the time column.
    pub has_time_column: bool,
    /// Time step and first time.
    pub dt: f64,
    pub t0: f64,
}

impl InputArgs {
    /// Usage checks that do not need the file.
    fn validate(&self) -> Result<(), CliError> {
        if let Some(dt) = self.dt {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(CliError::usage(format!(
                    "--dt must be finite and > 0, got {dt}"
                )));
            }
        }
        if let Some(t0) = self.t0 {
            if !t0.is_finite() {
                return Err(CliError::usage(format!("--t0 must be finite, got {t0}")));
            }
        }
        if !(self.time_tolerance.is_finite() && self.time_tolerance > 0.0) {
            return Err(CliError::usage(format!(
                "--time-tolerance must be finite and > 0, got {}",
                self.time_tolerance
            )));
        }
        if self.columns.is_empty() && self.re.is_none() && self.polar.is_none() {
            return Err(CliError::usage(
                "no series selected: give --column NAME, --re COL --im COL, or --polar AMP,ANGLE",
            ));
        }
        Ok(())
    }

    fn csv_options(&self) -> Result<CsvOptions, CliError> {
        let delimiter = match &self.delimiter {
            None => None,
            Some(d) => Some(Delimiter::parse(d).ok_or_else(|| {
                CliError::usage(format!(
                    "--delimiter must be one of , ; tab space (or one ASCII character), got {d:?}"
                ))
            })?),
        };
        Ok(CsvOptions {
            delimiter,
            has_header: if self.no_header { Some(false) } else { None },
        })
    }

    /// The value columns to read, before the time column.
    fn value_columns(&self) -> Result<Vec<ColumnRef>, CliError> {
        if let (Some(re), Some((im, _))) = (&self.re, self.imaginary_part()) {
            return Ok(vec![ColumnRef::parse(re), ColumnRef::parse(im)]);
        }
        if let Some(polar) = &self.polar {
            let parts: Vec<&str> = polar.split(',').collect();
            if parts.len() != 2 || parts.iter().any(|p| p.trim().is_empty()) {
                return Err(CliError::usage(format!(
                    "--polar takes AMP_COL,ANGLE_COL, got {polar:?}"
                )));
            }
            return Ok(parts.into_iter().map(ColumnRef::parse).collect());
        }
        Ok(self.columns.iter().map(|c| ColumnRef::parse(c)).collect())
    }

    /// Reads the file and the selected columns. With `uniform`, a time column must be
    /// uniformly spaced; without, it may be anything (for `naff plot`).
    pub fn load(&self, uniform: bool) -> Result<Loaded, CliError> {
        self.validate()?;
        let options = self.csv_options()?;
        let mut select = Vec::new();
        if let Some(t) = &self.time {
            select.push(ColumnRef::parse(t));
        }
        select.extend(self.value_columns()?);
        let source = Source::open(&self.input)?;
        let columns = read_columns(&source, &options, &select)?;
        let (dt, t0) = match &self.time {
            Some(_) if uniform => columns.uniform_time(0, self.time_tolerance)?,
            Some(_) => {
                let t = &columns.values[0];
                ((t[t.len() - 1] - t[0]) / (t.len() - 1) as f64, t[0])
            }
            None => (self.dt.unwrap_or(1.0), self.t0.unwrap_or(0.0)),
        };
        Ok(Loaded {
            file: source.name,
            has_time_column: self.time.is_some(),
            columns,
            dt,
            t0,
        })
    }

    /// The --im column and its sign: `-COL` is the column COL negated.
    fn imaginary_part(&self) -> Option<(&str, f64)> {
        let im = self.im.as_deref()?;
        Some(match im.strip_prefix('-') {
            Some(column) if !column.is_empty() => (column, -1.0),
            _ => (im, 1.0),
        })
    }

    /// Whether the selection is one complex series.
    pub fn is_complex(&self) -> bool {
        self.re.is_some() || self.polar.is_some()
    }

    /// The series of the selection: one per --column, or one complex series.
    pub fn series(&self, loaded: &Loaded) -> Result<Vec<NamedSeries>, CliError> {
        let offset = usize::from(loaded.has_time_column);
        let values = &loaded.columns.values[offset..];
        let names = &loaded.columns.names[offset..];
        let at = |e: naff::Error| CliError::data(format!("{}: {e}", loaded.file));
        if self.re.is_some() || self.polar.is_some() {
            let im_sign = self.imaginary_part().map_or(1.0, |(_, sign)| sign);
            let z: Vec<Complex64> = if self.re.is_some() {
                values[0]
                    .iter()
                    .zip(&values[1])
                    .map(|(&re, &im)| Complex64::new(re, im_sign * im))
                    .collect()
            } else {
                let scale = if self.degrees { 1f64.to_radians() } else { 1.0 };
                values[0]
                    .iter()
                    .zip(&values[1])
                    .map(|(&a, &angle)| Complex64::from_polar(a, angle * scale))
                    .collect()
            };
            let plus_or_minus = if im_sign < 0.0 { '−' } else { '+' };
            let name = format!("{} {plus_or_minus} i·{}", names[0], names[1]);
            let name = if self.polar.is_some() {
                format!("{}·exp(i·{})", names[0], names[1])
            } else {
                name
            };
            return Ok(vec![NamedSeries {
                name,
                series: Series::complex(z, loaded.dt, loaded.t0).map_err(at)?,
            }]);
        }
        names
            .iter()
            .zip(values)
            .map(|(name, v)| {
                Ok(NamedSeries {
                    name: name.clone(),
                    series: Series::real(v.clone(), loaded.dt, loaded.t0).map_err(at)?,
                })
            })
            .collect()
    }
}

/// How `--polish` is given on the command line.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolishArg {
    Off,
    Auto,
    On,
}

/// The engine's settings.
#[derive(clap::Args, Debug, Clone)]
pub struct AnalysisArgs {
    /// Maximum number of terms (≥ 1). By default, 20.
    #[arg(short = 'k', long, value_name = "K")]
    pub terms: Option<usize>,
    /// Hann order p of the window (1 + cos πτ)^p; 0 is rectangular. By default, 1.
    #[arg(short = 'p', long, value_name = "P")]
    pub window_order: Option<u32>,
    /// Stop below this amplitude relative to the strongest term, in [0, 1). By default,
    /// 1e-10.
    #[arg(long, value_name = "REL")]
    pub min_amplitude: Option<f64>,
    /// Refer phases to this time (same unit as the time column). By default, t = 0.
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub phase_origin: Option<f64>,
    /// Stop on a frequency within this fraction of 2π/T of one already found, in (0, 1].
    /// By default, 0.1.
    #[arg(long, value_name = "FRACTION")]
    pub duplicate_tolerance: Option<f64>,
    /// Cap on passes of iterative re-refinement (0 switches it off). By default, 20.
    #[arg(long, value_name = "N")]
    pub refine_iterations: Option<usize>,
    /// Zero-padding factor of the coarse FFT, 1..=16. By default, 2.
    #[arg(long, value_name = "FACTOR")]
    pub padding: Option<usize>,
    /// Final least-squares polish. By default, auto.
    #[arg(long, value_enum, value_name = "WHEN")]
    pub polish: Option<PolishArg>,
    /// Stop when the next term's amplitude is below this many of its standard errors (the
    /// noise measured on the residual's spectrum); 0 switches it off. By default
    /// √(2 ln(N/1e-3)): white noise alone adds a term with probability 1e-3 (5.3 at
    /// N = 1024, 6.4 at 2^20).
    #[arg(long, value_name = "SNR")]
    pub min_snr: Option<f64>,
    /// The resolution rule: no two terms closer than this many bins 2π/T. By default the
    /// window's main-lobe half-width, p + 1. Lower values are super-resolution: they can
    /// split close lines of exact synthetic data, but fit noisy, drifting or modulated
    /// lines by meaningless clusters of terms.
    #[arg(long, value_name = "BINS")]
    pub min_separation: Option<f64>,
    /// The model-error estimate of every term: `window` (the shift of each line when the
    /// window order goes from p to p + 1), `halves` (the difference between the first
    /// and the second half of the record) or `off`. By default, window.
    #[arg(long, value_name = "TEST", value_parser = parse_stability)]
    pub stability: Option<naff::Stability>,
}

fn parse_stability(text: &str) -> Result<naff::Stability, String> {
    text.parse()
}

impl AnalysisArgs {
    /// The engine's builder, validated: nonsense is a one-line usage error.
    pub fn builder(&self) -> Result<NaffBuilder, CliError> {
        if self.terms == Some(0) {
            return Err(CliError::usage("--terms must be at least 1, got 0"));
        }
        let mut b = naff::Naff::builder();
        if let Some(k) = self.terms {
            b = b.max_terms(k);
        }
        if let Some(p) = self.window_order {
            b = b.window_order(p);
        }
        if let Some(r) = self.min_amplitude {
            b = b.min_relative_amplitude(r);
        }
        if let Some(t) = self.phase_origin {
            b = b.phase_origin(t);
        }
        if let Some(d) = self.duplicate_tolerance {
            b = b.duplicate_tolerance(d);
        }
        if let Some(n) = self.refine_iterations {
            b = b.max_refinement_iterations(n);
        }
        if let Some(f) = self.padding {
            b = b.padding(f);
        }
        if let Some(p) = self.polish {
            b = b.polish(match p {
                PolishArg::Off => Polish::Off,
                PolishArg::Auto => Polish::Auto,
                PolishArg::On => Polish::On,
            });
        }
        if let Some(s) = self.min_snr {
            b = b.min_signal_to_noise(s);
        }
        if let Some(bins) = self.min_separation {
            b = b.min_separation(bins);
        }
        b = b.stability(self.stability.unwrap_or(naff::Stability::Window));
        // Validate every option here, before any file is read.
        b.clone()
            .options()
            .map_err(|e| CliError::usage(option_message(&e)))?;
        Ok(b)
    }

    /// The window order in effect.
    pub fn window_order_or_default(&self) -> u32 {
        self.window_order.unwrap_or(1)
    }
}

/// The engine's option error with the command-line flag name.
fn option_message(e: &naff::Error) -> String {
    match e {
        naff::Error::InvalidOption {
            name,
            value,
            reason,
        } => {
            let flag = match *name {
                "max_terms" => "--terms",
                "window_order" => "--window-order",
                "min_relative_amplitude" => "--min-amplitude",
                "duplicate_tolerance" => "--duplicate-tolerance",
                "refinement_tolerance" => "refinement tolerance",
                "padding" => "--padding",
                "min_signal_to_noise" => "--min-snr",
                "min_separation" => "--min-separation",
                "stability" => "--stability",
                other => other,
            };
            format!("{flag} {reason}, got {value}")
        }
        naff::Error::NonFiniteParameter { name, value } => {
            let flag = if *name == "phase_origin" {
                "--phase-origin"
            } else {
                name
            };
            format!("{flag} must be finite, got {value}")
        }
        other => other.to_string(),
    }
}

/// Whether to show progress: stderr is a terminal and --quiet was not given.
pub fn show_progress(quiet: bool) -> bool {
    use std::io::IsTerminal;
    !quiet && std::io::stderr().is_terminal()
}

/// A spinner on stderr while `f` runs, when `show` is true.
pub fn with_spinner<T>(show: bool, message: String, f: impl FnOnce() -> T) -> T {
    if !show {
        return f();
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(message);
    bar.enable_steady_tick(std::time::Duration::from_millis(120));
    let out = f();
    bar.finish_and_clear();
    out
}

/// The integration's progress bar on stderr (steps done of `total_steps`), hidden
/// unless `show` (see [`show_progress`]).
pub fn step_progress_bar(show: bool, total_steps: u64) -> indicatif::ProgressBar {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(total_steps), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} integrating [{bar:40}] {percent:>3}% {human_pos}/{human_len} steps, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar
}

/// Identification of the terms against proper modes (`naff::identify`).
#[derive(clap::Args, Debug, Clone)]
pub struct ModesArgs {
    /// Identify each term as an integer combination of the proper modes in FILE (.csv or
    /// .toml: name, frequency, unit), or `titan` for the paper's built-in set. The data's
    /// time unit comes from --time-unit (years or days; by default, years).
    #[arg(long, value_name = "FILE|titan")]
    pub modes: Option<std::path::PathBuf>,
    /// With --modes: largest total order |k|₁ of a combination.
    #[arg(long, value_name = "K", default_value_t = 8, requires = "modes")]
    pub max_order: u32,
    /// With --modes: largest number of modes in a combination.
    #[arg(long, value_name = "M", default_value_t = 3, requires = "modes")]
    pub max_modes: usize,
    /// With --modes: accept a combination within this many standard errors of the term.
    #[arg(long, value_name = "N", default_value_t = 3.0, requires = "modes")]
    pub n_sigma: f64,
    /// With --modes: floor of the tolerance relative to |ν|.
    #[arg(long, value_name = "REL", default_value_t = 1e-10, requires = "modes")]
    pub id_tolerance: f64,
    /// With --modes: ASCII mode names (`phi_v - 2*Phi_6`) instead of Unicode.
    #[arg(long, requires = "modes")]
    pub ascii: bool,
}

/// A ready identifier and how to write its names.
pub struct Labeller {
    identifier: naff::identify::Identifier,
    style: naff::identify::NameStyle,
}

impl ModesArgs {
    /// The identifier, when --modes is given. `time_unit` is the data's --time-unit.
    pub fn labeller(&self, time_unit: Option<&str>) -> Result<Option<Labeller>, CliError> {
        use naff::identify::{Identifier, NameStyle, TimeUnit};
        let Some(path) = &self.modes else {
            return Ok(None);
        };
        let time = match time_unit.map(|u| (u, naff_io::unit_in_days(u))) {
            None => TimeUnit::Years,
            Some((_, Some(naff::JULIAN_YEAR_DAYS))) => TimeUnit::Years,
            Some((_, Some(1.0))) => TimeUnit::Days,
            Some((u, _)) => {
                return Err(CliError::usage(format!(
                    "--modes needs --time-unit years or days, got {u:?}"
                )))
            }
        };
        let modes = naff_titan::modes::load_mode_set(path, time)
            .map_err(|e| CliError::usage(e.to_string()))?;
        let identifier = Identifier::builder(modes)
            .max_order(self.max_order)
            .max_modes(self.max_modes)
            .n_sigma(self.n_sigma)
            .relative_tolerance(self.id_tolerance)
            .build()
            .map_err(|e| CliError::usage(e.to_string()))?;
        let style = if self.ascii {
            NameStyle::Ascii
        } else {
            NameStyle::Unicode
        };
        Ok(Some(Labeller { identifier, style }))
    }
}

impl Labeller {
    /// One label per term of `d`, in order.
    pub fn labels(
        &self,
        d: &naff::Decomposition,
    ) -> Result<Vec<Option<naff::identify::TermLabel>>, naff::Error> {
        let modes = self.identifier.modes();
        Ok(self
            .identifier
            .identify(d)?
            .iter()
            .map(|id| Some(naff::identify::TermLabel::new(id, modes, self.style)))
            .collect())
    }
}

/// The PNG that `spectrum` and `plot` write.
#[derive(clap::Args, Debug, Clone)]
pub struct ImageArgs {
    /// The PNG file to write.
    #[arg(long, value_name = "FILE")]
    pub png: PathBuf,
    /// Image width in pixels.
    #[arg(long, default_value_t = naff_plot::DEFAULT_SIZE.0)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = naff_plot::DEFAULT_SIZE.1)]
    pub height: u32,
}

impl ImageArgs {
    /// Rejects sizes the renderer cannot draw.
    pub fn check(&self) -> Result<(), CliError> {
        Ok(naff_plot::check_size(self.width, self.height)?)
    }
}
