//! Output: a readable text form for terminals, CSV and JSON for machines, for every command.
//!
//! # The rule
//!
//! The library computes, `report` writes. Every writer and every output-only shape lives
//! here, one file per output kind ([`engine`] for `bound` and `table`, [`game`],
//! [`decomposition`] for `arcs` and `decompose`, [`simulation`], [`nonholonomic`] for
//! `diffdrive`); the modules that compute know nothing of formats or `io::Write`.
//!
//! * **One [`Report`] per output**, with one short function per format; [`write()`] is the
//!   only `match` on [`Format`].
//! * **Tables are lists of [`Column`]s**: a column names its header and unit and formats its
//!   cell, so one list yields both the header line and every row, in CSV ([`write_csv`]) and
//!   in text ([`write_text`]); a header cannot drift from its rows.
//! * **JSON is serde on the domain types** where they are the output: their `Serialize` is
//!   their output form, angles in degrees under keys ending in `_deg`
//!   ([`crate::plane::degrees`]). A struct here copies a domain type only where the output
//!   must differ, and its documentation says why.
//! * **Units in the names**: a [`Unit::Degrees`] column is `…_deg` in CSV and `… (°)` in
//!   text; every document speaks degrees. Modes are typed enums, never strings.
//!
//! Every writer is deterministic: the same values give the same bytes (numbers print in
//! Rust's shortest round-trip form in CSV and JSON, see [`human`] for text). The one
//! exception is `socp.solve_seconds` of `vigil bound`, wall-clock time.

pub mod decomposition;
pub mod engine;
pub mod game;
pub mod nonholonomic;
pub mod simulation;
pub mod synthesis;

use std::io::{self, Write};

use serde::Serialize;

use crate::error::short_numbers;

/// Output format of the writers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// Aligned columns for a terminal.
    #[default]
    Table,
    /// Comma-separated values with a header line.
    Csv,
    /// JSON.
    Json,
}

/// One output of vigil in its three formats; [`write()`] picks one.
pub trait Report {
    /// The text form: header lines and right-aligned tables.
    ///
    /// # Errors
    /// Any I/O error of `out`.
    fn text(&self, out: &mut dyn Write) -> io::Result<()>;

    /// The CSV form: one header line, then one line per row.
    ///
    /// # Errors
    /// Any I/O error of `out`, or [`io::ErrorKind::InvalidInput`] for an output without
    /// a CSV form.
    fn csv(&self, out: &mut dyn Write) -> io::Result<()>;

    /// The JSON form, pretty-printed, with a final newline.
    ///
    /// # Errors
    /// Any I/O error of `out`.
    fn json(&self, out: &mut dyn Write) -> io::Result<()>;
}

/// Writes `report` to `out` in `format`.
///
/// # Errors
/// As the format's writer: any I/O error of `out`.
pub fn write(out: &mut dyn Write, report: &dyn Report, format: Format) -> io::Result<()> {
    match format {
        Format::Table => report.text(out),
        Format::Csv => report.csv(out),
        Format::Json => report.json(out),
    }
}

/// Writes `value` as pretty-printed JSON and a newline.
///
/// # Errors
/// Any I/O error of `out`.
pub fn write_json(out: &mut dyn Write, value: &impl Serialize) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, value).map_err(io::Error::other)?;
    writeln!(out)
}

/// The unit of a column, appended to its header: `_deg` in CSV, ` (°)` in text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// No unit in the header (lengths, times and speeds are in the problem's units).
    None,
    /// Degrees.
    Degrees,
}

/// One column of a table: its header, its unit and how a row fills its cell.
pub struct Column<R> {
    /// The header without its unit: a snake_case key in CSV, a title in text.
    pub name: &'static str,
    /// The unit, appended to the header.
    pub unit: Unit,
    /// The cell of one row.
    pub cell: fn(&R) -> String,
}

// By hand: a derive would ask R: Clone, but a column only holds a name and a function.
impl<R> Clone for Column<R> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<R> Copy for Column<R> {}

impl<R> Column<R> {
    /// A column without a unit.
    pub const fn new(name: &'static str, cell: fn(&R) -> String) -> Self {
        Column {
            name,
            unit: Unit::None,
            cell,
        }
    }

    /// A column in degrees.
    pub const fn degrees(name: &'static str, cell: fn(&R) -> String) -> Self {
        Column {
            name,
            unit: Unit::Degrees,
            cell,
        }
    }

