//! Reading an input file (a scenario, a data table, a shard's records) safely: only a regular
//! file, opened without blocking (a FIFO or a device given as a file is refused at once instead
//! of hanging), and never more than a stated number of bytes (a link to `/dev/zero`, or the
//! wrong file, cannot exhaust memory).

use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

/// Why an input file could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// Opening or reading failed, or the bytes are not UTF-8 (the message is the I/O error's).
    #[error(transparent)]
    Io(#[from] std::io::Error),
    /// The file holds more than the limit (the wrong file, or one grown out of bounds).
    #[error("the file holds more than {limit_bytes} bytes, the most marsnet reads here")]
    TooLarge {
        /// The limit, bytes.
        limit_bytes: u64,
    },
    /// The path names a FIFO, a device, a socket or a folder.
    #[error("it is not a regular file (a {kind}); give a file")]
    NotRegular {
        /// What it is instead.
        kind: &'static str,
    },
}

/// What a non-regular file is, in words.
fn kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "folder"
    } else if t.is_fifo() {
        "FIFO"
    } else if t.is_char_device() || t.is_block_device() {
        "device"
    } else if t.is_socket() {
        "socket"
    } else {
        "special file"
    }
}

/// The bytes of the regular file at `path` (links followed), at most `limit` of them.
///
/// # Errors
/// [`ReadError::NotRegular`] for anything but a regular file (checked on the opened file, so
/// nothing can be swapped in between), [`ReadError::TooLarge`] past `limit`, else the I/O error.
pub fn read_bytes(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let nonblocking = rustix::fs::OFlags::NONBLOCK.bits();
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(i32::try_from(nonblocking).unwrap_or(0))
        .open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular {
            kind: kind(meta.file_type()),
        });
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge { limit_bytes: limit });
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit_bytes: limit });
    }
    Ok(bytes)
}

/// The UTF-8 text of the regular file at `path`, at most `limit` bytes ([`read_bytes`]).
///
/// # Errors
/// As [`read_bytes`], and an I/O error of kind `InvalidData` for bytes that are not UTF-8.
pub fn read_text_capped(path: &Path, limit: u64) -> Result<String, ReadError> {
    String::from_utf8(read_bytes(path, limit)?).map_err(|_| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fifo_a_folder_and_a_device_are_refused_without_blocking() {
        let dir = tempfile::tempdir().expect("tempdir");
        let fifo = dir.path().join("f");
        rustix::fs::mkfifoat(
            rustix::fs::CWD,
            &fifo,
            rustix::fs::Mode::RUSR | rustix::fs::Mode::WUSR,
        )
        .expect("mkfifo");
        for (path, what) in [
            (fifo.as_path(), "FIFO"),
            (dir.path(), "folder"),
            (Path::new("/dev/zero"), "device"),
        ] {
            let e = read_bytes(path, 100).expect_err("not a regular file");
            assert!(
                matches!(e, ReadError::NotRegular { kind } if kind == what),
                "{}: {e}",
                path.display()
            );
        }
        let file = dir.path().join("a.toml");
        std::fs::write(&file, b"abcdef").expect("write");
        assert_eq!(read_bytes(&file, 6).expect("read"), b"abcdef");
        assert!(matches!(
            read_bytes(&file, 5),
            Err(ReadError::TooLarge { limit_bytes: 5 })
        ));
        std::fs::write(&file, [0xff, 0xfe]).expect("write");
        assert!(matches!(read_text_capped(&file, 6), Err(ReadError::Io(_))));
    }
}
