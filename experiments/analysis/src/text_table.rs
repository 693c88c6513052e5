//! A CSV table read back with every value checked ([`TextTable`]): each column is read as text
//! and parsed here, so that a damaged value (a row cut short, a non-number, an unknown name) is
//! refused naming the file, its line and its column, rather than read as missing. `uavc
//! compare` and `uavc plot` read the tables they did not write in this run this way.

use crate::error::{bad_input, BadInput};
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// A CSV table with every column as text.
pub struct TextTable {
    path: PathBuf,
    frame: DataFrame,
}

impl TextTable {
    /// Read `path`; a file that is not CSV is bad input naming it.
    pub fn read(path: &Path) -> anyhow::Result<Self> {
        let frame = CsvReadOptions::default()
            .with_has_header(true)
            .with_infer_schema_length(Some(0))
            .try_into_reader_with_file_path(Some(path.into()))
            .and_then(|r| r.finish())
            .or_else(|e| {
                let first = e.to_string().lines().next().unwrap_or("").to_string();
                bad_input(format!("{}: {first}", path.display()))
            })?;
        Ok(TextTable {
            path: path.to_path_buf(),
            frame,
        })
    }

    /// Rows, the header not counted.
    pub fn height(&self) -> usize {
        self.frame.height()
    }

    pub fn has(&self, name: &str) -> bool {
        self.frame.column(name).is_ok()
    }

    /// A column's values as text, `None` where the field is empty; a missing column is bad
    /// input naming it.
    pub fn texts(&self, name: &str) -> anyhow::Result<Vec<Option<String>>> {
        let Ok(column) = self.frame.column(name) else {
            return bad_input(format!("{}: no column '{name}'", self.path.display()));
        };
        let values = column.str()?;
        Ok((0..values.len())
            .map(|i| values.get(i).filter(|v| !v.is_empty()).map(str::to_string))
            .collect())
    }

    /// A damaged field: the file, its line (the header is line 1) and the column.
    fn damaged(&self, row: usize, name: &str, what: String) -> anyhow::Error {
        BadInput(format!(
            "{}: line {}, column '{name}': {what}",
            self.path.display(),
            row + 2
        ))
        .into()
    }

    /// A column every row must fill, parsed with `parse` (`expected` says what it should be).
    pub fn required<T>(
        &self,
        name: &str,
        parse: impl Fn(&str) -> Option<T>,
        expected: &str,
    ) -> anyhow::Result<Vec<T>> {
        self.texts(name)?
            .into_iter()
            .enumerate()
            .map(|(i, v)| match v {
                Some(t) => parse(&t)
                    .ok_or_else(|| self.damaged(i, name, format!("'{t}' is not {expected}"))),
                None => Err(self.damaged(i, name, "no value (a row cut short?)".into())),
            })
            .collect()
    }

    /// A column of numbers whose empty fields mean "no value"; `NaN` is a value only where
    /// `nan_allowed` (a summary's deviation of one mission), else a damaged field.
    pub fn numbers(&self, name: &str, nan_allowed: bool) -> anyhow::Result<Vec<Option<f64>>> {
        self.texts(name)?
            .into_iter()
            .enumerate()
            .map(|(i, v)| match v {
                None => Ok(None),
                Some(t) => match t.parse::<f64>() {
                    Ok(x) if nan_allowed || !x.is_nan() => Ok(Some(x)),
                    _ => Err(self.damaged(i, name, format!("'{t}' is not a number"))),
                },
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damaged_fields_are_named_by_line_and_column() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        std::fs::write(&path, "a,b\n1,x\n2,\nNaN,3\n").unwrap();
        let table = TextTable::read(&path).unwrap();
        assert_eq!(table.height(), 3);
        let e = table
            .required("b", |t| t.parse::<u32>().ok(), "a count")
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("line 2, column 'b': 'x' is not a count"), "{e}");
        let e = table.numbers("a", false).unwrap_err().to_string();
        assert!(
            e.ends_with("line 4, column 'a': 'NaN' is not a number"),
            "{e}"
        );
        assert!(table.numbers("a", true).unwrap()[2].unwrap().is_nan());
        let e = table.texts("c").unwrap_err().to_string();
        assert!(e.ends_with("no column 'c'"), "{e}");
        assert!(table.has("a") && !table.has("c"));
    }
}
