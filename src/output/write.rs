//! Where output goes: standard output or files, written so that a failure never leaves a
//! partial result.
//!
//! - [`Format`] is the one choice a command makes: a table for people, JSON or CSV for programs.
//! - [`to_stdout`] writes through a buffered lock of standard output and turns every write error
//!   into [`Error::Stdout`]; a closed pipe is recognised by [`Error::is_broken_pipe`], which the
//!   binary treats as a normal end (as `head` users expect).
//! - [`OutputSet`] stages every file of a command in a temporary file beside its target and
//!   renames them only when all of them are complete: all or nothing. A single file is an
//!   [`OutputSet`] of one ([`write_atomic`]).
//! - [`remove_unfinished_and_exit`] removes every file and folder of the sets still in
//!   progress: the binary calls it when interrupted (Ctrl-C), so that even then nothing partial
//!   is left.

use std::ffi::OsString;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::Serialize;

use crate::error::{Error, Result};

/// How a command writes its result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// A table for people (the default).
    #[default]
    Table,
    /// One JSON value.
    Json,
    /// CSV with a header line.
    Csv,
}

/// A typed result that can be written in each [`Format`].
pub trait Report {
    /// A table for people.
    fn write_table(&self, w: &mut dyn Write) -> io::Result<()>;
    /// One JSON value, followed by a newline.
    fn write_json(&self, w: &mut dyn Write) -> io::Result<()>;
    /// CSV: a header, then one row per record.
    fn write_csv(&self, w: &mut dyn Write) -> io::Result<()>;

    /// Write in `format`.
    fn write(&self, format: Format, w: &mut dyn Write) -> io::Result<()> {
        match format {
            Format::Table => self.write_table(w),
            Format::Json => self.write_json(w),
            Format::Csv => self.write_csv(w),
        }
    }
}

/// Write `value` as indented JSON followed by a newline.
pub fn json_pretty(w: &mut dyn Write, value: &impl Serialize) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *w, value)?;
    writeln!(w)
}

/// Write `value` as compact JSON (one line) followed by a newline: for large results.
pub fn json_compact(w: &mut dyn Write, value: &impl Serialize) -> io::Result<()> {
    serde_json::to_writer(&mut *w, value)?;
    writeln!(w)
}

/// A CSV writer over `w`; its errors convert to [`io::Error`] with `?`.
pub fn csv_writer(w: &mut dyn Write) -> csv::Writer<&mut dyn Write> {
    csv::Writer::from_writer(w)
}

/// Write to standard output through one buffered lock, then flush. Every failure (a full disk,
/// a closed pipe) is [`Error::Stdout`].
pub fn to_stdout(f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
    let stdout = io::stdout();
    let mut w = io::BufWriter::new(stdout.lock());
    f(&mut w)
        .and_then(|()| w.flush())
        .map_err(|source| Error::Stdout { source })
}

/// Write one file atomically: a temporary file beside `path`, renamed when complete.
pub fn write_atomic(path: &Path, f: impl FnOnce(&mut dyn Write) -> io::Result<()>) -> Result<()> {
    let set = OutputSet::new();
    set.write(path, "the output", f)?;
    set.commit().map(|_| ())
}

/// A path that exists only while an [`OutputSet`] is in progress.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Unfinished {
    /// A temporary file, or a target renamed during a commit that has not finished.
    File(PathBuf),
    /// A folder the set created (removed only if empty).
    Dir(PathBuf),
    /// A staging folder and everything in it.
    Tree(PathBuf),
}

/// Every path of the sets in progress, for [`remove_unfinished_and_exit`].
static UNFINISHED: Mutex<Vec<Unfinished>> = Mutex::new(Vec::new());

fn track(u: Unfinished) {
    lock(&UNFINISHED).push(u);
}

fn untrack(u: &Unfinished) {
    let mut list = lock(&UNFINISHED);
    if let Some(i) = list.iter().rposition(|x| x == u) {
        list.remove(i);
    }
}

/// Remove every temporary file, staging folder, new folder and half-committed target of the
/// [`OutputSet`]s in progress, then end the program with `code`. For an interrupted program (a
/// signal handler). The registry stays locked until the end, so no set creates a file after
/// the removal (files are created under the same lock).
pub fn remove_unfinished_and_exit(code: i32) -> ! {
    let list = lock(&UNFINISHED);
    for u in list.iter().rev() {
        let _ = match u {
            Unfinished::File(p) => std::fs::remove_file(p),
            Unfinished::Dir(p) => std::fs::remove_dir(p),
            Unfinished::Tree(p) => std::fs::remove_dir_all(p),
        };
    }
    std::process::exit(code)
}

/// One staged file: complete in its temporary file, waiting for the rename.
#[derive(Debug)]
struct Staged {
    temp: tempfile::TempPath,
    target: PathBuf,
    what: String,
}

