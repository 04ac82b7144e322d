//! End-to-end protection: the checksum, the rolling counter and the freshness value every message
//! carries.
//!
//! - **Freshness value** (FV): the sender's full cycle number k, the cycle the frame belongs to.
//!   It is not sent whole: the 4-bit rolling counter is its low 4 bits (k mod 16), and the
//!   checksum covers the whole value, so a frame from another cycle fails the checksum even when
//!   its counter matches (the implicit freshness value of AUTOSAR E2E / SecOC). The heartbeat
//!   and the driver status carry k in full (`cycle`, `robot_cycle`); their FV is that signal.
//! - **CRC-8/SAE-J1850** (polynomial 0x1D, initial value 0xFF, final XOR 0xFF, not reflected)
//!   over the CAN identifier as 4 bytes little-endian, the FV's low 32 bits as 4 bytes
//!   little-endian, then all payload bytes with the CRC signal's bits taken as 0. The identifier
//!   catches a payload under the wrong ID, the FV a frame of another cycle.
//!
//! What the receiver takes as a frame's FV ([`Expect`]):
//! - **lockstep**: both nodes are in the same cycle k, so a frame is accepted only as a frame of
//!   cycle k: its counter must be k mod 16 and its checksum right with FV = k; a heartbeat or
//!   status frame must carry k itself (all 32 bits), and the sender's other frames are taken
//!   only after its heartbeat or status frame of cycle k (which it sends first). A frame of any
//!   other cycle is rejected: stale by its counter (15 in 16), or, when the counter happens to
//!   match, for coming before the sender's cycle-k heartbeat ("no freshness") or for its
//!   checksum. What is left is the CRC's width: a replay whose counter matches and that slips
//!   between the sender's heartbeat and its own frame of the cycle passes 1 time in 256.
//! - **real time**: each node counts its own cycles, so the receiver follows the sender's: the
//!   FV of a heartbeat or status frame is the cycle it carries; any other frame's FV is the value
//!   with its counter's low 4 bits nearest the sender's newest known cycle n, in
//!   [n − [`MAX_AGE`], n − MAX_AGE + 15]. A frame more than MAX_AGE cycles older than the sender's
//!   newest is therefore stale (rejected), and an older frame of the same message than one
//!   already accepted too. Before a sender's first heartbeat or status frame its other frames
//!   cannot be placed and are rejected ("no freshness").

use crate::codec::{Reject, extract_bits, insert_bits};
use crate::dbc::MessageDef;

/// Real time: a frame older than the sender's newest known cycle by more than this many cycles
/// is stale (70 ms at the 10 ms control period).
pub const MAX_AGE: u64 = 7;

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

/// The checksum of a message's payload for the freshness value `fv` (the CRC signal's own bits
/// count as 0).
pub fn message_crc(msg: &MessageDef, data: &[u8], fv: u64) -> u8 {
    let mut zeroed = data.to_vec();
    if zeroed.len() * 8 > usize::from(msg.signals[msg.crc].start_bit) {
        insert_bits(&mut zeroed, &msg.signals[msg.crc], 0);
    }
    let fv = (fv & 0xFFFF_FFFF) as u32;
    crc8_j1850(msg.id.to_le_bytes().into_iter().chain(fv.to_le_bytes()).chain(zeroed))
}

/// Is the checksum of `data` right for the freshness value `fv`? (Length must already be right.)
pub fn crc_ok(msg: &MessageDef, data: &[u8], fv: u64) -> bool {
    extract_bits(data, &msg.signals[msg.crc]) as u8 == message_crc(msg, data, fv)
}

/// The rolling counter of cycle `fv`.
pub fn counter_of(fv: u64) -> u8 {
    (fv & 0x0F) as u8
}

/// What the receiver knows of a frame's cycle when it arrives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Expect {
    /// Lockstep: the frame must belong to cycle `k`; `carried`: the cycle the frame carries
    /// itself (heartbeat, status); `synced`: the sender's heartbeat or status frame of cycle k
    /// has been accepted (or the sender sends none).
    Cycle { k: u64, carried: Option<u64>, synced: bool },
    /// Real time: the cycle the frame carries itself (heartbeat, status), and the sender's newest
    /// known cycle.
    Sender { carried: Option<u64>, newest: Option<u64> },
}

