//! Tabulated functions of wavelength: two-column CSV (nm, value; the formats of
//! `crate::io::csv`), optional header line, piecewise-linear between samples.

use crate::io::csv::Csv;
use std::path::Path;

/// A piecewise-linear function of wavelength, from samples with strictly ascending nm.
#[derive(Clone, Debug, PartialEq)]
pub struct Tabulated {
    pub nm: Vec<f64>,
    pub value: Vec<f64>,
}

impl Tabulated {
    pub fn new(nm: Vec<f64>, value: Vec<f64>) -> Result<Self, String> {
        if nm.len() < 2 || nm.len() != value.len() {
            return Err(format!(
                "a tabulated spectrum needs at least 2 (nm, value) rows, got {}",
                nm.len()
            ));
        }
        if let Some(w) = nm.iter().find(|w| !(**w > 0.0 && w.is_finite())) {
            return Err(format!(
                "wavelengths must be positive and finite, got {w} nm"
            ));
        }
        for w in nm.windows(2) {
            if !(w[1] > w[0]) {
                return Err(format!(
                    "wavelengths must be strictly ascending, got {} then {}",
                    w[0], w[1]
                ));
            }
        }
        if let Some(v) = value.iter().find(|v| !v.is_finite() || **v < 0.0) {
            return Err(format!("values must be finite and >= 0, got {v}"));
        }
        Ok(Self { nm, value })
    }

    /// Parse CSV text (see `crate::io::csv`): rows `nm, value`, one header line allowed
    /// before them; `origin` names the file in errors.
    pub fn parse_csv(text: &str, origin: &str) -> Result<Self, String> {
        Self::from_rows(&Csv::parse(text, origin)?)
    }

    pub fn load_csv(path: &Path) -> Result<Self, String> {
        Self::from_rows(&Csv::read(path)?)
    }

    fn from_rows(csv: &Csv) -> Result<Self, String> {
        let mut nm = Vec::new();
        let mut value = Vec::new();
        for (i, row) in csv.rows.iter().enumerate() {
            if row.fields.len() != 2 && !(i == 0 && csv.number(row, 0).is_err()) {
                return Err(format!(
                    "{}: expected two columns 'nm,value', got {} in '{}'",
                    csv.at(row),
                    row.fields.len(),
                    row.text()
                ));
            }
            match (csv.number(row, 0), csv.number(row, 1)) {
                (Ok(a), Ok(b)) => {
                    nm.push(a);
                    value.push(b);
                }
                // one header line is allowed before the data
                _ if i == 0 => continue,
                (Err(e), _) | (_, Err(e)) => {
                    return Err(format!(
                        "{e}: expected two numbers 'nm,value', got '{}'",
                        row.text()
                    ))
                }
            }
        }
        Self::new(nm, value).map_err(|e| format!("{}: {e}", csv.origin))
    }

    pub fn lo_nm(&self) -> f64 {
        self.nm[0]
    }

    pub fn hi_nm(&self) -> f64 {
        *self.nm.last().unwrap()
    }

    /// Linear interpolation; zero outside the table.
    pub fn eval(&self, lambda_nm: f64) -> f64 {
        if lambda_nm < self.lo_nm() || lambda_nm > self.hi_nm() {
            return 0.0;
        }
        let i = self
            .nm
            .partition_point(|&x| x <= lambda_nm)
            .clamp(1, self.nm.len() - 1);
        let (x0, x1) = (self.nm[i - 1], self.nm[i]);
        let t = (lambda_nm - x0) / (x1 - x0);
        self.value[i - 1] + t * (self.value[i] - self.value[i - 1])
    }

    /// Exact integral of the piecewise-linear interpolant over [a, b] (zero outside).
    pub fn integral(&self, a: f64, b: f64) -> f64 {
        let (a, b) = (a.max(self.lo_nm()), b.min(self.hi_nm()));
        if b <= a {
            return 0.0;
        }
        let mut sum = 0.0;
        let mut x = a;
        let mut i = self.nm.partition_point(|&v| v <= a).max(1);
        while x < b && i < self.nm.len() {
            let x_next = self.nm[i].min(b);
            sum += 0.5 * (self.eval(x) + self.eval(x_next)) * (x_next - x);
            x = x_next;
            i += 1;
        }
        sum
    }

    /// The range where the function exceeds `fraction` of its maximum.
    pub fn significant_range(&self, fraction: f64) -> Option<(f64, f64)> {
        let peak = self.value.iter().cloned().fold(0.0, f64::max);
        if peak <= 0.0 {
            return None;
        }
        let above = |v: &f64| *v > fraction * peak;
        let first = self.value.iter().position(above)?;
        let last = self.value.iter().rposition(above)?;
        Some((
            self.nm[first.saturating_sub(1)],
            self.nm[(last + 1).min(self.nm.len() - 1)],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extra_columns_and_non_positive_wavelengths_are_refused() {
        let e = Tabulated::parse_csv("nm,value\n400,0,7\n500,2,7\n", "x.csv").unwrap_err();
        assert!(e.contains("line 2") && e.contains("two columns"), "{e}");
        for bad in ["-10,1\n500,2\n", "0,1\n500,2\n"] {
            let e = Tabulated::parse_csv(bad, "x.csv").unwrap_err();
            assert!(e.contains("x.csv") && e.contains("must be positive"), "{e}");
        }
        // a header with more labels than columns is still a header
        assert!(Tabulated::parse_csv("nm,value,comment\n400,0\n500,2\n", "x.csv").is_ok());
    }

    #[test]
    fn parses_header_comments_and_rows() {
        let t = Tabulated::parse_csv("# made by hand\nnm,value\n400,0\n500,2\n", "x.csv").unwrap();
        assert_eq!(t.nm, vec![400.0, 500.0]);
        assert!((t.eval(450.0) - 1.0).abs() < 1e-12);
        assert!((t.integral(400.0, 500.0) - 100.0).abs() < 1e-9);
        assert!((t.integral(0.0, 450.0) - 25.0).abs() < 1e-9);
    }

    #[test]
    fn semicolons_tabs_bom_and_crlf_read_alike() {
        let plain = Tabulated::parse_csv("nm,value\n400,0\n500,2\n", "x.csv").unwrap();
        for text in [
            "nm;value\n400;0\n500;2\n",
            "nm\tvalue\r\n400\t0\r\n500\t2\r\n",
            "\u{feff}\"nm\",\"value\"\r\n400,0\r\n# between\r\n500,2",
        ] {
            assert_eq!(
                Tabulated::parse_csv(text, "x.csv"),
                Ok(plain.clone()),
                "{text:?}"
            );
        }
    }

    #[test]
    fn reports_file_and_line() {
        let e = Tabulated::parse_csv("400,1\n500,x\n", "s.csv").unwrap_err();
        assert!(
            e.starts_with("s.csv: line 2, column 2: expected a number, got 'x'"),
            "{e}"
        );
        let e = Tabulated::parse_csv("400,1\n300,1\n", "s.csv").unwrap_err();
        assert!(e.contains("ascending"), "{e}");
        let e = Tabulated::parse_csv("400,-1\n500,1\n", "s.csv").unwrap_err();
        assert!(e.contains(">= 0"), "{e}");
    }
}
