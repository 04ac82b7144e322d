//! Codec benchmark: time per frame to encode and to decode (with CRC and counter) every message
//! of the shipped layout. Prints figures; asserts nothing about speed.

use std::hint::black_box;
use std::time::Instant;

use can_bridge::codec::{decode_message, encode_message};
use can_bridge::dbc::{Database, Layout};

fn main() {
    let db = Database::hexapod();
    for layout in [Layout::Classic, Layout::Fd] {
        let msgs: Vec<_> = db.layout(layout).into_iter().map(|m| &db.messages[m]).collect();
        let values: Vec<Vec<f64>> =
            msgs.iter().map(|m| m.signals.iter().map(|s| 0.3 * s.max + 0.1 * s.min).collect()).collect();
        let frames: Vec<Vec<u8>> = msgs.iter().zip(&values).map(|(m, v)| encode_message(m, v, 5).unwrap()).collect();
        let rounds = if layout == Layout::Classic { 20_000 } else { 5_000 };
        let t0 = Instant::now();
        for r in 0..rounds {
            for (m, v) in msgs.iter().zip(&values) {
                black_box(encode_message(m, black_box(v), r as u64).unwrap());
            }
        }
        let enc = t0.elapsed().as_secs_f64() / (rounds * msgs.len()) as f64;
        let t0 = Instant::now();
        for _ in 0..rounds {
            for (m, f) in msgs.iter().zip(&frames) {
                black_box(decode_message(m, black_box(f), 5).unwrap());
            }
        }
        let dec = t0.elapsed().as_secs_f64() / (rounds * msgs.len()) as f64;
        let bytes: usize = msgs.iter().map(|m| m.len).sum();
        println!(
            "codec, {layout} layout ({} messages, {bytes} bytes per cycle): encode {:.2} µs/frame, decode {:.2} µs/frame, one full cycle {:.1} µs",
            msgs.len(),
            enc * 1e6,
            dec * 1e6,
            (enc + dec) * 1e6 * msgs.len() as f64
        );
    }
}
