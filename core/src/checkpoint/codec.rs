//! The byte layer of a checkpoint: little-endian scalars, length-prefixed strings and
//! arrays, and a reader that checks every length against the bytes left before it
//! allocates, so a damaged or hostile file is an error, never a huge allocation or a panic.

use super::CheckpointError;
use crate::real::{Real, Vector};

/// Appends values to a byte buffer.
#[derive(Default)]
pub struct Encoder {
    /// The bytes written so far.
    pub buf: Vec<u8>,
}

impl Encoder {
    /// One byte.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// A 32-bit unsigned integer.
    pub fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A 64-bit unsigned integer.
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A length or count.
    pub fn count(&mut self, n: usize) {
        self.u64(n as u64);
    }

    /// A bool as one byte.
    pub fn bool(&mut self, v: bool) {
        self.u8(u8::from(v));
    }

    /// An f64, bit for bit.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }

    /// An optional f64: a presence byte, then the value.
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        if let Some(x) = v {
            self.f64(x);
        }
    }

    /// A UTF-8 string with its length.
    pub fn str(&mut self, s: &str) {
        self.count(s.len());
        self.buf.extend_from_slice(s.as_bytes());
    }

    /// f64 values with their count.
    pub fn f64s(&mut self, v: &[f64]) {
        self.count(v.len());
        for &x in v {
            self.f64(x);
        }
    }

    /// A value of the simulation's precision in its own width (4 bytes for f32), bit for bit.
    pub fn real<T: Real>(&mut self, v: T) {
        if T::NAME == "f32" {
            self.u32(v.to_f32().to_bits());
        } else {
            self.f64(v.to_f64());
        }
    }

    /// Values of the simulation's precision with their count.
    pub fn reals<T: Real>(&mut self, v: &[T]) {
        self.count(v.len());
        for &x in v {
            self.real(x);
        }
    }

    /// D-vectors of the simulation's precision with their count.
    pub fn vectors<T: Real, const D: usize>(&mut self, v: &[Vector<T, D>]) {
        self.count(v.len());
        for x in v {
            for &c in x.iter() {
                self.real(c);
            }
        }
    }
}

/// Reads values back in the order they were written.
pub struct Decoder<'a> {
    data: &'a [u8],
    at: usize,
}

impl<'a> Decoder<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Decoder { data, at: 0 }
    }

    /// True when every byte has been read.
    pub fn done(&self) -> bool {
        self.at == self.data.len()
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.data.len() - self.at
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.data.len())
            .ok_or(CheckpointError::Truncated)?;
        let s = &self.data[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self) -> Result<[u8; N], CheckpointError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }

    /// One byte.
    pub fn u8(&mut self) -> Result<u8, CheckpointError> {
        Ok(self.array::<1>()?[0])
    }

    /// A 32-bit unsigned integer.
    pub fn u32(&mut self) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(self.array()?))
    }

    /// A 64-bit unsigned integer.
    pub fn u64(&mut self) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.array()?))
    }

    /// A count of items of `item_bytes` each, refused when the bytes left cannot hold them.
    pub fn count(&mut self, item_bytes: usize) -> Result<usize, CheckpointError> {
        let n = self.u64()?;
        let left = (self.data.len() - self.at) as u64;
        if n.saturating_mul(item_bytes.max(1) as u64) > left {
            return Err(CheckpointError::Truncated);
        }
        Ok(n as usize)
    }

    /// A bool written as one byte.
    pub fn bool(&mut self) -> Result<bool, CheckpointError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(CheckpointError::Malformed("a flag that is neither 0 nor 1")),
        }
    }

    /// An f64, bit for bit.
    pub fn f64(&mut self) -> Result<f64, CheckpointError> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// An optional f64.
    pub fn opt_f64(&mut self) -> Result<Option<f64>, CheckpointError> {
        Ok(if self.bool()? {
            Some(self.f64()?)
        } else {
            None
        })
    }

    /// A UTF-8 string.
    pub fn str(&mut self) -> Result<String, CheckpointError> {
        let n = self.count(1)?;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| CheckpointError::Malformed("a text that is not UTF-8"))
    }

    /// f64 values with their count.
    pub fn f64s(&mut self) -> Result<Vec<f64>, CheckpointError> {
        let n = self.count(8)?;
        (0..n).map(|_| self.f64()).collect()
    }

    /// A value of the simulation's precision.
    pub fn real<T: Real>(&mut self) -> Result<T, CheckpointError> {
        Ok(if T::NAME == "f32" {
            // f32 -> f64 -> f32 is exact.
            T::of(f32::from_bits(self.u32()?) as f64)
        } else {
            T::of(self.f64()?)
        })
    }

    /// Values of the simulation's precision with their count.
    pub fn reals<T: Real>(&mut self) -> Result<Vec<T>, CheckpointError> {
        let n = self.count(std::mem::size_of::<T>())?;
        (0..n).map(|_| self.real()).collect()
    }

    /// D-vectors of the simulation's precision with their count.
    pub fn vectors<T: Real, const D: usize>(
        &mut self,
    ) -> Result<Vec<Vector<T, D>>, CheckpointError> {
        let n = self.count(D * std::mem::size_of::<T>())?;
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let mut v = Vector::<T, D>::zeros();
            for c in v.iter_mut() {
                *c = self.real()?;
            }
            out.push(v);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_read_back_bit_for_bit_and_short_data_is_an_error() {
        let mut e = Encoder::default();
        e.u8(7);
        e.f64(-0.0);
        e.opt_f64(None);
        e.opt_f64(Some(f64::MIN_POSITIVE));
        e.str("sand é");
        e.reals::<f32>(&[1.0e-30, -3.5]);
        e.vectors::<f64, 2>(&[Vector::<f64, 2>::new(0.1, 0.2)]);
        let mut d = Decoder::new(&e.buf);
        assert_eq!(d.u8().unwrap(), 7);
        assert_eq!(d.f64().unwrap().to_bits(), (-0.0f64).to_bits());
        assert_eq!(d.opt_f64().unwrap(), None);
        assert_eq!(d.opt_f64().unwrap(), Some(f64::MIN_POSITIVE));
        assert_eq!(d.str().unwrap(), "sand é");
        assert_eq!(d.reals::<f32>().unwrap(), vec![1.0e-30, -3.5]);
        assert_eq!(d.vectors::<f64, 2>().unwrap()[0][1], 0.2);
        assert!(d.done());

        // A count larger than the bytes left is refused before any allocation.
        let mut e = Encoder::default();
        e.count(usize::MAX / 2);
        assert!(matches!(
            Decoder::new(&e.buf).reals::<f64>(),
            Err(CheckpointError::Truncated)
        ));
        assert!(matches!(
            Decoder::new(&[1, 2]).u32(),
            Err(CheckpointError::Truncated)
        ));
    }
}
