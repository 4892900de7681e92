//! CSV input and output: numeric columns in, decompositions out as a
//! paper-style table, CSV or JSON, and that JSON back in (for `naff alias`).
//!
//! - [`read_columns`] reads selected columns of a delimited file (`,` `;` tab or
//!   whitespace, `#` comments, optional header, Fortran `D` exponents) with errors naming
//!   file, line, column and text; [`Columns::uniform_time`] checks a time column.
//! - [`write_table`], [`write_csv`], [`write_json`] write [`Report`]s;
//!   [`read_decomposition_json`] and [`read_decompositions_json`] read the JSON back.

mod error;
mod output;
mod read;

pub use error::IoError;
pub use naff::SeriesForm;
pub use output::{
    parse_decompositions_json, read_decomposition_json, read_decompositions_json, unit_in_days,
    write_csv, write_json, write_table, DecompositionJson, LabelStatus, LoadedDecomposition,
    RefinementJson, Report, Row, StopReasonJson, TermJson, TermLabel, CSV_COLUMNS,
};
pub use read::{
    column_names, parse_number, read_columns, ColumnRef, Columns, CsvOptions, Delimiter, Source,
};
