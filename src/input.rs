//! The one way input files (gear, campaign and cases files) are read: a regular file, no larger
//! than the limit of its kind, read once.
//!
//! A named pipe would block the reader until something writes to it, and a device such as
//! `/dev/zero` or a file that keeps growing would fill the memory; both are refused with a
//! message naming the file, before anything is written.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// What an input file is, for its size limit and its messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A gear file (TOML).
    Gear,
    /// A campaign file (TOML).
    Campaign,
    /// A `cases_file` (CSV or Parquet).
    CasesFile,
    /// A fit file (TOML).
    Fit,
    /// A measured drop test of a fit (CSV).
    DropTest,
}

impl InputKind {
    /// The largest file of this kind that is read, bytes: 4 MiB for a gear or campaign file (the
    /// shipped ones are a few kB), 256 MiB for a cases file (whose cells are bounded too, by
    /// `campaign`'s cases-file reader).
    pub const fn max_bytes(self) -> u64 {
        match self {
            InputKind::Gear | InputKind::Campaign | InputKind::Fit => 4 << 20,
            InputKind::CasesFile | InputKind::DropTest => 256 << 20,
        }
    }

    /// What a file larger than the limit is, and what to do instead.
    fn too_large(self) -> String {
        let limit = self.max_bytes() >> 20;
        match self {
            InputKind::Gear => format!("is larger than the {limit} MiB that a gear file may be"),
            InputKind::Campaign => format!("is larger than the {limit} MiB that a campaign file may be"),
            InputKind::Fit => format!("is larger than the {limit} MiB that a fit file may be"),
            InputKind::DropTest => format!(
                "is larger than the {limit} MiB that a drop test may be: resample it to fewer rows (the fit's \
                 landings are resampled onto its times)"
            ),
            InputKind::CasesFile => format!(
                "is larger than the {limit} MiB that a cases file may be: split it into several campaigns, or \
                 sample the inputs with [inputs]"
            ),
        }
    }
}

/// The bytes of the input file at `path`: an error (kind `InvalidInput`) if it is not a regular
/// file (a directory, a named pipe, a device) or is larger than `kind`'s limit, else the usual
/// I/O errors (a missing file, no permission).
pub fn read(path: &Path, kind: InputKind) -> io::Result<Vec<u8>> {
    regular(&std::fs::metadata(path)?)?;
    let mut file = File::open(path)?;
    // Checked again on the open file, in case the path was replaced in between.
    let meta = file.metadata()?;
    regular(&meta)?;
    let limit = kind.max_bytes();
    let too_large = || io::Error::new(io::ErrorKind::InvalidInput, kind.too_large());
    if meta.len() > limit {
        return Err(too_large());
    }
    // Bounded as well while reading: a file may grow after it was measured.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.by_ref().take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large());
    }
    Ok(bytes)
}

/// `bytes` as UTF-8 text, or an error (kind `InvalidData`) saying where it is not.
pub fn text(bytes: Vec<u8>) -> io::Result<String> {
    String::from_utf8(bytes).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!("is not UTF-8 text (byte {} is not valid): save it as UTF-8", e.utf8_error().valid_up_to()),
        )
    })
}

/// An error unless `meta` is a regular file's, naming what it is instead.
fn regular(meta: &std::fs::Metadata) -> io::Result<()> {
    let t = meta.file_type();
    if t.is_file() {
        return Ok(());
    }
    let what = if t.is_dir() { "a directory" } else { special(&t) };
    Err(io::Error::new(io::ErrorKind::InvalidInput, format!("is {what}, not a regular file")))
}

#[cfg(unix)]
fn special(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_fifo() {
        "a named pipe (FIFO)"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

#[cfg(not(unix))]
fn special(_: &std::fs::FileType) -> &'static str {
    "a special file"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_within_the_limit_are_read() {
        let dir = std::env::temp_dir().join(format!("touchdown-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = read(&dir, InputKind::Gear).unwrap_err();
        assert!(e.to_string().starts_with("is a directory, not a regular file"), "{e}");
        #[cfg(unix)]
        {
            let e = read(Path::new("/dev/zero"), InputKind::CasesFile).unwrap_err();
            assert_eq!(e.to_string(), "is a character device, not a regular file");
        }
        let big = dir.join("big.toml");
        let f = File::create(&big).unwrap();
        f.set_len(InputKind::Gear.max_bytes() + 1).unwrap();
        let e = read(&big, InputKind::Gear).unwrap_err();
        assert!(e.to_string().contains("larger than the 4 MiB that a gear file may be"), "{e}");
        f.set_len(InputKind::Gear.max_bytes()).unwrap();
        assert_eq!(read(&big, InputKind::Gear).unwrap().len() as u64, InputKind::Gear.max_bytes());
        let e = text(vec![b'a', 0xff]).unwrap_err();
        assert!(e.to_string().contains("byte 1 is not valid"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
