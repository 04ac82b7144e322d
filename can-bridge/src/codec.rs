//! Encoding and decoding of signals and whole messages, as the DBC says.
//!
//! Quantisation (the same formula as `hexapod_cosim.quantize`, so that a direct co-simulation can
//! apply exactly what the bus does):
//!
//! ```text
//! x   = (physical - offset) / factor
//! raw = sign(x) * floor(|x| + 0.5)            (round half away from zero)
//! raw = clamp(raw, raw_min, raw_max)
//! decoded = clamp(offset + factor * raw, min, max)
//! ```

use crate::dbc::{MessageDef, SignalDef};
use crate::e2e;

/// Why a received frame was not accepted (the E2E receiver adds the counter and freshness
/// checks, [`e2e`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reject {
    WrongLength,
    BadChecksum,
    RepeatedCounter,
    /// A frame of another cycle than the one the receiver takes (lockstep), or older than the
    /// sender's newest by more than [`e2e::MAX_AGE`] cycles or than the last frame accepted
    /// (real time).
    StaleCounter,
    /// The sender's cycle is not known for this frame: lockstep, its heartbeat or status frame
    /// of the cycle has not come yet; real time, none of it has come so far.
    NoFreshness,
}

impl Reject {
    pub const ALL: [Reject; 5] =
        [Reject::WrongLength, Reject::BadChecksum, Reject::RepeatedCounter, Reject::StaleCounter, Reject::NoFreshness];

    pub fn name(self) -> &'static str {
        match self {
            Reject::WrongLength => "wrong_length",
            Reject::BadChecksum => "bad_checksum",
            Reject::RepeatedCounter => "repeated_counter",
            Reject::StaleCounter => "stale_counter",
            Reject::NoFreshness => "no_freshness",
        }
    }
}

/// Read the raw bits of a signal (zero-extended).
pub fn extract_bits(data: &[u8], sig: &SignalDef) -> u64 {
    let mut raw = 0u64;
    if sig.big_endian {
        let mut pos = usize::from(sig.start_bit);
        for _ in 0..sig.size {
            raw = (raw << 1) | u64::from((data[pos / 8] >> (pos % 8)) & 1);
            pos = if pos % 8 == 0 { pos + 15 } else { pos - 1 };
        }
    } else {
        let start = usize::from(sig.start_bit);
        for i in (0..usize::from(sig.size)).rev() {
            let pos = start + i;
            raw = (raw << 1) | u64::from((data[pos / 8] >> (pos % 8)) & 1);
        }
    }
    raw
}

/// Write the raw bits of a signal (the low `size` bits of `raw`).
pub fn insert_bits(data: &mut [u8], sig: &SignalDef, raw: u64) {
    let n = usize::from(sig.size);
    let mut put = |pos: usize, bit: u64| {
        let mask = 1u8 << (pos % 8);
        if bit & 1 == 1 {
            data[pos / 8] |= mask;
        } else {
            data[pos / 8] &= !mask;
        }
    };
    if sig.big_endian {
        let mut pos = usize::from(sig.start_bit);
        for i in (0..n).rev() {
            put(pos, raw >> i);
            pos = if pos % 8 == 0 { pos + 15 } else { pos - 1 };
        }
    } else {
        let start = usize::from(sig.start_bit);
        for i in 0..n {
            put(start + i, raw >> i);
        }
    }
}

/// Raw bits as a signed/unsigned integer.
pub fn raw_value(sig: &SignalDef, bits: u64) -> i128 {
    let n = u32::from(sig.size);
    if sig.signed && n < 128 && (bits >> (n - 1)) & 1 == 1 { i128::from(bits) - (1i128 << n) } else { i128::from(bits) }
}

/// Physical value of raw bits: `clamp(offset + factor * raw, min, max)`.
pub fn decode_signal(sig: &SignalDef, bits: u64) -> f64 {
    let v = sig.offset + sig.factor * raw_value(sig, bits) as f64;
    v.clamp(sig.min, sig.max)
}

