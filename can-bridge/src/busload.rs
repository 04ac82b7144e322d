//! Worst-case bus load of a layout: every message once per control period.
//!
//! Classic CAN (Davis, Burns, Bril, Lukkien, "Controller Area Network (CAN) schedulability
//! analysis: refuted, revisited and revised", Real-Time Systems 35, 2007, Eq. 4): a frame of
//! `s` data bytes takes at most `g + 8s + 13 + floor((g + 8s - 1) / 4)` bit times, with g = 34
//! (11-bit identifier) or 54 (29-bit): the control fields, CRC, ACK, EOF, the 3-bit interframe
//! space, and the worst-case stuff bits of the stuffed part.
//!
//! CAN FD (ISO 11898-1:2015 frame format), bounded from above:
//! - nominal bit rate: SOF to BRS (17 bits with an 11-bit identifier, 36 with 29 bits) plus one
//!   stuff bit per 4 of them (rounded up), then CRC delimiter, ACK slot and delimiter, EOF and the
//!   interframe space (13 bits);
//! - data bit rate: ESI, DLC and the data (5 + 8s bits) plus one stuff bit per 4 (rounded up),
//!   then the stuff count and CRC field (4 + 17 bits up to 16 data bytes, 4 + 21 above) with
//!   one fixed stuff bit per 4 bits (rounded up).

use crate::dbc::MessageDef;

/// Worst-case length of a classic CAN data frame in bit times (interframe space included).
pub fn classic_frame_bits(data_bytes: usize, extended: bool) -> u64 {
    let g: u64 = if extended { 54 } else { 34 };
    let s = data_bytes as u64;
    g + 8 * s + 13 + (g + 8 * s - 1) / 4
}

/// Worst-case bit counts of a CAN FD frame: (bits at the nominal rate, bits at the data rate).
pub fn fd_frame_bits(data_bytes: usize, extended: bool) -> (u64, u64) {
    let arb: u64 = if extended { 36 } else { 17 };
    let nominal = arb + arb.div_ceil(4) + 13;
    let payload = 5 + 8 * data_bytes as u64;
    let crc_field: u64 = if data_bytes <= 16 { 4 + 17 } else { 4 + 21 };
    let data = payload + payload.div_ceil(4) + crc_field + crc_field.div_ceil(4);
    (nominal, data)
}

/// Bit rates of the bus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bitrates {
    /// Nominal (arbitration) bit rate, bit/s.
    pub nominal: f64,
    /// CAN FD data-phase bit rate, bit/s (unused for classic frames).
    pub data: f64,
}

/// One row of the budget.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrameLoad {
    pub name: String,
    pub id: u32,
    pub fd: bool,
    pub bytes: usize,
    /// Worst-case bit times (nominal + data phase for FD).
    pub bits: u64,
    /// Worst-case time on the wire per period, s (the frame's time times its share).
    pub time_s: f64,
    /// Frames per period: 1, or period / cycle time for a message sent less often.
    pub share: f64,
}

/// The budget of a set of messages, each sent once per period.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BusLoad {
    pub frames: Vec<FrameLoad>,
    pub period_s: f64,
    pub nominal_bitrate: f64,
    pub data_bitrate: f64,
    /// Sum of the frames' worst-case times per period, s.
    pub busy_s: f64,
    /// busy_s / period_s (1.0 = 100 %).
    pub load: f64,
}

impl BusLoad {
    pub fn of(messages: &[&MessageDef], period_s: f64, rates: Bitrates) -> BusLoad {
        let all: Vec<(&MessageDef, f64)> = messages.iter().map(|&m| (m, 1.0)).collect();
        BusLoad::of_shares(&all, period_s, rates)
    }

    /// The budget of messages each sent `share` times per period (1: every period, as the
    /// bridge sends the DBC messages; 0.1: every tenth).
    pub fn of_shares(messages: &[(&MessageDef, f64)], period_s: f64, rates: Bitrates) -> BusLoad {
        let frames: Vec<FrameLoad> = messages
            .iter()
            .map(|&(m, share)| {
                let (bits, time_s) = if m.fd {
                    let (n, d) = fd_frame_bits(m.len, m.extended);
                    (n + d, n as f64 / rates.nominal + d as f64 / rates.data)
                } else {
                    let b = classic_frame_bits(m.len, m.extended);
                    (b, b as f64 / rates.nominal)
                };
                FrameLoad {
                    name: m.name.clone(),
                    id: m.id,
                    fd: m.fd,
                    bytes: m.len,
                    bits,
                    time_s: time_s * share,
                    share,
                }
            })
            .collect();
        let busy_s = frames.iter().map(|f| f.time_s).sum::<f64>();
        BusLoad {
            frames,
            period_s,
            nominal_bitrate: rates.nominal,
            data_bitrate: rates.data,
            busy_s,
            load: busy_s / period_s,
        }
    }