/// The files of one command, all or nothing.
///
/// Each [`write`](OutputSet::write) goes to a temporary file in the target's folder (so the
/// final rename stays on one file system and is atomic); [`commit`](OutputSet::commit) renames
/// them all. Dropping the set without committing, after an error anywhere, removes every
/// temporary file and every folder the set created, so a failed run leaves nothing behind.
/// If a rename fails during the commit, the files renamed before it are removed again (a file
/// they replaced is not restored: the old result is gone either way, no new one is partial).
/// `write` takes `&self`, so the files may be produced in parallel.
#[derive(Debug, Default)]
pub struct OutputSet {
    staged: Mutex<Vec<Staged>>,
    created_dirs: Mutex<Vec<PathBuf>>,
    trees: Mutex<Vec<Unfinished>>,
}

impl OutputSet {
    /// An empty set.
    pub fn new() -> OutputSet {
        OutputSet::default()
    }

    /// Create `dir` (and its missing parents) for the set's files; on failure or without a
    /// commit, the folders it created are removed again (if empty).
    pub fn create_dir(&self, dir: &Path) -> Result<()> {
        let mut missing = Vec::new();
        let mut d = Some(dir);
        while let Some(p) = d.filter(|p| !p.as_os_str().is_empty() && !p.exists()) {
            missing.push(p.to_path_buf());
            d = p.parent();
        }
        let mut registry = lock(&UNFINISHED);
        std::fs::create_dir_all(dir).map_err(|source| Error::WriteFile {
            path: dir.to_path_buf(),
            source,
        })?;
        // Outermost first, so that removal (in reverse) goes deepest first.
        for d in missing.iter().rev() {
            registry.push(Unfinished::Dir(d.clone()));
        }
        drop(registry);
        lock(&self.created_dirs).extend(missing);
        Ok(())
    }

    /// A fresh staging folder inside `parent` (which must exist), for a producer that writes its
    /// files itself: removed with everything in it when dropped, or when the program is
    /// interrupted.
    pub fn staging_dir(&self, parent: &Path) -> Result<tempfile::TempDir> {
        let mut registry = lock(&UNFINISHED);
        let dir = tempfile::Builder::new()
            .prefix(".staging-")
            .tempdir_in(parent)
            .map_err(|source| Error::WriteFile {
                path: parent.to_path_buf(),
                source,
            })?;
        let tree = Unfinished::Tree(dir.path().to_path_buf());
        registry.push(tree.clone());
        drop(registry);
        lock(&self.trees).push(tree);
        Ok(dir)
    }

    /// Stage `path`: `f` writes its contents to a temporary file beside it. `what` names the
    /// output in errors (e.g. `--plot`). Naming one file twice in a set is an error.
    pub fn write(
        &self,
        path: &Path,
        what: &str,
        f: impl FnOnce(&mut dyn Write) -> io::Result<()>,
    ) -> Result<()> {
        let err = |source: io::Error| Error::WriteFile {
            path: path.to_path_buf(),
            source,
        };
        if let Some(s) = lock(&self.staged)
            .iter()
            .find(|s| same_file(&s.target, path))
        {
            return Err(Error::DuplicateOutput {
                path: path.to_path_buf(),
                first: s.what.clone(),
                second: what.to_string(),
            });
        }
        let name = path
            .file_name()
            .ok_or_else(|| err(io::Error::other("not a file name")))?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let mut prefix = OsString::from(".");
        prefix.push(name);
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            // Ordinary permissions (subject to the umask), not the temporary file's 0600.
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        // Created and registered under the registry's lock: an interruption sees every file.
        let (file, temp) = {
            let mut registry = lock(&UNFINISHED);
            let file = builder.tempfile_in(dir).map_err(err)?;
            let temp = Unfinished::File(file.path().to_path_buf());
            registry.push(temp.clone());
            (file, temp)
        };
        let written = (|| {
            let mut w = io::BufWriter::new(file);
            f(&mut w).and_then(|()| w.flush())?;
            let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
            file.as_file().sync_all()?;
            Ok(file)
        })();
        match written {
            Ok(file) => {
                lock(&self.staged).push(Staged {
                    temp: file.into_temp_path(),
                    target: path.to_path_buf(),
                    what: what.to_string(),
                });
                Ok(())
            }
            Err(e) => {
                // The temporary file is gone with the writer.
                untrack(&temp);
                Err(err(e))
            }
        }
    }

    /// Stage `path` with `contents`.
    pub fn write_str(&self, path: &Path, what: &str, contents: &str) -> Result<()> {
        self.write(path, what, |w| w.write_all(contents.as_bytes()))
    }

    /// How many files are staged.
    pub fn len(&self) -> usize {
        lock(&self.staged).len()
    }

