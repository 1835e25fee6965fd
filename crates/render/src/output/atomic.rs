//! Atomic file replacement: the target path holds either its previous content or the complete
//! new content, never a half-written file.
//!
//! The new content goes to a temporary file in the target's directory (same file system, so the
//! rename is atomic), named `.{file name}.{random}.tmp`. It is flushed and fsynced, renamed
//! over the target (POSIX `rename(2)` replaces atomically), and then the directory is fsynced
//! so that the rename itself survives a crash. On any error the temporary file is removed and
//! the target is untouched. Only if the process is killed (SIGKILL, power loss) between
//! creation and rename can a stray `.….tmp` file remain; the target is still intact.

use super::OutputError;
use std::fmt::Display;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes `path` atomically: `encode` writes the whole content into the buffered temporary
/// file it is given (which is `Write + Seek`); an `Err` from it becomes
/// [`OutputError::Encode`] and leaves nothing behind.
pub fn write_atomically<E, F>(path: &Path, encode: F) -> Result<(), OutputError>
where
    E: Display,
    F: FnOnce(&mut BufWriter<&mut File>) -> Result<(), E>,
{
    let io_error = |action: &'static str, target: &Path| {
        let target = target.to_path_buf();
        move |source| OutputError::Io {
            path: target,
            action,
            source,
        }
    };
    let file_name = path.file_name().ok_or_else(|| OutputError::Invalid {
        path: path.to_path_buf(),
        reason: "the output path names no file".to_owned(),
    })?;
    // A rename would replace a device, pipe or directory of that name (`--out /dev/null` run
    // as root would replace the system's /dev/null with an image file): refuse anything but a
    // regular file or a new name.
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        return Err(OutputError::Invalid {
            path: path.to_path_buf(),
            reason: "exists and is not a regular file (a directory, device or pipe); refusing to replace it".to_owned(),
        });
    }
    let dir = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(file_name);
    prefix.push(".");

    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        // tempfile's default mode is 0600; an image should get the usual 0666 minus umask.
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut temp = builder
        .tempfile_in(dir)
        .map_err(io_error("create a temporary file in", dir))?;

    let temp_path = temp.path().to_path_buf();
    {
        let mut writer = BufWriter::new(temp.as_file_mut());
        encode(&mut writer).map_err(|reason| OutputError::Encode {
            path: path.to_path_buf(),
            reason: reason.to_string(),
        })?;
        writer.flush().map_err(io_error("write", &temp_path))?;
    }
    temp.as_file()
        .sync_all()
        .map_err(io_error("fsync", &temp_path))?;
    temp.persist(path)
        .map_err(|e| io_error("rename a temporary file onto", path)(e.error))?;
    sync_directory(dir).map_err(io_error("fsync the directory", dir))?;
    Ok(())
}

/// Fsyncs a directory so a rename inside it is durable (a no-op where directories cannot be
/// opened as files).
fn sync_directory(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn success_leaves_only_the_target() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.bin");
        write_atomically(&target, |w| w.write_all(b"first")).unwrap();
        write_atomically(&target, |w| w.write_all(b"second")).unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"second");
        assert_eq!(entries(dir.path()), ["out.bin"]);
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn the_output_gets_0666_minus_umask_not_tempfiles_0600() {
        use std::os::unix::fs::PermissionsExt;
        let status = std::fs::read_to_string("/proc/self/status").unwrap();
        let umask = status
            .lines()
            .find_map(|l| l.strip_prefix("Umask:"))
            .map(|v| u32::from_str_radix(v.trim(), 8).unwrap())
            .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.bin");
        write_atomically(&target, |w| w.write_all(b"x")).unwrap();
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(
            mode & 0o777,
            0o666 & !umask,
            "mode {mode:o}, umask {umask:o}"
        );
    }

    #[test]
    fn encoder_failure_leaves_nothing_and_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.bin");
        let err = write_atomically(&target, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("encoder gave up"))
        })
        .unwrap_err();
        assert!(matches!(err, OutputError::Encode { .. }), "{err}");
        assert!(err.to_string().contains("out.bin") && err.to_string().contains("encoder gave up"));
        assert!(entries(dir.path()).is_empty());

        std::fs::write(&target, b"old").unwrap();
        write_atomically(&target, |_| Err("no")).unwrap_err();
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["out.bin"]);
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("no-such-dir").join("out.bin");
        let err = write_atomically(&target, |w| w.write_all(b"x")).unwrap_err();
        assert!(matches!(err, OutputError::Io { .. }));
        assert!(err.to_string().contains("no-such-dir"), "{err}");
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn a_directory_is_refused_before_anything_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("occupied");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), b"k").unwrap();
        let err = write_atomically(&target, |w| w.write_all(b"x")).unwrap_err();
        assert!(
            matches!(&err, OutputError::Invalid { reason, .. } if reason.contains("not a regular file")),
            "{err}"
        );
        assert_eq!(entries(dir.path()), ["occupied"]);
        assert_eq!(entries(&target), ["keep"]);
    }
}