    /// A markdown table of the budget.
    pub fn to_markdown(&self) -> String {
        let fd = self.frames.iter().any(|f| f.fd);
        let mut s = String::new();
        s.push_str(
            "| message | ID | bytes | worst-case bits | per period | time (µs) |\n|---|---|---:|---:|---:|---:|\n",
        );
        for f in &self.frames {
            s.push_str(&format!(
                "| {} | 0x{:03X} | {} | {} | {:.2} | {:.1} |\n",
                f.name,
                f.id,
                f.bytes,
                f.bits,
                f.share,
                f.time_s * 1e6
            ));
        }
        let rates = if fd {
            format!("{:.0} kbit/s nominal, {:.0} kbit/s data", self.nominal_bitrate / 1e3, self.data_bitrate / 1e3)
        } else {
            format!("{:.0} kbit/s", self.nominal_bitrate / 1e3)
        };
        s.push_str(&format!(
            "\n{} frames per period of {} ms at {}: {:.1} µs busy, bus load {:.1} %\n",
            self.frames.len(),
            self.period_s * 1e3,
            rates,
            self.busy_s * 1e6,
            self.load * 100.0
        ));
        s
    }

    /// `Err` above 100 % (the layout cannot be carried), a warning text above 50 %.
    pub fn verdict(&self) -> Result<Option<String>, String> {
        let pct = self.load * 100.0;
        if self.load > 1.0 {
            Err(format!(
                "worst-case bus load {pct:.1} % exceeds 100 %: {} frames need {:.1} µs per {:.1} ms period; use a longer period, a higher bit rate or CAN FD",
                self.frames.len(),
                self.busy_s * 1e6,
                self.period_s * 1e3
            ))
        } else if self.load > 0.5 {
            Ok(Some(format!(
                "worst-case bus load {pct:.1} % is above 50 %: little margin for other traffic and retransmissions"
            )))
        } else {
            Ok(None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dbc::{Database, Layout};

    #[test]
    fn classic_bits_match_the_literature() {
        // Davis et al. 2007: 8 data bytes, 11-bit ID -> 135 bits; 29-bit ID -> 160 bits
        assert_eq!(classic_frame_bits(8, false), 135);
        assert_eq!(classic_frame_bits(8, true), 160);
        assert_eq!(classic_frame_bits(0, false), 55);
    }

    #[test]
    fn hexapod_budget() {
        let db = Database::hexapod();
        let msgs = |l| db.layout(l).into_iter().map(|i| &db.messages[i]).collect::<Vec<_>>();
        let classic = BusLoad::of(&msgs(Layout::Classic), 0.01, Bitrates { nominal: 1e6, data: 1e6 });
        // 19 frames * 135 bits = 2565 bits per 10 ms at 1 Mbit/s
        assert_eq!(classic.frames.len(), 19);
        assert!((classic.load - 0.2565).abs() < 1e-12, "{}", classic.load);
        assert_eq!(classic.verdict(), Ok(None));
        // the same layout at 1 kHz cannot be carried
        let fast = BusLoad::of(&msgs(Layout::Classic), 0.001, Bitrates { nominal: 1e6, data: 1e6 });
        assert!(fast.verdict().is_err());
        // CAN FD at 1 kHz, 1 Mbit/s nominal, 5 Mbit/s data
        let fd = BusLoad::of(&msgs(Layout::Fd), 0.001, Bitrates { nominal: 1e6, data: 5e6 });
        assert!(fd.load < 0.5, "{}", fd.load);
        let fd2 = BusLoad::of(&msgs(Layout::Fd), 0.001, Bitrates { nominal: 1e6, data: 2e6 });
        assert!(matches!(fd2.verdict(), Ok(Some(_))), "{}", fd2.load);
        // CANopen drives: 6 CO_ frames (810 bits), the SYNC (65), per drive RPDO1 (4 bytes, 95)
        // and TPDO1 (135) every period, TPDO2 (6 bytes, 115) and the heartbeat (65) a tenth:
        // 5339 bits per 10 ms
        let ids: Vec<u8> = (1..=18).collect();
        let owned = crate::launch::budget(&db, Layout::CanOpen, Some(&ids), 0.01);
        let shares: Vec<_> = owned.iter().map(|(m, s)| (m, *s)).collect();
        let co = BusLoad::of_shares(&shares, 0.01, Bitrates { nominal: 1e6, data: 1e6 });
        assert_eq!(co.frames.len(), 6 + 1 + 4 * 18);
        assert!((co.load - 0.5339).abs() < 1e-9, "{}", co.load);
    }
}
