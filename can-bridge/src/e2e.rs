//! End-to-end protection: the checksum and the rolling counter every message carries.
//!
//! - CRC-8/SAE-J1850 (polynomial 0x1D, initial value 0xFF, final XOR 0xFF, not reflected) over the
//!   CAN identifier as 4 bytes little-endian, then all payload bytes with the CRC signal's bits
//!   taken as 0. Including the identifier catches a payload that arrives under the wrong ID.
//! - Counter: 4 bits, +1 per transmission of the message, 15 wraps to 0; the first frame carries 0.
//!
//! A [`Receiver`] keeps, per message, the last accepted counter and accepts a frame only when the
//! counter moved forward by 1..=`max_delta` (1 in lockstep, where nothing may be lost); a counter
//! that did not move is "repeated", one that moved by more (or backwards) is "stale". Both are
//! dropped and counted by the caller.

use crate::codec::{Reject, extract_bits, insert_bits};
use crate::dbc::MessageDef;

/// CRC-8/SAE-J1850 of `bytes` (check value of "123456789": 0x4B).
pub fn crc8_j1850(bytes: impl IntoIterator<Item = u8>) -> u8 {
    let mut crc = 0xFFu8;
    for b in bytes {
        crc ^= b;
        for _ in 0..8 {
            crc = if crc & 0x80 != 0 { (crc << 1) ^ 0x1D } else { crc << 1 };
        }
    }
    crc ^ 0xFF
}

/// The checksum of a message's payload (the CRC signal's own bits count as 0).
pub fn message_crc(msg: &MessageDef, data: &[u8]) -> u8 {
    let mut zeroed = data.to_vec();
    if zeroed.len() * 8 > usize::from(msg.signals[msg.crc].start_bit) {
        insert_bits(&mut zeroed, &msg.signals[msg.crc], 0);
    }
    crc8_j1850(msg.id.to_le_bytes().into_iter().chain(zeroed))
}

/// Is the checksum of `data` right? (Length must already be right.)
pub fn crc_ok(msg: &MessageDef, data: &[u8]) -> bool {
    extract_bits(data, &msg.signals[msg.crc]) as u8 == message_crc(msg, data)
}

/// Rolling-counter state of one received message.
#[derive(Debug, Clone, PartialEq)]
pub struct Receiver {
    last: Option<u8>,
    /// Largest forward step accepted (1..=15).
    pub max_delta: u8,
}

impl Receiver {
    /// A receiver that takes any counter first (real-time mode: a node may join a running bus).
    pub fn new(max_delta: u8) -> Receiver {
        Receiver { last: None, max_delta: max_delta.clamp(1, 15) }
    }

    /// A receiver that expects the sender's first frame (counter 0) next: lockstep mode, where
    /// both sides start together and frames replayed from earlier runs must not count.
    pub fn expecting_first(max_delta: u8) -> Receiver {
        Receiver { last: Some(15), max_delta: max_delta.clamp(1, 15) }
    }

    /// Check a counter; on acceptance it becomes the last one. Returns the number of frames lost
    /// in between (delta - 1).
    pub fn check(&mut self, counter: u8) -> Result<u8, Reject> {
        let counter = counter & 0x0F;
        let Some(last) = self.last else {
            self.last = Some(counter);
            return Ok(0);
        };
        let delta = counter.wrapping_sub(last) & 0x0F;
        if delta == 0 {
            Err(Reject::RepeatedCounter)
        } else if delta > self.max_delta {
            Err(Reject::StaleCounter)
        } else {
            self.last = Some(counter);
            Ok(delta - 1)
        }
    }

    /// The counter the next in-order frame carries, when known.
    pub fn expected(&self) -> Option<u8> {
        self.last.map(|c| (c + 1) & 0x0F)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_check_value() {
        assert_eq!(crc8_j1850(*b"123456789"), 0x4B);
        assert_eq!(crc8_j1850([]), 0x00);
    }

    #[test]
    fn counter_window() {
        let mut r = Receiver::expecting_first(1);
        assert_eq!(r.check(1), Err(Reject::StaleCounter));
        assert_eq!(r.check(15), Err(Reject::RepeatedCounter));
        assert_eq!(r.check(0), Ok(0));
        assert_eq!(r.check(0), Err(Reject::RepeatedCounter));
        assert_eq!(r.check(2), Err(Reject::StaleCounter));
        for c in 1..40u8 {
            assert_eq!(r.check(c % 16), Ok(0));
        }
        let mut r = Receiver::new(3);
        assert_eq!(r.check(9), Ok(0));
        assert_eq!(r.check(12), Ok(2));
        assert_eq!(r.check(11), Err(Reject::StaleCounter));
        assert_eq!(r.check(0), Err(Reject::StaleCounter));
        assert_eq!(r.check(13), Ok(0));
        assert_eq!(r.expected(), Some(14));
    }
}
