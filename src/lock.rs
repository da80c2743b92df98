//! The data-folder lock (docs/running.md, "The folder lock"): one run at a
//! time writes into a data folder.
//!
//! A run (`sphc i`, `b`, `d`, `s`, `r`, and the library's `run_problem`)
//! creates `sphc.lock` in its data folder with create-new semantics
//! (`O_CREAT|O_EXCL`: of two runs starting at once exactly one succeeds,
//! and a planted symbolic link is never followed) before it writes anything,
//! and removes it when it ends, on an error too (the lock is dropped on every
//! return and on a panic). The file holds the owner's process id, host,
//! start time and command line.
//!
//! A run killed outright (SIGKILL, Ctrl-C, a crash of the machine) leaves
//! the file behind. The next run in that folder refuses to start and says
//! whether the owner still runs: on the same host a process id that no
//! longer exists is reported as a stale lock, to be removed by hand
//! (`rm DIR/sphc.lock`). sphc never removes a lock it did not create: a
//! process id may be reused, and a folder on a shared file system may be in
//! use from another host.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The lock file's name in the data folder.
pub const LOCK_NAME: &str = "sphc.lock";

/// A data folder that could not be locked, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("data folder {}: {msg}", dir.display())]
pub struct LockError {
    pub dir: PathBuf,
    pub msg: String,
}

/// The lock held by this run; removed on drop.
#[derive(Debug)]
pub struct DirLock {
    path: PathBuf,
    /// What we wrote: the file is removed only if it still holds it.
    contents: String,
}

impl DirLock {
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // a lock someone replaced by hand is theirs now
        if fs::read_to_string(&self.path).is_ok_and(|t| t == self.contents) {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// This machine's name (Linux: the kernel's hostname; else $HOSTNAME).
pub fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .find_map(|p| fs::read_to_string(p).ok())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// Whether process `pid` exists on this host: Some(true/false) where the
/// system says (Linux: /proc), None where it cannot be told.
pub fn process_alive(pid: u32) -> Option<bool> {
    let proc_root = Path::new("/proc");
    if !proc_root.join("self").exists() {
        return None;
    }
    Some(proc_root.join(pid.to_string()).exists())
}

fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

fn unquote(s: &str) -> String {
    let s = s.trim();
    let inner = s
        .strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(s);
    inner.replace("\\\"", "\"").replace("\\\\", "\\")
}

/// The `key = value` fields of a lock file.
fn field(text: &str, key: &str) -> Option<String> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once('=')?;
        (k.trim() == key).then(|| unquote(v))
    })
}

/// A unique id for each lock this process takes (tests run many at once).
fn next_id() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static NEXT: AtomicU64 = AtomicU64::new(0);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Lock `dir` for one run (see the module comment).
pub fn acquire(dir: &Path) -> Result<DirLock, LockError> {
    if !crate::parallel::is_root() {
        // rank 0 holds the lock of an MPI run; the others hold nothing
        return Ok(DirLock {
            path: PathBuf::new(),
            contents: String::new(),
        });
    }
    let path = dir.join(LOCK_NAME);
    let fail = |msg: String| LockError {
        dir: dir.to_path_buf(),
        msg,
    };
    let command: Vec<String> = std::env::args().collect();
    let contents = format!(
        "# sphc: a run is using this data folder; removed when it ends (docs/running.md)\npid = {}\nhost = {}\nstarted = {}\ncommand = {}\nid = {}\n",
        std::process::id(),
        quote(&host_name()),
        quote(&crate::output::clock_string(std::time::SystemTime::now())),
        quote(&command.join(" ")),
        next_id()
    );
    match OpenOptions::new().write(true).create_new(true).open(&path) {
        Ok(mut f) => {
            let lock = DirLock { path, contents };
            if let Err(e) = f.write_all(lock.contents.as_bytes()) {
                return Err(fail(format!(
                    "cannot write the lock file {}: {e}",
                    lock.path.display()
                )));
            }
            Ok(lock)
        }
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(fail(held(&path))),
        Err(e) => Err(fail(format!("cannot write here: {e}"))),
    }
}

/// The message for a lock file that is already there.
fn held(path: &Path) -> String {
    let text = match fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            return format!(
                "{} exists but cannot be read ({e}): another run may be using this folder; if none is, remove it",
                path.display()
            )
        }
    };
    let pid = field(&text, "pid").and_then(|p| p.parse::<u32>().ok());
    let host = field(&text, "host").unwrap_or_else(|| "?".into());
    let started = field(&text, "started").unwrap_or_else(|| "?".into());
    let command = field(&text, "command").unwrap_or_default();
    let Some(pid) = pid else {
        return format!(
            "{} exists but is not a lock sphc wrote (no pid): another run may be using this folder; if none is, remove it",
            path.display()
        );
    };
    let owner = format!("pid {pid} on host {host}, started {started}: `{command}`");
    if host == host_name() {
        match process_alive(pid) {
            Some(false) => format!(
                "locked by a run that is no longer running ({owner}): it crashed or was killed; remove {} and run again",
                path.display()
            ),
            Some(true) => format!(
                "in use by another run ({owner}): wait for it to end, or use another data folder (if that process is not sphc, remove {})",
                path.display()
            ),
            None => format!(
                "locked by another run ({owner}); if it is no longer running, remove {}",
                path.display()
            ),
        }
    } else {
        format!(
            "locked by a run on another host ({owner}); if it is no longer running, remove {}",
            path.display()
        )
    }
}
