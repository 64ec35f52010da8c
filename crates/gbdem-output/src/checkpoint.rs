//! Versioned, checksummed binary checkpoints for any serde payload.
//!
//! # File layout (format version 1)
//!
//! All integers are little-endian.
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `b"GBDEMCKP"` |
//! | 4 | container format version, `u32` ([`FORMAT_VERSION`]) |
//! | 2 + n | payload kind: `u16` byte length, then UTF-8 (e.g. `"world"`, `"specimen"`) |
//! | 2 + n | producer version: `u16` byte length, then UTF-8 (e.g. `"gbdem 0.1.0 (abc123)"`) |
//! | 8 | payload length in bytes, `u64` |
//! | 4 | CRC-32 (IEEE) of all preceding header bytes followed by the payload, `u32` |
//! | len | payload: [postcard](https://docs.rs/postcard) encoding of the value |
//!
//! The checksum covers the header too, so any corrupted byte is detected; the kind and version
//! fields are still checked first so that the more specific error wins. postcard stores `f64` as
//! its 8 raw bytes, so a round trip is bitwise exact (NaN payloads and `-0.0` included).
//!
//! The container version only describes this layout. The payload's own layout is the caller's
//! business: gbdem bumps the kind string (`"lab-run"` → `"lab-run-v2"`) when a payload type's
//! serde shape changes (a test in the CLI pins the shapes), so an old file is refused with
//! [`IoError::WrongKind`], which names the producer, instead of decoding into garbage.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::IoError;
use crate::atomic::write_atomic_with;

/// The 8 bytes every gbdem checkpoint starts with.
pub const MAGIC: [u8; 8] = *b"GBDEMCKP";

/// Container format version written by [`save`] and the only one [`load`] reads.
pub const FORMAT_VERSION: u32 = 1;

/// Longest possible header: the two strings are at most `u16::MAX` bytes each.
const MAX_HEADER_LEN: usize = 8 + 4 + 2 + u16::MAX as usize + 2 + u16::MAX as usize + 8 + 4;

/// The header fields of a checkpoint file, as returned by [`read_header`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckpointHeader {
    /// Container format version.
    pub format_version: u32,
    /// Payload kind, e.g. `"world"`.
    pub kind: String,
    /// Version string of the program that wrote the file.
    pub producer_version: String,
    /// Payload length in bytes.
    pub payload_len: u64,
    /// CRC-32 of the header bytes before it and the payload.
    pub checksum: u32,
}

/// Serialises `value` with postcard and writes it atomically to `path` as a checkpoint of the
/// given `kind`, recording `producer_version` (the writing program's version string).
///
/// `kind` and `producer_version` must each be at most 65 535 bytes of UTF-8.
pub fn save<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    kind: &str,
    producer_version: &str,
    value: &T,
) -> Result<(), IoError> {
    let path = path.as_ref();
    let payload = postcard::to_allocvec(value).map_err(|error| IoError::Encode {
        path: path.to_path_buf(),
        error,
    })?;
    let header = encode_header(path, kind, producer_version, &payload)?;
    write_atomic_with(path, |w| {
        w.write_all(&header)?;
        w.write_all(&payload)
    })
}

/// Reads the checkpoint at `path`, checks that it holds a payload of kind `expected_kind`, that
/// it is complete and uncorrupted, and decodes the payload as `T`.
///
/// Errors, in the order they are checked: [`IoError::Read`], [`IoError::NotACheckpoint`],
/// [`IoError::Truncated`] (header), [`IoError::UnsupportedVersion`], [`IoError::Corrupt`]
/// (header strings), [`IoError::WrongKind`], [`IoError::Truncated`] (payload) or
/// [`IoError::Corrupt`] (trailing bytes), [`IoError::ChecksumMismatch`], [`IoError::Decode`].
pub fn load<T: DeserializeOwned>(
    path: impl AsRef<Path>,
    expected_kind: &str,
) -> Result<T, IoError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|error| IoError::Read {
        path: path.to_path_buf(),
        error,
    })?;
    decode(path, &bytes, expected_kind)
}

/// Reads only the header of the checkpoint at `path` (not the payload), e.g. to report which
/// program wrote it. Checks the magic bytes and the format version but not the checksum.
pub fn read_header(path: impl AsRef<Path>) -> Result<CheckpointHeader, IoError> {
    let path = path.as_ref();
    let rerr = |error| IoError::Read {
        path: path.to_path_buf(),
        error,
    };
    let mut bytes = Vec::new();
    File::open(path)
        .map_err(rerr)?
        .take(MAX_HEADER_LEN as u64)
        .read_to_end(&mut bytes)
        .map_err(rerr)?;
    parse_header(path, &bytes).map(|(h, _)| h)
}

