//! File-system helpers for dumps: atomic whole-file writes (a crash or a full
//! disk never leaves a half-written `s.##` in place of a good one) and synced
//! appends for the history file (manual §2.2).
//!
//! In an MPI run (docs/mpi.md) only rank 0 writes: on the other ranks these
//! helpers do nothing and succeed.
//!
//! Temporary files are created with create-new semantics (`O_CREAT|O_EXCL`),
//! which never follow a symbolic link: whatever is planted under a temporary
//! name, sphc writes only the file it has just created in the data folder.

use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

/// A file operation that failed, naming the file.
#[derive(Debug, Error)]
pub enum IoError {
    #[error("{}: cannot create temporary file {} (is the folder writable?): {source}", path.display(), tmp.display())]
    Create {
        path: PathBuf,
        tmp: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {op} failed (disk full?): {source}", path.display())]
    Write {
        path: PathBuf,
        op: &'static str,
        source: std::io::Error,
    },
    #[error("{}: cannot rename {} into place: {source}", path.display(), tmp.display())]
    Rename {
        path: PathBuf,
        tmp: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: cannot open for appending: {source}", path.display())]
    Open {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: {source}", path.display())]
    Content {
        path: PathBuf,
        source: Box<dyn std::error::Error + Send + Sync>,
    },
}

/// The temporary name `path.tmp.<pid>`, in the same folder so the rename
/// stays on one file system.
pub fn temp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(format!(".tmp.{}", std::process::id()));
    path.with_file_name(name)
}

/// Write `path` atomically: `f` writes into `path.tmp.<pid>`, which is then
/// flushed, fsynced and renamed over `path`. On any error (from `f` or the
/// file system) the temporary file is removed and `path` is left untouched.
pub fn write_atomic<E>(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), IoError>
where
    E: Into<Box<dyn std::error::Error + Send + Sync>>,
{
    write_replace(path, true, f)
}

/// As [`write_atomic`]; with `sync = false` the fsyncs are skipped. The
/// rename still makes the replacement atomic for readers and safe against
/// the process being killed (the kernel holds the data); only an operating
/// system crash or power loss could then lose the new contents. Used for
/// small, frequently rewritten files (status.txt).
pub fn write_replace<E>(
    path: &Path,
    sync: bool,
    f: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), IoError>
where
    E: Into<Box<dyn std::error::Error + Send + Sync>>,
{
    // in an MPI run rank 0 alone writes (every rank holds the same state)
    if !crate::parallel::is_root() {
        return Ok(());
    }
    let tmp = temp_path(path);
    let file = create_new(&tmp).map_err(|source| IoError::Create {
        path: path.to_path_buf(),
        tmp: tmp.clone(),
        source,
    })?;
    let result = fill_and_sync(path, file, sync, f);
    let result = result.and_then(|()| {
        fs::rename(&tmp, path).map_err(|source| IoError::Rename {
            path: path.to_path_buf(),
            tmp: tmp.clone(),
            source,
        })
    });
    if result.is_err() {
        // The temp file is garbage now; failing to remove it changes nothing.
        let _ = fs::remove_file(&tmp);
        return result;
    }
    if sync {
        sync_parent(path);
    }
    Ok(())
}

/// Create `tmp` as a new file, never opening what is already there. A name
/// already taken (a leftover of a killed run with the same process id, or a
/// planted symbolic link) is unlinked first: `remove_file` removes a link,
/// not its target. If the name is taken again before the create, the create
/// fails: nothing outside the folder is ever opened.
fn create_new(tmp: &Path) -> std::io::Result<File> {
    let open = || OpenOptions::new().write(true).create_new(true).open(tmp);
    match open() {
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            fs::remove_file(tmp)?;
            open()
        }
        r => r,
    }
}

fn fill_and_sync<E>(
    path: &Path,
    file: File,
    sync: bool,
    f: impl FnOnce(&mut BufWriter<File>) -> Result<(), E>,
) -> Result<(), IoError>
where
    E: Into<Box<dyn std::error::Error + Send + Sync>>,
{
    let mut w = BufWriter::new(file);
    f(&mut w).map_err(|e| IoError::Content {
        path: path.to_path_buf(),
        source: e.into(),
    })?;
    let write_err = |op| {
        let path = path.to_path_buf();
        move |source| IoError::Write { path, op, source }
    };
    let file = w
        .into_inner()
        .map_err(|e| write_err("write")(e.into_error()))?;
    if sync {
        file.sync_all().map_err(write_err("fsync"))?;
    }
    Ok(())
}

/// Make the rename itself durable where the platform allows it; a failure
/// here cannot be acted on (the data is already in place), so it is ignored.
fn sync_parent(path: &Path) {
    #[cfg(unix)]
    if let Some(dir) = path.parent() {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        if let Ok(d) = File::open(dir) {
            let _ = d.sync_all();
        }
    }
}

/// Append one line (a newline is added unless present) to `path`, creating
/// it if needed, then flush and fsync, so each history row survives a crash.
pub fn append_line_synced(path: &Path, line: &str) -> Result<(), IoError> {
    debug_assert!(
        !line.trim_end_matches('\n').contains('\n'),
        "append_line_synced takes one line"
    );
    if !crate::parallel::is_root() {
        return Ok(());
    }
    let mut file = OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(|source| IoError::Open {
            path: path.to_path_buf(),
            source,
        })?;
    let werr = |op| {
        let path = path.to_path_buf();
        move |source| IoError::Write { path, op, source }
    };
    let mut buf = String::with_capacity(line.len() + 1);
    buf.push_str(line);
    if !buf.ends_with('\n') {
        buf.push('\n');
    }
    file.write_all(buf.as_bytes()).map_err(werr("write"))?;
    file.flush().map_err(werr("flush"))?;
    file.sync_data().map_err(werr("fsync"))
}

/// Whether a file can be created in `dir` (created new, never through a
/// planted link, and removed at once).
pub fn write_probe(dir: &Path) -> std::io::Result<()> {
    if !crate::parallel::is_root() {
        return Ok(());
    }
    let probe = dir.join(format!(".sphc-write-test.{}", std::process::id()));
    let _ = std::fs::remove_file(&probe);
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)?;
    std::fs::remove_file(&probe)
}
