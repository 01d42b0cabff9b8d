//! An output file that is never left half written. The text goes to a temporary file beside
//! the output, in the same directory, and is renamed into place when it is complete. The output
//! path then holds its previous content or the whole new one, never a mix or a cut-off row.
//!
//! The temporary file is created first, before any work, so that a path that cannot be written
//! (a missing directory, a directory, an empty name) fails at once. A long run streams its rows
//! into it as they are computed ([`OutputFile::append`], flushed at least once a second). A run
//! killed outright leaves them in `.NAME.XXXXXX.partial` beside the output; a run that ends in
//! any other way rewrites the file with its final text and renames it into place
//! ([`OutputFile::commit`]). A writer dropped without a commit (the work failed before it had
//! anything to write) removes its temporary file.

use std::fs::File;
use std::io::{self, Seek, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant, SystemTime};

/// The temporary files that hold nothing worth keeping yet (no row streamed into them): a
/// process that must stop at once removes them ([`remove_empty_temporaries`]).
static EMPTY_TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Forgets `temp` as an empty temporary file (it holds rows now, or it is gone).
fn forget_empty(temp: &Path) {
    if let Ok(mut list) = EMPTY_TEMPORARIES.lock() {
        list.retain(|p| p != temp);
    }
}

/// Removes every temporary file that holds nothing yet, for a process about to exit without
/// its destructors (a second Ctrl-C); those with streamed rows stay, as `.NAME.XXXXXX.partial`.
pub fn remove_empty_temporaries() {
    if let Ok(mut list) = EMPTY_TEMPORARIES.lock() {
        for p in list.drain(..) {
            let _ = std::fs::remove_file(p);
        }
    }
}

/// Streamed text reaches the disk at least this often.
const FLUSH_EVERY: Duration = Duration::from_secs(1);

/// Why an output could not be written, with the path and what the system said.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {message}")]
pub struct OutputError {
    /// The output path as given.
    pub path: String,
    /// What went wrong, and what is on disk now.
    pub message: String,
}

/// What [`OutputFile::commit`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Committed {
    /// Another writer changed the output while this one was being written: its file was
    /// replaced by this one.
    pub replaced_another: bool,
}

/// An output being written (module docs).
#[derive(Debug)]
pub struct OutputFile {
    path: String,
    target: PathBuf,
    temp: PathBuf,
    file: io::BufWriter<File>,
    last_flush: Instant,
    /// The output's modification time when this writer started (`None`: it did not exist).
    before: Option<SystemTime>,
    /// The first write error while streaming: later appends are skipped, the final rewrite tries
    /// again.
    broken: Option<io::Error>,
    /// Renamed into place, or removed: nothing left to clean up.
    done: bool,
    /// Rows were streamed into the temporary file: it is worth keeping if the process dies.
    streamed: bool,
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
        forget_empty(&self.temp);
    }
}