/// The freshness value a frame with rolling counter `counter` is checked against, or why it
/// cannot be placed. `last`: the FV of the last frame of the message accepted.
pub fn freshness(counter: u8, expect: Expect, last: Option<u64>) -> Result<u64, Reject> {
    let counter = counter & 0x0F;
    match expect {
        Expect::Cycle { k, .. } if counter != counter_of(k) => Err(if last.is_some_and(|l| counter_of(l) == counter) {
            Reject::RepeatedCounter
        } else {
            Reject::StaleCounter
        }),
        Expect::Cycle { k, carried: Some(c), .. } if (c & 0xFFFF_FFFF) != (k & 0xFFFF_FFFF) => {
            Err(Reject::StaleCounter)
        }
        Expect::Cycle { synced: false, .. } => Err(Reject::NoFreshness),
        Expect::Cycle { k, .. } => Ok(k),
        // A carried cycle whose low bits are not the counter: not a frame of ours, or corrupted.
        Expect::Sender { carried: Some(c), .. } if counter_of(c) != counter => Err(Reject::BadChecksum),
        Expect::Sender { carried: Some(c), .. } => Ok(c),
        Expect::Sender { newest: Some(n), .. } => {
            let lo = n.saturating_sub(MAX_AGE);
            Ok(lo + u64::from(counter.wrapping_sub(counter_of(lo)) & 0x0F))
        }
        Expect::Sender { newest: None, .. } => Err(Reject::NoFreshness),
    }
}

/// The freshness state of one received message: the FV of the last frame accepted.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Receiver {
    pub last: Option<u64>,
}

impl Receiver {
    /// Accept a frame whose checksum is right for `fv` unless it is not newer than the last one
    /// accepted. Returns the number of frames of the message lost in between.
    pub fn accept(&mut self, fv: u64, newest: Option<u64>) -> Result<u64, Reject> {
        match self.last {
            Some(l) if fv == l => return Err(Reject::RepeatedCounter),
            Some(l) if fv < l => return Err(Reject::StaleCounter),
            _ => {}
        }
        if newest.is_some_and(|n| fv + MAX_AGE < n) {
            return Err(Reject::StaleCounter);
        }
        let lost = self.last.map_or(0, |l| fv - l - 1);
        self.last = Some(fv);
        Ok(lost)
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
    fn lockstep_takes_only_the_frames_of_its_own_cycle() {
        let mut r = Receiver::default();
        let cycle = |k| Expect::Cycle { k, carried: None, synced: true };
        assert_eq!(freshness(1, cycle(0), r.last), Err(Reject::StaleCounter));
        assert_eq!(freshness(0, cycle(0), r.last), Ok(0));
        assert_eq!(r.accept(0, None), Ok(0));
        assert_eq!(r.accept(0, None), Err(Reject::RepeatedCounter));
        // the same counter again in cycle 1: a repeat of cycle 0
        assert_eq!(freshness(0, cycle(1), r.last), Err(Reject::RepeatedCounter));
        // cycle 16 carries counter 0 like cycle 0: its FV is 16, so cycle 0's checksum fails
        assert_eq!(freshness(0, cycle(16), r.last), Ok(16));
        // a heartbeat of cycle 0 replayed in cycle 16 carries 0; a frame before the sender's
        // heartbeat of the cycle is not placed
        assert_eq!(
            freshness(0, Expect::Cycle { k: 16, carried: Some(0), synced: true }, None),
            Err(Reject::StaleCounter)
        );
        assert_eq!(freshness(0, Expect::Cycle { k: 16, carried: None, synced: false }, None), Err(Reject::NoFreshness));
        // a cycle that never came is lost; the next one is taken (resynchronisation)
        assert_eq!(r.accept(3, None), Ok(2));
        assert_eq!(freshness(4, cycle(5), r.last), Err(Reject::StaleCounter));
    }

    #[test]
    fn real_time_follows_the_senders_cycle() {
        let sender = |carried, newest| Expect::Sender { carried, newest };
        assert_eq!(freshness(3, sender(None, None), None), Err(Reject::NoFreshness));
        assert_eq!(freshness(3, sender(Some(35), None), None), Ok(35));
        assert_eq!(freshness(4, sender(Some(35), None), None), Err(Reject::BadChecksum));
        // the window [n - 7, n + 8] around the newest cycle n = 35
        assert_eq!(freshness(counter_of(28), sender(None, Some(35)), None), Ok(28));
        assert_eq!(freshness(counter_of(43), sender(None, Some(35)), None), Ok(43));
        assert_eq!(freshness(counter_of(27), sender(None, Some(35)), None), Ok(43));
        assert_eq!(freshness(counter_of(2), sender(None, Some(3)), None), Ok(2));
        let mut r = Receiver::default();
        assert_eq!(r.accept(30, Some(35)), Ok(0));
        assert_eq!(r.accept(34, Some(35)), Ok(3));
        assert_eq!(r.accept(33, Some(35)), Err(Reject::StaleCounter));
        assert_eq!(r.accept(34, Some(35)), Err(Reject::RepeatedCounter));
        // a heartbeat replayed from long ago carries its old cycle
        let mut hb = Receiver::default();
        assert_eq!(hb.accept(100, Some(100)), Ok(0));
        assert_eq!(hb.accept(20, Some(100)), Err(Reject::StaleCounter));
    }
}