fn encode_header(
    path: &Path,
    kind: &str,
    producer_version: &str,
    payload: &[u8],
) -> Result<Vec<u8>, IoError> {
    let len16 = |s: &str, what: &str| {
        u16::try_from(s.len()).map_err(|_| {
            IoError::invalid(
                path,
                format!(
                    "checkpoint {what} is {} bytes long; at most 65535 fit",
                    s.len()
                ),
            )
        })
    };
    let kind_len = len16(kind, "kind")?;
    let producer_len = len16(producer_version, "producer version")?;

    let mut h = Vec::with_capacity(32 + kind.len() + producer_version.len());
    h.extend_from_slice(&MAGIC);
    h.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    h.extend_from_slice(&kind_len.to_le_bytes());
    h.extend_from_slice(kind.as_bytes());
    h.extend_from_slice(&producer_len.to_le_bytes());
    h.extend_from_slice(producer_version.as_bytes());
    h.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    let mut crc = crc32fast::Hasher::new();
    crc.update(&h);
    crc.update(payload);
    h.extend_from_slice(&crc.finalize().to_le_bytes());
    Ok(h)
}

/// Byte cursor over the header that reports a short read as [`IoError::Truncated`].
struct Cursor<'a> {
    path: &'a Path,
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], IoError> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(IoError::Truncated {
                path: self.path.to_path_buf(),
                detail: format!(
                    "the file ends after {} bytes, inside the header's {what}",
                    self.bytes.len()
                ),
            }),
        }
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], IoError> {
        let s = self.take(N, what)?;
        let mut a = [0u8; N];
        a.copy_from_slice(s);
        Ok(a)
    }

    fn string(&mut self, what: &str) -> Result<String, IoError> {
        let len = u16::from_le_bytes(self.array(what)?) as usize;
        let s = self.take(len, what)?;
        String::from_utf8(s.to_vec()).map_err(|_| IoError::Corrupt {
            path: self.path.to_path_buf(),
            detail: format!("the header's {what} is not valid UTF-8"),
        })
    }
}

/// Parses the header; returns it with the offset where the payload starts.
fn parse_header(path: &Path, bytes: &[u8]) -> Result<(CheckpointHeader, usize), IoError> {
    let n = MAGIC.len().min(bytes.len());
    if bytes[..n] != MAGIC[..n] {
        return Err(IoError::NotACheckpoint {
            path: path.to_path_buf(),
        });
    }
    let mut c = Cursor {
        path,
        bytes,
        pos: 0,
    };
    c.take(MAGIC.len(), "magic bytes")?;
    let format_version = u32::from_le_bytes(c.array("format version")?);
    if format_version != FORMAT_VERSION {
        return Err(IoError::UnsupportedVersion {
            path: path.to_path_buf(),
            found: format_version,
            supported: FORMAT_VERSION,
        });
    }
    let kind = c.string("payload kind")?;
    let producer_version = c.string("producer version")?;
    let payload_len = u64::from_le_bytes(c.array("payload length")?);
    let checksum = u32::from_le_bytes(c.array("checksum")?);
    let header = CheckpointHeader {
        format_version,
        kind,
        producer_version,
        payload_len,
        checksum,
    };
    Ok((header, c.pos))
}

