//! LaTeX tables: every table the reports write is also a `booktabs` `.tex` file, a `table`
//! float (`table*` when wide) with a caption, a label, units in the header and no package
//! beyond `booktabs`.
//!
//! Columns follow the results tables' naming: a suffix gives the unit (`_s`, `_ms`, `_m`,
//! `_pct`), and a column `X_ci95` beside `X` is the half-width of X's 95 % confidence interval.
//! Such a pair becomes one column `X ± CI`, rounded to what the interval supports: the interval
//! to one significant digit (two when that digit is 1), the mean to the same decimal place.

/// The unit a column's name ends with, as LaTeX, and the name without it.
fn unit_of(name: &str) -> (&str, Option<&'static str>) {
    for (suffix, unit) in [("_pct", r"\%"), ("_ms", "ms"), ("_s", "s"), ("_m", "m")] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return (stem, Some(unit));
        }
    }
    (name, None)
}

/// A header cell: the name in words, and its unit in parentheses.
pub fn header_cell(name: &str) -> String {
    let (stem, unit) = unit_of(name);
    let words = escape(&stem.replace('_', " "));
    match unit {
        Some(unit) => format!("{words} ({unit})"),
        None => words,
    }
}

/// Text made safe for LaTeX: its special characters escaped, and the few non-ASCII symbols the
/// tables use written as LaTeX (so no package beyond the defaults is needed).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str(r"\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str(r"\textasciitilde{}"),
            '^' => out.push_str(r"\textasciicircum{}"),
            '`' => {}
            '–' => out.push_str("--"),
            '—' => out.push_str("---"),
            '−' => out.push_str("$-$"),
            '×' => out.push_str(r"$\times$"),
            '±' => out.push_str(r"$\pm$"),
            '≤' => out.push_str(r"$\leq$"),
            '≥' => out.push_str(r"$\geq$"),
            '…' => out.push_str(r"\ldots{}"),
            'τ' => out.push_str(r"$\tau$"),
            'ρ' => out.push_str(r"$\rho$"),
            '²' => out.push_str(r"\textsuperscript{2}"),
            c if c.is_ascii() => out.push(c),
            _ => out.push('?'),
        }
    }
    out
}

/// Decimal places of a number written as text (`"12.50"` → 2).
fn decimals(cell: &str) -> usize {
    cell.split_once('.').map_or(0, |(_, d)| {
        d.chars().take_while(char::is_ascii_digit).count()
    })
}

/// `mean ± ci` rounded to what the interval supports; no more decimals than the mean's cell
/// had (an interval below that shows as ± 0). Cells that are not numbers (an en dash for "none") stay as they are.
pub fn with_interval(mean: &str, ci: &str) -> String {
    let (Ok(m), Ok(c)) = (mean.trim().parse::<f64>(), ci.trim().parse::<f64>()) else {
        return escape(mean);
    };
    if !(m.is_finite() && c.is_finite()) || c <= 0.0 {
        return number(mean);
    }
    let magnitude = c.log10().floor() as i32;
    let leading = (c / 10f64.powi(magnitude)).floor() as i32;
    let significant = if leading == 1 { 2 } else { 1 };
    let places = significant - 1 - magnitude;
    if places < 0 {
        // An interval of tens or more: round both to its leading digit's place (1234 ± 250 →
        // 1200 ± 300).
        let unit = 10f64.powi(-places);
        let (m, c) = ((m / unit).round() * unit, (c / unit).round() * unit);
        return format!("${m:.0} \\pm {c:.0}$");
    }
    let places = (places as usize).min(decimals(mean));
    format!("${m:.places$} \\pm {c:.places$}$")
}

