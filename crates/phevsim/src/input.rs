//! Reading input files with a size cap, so that `/dev/zero` or a mistaken
//! multi-gigabyte file is refused instead of filling memory.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest vehicle spec or scenario file read, bytes (16 MiB).
pub const MAX_SPEC_BYTES: u64 = 16 << 20;

/// Largest cycle file read, bytes (256 MiB: about 10 M rows of CSV).
pub const MAX_CYCLE_BYTES: u64 = 256 << 20;

/// The bytes of `path`, or an input error if it holds more than
/// `max_bytes` (checked while reading: a device reports no length).
pub fn read_limited(path: &Path, max_bytes: u64) -> Result<Vec<u8>> {
    let file = std::fs::File::open(path).map_err(|source| Error::io(path, "cannot read", source))?;
    let mut bytes = Vec::new();
    file.take(max_bytes + 1).read_to_end(&mut bytes).map_err(|source| Error::io(path, "cannot read", source))?;
    if bytes.len() as u64 > max_bytes {
        return Err(Error::Format {
            path: path.display().to_string(),
            message: format!("is larger than the {} MiB an input of this kind may be", max_bytes >> 20),
        });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue "Reliability", item 19): `vehicle check /dev/zero`
    /// grew to 24 GB.
    #[test]
    fn an_endless_input_is_refused_at_its_cap() {
        let message = read_limited(Path::new("/dev/zero"), 1 << 20).unwrap_err().to_string();
        assert!(message.contains("/dev/zero: is larger than the 1 MiB"), "{message}");
        let folder = tempfile::tempdir().expect("temp dir");
        let small = folder.path().join("small.txt");
        std::fs::write(&small, "abc").expect("write");
        assert_eq!(read_limited(&small, 3).expect("fits"), b"abc");
        assert!(read_limited(&small, 2).is_err());
    }
}