    /// The CSV header: the name, `_deg` for degrees.
    pub fn csv_header(&self) -> String {
        match self.unit {
            Unit::None => self.name.to_string(),
            Unit::Degrees => format!("{}_deg", self.name),
        }
    }

    /// The text header: the name, ` (°)` for degrees.
    pub fn text_header(&self) -> String {
        match self.unit {
            Unit::None => self.name.to_string(),
            Unit::Degrees => format!("{} (°)", self.name),
        }
    }
}

/// Writes `rows` as CSV under the headers of `columns`.
///
/// # Errors
/// Any I/O error of `out`.
pub fn write_csv<'r, R: 'r>(
    out: &mut dyn Write,
    columns: &[Column<R>],
    rows: impl IntoIterator<Item = &'r R>,
) -> io::Result<()> {
    let header: Vec<String> = columns.iter().map(Column::csv_header).collect();
    writeln!(out, "{}", header.join(","))?;
    for r in rows {
        let cells: Vec<String> = columns.iter().map(|c| (c.cell)(r)).collect();
        writeln!(out, "{}", cells.join(","))?;
    }
    Ok(())
}

/// Writes `rows` as right-aligned text columns under the headers of `columns`, with a
/// line of dashes between.
///
/// # Errors
/// Any I/O error of `out`.
pub fn write_text<'r, R: 'r>(
    out: &mut dyn Write,
    columns: &[Column<R>],
    rows: impl IntoIterator<Item = &'r R>,
) -> io::Result<()> {
    let headers: Vec<String> = columns.iter().map(Column::text_header).collect();
    let cells: Vec<Vec<String>> = rows
        .into_iter()
        .map(|r| columns.iter().map(|c| (c.cell)(r)).collect())
        .collect();
    let mut widths: Vec<usize> = headers.iter().map(|h| h.chars().count()).collect();
    for r in &cells {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| -> String {
        cells
            .iter()
            .zip(&widths)
            .map(|(c, &w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    writeln!(out, "{}", line(&headers))?;
    let dashes: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
    writeln!(out, "{}", line(&dashes))?;
    for r in &cells {
        writeln!(out, "{}", line(r))?;
    }
    Ok(())
}

/// Writes `(quantity, value)` pairs as a two-column text table.
///
/// # Errors
/// Any I/O error of `out`.
pub fn write_key_values(out: &mut dyn Write, rows: &[(&str, String)]) -> io::Result<()> {
    let columns: [Column<(&str, String)>; 2] = [
        Column::new("quantity", |r| r.0.to_string()),
        Column::new("value", |r| r.1.clone()),
    ];
    write_text(out, &columns, rows)
}

/// Formats a number for people: six significant digits, plain notation between 1e-4 and
/// 1e6, scientific outside.
pub fn human(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.5e}")
    }
}

/// An input echoed in a text header: its shortest round-trip form, in exponent form when
/// the decimal one is long (1e300, not 301 digits; see [`short_numbers`]).
pub fn shown(x: f64) -> String {
    short_numbers(&x.to_string())
}

/// A CSV cell for an optional value: its shortest round-trip form, empty when absent.
pub fn optional<T: ToString>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}

/// The error of an output that has no CSV form.
pub(crate) fn no_csv(what: &str) -> io::Error {
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("{what} has no CSV form; use --format table or json"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn human_numbers() {
        assert_eq!(human(1.23456789), "1.23457");
        assert_eq!(human(123.456789), "123.457");
        assert_eq!(human(0.00123456789), "0.00123457");
        assert_eq!(human(0.0), "0");
        assert_eq!(human(1.5e-7), "1.50000e-7");
    }

    /// One column list gives the header and every row, in both forms, with the unit in
    /// the header.
    #[test]
    fn columns_give_header_and_rows() {
        let columns: [Column<(f64, f64)>; 2] = [
            Column::new("x", |r| r.0.to_string()),
            Column::degrees("angle", |r| r.1.to_string()),
        ];
        let rows = [(1.5, 90.0), (-2.0, 180.0)];
        let mut csv = Vec::new();
        write_csv(&mut csv, &columns, &rows).unwrap();
        assert_eq!(
            String::from_utf8(csv).unwrap(),
            "x,angle_deg\n1.5,90\n-2,180\n"
        );
        let mut text = Vec::new();
        write_text(&mut text, &columns, &rows).unwrap();
        assert_eq!(
            String::from_utf8(text).unwrap(),
            "  x  angle (°)\n---  ---------\n1.5         90\n -2        180\n"
        );
    }
}