/// A number cell in math mode (so a minus is a minus, and `1.9e-6` is `1.9 \times 10^{-6}`);
/// anything else as text.
fn number(cell: &str) -> String {
    let cell = cell.trim();
    if !cell.parse::<f64>().is_ok_and(f64::is_finite) {
        return escape(cell);
    }
    match cell.split_once(['e', 'E']) {
        Some((mantissa, exponent)) => {
            let exponent = exponent.trim_start_matches('+');
            let digits = |d: &str| match d.trim_start_matches('0') {
                "" => "0".to_string(),
                d => d.to_string(),
            };
            let exponent = match exponent.strip_prefix('-') {
                Some(d) => format!("-{}", digits(d)),
                None => digits(exponent),
            };
            format!("${mantissa} \\times 10^{{{exponent}}}$")
        }
        None => format!("${cell}$"),
    }
}

/// The booktabs table of `header` and `rows`, captioned with `caption` and labelled
/// `tab:<label>`.
pub fn booktabs(label: &str, caption: &str, header: &[String], rows: &[Vec<String>]) -> String {
    // Columns: each one, or a mean with its interval folded into it.
    let mut columns: Vec<(usize, Option<usize>)> = Vec::new();
    // A column with one value in every row says nothing per row: it goes into the caption.
    let same = |i: usize| rows.len() > 1 && rows.iter().all(|r| r[i] == rows[0][i]);
    // Not every column: a table whose every column is constant keeps them all.
    let all_same = (0..header.len()).all(same);
    let constant = |i: usize| !all_same && same(i);
    let mut constants: Vec<String> = Vec::new();
    for (i, name) in header.iter().enumerate() {
        if name.ends_with("_ci95") && header.iter().any(|h| format!("{h}_ci95") == *name) {
            continue;
        }
        let interval = header.iter().position(|h| *h == format!("{name}_ci95"));
        if constant(i) && interval.is_none_or(constant) {
            if !rows[0][i].trim().is_empty() {
                constants.push(format!("{} {}", header_cell(name), number(&rows[0][i])));
            }
            continue;
        }
        columns.push((i, interval));
    }
    // A column of numbers, where a cell may also say there is none or that it spans all.
    let numeric = |i: usize| {
        rows.iter().all(|r| {
            let c = r[i].trim();
            matches!(c, "" | "–" | "all") || c.parse::<f64>().is_ok()
        })
    };
    let align: String = columns
        .iter()
        .map(|&(i, _)| if numeric(i) { 'r' } else { 'l' })
        .collect();
    let float = if columns.len() > 7 { "table*" } else { "table" };
    let mut tex = String::new();
    tex.push_str(&format!(
        "% Written by uavc; needs \\usepackage{{booktabs}}.\n\\begin{{{float}}}\n\\centering\n"
    ));
    if columns.len() > 7 {
        tex.push_str("\\small\n\\setlength{\\tabcolsep}{3pt}\n");
    }
    let mut caption = escape(caption);
    if !constants.is_empty() {
        caption.push_str(&format!(" In every row: {}.", constants.join(", ")));
    }
    tex.push_str(&format!("\\caption{{{caption}}}\n"));
    tex.push_str(&format!("\\label{{tab:{label}}}\n"));
    tex.push_str(&format!("\\begin{{tabular}}{{{align}}}\n\\toprule\n"));
    let head: Vec<String> = columns
        .iter()
        .map(|&(i, interval)| {
            let cell = header_cell(&header[i]);
            if interval.is_some() {
                format!("{cell} $\\pm$ CI")
            } else {
                cell
            }
        })
        .collect();
    tex.push_str(&format!("{} \\\\\n\\midrule\n", head.join(" & ")));
    for row in rows {
        let cells: Vec<String> = columns
            .iter()
            .map(|&(i, interval)| match interval {
                Some(j) => with_interval(&row[i], &row[j]),
                None if numeric(i) => number(&row[i]),
                None => escape(&row[i]),
            })
            .collect();
        tex.push_str(&format!("{} \\\\\n", cells.join(" & ")));
    }
    tex.push_str(&format!(
        "\\bottomrule\n\\end{{tabular}}\n\\end{{{float}}}\n"
    ));
    tex
}

