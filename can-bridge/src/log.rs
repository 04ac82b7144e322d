//! The CSV log of a run: a header of column names, then one row per cycle. Values are written as
//! the shortest text that reads back to the same f64; a value that is not finite (an input not
//! set this row) is an empty cell.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub struct CsvLog<W: Write = BufWriter<File>> {
    w: W,
    columns: usize,
    line: String,
}

impl CsvLog {
    /// Create the file and write the header.
    pub fn create(path: &Path, columns: &[String]) -> Result<CsvLog, String> {
        let f = File::create(path).map_err(|e| format!("cannot write log {}: {e}", path.display()))?;
        CsvLog::new(BufWriter::new(f), columns)
    }
}

impl<W: Write> CsvLog<W> {
    pub fn new(mut w: W, columns: &[String]) -> Result<CsvLog<W>, String> {
        writeln!(w, "{}", columns.join(",")).map_err(|e| e.to_string())?;
        Ok(CsvLog { w, columns: columns.len(), line: String::new() })
    }

    /// One row: the values of `parts` one after the other (as many as there are columns);
    /// `flush` pushes it to the file at once.
    pub fn row(&mut self, parts: &[&[f64]], flush: bool) -> Result<(), String> {
        let line = &mut self.line;
        line.clear();
        line.reserve(32 * self.columns);
        for (i, &x) in parts.iter().flat_map(|p| p.iter()).enumerate() {
            if i > 0 {
                line.push(',');
            }
            if x.is_finite() {
                // shortest text that reads back to the same f64
                line.push_str(&format!("{x:?}"));
            }
        }
        writeln!(self.w, "{line}").map_err(|e| format!("writing the log: {e}"))?;
        if flush {
            self.flush()?;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> Result<(), String> {
        self.w.flush().map_err(|e| format!("writing the log: {e}"))
    }

    /// The writer (tests).
    pub fn into_inner(self) -> W {
        self.w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_shortest_round_trip_text_and_empty_cells() {
        let cols: Vec<String> = ["time", "a", "b", "c"].map(String::from).into();
        let mut log = CsvLog::new(Vec::new(), &cols).unwrap();
        log.row(&[&[0.0], &[0.1, f64::NAN], &[1.0 / 3.0]], false).unwrap();
        log.row(&[&[0.01], &[], &[-2.5, f64::INFINITY, 1e-300]], true).unwrap();
        let text = String::from_utf8(log.into_inner()).unwrap();
        assert_eq!(text, "time,a,b,c\n0.0,0.1,,0.3333333333333333\n0.01,-2.5,,1e-300\n");
    }
}
