//! The checkpoint file of a run (issue 19): the state a run needs to go on
//! from a step, in a versioned, checksummed binary file written
//! atomically.
//!
//! Layout, little-endian:
//!
//! | bytes | what |
//! |---|---|
//! | 8 | magic `HFDEMCKP` |
//! | 4 | format version ([`VERSION`]) |
//! | 8 | payload length n |
//! | n | payload: the scene (JSON) and the sections of the loop's parts, in the order they were written |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! A file whose magic, version, length or checksum does not match is
//! refused with the reason ([`read`]); the payload is then read through a
//! [`Reader`], which refuses reads past its end. What goes into the
//! payload, and in which order, is the run's business (`run::resume`).

use std::path::{Path, PathBuf};

use crate::Error;

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"HFDEMCKP";
/// The format version this build writes and reads. Version 2 added the
/// energies' count of damaged points in contact; a version-1 file is
/// refused with its version.
pub const VERSION: u32 = 2;
/// Bytes before the payload: magic, version, length.
const HEADER: usize = 8 + 4 + 8;

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Builds a checkpoint's payload.
#[derive(Debug, Default)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// An empty payload.
    pub fn new() -> Self {
        Writer::default()
    }

    /// Appends a `u64`.
    pub fn u64(&mut self, x: u64) {
        self.buf.extend_from_slice(&x.to_le_bytes());
    }

    /// Appends an `f64`, bit for bit.
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }

    /// Appends a `bool`.
    pub fn bool(&mut self, x: bool) {
        self.buf.push(u8::from(x));
    }

    /// Appends an `Option<f64>`.
    pub fn opt_f64(&mut self, x: Option<f64>) {
        self.bool(x.is_some());
        self.f64(x.unwrap_or(0.0));
    }

    /// Appends a length-prefixed byte string.
    pub fn bytes(&mut self, x: &[u8]) {
        self.u64(x.len() as u64);
        self.buf.extend_from_slice(x);
    }

    /// Appends a length-prefixed sequence of `f64`.
    pub fn f64s(&mut self, xs: impl ExactSizeIterator<Item = f64>) {
        self.u64(xs.len() as u64);
        self.buf.reserve(8 * xs.len());
        for x in xs {
            self.f64(x);
        }
    }

    /// The payload so far (bytes).
    pub fn len(&self) -> usize {
        self.buf.len()
    }

    /// True if nothing was written.
    pub fn is_empty(&self) -> bool {
        self.buf.is_empty()
    }

    /// The whole file: header, payload, checksum.
    pub fn into_file(self) -> Vec<u8> {
        let mut out = Vec::with_capacity(HEADER + self.buf.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(self.buf.len() as u64).to_le_bytes());
        out.extend_from_slice(&self.buf);
        let sum = fnv1a(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }
}

/// Reads a checkpoint's payload in the order it was written.
#[derive(Debug)]
pub struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    fn corrupt(&self, what: &str) -> Error {
        Error::Checkpoint {
            path: self.path.to_path_buf(),
            reason: format!(
                "payload ends inside {what} (byte {} of {})",
                self.pos,
                self.buf.len()
            ),
        }
    }

    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], Error> {
        let end = self.pos.checked_add(n).filter(|e| *e <= self.buf.len());
        match end {
            Some(end) => {
                let s = &self.buf[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(self.corrupt(what)),
        }
    }

    /// A `u64`.
    pub fn u64(&mut self, what: &str) -> Result<u64, Error> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }

    /// An `f64`.
    pub fn f64(&mut self, what: &str) -> Result<f64, Error> {
        self.u64(what).map(f64::from_bits)
    }

    /// A `bool`.
    pub fn bool(&mut self, what: &str) -> Result<bool, Error> {
        match self.take(1, what)? {
            [0] => Ok(false),
            [1] => Ok(true),
            _ => Err(self.mismatch(what, "a flag that is neither 0 nor 1")),
        }
    }

    /// An `Option<f64>`.
    pub fn opt_f64(&mut self, what: &str) -> Result<Option<f64>, Error> {
        let some = self.bool(what)?;
        let x = self.f64(what)?;
        Ok(some.then_some(x))
    }

    /// A length-prefixed byte string.
    pub fn bytes(&mut self, what: &str) -> Result<&'a [u8], Error> {
        let n = self.u64(what)?;
        let n = usize::try_from(n).map_err(|_| self.corrupt(what))?;
        self.take(n, what)
    }

    /// A `usize` written as `u64`.
    pub fn usize(&mut self, what: &str) -> Result<usize, Error> {
        let n = self.u64(what)?;
        usize::try_from(n).map_err(|_| self.mismatch(what, "a count beyond this machine's usize"))
    }

    /// A length-prefixed sequence of `f64` of exactly `n` values, each
    /// handed to `put` with its index.
    pub fn f64s(&mut self, what: &str, n: usize, mut put: impl FnMut(usize, f64)) -> Result<(), Error> {
        let len = self.u64(what)?;
        if len != n as u64 {
            return Err(self.mismatch(what, &format!("{len} values where the scene's model has {n}")));
        }
        let bytes = self.take(8 * n, what)?;
        for (i, c) in bytes.chunks_exact(8).enumerate() {
            let mut a = [0u8; 8];
            a.copy_from_slice(c);
            put(i, f64::from_bits(u64::from_le_bytes(a)));
        }
        Ok(())
    }

    /// An error naming this checkpoint: `what` holds `found`.
    pub fn mismatch(&self, what: &str, found: &str) -> Error {
        Error::Checkpoint {
            path: self.path.to_path_buf(),
            reason: format!("{what}: {found}"),
        }
    }

    /// Fails unless the whole payload was read.
    pub fn end(&self) -> Result<(), Error> {
        if self.pos == self.buf.len() {
            Ok(())
        } else {
            Err(self.mismatch(
                "payload",
                &format!("{} bytes left after the last section", self.buf.len() - self.pos),
            ))
        }
    }
}

