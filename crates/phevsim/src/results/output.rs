//! Writing outputs whole or not at all, and guarding output directories.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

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
    let prefix = format!(".{}.partial-", file_name.to_string_lossy());
    remove_stale_partials(directory, &prefix);
    let temporary = directory.join(format!("{prefix}{}", std::process::id()));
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

/// Removes `prefix<PID>` files whose process is gone: what a killed write
/// left. Where `/proc` cannot tell (not Linux), nothing is removed.
fn remove_stale_partials(directory: &Path, prefix: &str) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = fs::read_dir(directory) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(|name| name.strip_prefix(prefix)) else { continue };
        if pid.parse::<u32>().is_ok() && !Path::new("/proc").join(pid).exists() {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Writes a value as pretty JSON, atomically.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    write_atomic(path, |writer| {
        serde_json::to_writer_pretty(&mut *writer, value).map_err(std::io::Error::other)?;
        writer.write_all(b"\n")
    })
}

/// Refuses an output folder below a file, naming the file (creating the
/// folder said only "cannot create: File exists" of its parent).
fn no_file_above(directory: &Path) -> Result<()> {
    match directory.ancestors().skip(1).find(|ancestor| ancestor.exists()) {
        Some(file) if !file.is_dir() => Err(Error::io(
            directory,
            "cannot use as output directory",
            std::io::Error::other(format!("{} is a file, not a folder", file.display())),
        )),
        _ => Ok(()),
    }
}

