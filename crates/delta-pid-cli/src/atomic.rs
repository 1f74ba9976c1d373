//! Atomic output (issue #14, item 3): a command's files appear complete or not at all.
//!
//! * A folder ([`StagedDir`], `reproduce --out DIR`): every file is written into a staging folder
//!   beside the target (`.DIR.partial-PID-N`, same file system), and only when all are written is
//!   it renamed into place, under an exclusive lock on `.DIR.lock` beside the target so that two
//!   runs into one folder replace it one after the other (the last one wins, whole). A previous
//!   report in the target is moved aside (`.DIR.old-PID-N`) and removed after the swap. On any
//!   failure (or a panic) the staging folder is removed and the target is left as it was: its
//!   previous contents intact, no half results, no new empty folder.
//! * A file ([`StagedFile`], `simulate --csv FILE`): written to `.FILE.partial-PID-N` beside it and
//!   renamed onto it when complete.
//!
//! `montecarlo --out DIR` and `pareto --out DIR` stage their folders the same way.
//!
//! A target folder is only ever replaced when it is empty or holds a previous output of the same
//! command (its signature files: `report.md` and `results.json` for `reproduce`, `montecarlo.csv`
//! for `montecarlo`, `pareto.csv` for `pareto`; and nothing but `.csv`, `.svg`, `.json` and `.md`
//! files); any
//! other folder is refused before any work (bad input, exit 2), so that `--out ~/Documents` can
//! never remove someone's files. The lock file stays (removing it would race with a waiting run).
//!
//! A new command that writes files stages them the same way: `StagedDir::begin` before its work
//! (it refuses a bad target up front), write into [`StagedDir::path`], then
//! [`StagedDir::commit`].

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use crate::error::CliError;

static COUNTER: AtomicU32 = AtomicU32::new(0);

/// `.NAME.TAG-PID-N` beside `target`.
fn sibling(target: &Path, tag: &str) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let file = format!(".{name}.{tag}-{}-{n}", std::process::id());
    target.with_file_name(file)
}

/// The folder `target` is in (`.` for a bare name).
fn parent_of(target: &Path) -> PathBuf {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A folder `flag` names that would be written into.
fn usage(flag: &str, target: &Path, why: &str) -> CliError {
    CliError::Usage(format!("{flag} {}: {why}", target.display()))
}

/// Whether `dir` may be replaced by a new output: empty, or a previous output only (every file
/// of `signature` present).
fn replaceable(flag: &str, dir: &Path, signature: &[&str]) -> Result<(), CliError> {
    let mut names = Vec::new();
    for entry in fs::read_dir(dir).map_err(CliError::io(dir))? {
        let entry = entry.map_err(CliError::io(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_file = entry.file_type().map_err(CliError::io(dir))?.is_file();
        let known = [".csv", ".svg", ".json", ".md"]
            .iter()
            .any(|ext| name.ends_with(ext));
        if !is_file || !known {
            return Err(usage(
                flag,
                dir,
                &format!(
                    "holds `{name}`, which is not part of a delta-pid report; give a new or \
                     empty folder, or one with a previous report (it is replaced as a whole)"
                ),
            ));
        }
        names.push(name);
    }
    let has = |n: &str| names.iter().any(|m| m == n);
    if names.is_empty() || signature.iter().all(|n| has(n)) {
        Ok(())
    } else {
        Err(usage(
            flag,
            dir,
            &format!(
                "holds files but no previous output of this command ({}); give a new or empty \
                 folder (it is replaced as a whole)",
                signature.join(" and ")
            ),
        ))
    }
}

/// A folder written as a whole (see the module docs).
#[derive(Debug)]
pub(crate) struct StagedDir {
    flag: &'static str,
    signature: &'static [&'static str],
    target: PathBuf,
    staging: PathBuf,
    done: bool,
}

impl StagedDir {
    /// Checks `target` (named by the user's `flag`) and creates the staging folder beside it,
    /// before any work: a target that is a file or a folder of other files is bad input; a
    /// parent folder that cannot be created or written is an I/O error.
    /// `signature`: the files that mark a previous output of the command (see the module docs).
    pub(crate) fn begin(
        flag: &'static str,
        target: &Path,
        signature: &'static [&'static str],
    ) -> Result<Self, CliError> {
        if target.file_name().is_none() {
            return Err(usage(
                flag,
                target,
                "names no folder of its own (give e.g. results)",
            ));
        }
        match fs::metadata(target) {
            Ok(m) if m.is_dir() => replaceable(flag, target, signature)?,
            Ok(_) => return Err(usage(flag, target, "is not a folder")),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(CliError::io(target)(e)),
        }
        let parent = parent_of(target);
        fs::create_dir_all(&parent).map_err(CliError::io(&parent))?;
        let staging = sibling(target, "partial");
        fs::create_dir(&staging).map_err(CliError::io(&staging))?;
        Ok(Self {
            flag,
            signature,
            target: target.to_path_buf(),
            staging,
            done: false,
        })
    }

    /// Where to write the files.
    pub(crate) fn path(&self) -> &Path {
        &self.staging
    }

    /// `err` about a staged file, about the file as the user will know it (`DIR/report.md`, not
    /// the staging folder's name).
    pub(crate) fn in_target(&self, err: CliError) -> CliError {
        let moved = |path: PathBuf| match path.strip_prefix(&self.staging) {
            Ok(rel) => self.target.join(rel),
            Err(_) => path,
        };
        match err {
            CliError::Io { path, source } => CliError::Io {
                path: moved(path),
                source,
            },
            CliError::Figure { path, reason } => CliError::Figure {
                path: moved(path),
                reason,
            },
            other => other,
        }
    }

    /// Moves the finished folder into place (see the module docs).
    pub(crate) fn commit(mut self) -> Result<(), CliError> {
        let lock_path = sibling_lock(&self.target);
        let lock = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(CliError::io(&lock_path))?;
        lock_exclusive(&lock).map_err(CliError::io(&lock_path))?;
        let mut old = None;
        match fs::metadata(&self.target) {
            Ok(m) if m.is_dir() => {
                // Another run may have put a report there meanwhile: still only a report.
                replaceable(self.flag, &self.target, self.signature)?;
                let aside = sibling(&self.target, "old");
                fs::rename(&self.target, &aside).map_err(CliError::io(&self.target))?;
                old = Some(aside);
            }
            Ok(_) => return Err(usage(self.flag, &self.target, "is not a folder")),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(CliError::io(&self.target)(e)),
        }
        if let Err(e) = fs::rename(&self.staging, &self.target) {
            // Put the previous report back.
            if let Some(aside) = &old {
                let _ = fs::rename(aside, &self.target);
            }
            return Err(CliError::io(&self.target)(e));
        }
        self.done = true;
        if let Some(aside) = old {
            let _ = fs::remove_dir_all(aside);
        }
        drop(lock);
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = fs::remove_dir_all(&self.staging);
        }
    }
}