/// Raw bits of a physical value (rounded half away from zero, saturated to the field).
/// `None` for a value that is not finite.
pub fn encode_signal(sig: &SignalDef, physical: f64) -> Option<u64> {
    if !physical.is_finite() {
        return None;
    }
    let x = (physical - sig.offset) / sig.factor;
    let r = x.signum() * (x.abs() + 0.5).floor();
    let (lo, hi) = sig.raw_range();
    let raw = if r <= lo as f64 {
        lo
    } else if r >= hi as f64 {
        hi
    } else {
        r as i128
    };
    let mask = if sig.size == 64 { u64::MAX } else { (1u64 << sig.size) - 1 };
    Some((raw as u64) & mask)
}

/// What the bus makes of a physical value: `decode(encode(x))`.
pub fn quantize(sig: &SignalDef, physical: f64) -> Option<f64> {
    encode_signal(sig, physical).map(|bits| decode_signal(sig, bits))
}

/// A value that cannot go on the bus.
#[derive(Debug, Clone, PartialEq)]
pub struct EncodeError {
    pub message: String,
    pub signal: String,
    pub value: f64,
}

impl std::fmt::Display for EncodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}: cannot encode {}", self.message, self.signal, self.value)
    }
}

impl std::error::Error for EncodeError {}

/// Encode a message of the sender's cycle `fv` (its freshness value): `values[i]` is the
/// physical value of signal `i` (the entries of the E2E signals are ignored); the rolling
/// counter is `fv`'s low 4 bits. The CRC, over the identifier, `fv` and the payload, is
/// computed last.
pub fn encode_message(msg: &MessageDef, values: &[f64], fv: u64) -> Result<Vec<u8>, EncodeError> {
    debug_assert_eq!(values.len(), msg.signals.len());
    let mut data = vec![0u8; msg.len];
    for i in msg.data_signals() {
        let sig = &msg.signals[i];
        let bits = encode_signal(sig, values[i]).ok_or_else(|| EncodeError {
            message: msg.name.clone(),
            signal: sig.name.clone(),
            value: values[i],
        })?;
        insert_bits(&mut data, sig, bits);
    }
    insert_bits(&mut data, &msg.signals[msg.counter], u64::from(e2e::counter_of(fv)));
    let crc = e2e::message_crc(msg, &data, fv);
    insert_bits(&mut data, &msg.signals[msg.crc], u64::from(crc));
    Ok(data)
}

/// A frame whose length and checksum are right: every signal's physical value and the counter.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded {
    pub values: Vec<f64>,
    pub counter: u8,
}

/// The rolling counter of a frame of the right length (not checked: see [`decode_message`]).
pub fn peek_counter(msg: &MessageDef, data: &[u8]) -> Result<u8, Reject> {
    if data.len() != msg.len {
        return Err(Reject::WrongLength);
    }
    Ok(extract_bits(data, &msg.signals[msg.counter]) as u8)
}

/// The raw value of signal `i` of a frame of the right length (not checked).
pub fn peek_raw(msg: &MessageDef, data: &[u8], i: usize) -> Result<u64, Reject> {
    if data.len() != msg.len {
        return Err(Reject::WrongLength);
    }
    Ok(extract_bits(data, &msg.signals[i]))
}