/// The first paragraph of a Markdown preamble, as a caption.
pub fn caption_of(preamble: &str) -> String {
    preamble
        .split("\n\n")
        .map(str::trim)
        .find(|p| !p.is_empty())
        .unwrap_or("")
        .replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_come_from_the_suffix() {
        assert_eq!(header_cell("mission_time_s"), "mission time (s)");
        assert_eq!(header_cell("gap_oracle_mean_pct"), r"gap oracle mean (\%)");
        assert_eq!(header_cell("compute_ms"), "compute (ms)");
        assert_eq!(header_cell("total_path_length_m"), "total path length (m)");
        assert_eq!(header_cell("solver"), "solver");
    }

    #[test]
    fn intervals_set_the_rounding() {
        assert_eq!(with_interval("14.10", "3.27"), r"$14 \pm 3$");
        assert_eq!(with_interval("14.10", "1.27"), r"$14.1 \pm 1.3$");
        assert_eq!(with_interval("0.2271", "0.0042"), r"$0.227 \pm 0.004$");
        // The mean keeps no more decimals than it was given.
        assert_eq!(with_interval("5.00", "0.0001"), r"$5.00 \pm 0.00$");
        assert_eq!(with_interval("5.00", "0"), "$5.00$");
        assert_eq!(with_interval("–", "–"), "--");
        assert_eq!(with_interval("1234.5", "250"), r"$1200 \pm 300$");
    }

    #[test]
    fn specials_are_escaped() {
        assert_eq!(escape("a_b & 5% #1"), r"a\_b \& 5\% \#1");
        assert_eq!(escape("pso incomplete ×1"), r"pso incomplete $\times$1");
        assert_eq!(escape("`coalition` – cost"), "coalition -- cost");
    }

    #[test]
    fn a_table_has_its_rows_and_folds_intervals() {
        let header: Vec<String> = ["solver", "mission_time_s", "mission_time_s_ci95", "n"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let rows = vec![
            vec!["ptcfa".into(), "219.04".into(), "12.3".into(), "100".into()],
            vec!["best-known".into(), "–".into(), "–".into(), "0".into()],
        ];
        let tex = booktabs("demo", "Mission time.", &header, &rows);
        assert!(tex.contains("\\begin{tabular}{lrr}"), "{tex}");
        assert!(
            tex.contains(r"solver & mission time (s) $\pm$ CI & n \\"),
            "{tex}"
        );
        assert!(tex.contains(r"ptcfa & $219 \pm 12$ & $100$ \\"), "{tex}");
        assert!(tex.contains(r"best-known & -- & $0$ \\"), "{tex}");
        assert_eq!(tex.matches(r"\\").count(), 3, "header and two rows");
        assert!(
            tex.contains("\\toprule") && tex.contains("\\midrule") && tex.contains("\\bottomrule")
        );
        assert!(tex.contains("\\label{tab:demo}"));
    }

    #[test]
    fn numbers_in_scientific_notation_are_powers_of_ten() {
        assert_eq!(number("1.9e-6"), r"$1.9 \times 10^{-6}$");
        assert_eq!(number("5.2e-13"), r"$5.2 \times 10^{-13}$");
        assert_eq!(number("5e0"), r"$5 \times 10^{0}$");
        assert_eq!(number("3e+07"), r"$3 \times 10^{7}$");
        assert_eq!(number("-0.5"), "$-0.5$");
    }

    #[test]
    fn constant_columns_go_into_the_caption() {
        let header: Vec<String> = ["uavs", "solver", "n"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let rows = vec![
            vec!["3".into(), "pso".into(), "10".into()],
            vec!["4".into(), "pso".into(), "12".into()],
        ];
        let tex = booktabs("demo", "Counts.", &header, &rows);
        assert!(tex.contains("\\begin{tabular}{rr}"), "{tex}");
        assert!(tex.contains("Counts. In every row: solver pso."), "{tex}");
        // A table whose every column is constant keeps them all.
        let same = vec![rows[0].clone(), rows[0].clone()];
        let tex = booktabs("demo", "Counts.", &header, &same);
        assert!(tex.contains("\\begin{tabular}{rlr}"), "{tex}");
    }
}