fn decode<T: DeserializeOwned>(
    path: &Path,
    bytes: &[u8],
    expected_kind: &str,
) -> Result<T, IoError> {
    let (header, start) = parse_header(path, bytes)?;
    if header.kind != expected_kind {
        return Err(IoError::WrongKind {
            path: path.to_path_buf(),
            expected: expected_kind.to_string(),
            found: header.kind,
            producer: header.producer_version,
        });
    }
    let have = (bytes.len() - start) as u64;
    if have < header.payload_len {
        return Err(IoError::Truncated {
            path: path.to_path_buf(),
            detail: format!(
                "the payload has {have} of the {} bytes the header announces",
                header.payload_len
            ),
        });
    }
    if have > header.payload_len {
        return Err(IoError::Corrupt {
            path: path.to_path_buf(),
            detail: format!(
                "{} unexpected bytes follow the {}-byte payload",
                have - header.payload_len,
                header.payload_len
            ),
        });
    }
    // `start` points just past the checksum field; the checksum covers everything before it.
    let payload = &bytes[start..];
    let mut crc = crc32fast::Hasher::new();
    crc.update(&bytes[..start - 4]);
    crc.update(payload);
    let found = crc.finalize();
    if found != header.checksum {
        return Err(IoError::ChecksumMismatch {
            path: path.to_path_buf(),
            expected: header.checksum,
            found,
        });
    }
    let decode_err = |message: String| IoError::Decode {
        path: path.to_path_buf(),
        kind: header.kind.clone(),
        producer: header.producer_version.clone(),
        message,
    };
    let (value, rest) =
        postcard::take_from_bytes::<T>(payload).map_err(|e| decode_err(e.to_string()))?;
    if !rest.is_empty() {
        return Err(decode_err(format!(
            "{} bytes of the payload were left over after decoding",
            rest.len()
        )));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::TempDir;
    use serde::Deserialize;

    #[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
    enum Phase {
        Settling,
        Loading { rate: f64 },
    }

    #[derive(Debug, Clone, Serialize, Deserialize)]
    struct World {
        step: u64,
        time: f64,
        positions: Vec<[f64; 3]>,
        values: Vec<f64>,
        name: String,
        phase: Phase,
        seed: Option<u64>,
    }

    const NAN_BITS: [u64; 6] = [
        0x7ff8_0000_0000_0000, // quiet NaN
        0xfff8_0000_0000_0000, // negative quiet NaN
        0x7ff8_0000_dead_beef, // quiet NaN with payload
        0x7ff0_0000_0000_0001, // signalling NaN
        0xfff4_0000_0000_1234, // negative signalling NaN with payload
        0x7fff_ffff_ffff_ffff, // all-ones mantissa
    ];

    fn sample() -> World {
        let mut values: Vec<f64> = NAN_BITS.iter().map(|&b| f64::from_bits(b)).collect();
        values.extend([
            -0.0,
            0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE / 4.0, // subnormal
            f64::MAX,
            1.0 / 3.0,
            -1.234_567_890_123_456_7e-300,
        ]);
        World {
            step: 123_456_789_012,
            time: 0.1 + 0.2,
            positions: (0..50)
                .map(|i| [i as f64 * 1e-3, -(i as f64).sqrt(), 1.0 / (i as f64 + 1.0)])
                .collect(),
            values,
            name: "Lac du Bonnet granite, ünïcode".into(),
            phase: Phase::Loading { rate: -0.0 },
            seed: Some(42),
        }
    }

    fn bits(w: &World) -> Vec<u64> {
        let mut b: Vec<u64> = w.values.iter().map(|v| v.to_bits()).collect();
        b.extend(w.positions.iter().flatten().map(|v| v.to_bits()));
        b.push(w.time.to_bits());
        if let Phase::Loading { rate } = w.phase {
            b.push(rate.to_bits());
        }
        b
    }

    fn saved(dir: &TempDir) -> (std::path::PathBuf, Vec<u8>) {
        let p = dir.path().join("w.ckp");
        save(&p, "world", "gbdem 0.1.0 (test)", &sample()).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        (p, bytes)
    }

    #[test]
    fn round_trip_is_bitwise() {
        let dir = TempDir::new();
        let (p, _) = saved(&dir);
        let back: World = load(&p, "world").unwrap();
        let orig = sample();
        assert_eq!(bits(&back), bits(&orig));
        assert_eq!(back.step, orig.step);
        assert_eq!(back.name, orig.name);
        assert_eq!(back.seed, orig.seed);
        assert!(back.values[6].is_sign_negative() && back.values[6] == 0.0);
    }

    #[test]
    fn header_is_readable_alone() {
        let dir = TempDir::new();
        let (p, bytes) = saved(&dir);
        let h = read_header(&p).unwrap();
        assert_eq!(h.format_version, FORMAT_VERSION);
        assert_eq!(h.kind, "world");
        assert_eq!(h.producer_version, "gbdem 0.1.0 (test)");
        let header_len = 8 + 4 + 2 + 5 + 2 + 18 + 8 + 4;
        assert_eq!(h.payload_len as usize, bytes.len() - header_len);
        assert_eq!(&bytes[..8], b"GBDEMCKP");
        assert_eq!(bytes[8..12], 1u32.to_le_bytes());
    }

    #[test]
    fn bad_magic() {
        let dir = TempDir::new();
        let p = dir.path().join("notes.txt");
        std::fs::write(&p, "this is a text file, not a checkpoint").unwrap();
        let e = load::<World>(&p, "world").unwrap_err();
        assert!(matches!(e, IoError::NotACheckpoint { .. }), "{e}");
        assert!(e.to_string().contains("notes.txt"));
        assert!(e.to_string().contains("not a gbdem checkpoint"));
        assert!(matches!(
            read_header(&p).unwrap_err(),
            IoError::NotACheckpoint { .. }
        ));
        std::fs::write(&p, "GB").unwrap(); // a prefix of the magic is a truncated file
        let e = load::<World>(&p, "world").unwrap_err();
        assert!(matches!(e, IoError::Truncated { .. }), "{e}");
    }

    #[test]
    fn unsupported_version() {
        let dir = TempDir::new();
        let (p, mut bytes) = saved(&dir);
        bytes[8..12].copy_from_slice(&7u32.to_le_bytes());
        std::fs::write(&p, &bytes).unwrap();
        let e = load::<World>(&p, "world").unwrap_err();
        match &e {
            IoError::UnsupportedVersion {
                found, supported, ..
            } => {
                assert_eq!((*found, *supported), (7, FORMAT_VERSION));
            }
            other => panic!("unexpected {other}"),
        }
        let msg = e.to_string();
        assert!(
            msg.contains("version 7") && msg.contains("reads version 1"),
            "{msg}"
        );
    }

    #[test]
    fn wrong_kind() {
        let dir = TempDir::new();
        let (p, _) = saved(&dir);
        let e = load::<World>(&p, "specimen").unwrap_err();
        assert!(matches!(e, IoError::WrongKind { .. }), "{e}");
        let msg = e.to_string();
        assert!(
            msg.contains("\"world\"") && msg.contains("\"specimen\"") && msg.contains("written by"),
            "{msg}"
        );
    }

    #[test]
    fn every_truncation_is_reported() {
        let dir = TempDir::new();
        let (p, bytes) = saved(&dir);
        for len in 0..bytes.len() {
            std::fs::write(&p, &bytes[..len]).unwrap();
            let e = load::<World>(&p, "world").unwrap_err();
            assert!(matches!(e, IoError::Truncated { .. }), "length {len}: {e}");
        }
    }

    #[test]
    fn flipped_payload_byte_is_a_checksum_mismatch() {
        let dir = TempDir::new();
        let (p, bytes) = saved(&dir);
        let payload_start = bytes.len() - read_header(&p).unwrap().payload_len as usize;
        for i in payload_start..bytes.len() {
            let mut b = bytes.clone();
            b[i] ^= 0x10;
            std::fs::write(&p, &b).unwrap();
            let e = load::<World>(&p, "world").unwrap_err();
            assert!(
                matches!(e, IoError::ChecksumMismatch { .. }),
                "byte {i}: {e}"
            );
            assert!(e.to_string().contains("corrupt"));
        }
    }

    #[test]
    fn any_flipped_byte_is_an_error() {
        let dir = TempDir::new();
        let (p, bytes) = saved(&dir);
        for i in 0..bytes.len() {
            for mask in [0x01u8, 0x80] {
                let mut b = bytes.clone();
                b[i] ^= mask;
                std::fs::write(&p, &b).unwrap();
                assert!(
                    load::<World>(&p, "world").is_err(),
                    "flip at byte {i} went undetected"
                );
            }
        }
    }

    #[test]
    fn trailing_bytes_are_corrupt() {
        let dir = TempDir::new();
        let (p, mut bytes) = saved(&dir);
        bytes.extend_from_slice(b"junk");
        std::fs::write(&p, &bytes).unwrap();
        let e = load::<World>(&p, "world").unwrap_err();
        assert!(matches!(e, IoError::Corrupt { .. }), "{e}");
    }

    #[test]
    fn payload_of_another_type_is_a_decode_error() {
        #[derive(Serialize)]
        struct Tiny {
            a: u8,
        }
        #[derive(Serialize)]
        struct Longer {
            a: u8,
            b: u8,
        }
        let dir = TempDir::new();
        let p = dir.path().join("t.ckp");
        save(&p, "world", "gbdem 0.0.1", &Tiny { a: 1 }).unwrap();
        let e = load::<World>(&p, "world").unwrap_err();
        assert!(matches!(e, IoError::Decode { .. }), "{e}");
        assert!(e.to_string().contains("gbdem 0.0.1"));
        save(&p, "world", "gbdem 0.0.1", &Longer { a: 1, b: 2 }).unwrap();
        let e = load::<u8>(&p, "world").unwrap_err();
        assert!(e.to_string().contains("left over"), "{e}");
    }

    #[test]
    fn missing_file_and_long_kind() {
        let dir = TempDir::new();
        let p = dir.path().join("absent.ckp");
        let e = load::<World>(&p, "world").unwrap_err();
        assert!(matches!(e, IoError::Read { .. }));
        assert!(e.to_string().contains("absent.ckp"));
        let long = "k".repeat(70_000);
        let e = save(&p, &long, "v", &1u8).unwrap_err();
        assert!(matches!(e, IoError::InvalidInput { .. }), "{e}");
        assert!(!p.exists());
    }
}
