//! The one reader of user CSV data (spectra, absorption coefficients, excitation-emission
//! matrices) and of the bundled CIE tables, on the `csv` crate.
//!
//! Accepted: fields separated by `,`, `;` or tab (one per file: the first of them on the
//! first data line), optionally in double quotes (`"a, b"`, `""` for a quote; a quoted
//! field ends on its line); lines starting with `#` (after blanks) are comments; blank lines
//! are skipped; a UTF-8 byte-order mark and CRLF line ends are allowed; fields are trimmed.
//! Rows may differ in length: what a row must hold is the caller's to check, with the row's
//! line for the message.

use std::path::Path;

/// One data row: its 1-based line in the file and its trimmed fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub line: u64,
    pub fields: Vec<String>,
}

/// The rows of a CSV file and the name its errors give it.
#[derive(Clone, Debug, PartialEq)]
pub struct Csv {
    pub origin: String,
    pub rows: Vec<Row>,
}

const DELIMITERS: [u8; 3] = [b',', b';', b'\t'];

/// The delimiter: the first of `DELIMITERS` outside quotes on the first line that is not
/// blank or a comment (`,` if it has none: a file of one column).
fn sniff_delimiter(text: &str) -> u8 {
    let line = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    let mut quoted = false;
    for b in line.bytes() {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted && DELIMITERS.contains(&b) {
            return b;
        }
    }
    b','
}

/// `origin: line L`, or `line L` for text of no name (a bundled table names itself).
fn located(origin: &str, line: u64) -> String {
    if origin.is_empty() {
        format!("line {line}")
    } else {
        format!("{origin}: line {line}")
    }
}

impl Csv {
    /// Parse `text`; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, String> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let delimiter = sniff_delimiter(text);
        // comments and blank lines never reach the parser, and each kept line is one record
        // (`lines` drops the '\r' of CRLF), so a record's index gives its line number
        let mut kept = String::with_capacity(text.len());
        let mut line_of = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            // quotes come in pairs ("" escapes one): an odd count leaves a field open
            if l.bytes().filter(|&b| b == b'"').count() % 2 == 1 {
                return Err(format!(
                    "{}: a quoted field is not closed on its line",
                    located(origin, i as u64 + 1)
                ));
            }
            kept.push_str(l);
            kept.push('\n');
            line_of.push(i as u64 + 1);
        }
        // one reader for the whole text: building a reader builds its parser's state machine,
        // which per line was most of the time spent reading the bundled tables
        let mut reader = ::csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(::csv::Trim::All)
            .delimiter(delimiter)
            .from_reader(kept.as_bytes());
        let mut rows = Vec::with_capacity(line_of.len());
        for (record, &line) in reader.records().zip(&line_of) {
            let record = record.map_err(|e| format!("{}: not CSV: {e}", located(origin, line)))?;
            rows.push(Row {
                line,
                fields: record.iter().map(str::to_string).collect(),
            });
        }
        if rows.len() != line_of.len() {
            return Err(format!(
                "{origin}: not CSV: {} lines gave {} records",
                line_of.len(),
                rows.len()
            ));
        }
        Ok(Self {
            origin: origin.to_string(),
            rows,
        })
    }

    /// Read and parse the file at `path`.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = super::read_data_text(path)?;
        Self::parse(&text, &path.display().to_string())
    }

    /// `origin: line L` of a row, to begin an error message.
    pub fn at(&self, row: &Row) -> String {
        located(&self.origin, row.line)
    }

    /// Field `col` (0-based) of `row` as a number; the error names file, line and column
    /// (1-based) and what was found.
    pub fn number(&self, row: &Row, col: usize) -> Result<f64, String> {
        let field = row.fields.get(col).ok_or_else(|| {
            format!(
                "{}, column {}: expected a number, the row has {} column(s)",
                self.at(row),
                col + 1,
                row.fields.len()
            )
        })?;
        field.parse::<f64>().map_err(|_| {
            format!(
                "{}, column {}: expected a number, got '{field}'",
                self.at(row),
                col + 1
            )
        })
    }

    /// Every field of `row` from column `from` (0-based) on, as numbers.
    pub fn numbers(&self, row: &Row, from: usize) -> Result<Vec<f64>, String> {
        (from..row.fields.len())
            .map(|c| self.number(row, c))
            .collect()
    }
}

impl Row {
    /// The row as it reads, fields joined by commas (for messages).
    pub fn text(&self) -> String {
        self.fields.join(",")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(c: &Csv) -> Vec<Vec<&str>> {
        c.rows
            .iter()
            .map(|r| r.fields.iter().map(String::as_str).collect())
            .collect()
    }

    #[test]
    fn delimiters_comma_semicolon_and_tab() {
        for text in ["400,1\n500,2\n", "400;1\n500;2\n", "400\t1\n500\t2\n"] {
            let c = Csv::parse(text, "d.csv").unwrap();
            assert_eq!(fields(&c), [["400", "1"], ["500", "2"]], "{text:?}");
        }
        // the first data line decides: a comma in a quoted field of a ';' file stays
        let c = Csv::parse("# a; comment, with both\nname;\"a, b\"\n", "d.csv").unwrap();
        assert_eq!(fields(&c), [["name", "a, b"]]);
    }

    #[test]
    fn quoting() {
        let c = Csv::parse("\"label, with comma\",\"say \"\"hi\"\"\",3\n", "q.csv").unwrap();
        assert_eq!(fields(&c), [["label, with comma", "say \"hi\"", "3"]]);
    }

    #[test]
    fn comments_blanks_bom_crlf_and_trimming() {
        let text = "\u{feff}# header comment\r\nnm , value\r\n\r\n  400 , 1.5 \r\n#x,y\r\n   \r\n500,2\r\n";
        let c = Csv::parse(text, "b.csv").unwrap();
        assert_eq!(fields(&c), [["nm", "value"], ["400", "1.5"], ["500", "2"]]);
        // lines are the file's, comments and blanks counted
        let lines: Vec<u64> = c.rows.iter().map(|r| r.line).collect();
        assert_eq!(lines, [2, 4, 7]);
        assert_eq!(c.number(&c.rows[1], 1), Ok(1.5));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let c = Csv::parse("400,1\n\n500,x\n600\n", "s.csv").unwrap();
        let e = c.numbers(&c.rows[1], 0).unwrap_err();
        assert_eq!(e, "s.csv: line 3, column 2: expected a number, got 'x'");
        let e = c.number(&c.rows[2], 1).unwrap_err();
        assert!(e.starts_with("s.csv: line 4, column 2:"), "{e}");
        let e = Csv::parse("# c\n400,\"1\n500,2\n", "q.csv").unwrap_err();
        assert_eq!(e, "q.csv: line 2: a quoted field is not closed on its line");
    }

    #[test]
    fn reads_files_and_names_them() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("m.csv");
        std::fs::write(&p, "ex,400,500\n450,0,0.5\n").unwrap();
        let c = Csv::read(&p).unwrap();
        assert_eq!(c.numbers(&c.rows[1], 0), Ok(vec![450.0, 0.0, 0.5]));
        let e = Csv::read(&d.path().join("none.csv")).unwrap_err();
        assert!(e.contains("none.csv") && e.contains("cannot read"), "{e}");
    }
}