/// Blocks until this process holds the exclusive lock on `file` (released when it is closed):
/// std's [`File::lock`] (flock on Unix, `LockFileEx` on Windows), so the swap is serialised on
/// every platform.
fn lock_exclusive(file: &File) -> io::Result<()> {
    file.lock()
}

fn sibling_lock(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    target.with_file_name(format!(".{name}.lock"))
}

/// A file written whole: into a temporary file beside it, renamed onto it when complete.
#[derive(Debug)]
pub(crate) struct StagedFile {
    target: PathBuf,
    staging: PathBuf,
    file: Option<File>,
}

impl StagedFile {
    /// Creates the temporary file beside `target` (named by the user's `flag`), before any
    /// work: a folder at `target` or a missing parent folder is bad input.
    pub(crate) fn begin(flag: &str, target: &Path) -> Result<Self, CliError> {
        if target.file_name().is_none() {
            return Err(usage(flag, target, "names no file"));
        }
        if fs::metadata(target).is_ok_and(|m| m.is_dir()) {
            return Err(usage(flag, target, "is a folder, not a file"));
        }
        let parent = parent_of(target);
        if !fs::metadata(&parent).is_ok_and(|m| m.is_dir()) {
            return Err(usage(flag, target, "its folder does not exist"));
        }
        let staging = sibling(target, "partial");
        let file = File::create_new(&staging).map_err(CliError::io(&staging))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            file: Some(file),
        })
    }

    /// Writes the contents with `write` (buffered), then renames the file into place.
    pub(crate) fn commit(
        mut self,
        write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<(), CliError> {
        let Some(file) = self.file.take() else {
            return Ok(());
        };
        let mut w = io::BufWriter::new(file);
        write(&mut w)
            .and_then(|()| w.flush())
            .map_err(CliError::io(&self.target))?;
        drop(w);
        fs::rename(&self.staging, &self.target).map_err(CliError::io(&self.target))?;
        Ok(())
    }
}

impl Drop for StagedFile {
    fn drop(&mut self) {
        // Not committed (or the rename failed): no half file.
        if fs::metadata(&self.staging).is_ok() {
            let _ = fs::remove_file(&self.staging);
        }
    }
}