/// Decode a message of the cycle `fv`, checking length and checksum (the counter and the
/// freshness: see [`e2e`]).
pub fn decode_message(msg: &MessageDef, data: &[u8], fv: u64) -> Result<Decoded, Reject> {
    if data.len() != msg.len {
        return Err(Reject::WrongLength);
    }
    if !e2e::crc_ok(msg, data, fv) {
        return Err(Reject::BadChecksum);
    }
    let values = msg.signals.iter().map(|s| decode_signal(s, extract_bits(data, s))).collect();
    Ok(Decoded { values, counter: extract_bits(data, &msg.signals[msg.counter]) as u8 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dbc::{Database, Layout};

    fn sig(start: u16, size: u16, big_endian: bool, signed: bool, factor: f64, offset: f64) -> SignalDef {
        let mut s = SignalDef {
            name: "s".into(),
            start_bit: start,
            size,
            big_endian,
            signed,
            factor,
            offset,
            min: 0.0,
            max: 0.0,
            unit: String::new(),
        };
        let (lo, hi) = s.raw_range();
        s.min = (offset + factor * lo as f64).min(offset + factor * hi as f64);
        s.max = (offset + factor * lo as f64).max(offset + factor * hi as f64);
        s
    }

    #[test]
    fn little_endian_signed_round_trip_and_rounding() {
        let s = sig(3, 13, false, true, 0.001, 0.0);
        let mut data = [0u8; 8];
        for (x, expected_raw) in
            [(1.2344, 1234i128), (-1.2345, -1235), (0.0005, 1), (-0.0005, -1), (100.0, 4095), (-100.0, -4096)]
        {
            let bits = encode_signal(&s, x).unwrap();
            assert_eq!(raw_value(&s, bits), expected_raw, "{x}");
            insert_bits(&mut data, &s, bits);
            assert_eq!(extract_bits(&data, &s), bits);
        }
        // neighbours untouched
        data = [0xFF; 8];
        insert_bits(&mut data, &s, 0);
        assert_eq!(data[0], 0b0000_0111);
        assert_eq!(data[1], 0);
        assert_eq!(data[2], 0xFF);
        assert!(encode_signal(&s, f64::NAN).is_none());
        assert!(encode_signal(&s, f64::INFINITY).is_none());
    }

    #[test]
    fn big_endian_matches_a_known_motorola_layout() {
        // 16-bit Motorola signal with its MSB at bit 7: bytes [0x12, 0x34] is 0x1234
        let s = sig(7, 16, true, false, 1.0, 0.0);
        assert_eq!(extract_bits(&[0x12, 0x34], &s), 0x1234);
        let mut data = [0u8; 2];
        insert_bits(&mut data, &s, 0xBEEF);
        assert_eq!(data, [0xBE, 0xEF]);
    }

    #[test]
    fn offset_and_range_clamp() {
        let mut s = sig(0, 8, false, false, 0.5, -10.0);
        s.min = -5.0;
        s.max = 20.0;
        assert_eq!(quantize(&s, -7.26), Some(-5.0));
        assert_eq!(quantize(&s, 3.26), Some(3.5));
        assert_eq!(quantize(&s, 3.24), Some(3.0));
        assert_eq!(quantize(&s, 1e9), Some(20.0));
    }

    #[test]
    fn hexapod_messages_round_trip_with_e2e() {
        let db = Database::hexapod();
        for m in db.layout(Layout::Classic).into_iter().chain(db.layout(Layout::Fd)) {
            let msg = &db.messages[m];
            let values: Vec<f64> = msg.signals.iter().map(|s| 0.37 * s.max + 0.21 * s.min).collect();
            for fv in (0..16u64).chain([19, 4_000_000_003]) {
                let data = encode_message(msg, &values, fv).unwrap();
                let d = decode_message(msg, &data, fv).unwrap();
                assert_eq!(d.counter, e2e::counter_of(fv));
                for i in msg.data_signals() {
                    let s = &msg.signals[i];
                    assert!((d.values[i] - values[i]).abs() <= 0.5 * s.resolution() + 1e-12, "{}.{}", msg.name, s.name);
                    assert_eq!(d.values[i], quantize(s, values[i]).unwrap());
                }
                // any single flipped bit is caught by the CRC (CRC-8 detects all 1-bit errors)
                for bit in 0..data.len() * 8 {
                    let mut bad = data.clone();
                    bad[bit / 8] ^= 1 << (bit % 8);
                    assert_eq!(decode_message(msg, &bad, fv), Err(Reject::BadChecksum), "{} bit {bit}", msg.name);
                }
                // the same bytes taken as a frame of another cycle with the same counter: the
                // freshness values differ in a few bits, which the CRC catches (here, for these)
                assert_eq!(decode_message(msg, &data, fv + 16), Err(Reject::BadChecksum), "{} fv {fv}", msg.name);
                assert_eq!(decode_message(msg, &data[..msg.len - 1], fv), Err(Reject::WrongLength));
            }
        }
    }
}
