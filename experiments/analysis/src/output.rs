//! Writing outputs: whole files or nothing (from the study crate), and aligned text tables.

pub use uav_coalitions_study::files::{publish, write_atomic};

/// A Markdown table.
pub fn markdown(header: &[String], rows: &[Vec<String>]) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for r in rows {
        s.push_str(&format!("| {} |\n", r.join(" | ")));
    }
    s
}

/// A number with `decimals` decimals, or an en dash when it is not finite.
pub fn fmt(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        without_negative_zero(format!("{v:.decimals$}"))
    } else {
        "–".into()
    }
}

/// One cell of a report table: what Markdown and LaTeX show (rounded to what the reader needs)
/// and what the CSV keeps (every digit, so that nothing downstream computes from rounded
/// values).
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub shown: String,
    pub exact: String,
}

impl Cell {
    /// No value: an en dash to read, an empty field in the CSV.
    pub fn none() -> Cell {
        Cell {
            shown: "–".into(),
            exact: String::new(),
        }
    }
}

impl From<String> for Cell {
    fn from(text: String) -> Self {
        Cell {
            exact: text.clone(),
            shown: text,
        }
    }
}

impl From<&str> for Cell {
    fn from(text: &str) -> Self {
        Cell::from(text.to_string())
    }
}

/// A number shown with `decimals` places and kept whole (the CSV leaves a missing one empty).
pub fn num(v: f64, decimals: usize) -> Cell {
    Cell {
        shown: fmt(v, decimals),
        exact: exact(v),
    }
}

/// A p-value: shown with four places, or in scientific notation below 10⁻⁴.
pub fn p_value(v: f64) -> Cell {
    let shown = if !v.is_finite() {
        "–".to_string()
    } else if v < 1e-4 {
        format!("{v:.1e}")
    } else {
        format!("{v:.4}")
    };
    Cell {
        shown,
        exact: exact(v),
    }
}

/// A confidence half-width shown with three significant digits ([`fmt_ci`]) and kept whole.
pub fn ci(v: f64) -> Cell {
    Cell {
        shown: fmt_ci(v),
        exact: exact(v),
    }
}

/// Every digit of a number (Rust's shortest round-trip form), empty when there is none.
pub fn exact(v: f64) -> String {
    if v.is_finite() {
        without_negative_zero(format!("{v}"))
    } else {
        String::new()
    }
}

/// What a row shows.
pub fn shown(row: &[Cell]) -> Vec<String> {
    row.iter().map(|c| c.shown.clone()).collect()
}

/// A number as text without a minus on a zero (`-0.0`, or `-0.00` from rounding −0.001).
pub fn without_negative_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| matches!(c, '0' | '.')) => rest.to_string(),
        _ => text,
    }
}

/// The half-width of a confidence interval with three significant digits (what the LaTeX
/// tables round from), or an en dash when there is none (fewer than two values).
pub fn fmt_ci(ci: f64) -> String {
    if !ci.is_finite() {
        return "–".into();
    }
    if ci == 0.0 {
        return "0".into();
    }
    let places = (2 - ci.abs().log10().floor() as i32).max(0) as usize;
    format!("{ci:.places$}")
}

/// Header cells from string literals.
pub fn column_names(names: &[&str]) -> Vec<String> {
    names.iter().map(|s| s.to_string()).collect()
}

/// A text table with right-aligned columns.
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    left: Vec<bool>,
}

impl Table {
    pub fn new(header: &[&str]) -> Self {
        Table {
            header: header.iter().map(|h| h.to_string()).collect(),
            rows: Vec::new(),
            left: vec![false; header.len()],
        }
    }

    /// Align these columns to the left (text), the others stay right-aligned (numbers).
    pub fn left_aligned(mut self, columns: &[usize]) -> Self {
        for &c in columns {
            if let Some(l) = self.left.get_mut(c) {
                *l = true;
            }
        }
        self
    }

    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    pub fn render(&self) -> String {
        let columns = self.header.len();
        let mut widths: Vec<usize> = self.header.iter().map(|h| h.chars().count()).collect();
        for r in &self.rows {
            for (w, c) in widths.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| {
            let mut s = String::new();
            for (i, c) in cells.iter().enumerate().take(columns) {
                if i > 0 {
                    s.push_str("  ");
                }
                if self.left[i] {
                    s.push_str(&format!("{:<width$}", c, width = widths[i]));
                } else {
                    s.push_str(&format!("{:>width$}", c, width = widths[i]));
                }
            }
            s.trim_end().to_string()
        };
        let mut out = line(&self.header);
        out.push('\n');
        out.push_str(
            &widths
                .iter()
                .map(|&w| "-".repeat(w))
                .collect::<Vec<_>>()
                .join("  "),
        );
        out.push('\n');
        for r in &self.rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zeros_have_no_minus_and_exact_cells_keep_every_digit() {
        assert_eq!(fmt(-0.0, 1), "0.0");
        assert_eq!(fmt(-0.001, 2), "0.00");
        assert_eq!(fmt(-0.01, 2), "-0.01");
        assert_eq!(exact(-0.0), "0");
        let c = num(1.0 / 3.0, 2);
        assert_eq!(c.shown, "0.33");
        assert_eq!(c.exact.parse::<f64>().unwrap(), 1.0 / 3.0);
        assert_eq!(num(f64::NAN, 2).exact, "");
        assert_eq!(p_value(2e-6).shown, "2.0e-6");
    }
}