/// Creates `directory` if needed. An existing non-empty directory is
/// refused unless `force` is set.
pub fn prepare_output_dir(directory: &Path, force: bool) -> Result<()> {
    no_file_above(directory)?;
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

/// A run's output folder, written whole or not at all (docs/DECISIONS.md
/// D39). The run writes into a staging folder beside the final one, under
/// an exclusive lock on `.<name>.lock`; [`StagedOutput::commit`] renames
/// it into place (replacing an old folder only with `force`). Dropped
/// uncommitted, by an error or a panic, the staging folder is removed; one
/// left by a killed run is removed by the next run, which holds the lock.
#[derive(Debug)]
pub struct StagedOutput {
    final_dir: PathBuf,
    staging_dir: PathBuf,
    /// Held for the run: a second run into the same folder is refused.
    _lock: File,
    committed: bool,
}

impl StagedOutput {
    /// Locks `directory` for this run and makes its staging folder. An
    /// existing non-empty folder is refused unless `force` is set; a folder
    /// another run holds is refused always.
    pub fn begin(directory: &Path, force: bool) -> Result<Self> {
        let refuse =
            |reason: &str| Error::io(directory, "cannot use as output directory", std::io::Error::other(reason));
        let name = directory
            .file_name()
            .filter(|name| !name.is_empty() && *name != "." && *name != "..")
            .ok_or_else(|| refuse("an output folder needs a name of its own"))?
            .to_string_lossy()
            .into_owned();
        no_file_above(directory)?;
        let parent = directory.parent().filter(|parent| !parent.as_os_str().is_empty()).unwrap_or(Path::new("."));
        fs::create_dir_all(parent).map_err(|source| Error::io(parent, "cannot create", source))?;
        if directory.exists() {
            if !directory.is_dir() {
                return Err(refuse("not a directory"));
            }
            let mut entries = fs::read_dir(directory).map_err(|source| Error::io(directory, "cannot read", source))?;
            if entries.next().is_some() && !force {
                return Err(Error::OutputNotEmpty { path: directory.display().to_string() });
            }
        }
        let lock_path = parent.join(format!(".{name}.lock"));
        let lock = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(|source| Error::io(&lock_path, "cannot create", source))?;
        if lock.try_lock().is_err() {
            return Err(Error::OutputBusy { path: directory.display().to_string() });
        }
        // Under the lock, any staging or replaced folder left behind is a
        // killed run's.
        let prefix = format!(".{name}.staging-");
        let replaced = format!(".{name}.old-");
        if let Ok(entries) = fs::read_dir(parent) {
            for entry in entries.flatten() {
                let file_name = entry.file_name().to_string_lossy().into_owned();
                if file_name.starts_with(&prefix) || file_name.starts_with(&replaced) {
                    let _ = fs::remove_dir_all(entry.path());
                }
            }
        }
        let staging_dir = parent.join(format!("{prefix}{}", std::process::id()));
        fs::create_dir(&staging_dir).map_err(|source| Error::io(&staging_dir, "cannot create", source))?;
        Ok(StagedOutput { final_dir: directory.to_path_buf(), staging_dir, _lock: lock, committed: false })
    }

    /// Where the run writes.
    pub fn path(&self) -> &Path {
        &self.staging_dir
    }

    /// Where the folder will be.
    pub fn final_path(&self) -> &Path {
        &self.final_dir
    }

    /// Moves the finished folder into place.
    pub fn commit(mut self) -> Result<()> {
        let old = self.staging_dir.with_file_name(format!(
            ".{}.old-{}",
            self.final_dir.file_name().map(|name| name.to_string_lossy().into_owned()).unwrap_or_default(),
            std::process::id()
        ));
        let replace = self.final_dir.exists();
        if replace {
            fs::rename(&self.final_dir, &old).map_err(|source| Error::io(&self.final_dir, "cannot replace", source))?;
        }
        fs::rename(&self.staging_dir, &self.final_dir)
            .map_err(|source| Error::io(&self.final_dir, "cannot move into place", source))?;
        self.committed = true;
        if replace {
            let _ = fs::remove_dir_all(&old);
        }
        Ok(())
    }
}

impl Drop for StagedOutput {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging_dir);
        }
    }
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

    /// A killed write's temporary file is removed by the next write of the
    /// same file; a live process's is left alone.
    #[test]
    fn a_killed_writes_temporary_is_cleaned_by_the_next_write() {
        let directory = tempfile::tempdir().unwrap();
        let path = directory.path().join("VALIDATION.md");
        let stale = directory.path().join(".VALIDATION.md.partial-4000000");
        // Process 1 is always alive: its write may be under way.
        let live = directory.path().join(".VALIDATION.md.partial-1");
        fs::write(&stale, "half").unwrap();
        fs::write(&live, "writing").unwrap();
        write_atomic(&path, |writer| writer.write_all(b"whole")).unwrap();
        assert!(!stale.exists(), "no process 4000000 (above Linux's pid_max)");
        assert!(live.exists());
        assert_eq!(entries(directory.path()), vec![".VALIDATION.md.partial-1", "VALIDATION.md"]);
    }

    /// Regression (issue "Reliability", items 4 and 6): two runs into one
    /// folder both succeeded and mixed their files, and a killed run left a
    /// half-written folder.
    #[test]
    fn a_staged_folder_is_whole_or_absent_and_held_by_one_run() {
        let parent = tempfile::tempdir().unwrap();
        let out = parent.path().join("run");
        let first = StagedOutput::begin(&out, false).unwrap();
        fs::write(first.path().join("summary.json"), "{}").unwrap();
        assert!(!out.exists(), "absent until committed");
        let second = StagedOutput::begin(&out, true).unwrap_err();
        assert!(matches!(second, Error::OutputBusy { .. }) && second.is_input_error(), "{second}");
        first.commit().unwrap();
        assert_eq!(entries(&out), vec!["summary.json"]);
        // A run that fails leaves the old folder as it was.
        let failing = StagedOutput::begin(&out, true).unwrap();
        fs::write(failing.path().join("figure.svg"), "<svg/>").unwrap();
        drop(failing);
        assert_eq!(entries(&out), vec!["summary.json"]);
        // Without force a finished folder is kept; with it, it is replaced whole.
        assert!(matches!(StagedOutput::begin(&out, false), Err(Error::OutputNotEmpty { .. })));
        let replacing = StagedOutput::begin(&out, true).unwrap();
        fs::write(replacing.path().join("timeseries.csv"), "time_s\n").unwrap();
        replacing.commit().unwrap();
        assert_eq!(entries(&out), vec!["timeseries.csv"]);
        // A killed run's staging folder is cleaned by the next run.
        fs::create_dir(parent.path().join(".run.staging-999999")).unwrap();
        fs::create_dir(parent.path().join(".run.old-999999")).unwrap();
        StagedOutput::begin(&out, true).unwrap().commit().unwrap();
        assert!(!parent.path().join(".run.staging-999999").exists());
        assert!(!parent.path().join(".run.old-999999").exists());
        assert!(
            entries(parent.path()).iter().all(|name| name == "run" || name == ".run.lock"),
            "{:?}",
            entries(parent.path())
        );
        assert!(StagedOutput::begin(Path::new("."), true).is_err());
    }

    /// Regression: an output folder below a file was refused as the file's
    /// "cannot create: File exists", naming neither the folder nor why.
    #[test]
    fn an_output_folder_below_a_file_is_refused_by_name() {
        let parent = tempfile::tempdir().unwrap();
        let file = parent.path().join("notes.txt");
        fs::write(&file, "x").unwrap();
        let out = file.join("run").join("deeper");
        let expected =
            format!("{}: cannot use as output directory: {} is a file, not a folder", out.display(), file.display());
        assert_eq!(StagedOutput::begin(&out, false).unwrap_err().to_string(), expected);
        assert_eq!(prepare_output_dir(&out, true).unwrap_err().to_string(), expected);
    }
}