    /// Whether no file is staged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Rename every staged file to its target, in the order staged. The targets, in that order.
    pub fn commit(self) -> Result<Vec<PathBuf>> {
        let staged = std::mem::take(&mut *lock(&self.staged));
        let mut done: Vec<PathBuf> = Vec::with_capacity(staged.len());
        let mut rest = staged.into_iter();
        while let Some(s) = rest.next() {
            let temp = Unfinished::File(s.temp.to_path_buf());
            // Until the last rename, a renamed target counts as unfinished: an interruption
            // removes it with the rest.
            track(Unfinished::File(s.target.clone()));
            if let Err(e) = s.temp.persist(&s.target) {
                untrack(&Unfinished::File(s.target.clone()));
                for path in &done {
                    let _ = std::fs::remove_file(path);
                    untrack(&Unfinished::File(path.clone()));
                }
                // The failed temporary file and `rest` are removed when dropped; so are the
                // folders this set created, by `Drop`.
                drop(e.path);
                untrack(&temp);
                for r in rest {
                    untrack(&Unfinished::File(r.temp.to_path_buf()));
                }
                return Err(Error::WriteFile {
                    path: s.target,
                    source: e.error,
                });
            }
            untrack(&temp);
            done.push(s.target);
        }
        for path in &done {
            untrack(&Unfinished::File(path.clone()));
        }
        for d in std::mem::take(&mut *lock(&self.created_dirs)) {
            untrack(&Unfinished::Dir(d));
        }
        Ok(done)
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        // Temporary files first (each `TempPath` removes its file), then the folders, deepest
        // first; a folder that is not empty stays.
        for s in std::mem::take(&mut *lock(&self.staged)) {
            untrack(&Unfinished::File(s.temp.to_path_buf()));
        }
        for t in std::mem::take(&mut *lock(&self.trees)) {
            if let Unfinished::Tree(p) = &t {
                let _ = std::fs::remove_dir_all(p);
            }
            untrack(&t);
        }
        for dir in std::mem::take(&mut *lock(&self.created_dirs)).iter() {
            let _ = std::fs::remove_dir(dir);
            untrack(&Unfinished::Dir(dir.clone()));
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Whether two paths name the same file (after resolving the folder, which must exist).
fn same_file(a: &Path, b: &Path) -> bool {
    let resolve = |p: &Path| -> Option<PathBuf> {
        let dir = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(dir.canonicalize().ok()?.join(p.file_name()?))
    };
    a == b || matches!((resolve(a), resolve(b)), (Some(x), Some(y)) if x == y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sg-write-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn commit_renames_every_file() {
        let d = temp("commit");
        let set = OutputSet::new();
        set.write_str(&d.join("a.txt"), "a", "alpha").unwrap();
        set.write_str(&d.join("b.txt"), "b", "beta").unwrap();
        // Nothing visible before the commit but the temporary files.
        assert!(entries(&d).iter().all(|n| n.starts_with('.')));
        set.commit().unwrap();
        assert_eq!(entries(&d), ["a.txt", "b.txt"]);
        assert_eq!(std::fs::read_to_string(d.join("b.txt")).unwrap(), "beta");
    }

    #[test]
    fn a_failure_leaves_no_file_and_no_folder() {
        let d = temp("fail");
        let set = OutputSet::new();
        set.create_dir(&d.join("new/sub")).unwrap();
        set.write_str(&d.join("new/sub/a.txt"), "a", "alpha")
            .unwrap();
        let e = set
            .write(&d.join("new/sub/b.txt"), "b", |w| {
                w.write_all(b"half")?;
                Err(io::Error::other("interrupted"))
            })
            .unwrap_err();
        assert!(e.to_string().contains("b.txt"), "{e}");
        drop(set);
        assert!(entries(&d).is_empty(), "{:?}", entries(&d));
    }

    #[test]
    fn a_missing_folder_fails_before_anything_is_renamed() {
        let d = temp("missing");
        let set = OutputSet::new();
        set.write_str(&d.join("ok.svg"), "--plot", "x").unwrap();
        let e = set
            .write_str(&d.join("no/such/dir/x.svg"), "--surface", "y")
            .unwrap_err();
        assert!(e.to_string().contains("no/such/dir/x.svg"), "{e}");
        drop(set);
        assert!(entries(&d).is_empty());
    }

    #[test]
    fn the_same_file_twice_is_refused() {
        let d = temp("twice");
        let set = OutputSet::new();
        set.write_str(&d.join("a.svg"), "--plot", "x").unwrap();
        let e = set
            .write_str(&d.join(".").join("a.svg"), "--surface", "y")
            .unwrap_err()
            .to_string();
        assert!(e.contains("--plot") && e.contains("--surface"), "{e}");
    }

    #[test]
    fn broken_pipe_is_recognised() {
        let e = Error::Stdout {
            source: io::Error::from(io::ErrorKind::BrokenPipe),
        };
        assert!(e.is_broken_pipe());
        let e = Error::Stdout {
            source: io::Error::from(io::ErrorKind::StorageFull),
        };
        assert!(!e.is_broken_pipe());
        // Through a CSV writer: the pipe's error comes wrapped in another I/O error.
        struct Closed;
        impl Write for Closed {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::from(io::ErrorKind::BrokenPipe))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let mut closed = Closed;
        let mut c = csv_writer(&mut closed);
        let wrapped: io::Error = c
            .write_record(["a"])
            .and_then(|()| c.flush().map_err(Into::into))
            .unwrap_err()
            .into();
        assert!(Error::Stdout { source: wrapped }.is_broken_pipe());
    }
}
