//! Small file helpers shared by the two commands: CSV writing with a
//! header, and creating an output file's folder.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Creates the folder `path` will be written in, if it is missing, and
/// says so on stdout (every command's output folders: created and said).
pub fn create_parent(path: &Path) -> Result<(), String> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
            fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            println!("created {}", dir.display());
            Ok(())
        }
        _ => Ok(()),
    }
}

/// Writes a CSV file: the header, then one line per row (cells already
/// formatted numbers; fmpy's `read_csv` reads nothing else).
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<(), String> {
    create_parent(path)?;
    let err = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
    let mut out = BufWriter::new(File::create(path).map_err(err)?);
    writeln!(out, "{}", header.join(",")).map_err(err)?;
    for row in rows {
        writeln!(out, "{}", row.join(",")).map_err(err)?;
    }
    // Flush here: an error in BufWriter's drop would be lost.
    out.flush().map_err(err)
}

/// A number cell: Rust's shortest round-trip form, `nan` for no value (a
/// form fmpy's `read_csv` and numpy both parse).
pub fn number(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        v.to_string()
    }
}