impl OutputFile {
    /// Checks that `path` can be written and opens the temporary file beside it.
    pub fn create(path: &str) -> Result<Self, OutputError> {
        let fail = |message: String| OutputError { path: path.to_string(), message };
        if path.is_empty() {
            return Err(fail("the output path is empty".into()));
        }
        let target = PathBuf::from(path);
        if target.is_dir() || path.ends_with('/') {
            return Err(fail("it is a directory: give a file name".into()));
        }
        let name = target.file_name().and_then(|n| n.to_str()).ok_or_else(|| fail("no file name".into()))?;
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(fail(format!("the directory {} does not exist", dir.display())));
        }
        let prefix = format!(".{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".partial");
        // The output keeps its permissions; a new one gets a file's usual (tempfile's own are
        // the owner's only).
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&target).map(|m| m.permissions().mode()).unwrap_or(0o644);
            builder.permissions(std::fs::Permissions::from_mode(mode));
        }
        let (file, temp) = builder
            .tempfile_in(&dir)
            .and_then(|t| t.keep().map_err(|e| e.error))
            .map_err(|e| fail(format!("cannot create a file in {}: {e}", dir.display())))?;
        let before = std::fs::metadata(&target).and_then(|m| m.modified()).ok();
        if let Ok(mut list) = EMPTY_TEMPORARIES.lock() {
            list.push(temp.clone());
        }
        Ok(Self {
            path: path.to_string(),
            target,
            temp,
            file: io::BufWriter::new(file),
            last_flush: Instant::now(),
            before,
            broken: None,
            done: false,
            streamed: false,
        })
    }

    /// The output path as given.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Where the text is until it is complete.
    pub fn temporary(&self) -> &Path {
        &self.temp
    }

    /// Appends streamed text (rows as a run computes them), flushed to the disk at least once a
    /// second. A write that fails is remembered, and the stream stops; the run goes on, and
    /// [`commit`](Self::commit) tries the whole text again.
    pub fn append(&mut self, text: &str) {
        if self.broken.is_some() {
            return;
        }
        if !self.streamed {
            self.streamed = true;
            forget_empty(&self.temp);
        }
        let mut write = || -> io::Result<()> {
            self.file.write_all(text.as_bytes())?;
            if self.last_flush.elapsed() >= FLUSH_EVERY {
                self.file.flush()?;
                self.last_flush = Instant::now();
            }
            Ok(())
        };
        if let Err(e) = write() {
            self.broken = Some(e);
        }
    }

    /// Replaces everything streamed so far by `text` (a tolerance search's next attempt starts
    /// again; the final text of a run).
    pub fn rewrite(&mut self, text: &str) -> io::Result<()> {
        self.rewrite_bytes(text.as_bytes())
    }

    /// [`rewrite`](Self::rewrite) with bytes.
    fn rewrite_bytes(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.file.flush()?;
        let file = self.file.get_mut();
        file.set_len(0)?;
        file.rewind()?;
        self.broken = None;
        self.file.write_all(bytes)?;
        self.file.flush()?;
        self.last_flush = Instant::now();
        Ok(())
    }

    /// Writes `text` as the whole output and renames it into place. On failure the output's
    /// previous content is untouched, the temporary file is removed, and the error says so.
    pub fn commit(self, text: &str) -> Result<Committed, OutputError> {
        self.commit_bytes(text.as_bytes())
    }

    /// [`commit`](Self::commit) with bytes (a checkpoint).
    pub fn commit_bytes(mut self, bytes: &[u8]) -> Result<Committed, OutputError> {
        let written = self.rewrite_bytes(bytes).and_then(|()| self.file.get_ref().sync_all());
        if let Err(e) = written {
            return Err(self.abandon(e));
        }
        self.rename_into_place()
    }

    /// Renames the complete temporary file onto the output.
    fn rename_into_place(mut self) -> Result<Committed, OutputError> {
        let changed = std::fs::metadata(&self.target).and_then(|m| m.modified()).ok();
        let replaced_another = changed.is_some() && changed != self.before;
        if let Err(e) = std::fs::rename(&self.temp, &self.target) {
            return Err(self.abandon(e));
        }
        self.done = true;
        Ok(Committed { replaced_another })
    }

    /// Appends `tail` to what was streamed and renames the whole into place: the final text of
    /// a run whose every row is already in the file. A stream that broke is not resumed: the
    /// caller writes the whole text with [`commit`](Self::commit) instead.
    pub fn commit_appending(mut self, tail: &str) -> Result<Committed, OutputError> {
        if let Some(e) = self.broken.take() {
            return Err(self.abandon(e));
        }
        let written = self
            .file
            .write_all(tail.as_bytes())
            .and_then(|()| self.file.flush())
            .and_then(|()| self.file.get_ref().sync_all());
        if let Err(e) = written {
            return Err(self.abandon(e));
        }
        self.rename_into_place()
    }

    /// Whether everything appended so far reached the file (no write failed since the last
    /// rewrite).
    pub fn is_intact(&self) -> bool {
        self.broken.is_none()
    }

    /// Removes the temporary file: nothing of this writer stays on disk (as when it is
    /// dropped without a commit).
    pub fn discard(self) {}

    /// The error of a failed final write, the temporary file removed (by the drop).
    fn abandon(self, e: io::Error) -> OutputError {
        let previous =
            if self.before.is_some() { "its previous content is untouched" } else { "nothing was written" };
        OutputError { path: self.path.clone(), message: format!("{e}; {previous}") }
    }
}

/// Writes `text` to `path` whole, or not at all (a temporary file renamed into place).
pub fn write_atomically(path: &str, text: &str) -> Result<(), OutputError> {
    OutputFile::create(path)?.commit(text).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("gmsm-output-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_path_that_cannot_be_written_fails_before_anything_is_written() {
        let d = dir("bad");
        for (path, says) in [
            ("".to_string(), "empty"),
            (d.display().to_string(), "directory"),
            (d.join("no_dir/x.csv").display().to_string(), "does not exist"),
        ] {
            let e = OutputFile::create(&path).unwrap_err();
            assert!(e.to_string().contains(says), "{path}: {e}");
        }
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing left behind");
    }

    #[test]
    fn the_output_is_the_old_text_until_the_new_one_is_complete() {
        let d = dir("atomic");
        let path = d.join("out.csv").display().to_string();
        std::fs::write(&path, "old\n").unwrap();
        let mut out = OutputFile::create(&path).unwrap();
        out.append("a,b\n1,2\n");
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old\n");
        let temp = out.temporary().to_path_buf();
        let done = out.commit("a,b\n1,2\n3,4\n").unwrap();
        assert!(!done.replaced_another);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n1,2\n3,4\n");
        assert!(!temp.exists());
    }

    #[test]
    fn a_second_writer_of_one_path_replaces_the_first_whole_and_says_so() {
        let d = dir("two");
        let path = d.join("out.csv").display().to_string();
        let (first, second) = (OutputFile::create(&path).unwrap(), OutputFile::create(&path).unwrap());
        assert!(!first.commit("first\n").unwrap().replaced_another);
        assert!(second.commit("second\n").unwrap().replaced_another);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "second\n");
    }
}
