//! Writing outputs whole or not at all, and guarding output directories.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};

/// Named scalar results of a run, in the order they were produced.
pub type Metrics = Vec<(String, f64)>;

/// Writes `path` atomically: `write` fills a temporary file beside it,
/// which is synced and renamed over `path` only if `write` succeeds. On any
/// failure the temporary file is removed and `path` is left as it was.
pub fn write_atomic(path: &Path, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    let directory = path.parent().filter(|parent| !parent.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let file_name = path
        .file_name()
        .ok_or_else(|| Error::io(path, "cannot write", std::io::Error::other("path has no file name")))?;
    let temporary = directory.join(format!(".{}.partial-{}", file_name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let file = File::create(&temporary)?;
        let mut writer = BufWriter::new(file);
        write(&mut writer)?;
        let file = writer.into_inner().map_err(|error| error.into_error())?;
        file.sync_all()?;
        fs::rename(&temporary, path)
    })();
    result.map_err(|source| {
        // Best effort: the temporary may not exist if creation failed.
        let _ = fs::remove_file(&temporary);
        Error::io(path, "cannot write", source)
    })
}

/// Writes a value as pretty JSON, atomically.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    write_atomic(path, |writer| {
        serde_json::to_writer_pretty(&mut *writer, value).map_err(std::io::Error::other)?;
        writer.write_all(b"\n")
    })
}

/// Creates `directory` if needed. An existing non-empty directory is
/// refused unless `force` is set.
pub fn prepare_output_dir(directory: &Path, force: bool) -> Result<()> {
    if directory.exists() {
        if !directory.is_dir() {
            return Err(Error::io(
                directory,
                "cannot use as output directory",
                std::io::Error::other("not a directory"),
            ));
        }
        let mut entries = fs::read_dir(directory).map_err(|source| Error::io(directory, "cannot read", source))?;
        if entries.next().is_some() && !force {
            return Err(Error::OutputNotEmpty { path: directory.display().to_string() });
        }
        return Ok(());
    }
    fs::create_dir_all(directory).map_err(|source| Error::io(directory, "cannot create", source))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(directory: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(directory)
            .unwrap()
            .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn atomic_write_replaces_whole_file() {
        let directory = tempfile::tempdir().unwrap();
        let path = directory.path().join("a.txt");
        write_atomic(&path, |writer| writer.write_all(b"first")).unwrap();
        write_atomic(&path, |writer| writer.write_all(b"second")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second");
        assert_eq!(entries(directory.path()), vec!["a.txt"]);
    }

    #[test]
    fn interrupted_write_leaves_no_partial_file_and_keeps_the_old_one() {
        let directory = tempfile::tempdir().unwrap();
        let fresh = directory.path().join("fresh.csv");
        let interrupted = |writer: &mut dyn Write| -> std::io::Result<()> {
            writer.write_all(b"time_s,speed_mps\n0,")?;
            Err(std::io::Error::other("interrupted"))
        };
        let error = write_atomic(&fresh, interrupted).unwrap_err();
        assert!(error.to_string().contains("interrupted"), "{error}");
        assert!(!fresh.exists());
        assert!(entries(directory.path()).is_empty(), "no temporary left behind");
        let existing = directory.path().join("existing.csv");
        fs::write(&existing, "old").unwrap();
        assert!(write_atomic(&existing, interrupted).is_err());
        assert_eq!(fs::read_to_string(&existing).unwrap(), "old");
        assert_eq!(entries(directory.path()), vec!["existing.csv"]);
    }

    #[test]
    fn non_empty_directories_need_force() {
        let directory = tempfile::tempdir().unwrap();
        let out = directory.path().join("out");
        prepare_output_dir(&out, false).unwrap();
        prepare_output_dir(&out, false).unwrap();
        fs::write(out.join("x"), "x").unwrap();
        assert!(matches!(prepare_output_dir(&out, false), Err(Error::OutputNotEmpty { .. })));
        prepare_output_dir(&out, true).unwrap();
        let file = directory.path().join("file");
        fs::write(&file, "").unwrap();
        assert!(prepare_output_dir(&file, true).is_err());
    }
}