/// A checkpoint file read whole and checked (magic, version, length,
/// checksum).
#[derive(Debug)]
pub struct File {
    /// Where it was read from.
    pub path: PathBuf,
    bytes: Vec<u8>,
}

impl File {
    /// A reader of its payload.
    pub fn reader(&self) -> Reader<'_> {
        Reader {
            buf: &self.bytes[HEADER..self.bytes.len() - 8],
            pos: 0,
            path: &self.path,
        }
    }

    /// Size of the whole file (bytes).
    pub fn len(&self) -> usize {
        self.bytes.len()
    }

    /// True for an empty file (never: [`read`] refuses it).
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }
}

/// Reads and checks a checkpoint file; a truncated, corrupt or foreign
/// file is refused with the reason.
pub fn read(path: &Path) -> Result<File, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    check(&bytes).map_err(|reason| Error::Checkpoint {
        path: path.to_path_buf(),
        reason,
    })?;
    Ok(File {
        path: path.to_path_buf(),
        bytes,
    })
}

/// The reason `bytes` is not a whole checkpoint of this version, if not.
fn check(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < HEADER + 8 {
        return Err(format!(
            "{} bytes: truncated (a checkpoint has at least {})",
            bytes.len(),
            HEADER + 8
        ));
    }
    if &bytes[..8] != MAGIC {
        return Err("not an hfdem checkpoint (wrong magic bytes)".into());
    }
    let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
    if version != VERSION {
        return Err(format!(
            "format version {version}; this hfdem reads version {VERSION}"
        ));
    }
    let mut n = [0u8; 8];
    n.copy_from_slice(&bytes[12..20]);
    let n = u64::from_le_bytes(n);
    let expected = (HEADER as u64).saturating_add(n).saturating_add(8);
    if bytes.len() as u64 != expected {
        return Err(format!(
            "{} bytes where its header announces {expected}: truncated or extended",
            bytes.len()
        ));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    let mut s = [0u8; 8];
    s.copy_from_slice(sum);
    if fnv1a(body) != u64::from_le_bytes(s) {
        return Err("checksum does not match its contents: the file is corrupt".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Vec<u8> {
        let mut w = Writer::new();
        w.bytes(b"scene");
        w.u64(7);
        w.opt_f64(Some(1.5));
        w.f64s([1.0, -0.0, f64::MIN_POSITIVE].into_iter());
        w.into_file()
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let dir = std::env::temp_dir().join(format!("hfdem-ckpt-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.ckpt");
        std::fs::write(&path, sample()).unwrap();
        let f = read(&path).unwrap();
        let mut r = f.reader();
        assert_eq!(r.bytes("scene").unwrap(), b"scene");
        assert_eq!(r.u64("n").unwrap(), 7);
        assert_eq!(r.opt_f64("o").unwrap(), Some(1.5));
        let mut got = Vec::new();
        r.f64s("xs", 3, |_, x| got.push(x.to_bits())).unwrap();
        assert_eq!(got, [1.0f64, -0.0, f64::MIN_POSITIVE].map(f64::to_bits));
        r.end().unwrap();
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn truncation_and_corruption_are_refused() {
        let good = sample();
        assert!(check(&good).is_ok());
        for cut in [0, 5, HEADER, good.len() - 1] {
            let e = check(&good[..cut]).unwrap_err();
            assert!(e.contains("truncated"), "cut at {cut}: {e}");
        }
        let mut bad = good.clone();
        bad[HEADER + 3] ^= 1;
        assert!(check(&bad).unwrap_err().contains("checksum"));
        let mut other = good.clone();
        other[8] = 99;
        assert!(check(&other).unwrap_err().contains("version 99"));
        let mut foreign = good;
        foreign[0] = b'X';
        assert!(check(&foreign).unwrap_err().contains("magic"));
    }

    #[test]
    fn reads_past_the_end_are_refused() {
        let mut w = Writer::new();
        w.u64(3);
        let file = File {
            path: PathBuf::from("x"),
            bytes: w.into_file(),
        };
        let mut r = file.reader();
        assert!(r.f64s("xs", 3, |_, _| {}).is_err());
        let mut r = file.reader();
        r.u64("n").unwrap();
        assert!(r.u64("more").is_err());
    }
}
