//! Property tests of the receive path: arbitrary frames never panic and are never taken unless
//! they are exactly right; encode/decode agree with the quantisation formula for arbitrary values.
//! A fixed-seed xorshift generator keeps every run identical (and a failure reproducible).

mod common;

use std::time::Instant;

use can_bridge::bus::{Frame, Kind, Received};
use can_bridge::codec::{self, decode_message, encode_message};
use can_bridge::dbc::{Database, Layout};
use can_bridge::transport::{Freshness, Inbox};
use common::Rng;

#[test]
fn arbitrary_frames_never_panic_and_garbage_is_never_accepted() {
    let db = Database::hexapod();
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let all: Vec<usize> = (0..db.messages.len()).collect();
    for lockstep in [true, false] {
        let mut inbox = Inbox::new(&db, &all, if lockstep { Freshness::Lockstep } else { Freshness::Realtime });
        let mut frames = 0u64;
        for _ in 0..300_000 {
            // an identifier of the layout most of the time, else anything (11 or 29 bits)
            let (id, extended) = match rng.below(4) {
                0 => (rng.below(1 << 29) as u32, true),
                1 => (rng.below(0x800) as u32, false),
                _ => {
                    let m = &db.messages[rng.below(db.messages.len() as u64) as usize];
                    (m.id, m.extended)
                }
            };
            let len = match rng.below(3) {
                0 => rng.below(65) as usize,
                _ => db.message_index(id, extended).map_or(8, |m| db.messages[m].len),
            };
            let data: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
            let fd = rng.below(2) == 0;
            // now and then a remote or an error frame (they carry no signals)
            let kind = match rng.below(50) {
                0 => Kind::Remote,
                1 => Kind::Error,
                _ => Kind::Data,
            };
            if lockstep && rng.below(100) == 0 {
                inbox.set_cycle(rng.below(1 << 33));
            }
            inbox.intake(Received { frame: Frame { id, extended, fd, data: data.clone() }, at: Instant::now(), kind });
            frames += 1;
            // the decoder alone, on every message whatever the frame
            let m = &db.messages[rng.below(db.messages.len() as u64) as usize];
            let _ = decode_message(m, &data, rng.next());
        }
        let accepted: u64 = inbox.slots.iter().map(|s| s.stats.accepted).sum();
        let rejected: u64 = inbox.slots.iter().map(|s| s.stats.rejected()).sum();
        assert_eq!(accepted + rejected + inbox.unknown_id + inbox.remote_frames + inbox.error_frames, frames);
        assert!(inbox.remote_frames > 0 && inbox.error_frames > 0);
        // random payloads pass the 8-bit CRC about once in 256 and then the counter check; far
        // fewer than 1 % of the frames can get through
        assert!(accepted * 100 < frames, "accepted {accepted} of {frames}");
        for s in &inbox.slots {
            for (values, _) in &s.queue {
                let msg = &db.messages[s.msg];
                for (v, sig) in values.iter().zip(&msg.signals) {
                    assert!(v.is_finite() && *v >= sig.min && *v <= sig.max, "{}.{} = {v}", msg.name, sig.name);
                }
            }
        }
    }
}

#[test]
fn encode_then_decode_is_the_quantisation_for_arbitrary_values() {
    let db = Database::hexapod();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for m in db.layout(Layout::Classic).into_iter().chain(db.layout(Layout::Fd)) {
        let msg = &db.messages[m];
        for _ in 0..2_000 {
            let values: Vec<f64> = msg
                .signals
                .iter()
                .map(|s| {
                    let span = s.max - s.min;
                    // inside the range, and sometimes far outside (saturates)
                    let u = (rng.next() >> 11) as f64 / (1u64 << 53) as f64;
                    s.min - 0.25 * span + 1.5 * span * u
                })
                .collect();
            let fv = rng.below(1 << 40);
            let data = encode_message(msg, &values, fv).unwrap();
            let d = decode_message(msg, &data, fv).unwrap();
            assert_eq!(d.counter, (fv & 0x0F) as u8);
            for i in msg.data_signals() {
                let s = &msg.signals[i];
                let q = codec::quantize(s, values[i]).unwrap();
                assert_eq!(d.values[i], q, "{}.{}", msg.name, s.name);
                if values[i] >= s.min && values[i] <= s.max {
                    assert!((q - values[i]).abs() <= 0.5 * s.resolution() * (1.0 + 1e-9), "{}.{}", msg.name, s.name);
                }
            }
        }
    }
}
