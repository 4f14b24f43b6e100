//! The one CSV reader of the host, on the `csv` crate: every file the host reads back
//! (its own `front.csv`, `digests.csv`, `probes.csv`, snapshots, and the bundled
//! reference data) goes through [`Table`].
//!
//! Rules: lines starting with `#` are comments (provenance headers); the first other
//! line is the header; columns are found by name; surrounding spaces are trimmed; a
//! last row without its newline was cut short by a kill and is dropped; any other row
//! with a different number of fields than the header is an error naming the line.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// A CSV table: column names and rows of text fields, with where it came from.
#[derive(Clone, Debug)]
pub struct Table {
    source: String,
    columns: Vec<String>,
    rows: Vec<(u64, csv::StringRecord)>,
}

impl Table {
    /// Reads the file at `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::bounded::text(path, crate::bounded::ROWS, "table")?;
        Table::parse(&text, &path.display().to_string())
    }

    /// Parses `text`; `source` names it in messages.
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        // A kill can leave a last row without its newline: only whole lines count.
        let whole = match text.rfind('\n') {
            Some(k) => &text[..=k],
            None => "",
        };
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(whole.as_bytes());
        let columns: Vec<String> = reader
            .headers()
            .with_context(|| format!("{source}: no header row"))?
            .iter()
            .map(str::to_string)
            .collect();
        if columns.is_empty() || columns.iter().all(String::is_empty) {
            bail!("{source} is empty: no header row");
        }
        let mut rows = Vec::new();
        for record in reader.records() {
            let record = record.with_context(|| format!("{source}: unreadable row"))?;
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != columns.len() {
                bail!(
                    "{source} line {line}: {} fields, the header has {}",
                    record.len(),
                    columns.len()
                );
            }
            rows.push((line, record));
        }
        Ok(Table {
            source: source.to_string(),
            columns,
            rows,
        })
    }

    /// The column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The index of the first column named one of `names` (a current name and the
    /// older names the same column had).
    pub fn column(&self, names: &[&str]) -> Result<usize> {
        names
            .iter()
            .find_map(|n| self.columns.iter().position(|c| c == n))
            .with_context(|| {
                format!(
                    "{} has no column {} (its columns: {})",
                    self.source,
                    names.join(" or "),
                    self.columns.join(", ")
                )
            })
    }

    /// The text of column `col` in every row.
    pub fn texts(&self, col: usize) -> impl Iterator<Item = &str> {
        self.rows.iter().map(move |(_, r)| &r[col])
    }

    /// The values of column `col` as numbers; an error names the line and the text. A
    /// value that is not finite (`NaN`, `inf`, `1e999`) is an error too: no file mps
    /// writes or bundles holds one.
    pub fn numbers(&self, col: usize) -> Result<Vec<f64>> {
        self.rows
            .iter()
            .map(|(line, r)| {
                let at = || {
                    format!(
                        "{} line {line}: `{}` in column {}",
                        self.source, &r[col], self.columns[col]
                    )
                };
                let v = r[col]
                    .parse::<f64>()
                    .with_context(|| format!("{} is not a number", at()))?;
                if !v.is_finite() {
                    bail!("{} is not a finite number", at());
                }
                Ok(v)
            })
            .collect()
    }

    /// The line of the file that row `row` was read from (1 is the first line).
    pub fn line(&self, row: usize) -> u64 {
        self.rows[row].0
    }

    /// The column named one of `names`, as numbers.
    pub fn numbers_of(&self, names: &[&str]) -> Result<Vec<f64>> {
        self.numbers(self.column(names)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_are_skipped_and_columns_found_by_name() {
        let t = Table::parse("# source: x\n# more\nb, a\n1, 2\n3,4\n", "t").unwrap();
        assert_eq!(t.columns(), ["b", "a"]);
        assert_eq!(t.numbers_of(&["a"]).unwrap(), [2.0, 4.0]);
        assert_eq!(
            t.numbers_of(&["new", "b"]).unwrap(),
            [1.0, 3.0],
            "an older name"
        );
        let e = t.column(&["c"]).unwrap_err().to_string();
        assert!(e.contains("t has no column c") && e.contains("b, a"), "{e}");
    }

    #[test]
    fn a_last_row_cut_short_is_dropped() {
        // `0.452805` cut after `0.`: the row is dropped, not read as 0.
        let t = Table::parse("t,z\n0.1,0.452805\n0.2,0.", "front").unwrap();
        assert_eq!(t.len(), 1);
        assert_eq!(t.numbers(1).unwrap(), [0.452805]);
        // A header cut short leaves nothing to read.
        assert!(Table::parse("t,z", "f").is_err());
    }

    #[test]
    fn a_row_with_the_wrong_field_count_or_a_bad_number_names_its_line() {
        let e = Table::parse("a,b\n1,2\n3\n", "f").unwrap_err().to_string();
        assert!(e.contains("f line 3: 1 fields"), "{e}");
        let t = Table::parse("a,b\n1,2\nx,4\n", "f").unwrap();
        let e = t.numbers(0).unwrap_err().to_string();
        assert!(e.contains("f line 3: `x`"), "{e}");
        assert!(Table::parse("", "f").is_err());
    }
}
