//! Serialized FMU states (`fmi2SerializeFMUstate`, `fmi2DeSerializeFMUstate`).
//!
//! A serialized state is a byte string an importer may store and hand to another instance of
//! the same FMU, in another process or on another machine. Layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMI2STAT` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8 | FNV-1a 64 checksum of everything after this field |
//! | 4 + n | the GUID of the model description, length-prefixed UTF-8 |
//! | 1 + 8 + 8 + 1 + 8 | the layer's state: state-machine state, time, start time, stop time (flag, value) |
//! | rest | the model's own bytes ([`crate::Model::serialize`]; [`encode`] for a serde type) |
//!
//! A blob that is truncated, corrupted (checksum), of another format version or of another
//! model (GUID) is refused with a message saying which.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{ModelError, ModelResult};

/// The magic at the start of every serialized state.
pub const MAGIC: &[u8; 8] = b"FMI2STAT";
/// Incremented whenever the layout above or a model's serialized fields change meaning.
pub const FORMAT_VERSION: u32 = 1;

/// A model's state as bytes, through serde in the compact postcard format (f64 as their
/// 8 bytes, so a round trip is bit-exact).
pub fn encode<T: Serialize>(value: &T) -> ModelResult<Vec<u8>> {
    postcard::to_allocvec(value).map_err(|e| ModelError::error(format!("the model state cannot be serialized: {e}")))
}

/// The inverse of [`encode`]; every byte must be used.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> ModelResult<T> {
    match postcard::take_from_bytes(bytes) {
        Ok((value, [])) => Ok(value),
        Ok((_, rest)) => Err(ModelError::error(format!("the model state has {} bytes too many", rest.len()))),
        Err(e) => Err(ModelError::error(format!("the model state cannot be read: {e}"))),
    }
}

/// The layer's part of a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LayerState {
    pub state: u8,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The blob of a state.
pub(crate) fn write(guid: &str, layer: LayerState, model: &[u8]) -> Vec<u8> {
    let mut body = Vec::with_capacity(4 + guid.len() + 26 + model.len());
    body.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    body.extend_from_slice(guid.as_bytes());
    body.push(layer.state);
    body.extend_from_slice(&layer.time.to_le_bytes());
    body.extend_from_slice(&layer.start_time.to_le_bytes());
    body.push(u8::from(layer.stop_time.is_some()));
    body.extend_from_slice(&layer.stop_time.unwrap_or(0.0).to_le_bytes());
    body.extend_from_slice(model);
    let mut out = Vec::with_capacity(20 + body.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&checksum(&body).to_le_bytes());
    out.extend_from_slice(&body);
    out
}

/// Splits a blob into the layer's state and the model's bytes, checking everything the
/// header allows to check.
pub(crate) fn read<'a>(blob: &'a [u8], guid: &str) -> Result<(LayerState, &'a [u8]), String> {
    let mut r = Reader { bytes: blob, at: 0 };
    let what = |e: &str| format!("the serialized FMU state ({} bytes) is {e}", blob.len());
    if r.take(8).ok_or_else(|| what("truncated (no header)"))? != MAGIC {
        return Err(what("not a state of an fmi2-export FMU (wrong magic)"));
    }
    let version = u32::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?);
    if version != FORMAT_VERSION {
        return Err(what(&format!("of format version {version}; this FMU reads version {FORMAT_VERSION}")));
    }
    let sum = u64::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?);
    if checksum(&blob[r.at..]) != sum {
        return Err(what("corrupted or truncated (checksum mismatch)"));
    }
    let n = u32::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?) as usize;
    let theirs = r.take(n).ok_or_else(|| what("truncated"))?;
    if theirs != guid.as_bytes() {
        return Err(what(&format!("of another model (GUID {}, this FMU is {guid})", String::from_utf8_lossy(theirs))));
    }
    let state = r.array::<1>().ok_or_else(|| what("truncated"))?[0];
    let time = f64::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?);
    let start_time = f64::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?);
    let has_stop = r.array::<1>().ok_or_else(|| what("truncated"))?[0];
    let stop = f64::from_le_bytes(r.array().ok_or_else(|| what("truncated"))?);
    let layer = LayerState { state, time, start_time, stop_time: (has_stop == 1).then_some(stop) };
    Ok((layer, &blob[r.at..]))
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n)?;
        let out = self.bytes.get(self.at..end)?;
        self.at = end;
        Some(out)
    }
    fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        self.take(N).map(|s| s.try_into().expect("length checked"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUID: &str = "{12345678-0000-8000-8000-000000000000}";

    fn blob() -> Vec<u8> {
        let layer = LayerState { state: 2, time: 1.5, start_time: 0.0, stop_time: Some(10.0) };
        write(GUID, layer, &encode(&(0.1_f64, [1u8, 2, 3])).unwrap())
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let b = blob();
        let (layer, model) = read(&b, GUID).unwrap();
        assert_eq!(layer, LayerState { state: 2, time: 1.5, start_time: 0.0, stop_time: Some(10.0) });
        let (x, a): (f64, [u8; 3]) = decode(model).unwrap();
        assert_eq!((x.to_bits(), a), (0.1_f64.to_bits(), [1, 2, 3]));
    }

    #[test]
    fn bad_blobs_are_refused_with_the_reason() {
        let b = blob();
        for n in [0, 5, 12, 20, b.len() - 1] {
            assert!(read(&b[..n], GUID).is_err(), "truncated to {n}");
        }
        let mut flipped = b.clone();
        *flipped.last_mut().unwrap() ^= 1;
        assert!(read(&flipped, GUID).unwrap_err().contains("checksum"));
        assert!(read(&b, "{other}").unwrap_err().contains("of another model"));
        let mut wrong = b.clone();
        wrong[0] = b'X';
        assert!(read(&wrong, GUID).unwrap_err().contains("wrong magic"));
        let mut newer = b.clone();
        newer[8] = 9;
        assert!(read(&newer, GUID).unwrap_err().contains("format version 9"));
        assert!(decode::<(f64, [u8; 3])>(&[1, 2]).is_err());
        assert!(decode::<u8>(&[1, 2]).unwrap_err().message.contains("too many"));
    }
}
