//! Reading the input files a user names (material files, study specs, tessellations) with a
//! size limit, so that pointing a flag at the wrong file (a disk image, a video) is a clear
//! error instead of an out-of-memory crash.

use std::io::Read;
use std::path::Path;

/// Largest text input read (material files, sweep and calibration specs): 64 MiB, far above
/// any real one (the preset is 7 kB).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;

/// Largest data input read (Neper `.tess`/`.tesr` files and raw voxel data): 4 GiB, a
/// 1024³ voxel map of 4-byte grain ids.
pub const MAX_DATA_BYTES: u64 = 4 << 30;

/// Read the whole file at `path` if it holds at most `max_bytes` bytes. A larger file is an
/// [`std::io::ErrorKind::InvalidData`] error that gives both sizes.
pub fn read_limited(path: &Path, max_bytes: u64) -> std::io::Result<Vec<u8>> {
    let too_big = |len: u64| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "the file has {len} bytes, more than the {max_bytes} read for this input (is it the right file?)"
            ),
        )
    };
    let file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    if len > max_bytes {
        return Err(too_big(len));
    }
    let mut bytes = Vec::with_capacity(len as usize);
    // `take` also bounds a file that grows while it is read (or a pipe without a length)
    file.take(max_bytes + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// Read a UTF-8 text input of at most [`MAX_TEXT_BYTES`].
pub fn read_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_limited(path, MAX_TEXT_BYTES)?).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text ({e})"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_above_the_limit_are_refused_with_both_sizes() {
        let dir = std::env::temp_dir().join(format!("gbdem-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("f.txt");
        std::fs::write(&p, "0123456789").unwrap();
        assert_eq!(read_limited(&p, 10).unwrap(), b"0123456789");
        let e = read_limited(&p, 9).unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::InvalidData);
        assert!(e.to_string().contains("10 bytes, more than the 9"), "{e}");
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(read_text(&p).unwrap_err().to_string().contains("not UTF-8"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
