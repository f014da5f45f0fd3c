//! SHA-256 digests of the files a run writes: checkpoint parts, result files and the
//! manifest's own, so that a flipped bit anywhere is found before the file is used.

use std::io::Read;
use std::path::Path;

use sha2::{Digest, Sha256};

use super::OutputError;

/// The SHA-256 of `bytes`, in lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// The SHA-256 (lowercase hex) and length of the file `path`, read in blocks.
pub fn file_sha256(path: &Path) -> Result<(String, u64), OutputError> {
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let mut file = std::fs::File::open(path).map_err(io)?;
    let (mut hasher, mut buf, mut len) = (Sha256::new(), vec![0u8; 1 << 20], 0u64);
    loop {
        let n = file.read(&mut buf).map_err(io)?;
        if n == 0 {
            return Ok((hex(&hasher.finalize()), len));
        }
        hasher.update(&buf[..n]);
        len += n as u64;
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
