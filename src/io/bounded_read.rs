//! Reading input files with a size bound: a config or data path that names /dev/zero, a
//! FIFO or a runaway file must be refused, not read until memory runs out or wait forever
//! for a writer. Only regular files are read, and never more than a limit per kind of file.

use std::io::Read;
use std::path::Path;

/// Largest config file read, bytes. Scene files are a few kB; 16 MiB leaves room for
/// generated ones.
pub const CONFIG_LIMIT_BYTES: u64 = 16 << 20;

/// Largest data file (spectrum or yield-matrix CSV) read, bytes. The bundled tables are a
/// few kB; 256 MiB is far above any tabulated spectrum.
pub const DATA_LIMIT_BYTES: u64 = 256 << 20;

/// `bytes` in the unit a person reads (the limits are whole MiB).
fn size_text(bytes: u64) -> String {
    if bytes >= 1 << 20 && bytes.is_multiple_of(1 << 20) {
        format!("{} MiB", bytes >> 20)
    } else {
        format!("{bytes} bytes")
    }
}

/// What kind of non-regular file `t` is, for the refusal.
fn kind_of(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a regular file"
    }
}

/// Read all of the regular file `path`, refusing it if it holds more than `limit_bytes`.
/// `what` names the file's role in messages ("config", "data file"); every message starts
/// with the path. Files of other types (FIFOs, devices, directories) are refused before they
/// are opened, so that a FIFO without a writer cannot block.
pub fn read_bounded(path: &Path, what: &str, limit_bytes: u64) -> Result<Vec<u8>, String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("{shown}: cannot read {what}: {e}"))?;
    if !meta.is_file() {
        return Err(format!(
            "{shown}: cannot read {what}: it is {}, and fluoray reads only regular files",
            kind_of(meta.file_type())
        ));
    }
    let limit = size_text(limit_bytes);
    if meta.len() > limit_bytes {
        return Err(format!(
            "{shown}: {what} is {} bytes, over the limit of {limit}",
            meta.len()
        ));
    }
    let file =
        std::fs::File::open(path).map_err(|e| format!("{shown}: cannot read {what}: {e}"))?;
    // one byte past the limit tells a file that grew since it was measured
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit_bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{shown}: cannot read {what}: {e}"))?;
    if bytes.len() as u64 > limit_bytes {
        return Err(format!(
            "{shown}: {what} grew past the limit of {limit} while being read"
        ));
    }
    Ok(bytes)
}

/// [`read_bounded`] as UTF-8 text.
pub fn read_text_bounded(path: &Path, what: &str, limit_bytes: u64) -> Result<String, String> {
    String::from_utf8(read_bounded(path, what, limit_bytes)?).map_err(|e| {
        format!(
            "{}: {what} is not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        )
    })
}

/// A config file's text, at most [`CONFIG_LIMIT_BYTES`].
pub fn read_config_text(path: &Path) -> Result<String, String> {
    read_text_bounded(path, "config", CONFIG_LIMIT_BYTES)
}

/// A data file's text (spectrum, yield matrix), at most [`DATA_LIMIT_BYTES`]. The readers of
/// data files call this instead of `std::fs::read_to_string`.
pub fn read_data_text(path: &Path) -> Result<String, String> {
    read_text_bounded(path, "data file", DATA_LIMIT_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_up_to_the_limit_and_refuses_past_it() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.toml");
        std::fs::write(&p, b"0123456789").unwrap();
        assert_eq!(read_bounded(&p, "config", 10).unwrap(), b"0123456789");
        let e = read_bounded(&p, "config", 9).unwrap_err();
        assert!(
            e.contains("a.toml") && e.contains("10 bytes") && e.contains("limit of 9 bytes"),
            "{e}"
        );
    }

    #[test]
    fn refuses_devices_directories_and_bad_text() {
        let d = tempfile::tempdir().unwrap();
        let e = read_bounded(d.path(), "config", 100).unwrap_err();
        assert!(e.contains("a directory"), "{e}");
        if Path::new("/dev/zero").exists() {
            let e = read_config_text(Path::new("/dev/zero")).unwrap_err();
            assert!(
                e.contains("/dev/zero") && e.contains("character device"),
                "{e}"
            );
        }
        let p = d.path().join("b.csv");
        std::fs::write(&p, b"450, 1\n\xff").unwrap();
        let e = read_data_text(&p).unwrap_err();
        assert!(e.contains("b.csv") && e.contains("offset 7"), "{e}");
        let e = read_data_text(&d.path().join("missing.csv")).unwrap_err();
        assert!(
            e.contains("missing.csv") && e.contains("cannot read data file"),
            "{e}"
        );
    }

    #[test]
    fn limits_print_in_mib() {
        assert_eq!(size_text(CONFIG_LIMIT_BYTES), "16 MiB");
        assert_eq!(size_text(DATA_LIMIT_BYTES), "256 MiB");
    }
}
