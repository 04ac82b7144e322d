//! The frame layout, read from a DBC file (parsed by `can-dbc`) and checked.
//!
//! The DBC is the one source of the layout: message identifiers, lengths, transmitters, and every
//! signal's bit position, byte order, sign, factor, offset and physical range come from it. This
//! module turns the parsed file into the tables the codec works on and refuses a file the bridge
//! could not carry correctly (overlapping signals, a signal outside its frame, a physical range the
//! raw field cannot represent, a message without its E2E signals, multiplexing).

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

use can_dbc::{AttributeValue, ByteOrder, Dbc, MessageId, MultiplexIndicator, NumericValue, ValueType};

/// The layout this crate ships: `can-bridge/hexapod.dbc`.
pub const HEXAPOD_DBC: &str = include_str!("../hexapod.dbc");

/// Name of the rolling-counter signal every message carries.
pub const COUNTER_SIGNAL: &str = "Counter";
/// Name of the checksum signal every message carries.
pub const CRC_SIGNAL: &str = "CRC";

/// The payload lengths a CAN FD frame can have (bytes).
pub const FD_LENGTHS: [usize; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64];

/// An error in a DBC file, with the object it concerns.
#[derive(Debug, Clone, PartialEq)]
pub struct DbcError(pub String);

impl fmt::Display for DbcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DbcError {}

/// One signal: where its raw integer sits in the payload and how it maps to a physical value,
/// `physical = offset + factor * raw`, limited to `[min, max]`.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalDef {
    pub name: String,
    /// DBC start bit: the LSB for little-endian (Intel) signals, the MSB for big-endian
    /// (Motorola) ones, in the DBC's bit numbering (byte * 8 + bit in byte).
    pub start_bit: u16,
    /// Length of the raw field in bits (1..=64).
    pub size: u16,
    pub big_endian: bool,
    pub signed: bool,
    pub factor: f64,
    pub offset: f64,
    /// Physical range (in `unit`); the raw field can represent all of it (checked).
    pub min: f64,
    pub max: f64,
    pub unit: String,
}

impl SignalDef {
    /// Smallest and largest raw value of the field.
    pub fn raw_range(&self) -> (i128, i128) {
        let n = u32::from(self.size);
        if self.signed { (-(1i128 << (n - 1)), (1i128 << (n - 1)) - 1) } else { (0, (1i128 << n) - 1) }
    }

    /// Physical resolution (the factor's magnitude).
    pub fn resolution(&self) -> f64 {
        self.factor.abs()
    }

    /// Bit positions (0 = bit 0 of byte 0) the signal occupies, LSB first.
    pub fn bit_positions(&self) -> Vec<usize> {
        let mut bits = Vec::with_capacity(usize::from(self.size));
        if self.big_endian {
            // Motorola: the start bit is the MSB; walk towards the LSB in the "sawtooth"
            // numbering (down within a byte, then to bit 7 of the next byte).
            let mut pos = usize::from(self.start_bit);
            for _ in 0..self.size {
                bits.push(pos);
                pos = if pos % 8 == 0 { pos + 15 } else { pos - 1 };
            }
            bits.reverse();
        } else {
            bits.extend((0..usize::from(self.size)).map(|i| usize::from(self.start_bit) + i));
        }
        bits
    }
}

/// One message (frame) of the layout.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageDef {
    pub name: String,
    /// CAN identifier (11 or 29 bits, without flags).
    pub id: u32,
    pub extended: bool,
    /// A CAN FD frame (DBC attribute `VFrameFormat` = `StandardCAN_FD` / `ExtendedCAN_FD`).
    pub fd: bool,
    /// Payload length in bytes; a frame of any other length is rejected.
    pub len: usize,
    /// The node that sends it.
    pub transmitter: String,
    pub signals: Vec<SignalDef>,
    /// Index in `signals` of the rolling counter and of the checksum.
    pub counter: usize,
    pub crc: usize,
    /// `GenMsgCycleTime` in seconds, if the DBC gives one.
    pub cycle_time: Option<f64>,
    pub comment: Option<String>,
}

impl MessageDef {
    /// Index of a signal by name.
    pub fn signal_index(&self, name: &str) -> Option<usize> {
        self.signals.iter().position(|s| s.name == name)
    }

    /// Whether signal `i` is one of the E2E protection signals.
    pub fn is_e2e(&self, i: usize) -> bool {
        i == self.counter || i == self.crc
    }

    /// Indices of the signals that carry data (all but Counter and CRC), in DBC order.
    pub fn data_signals(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.signals.len()).filter(|&i| !self.is_e2e(i))
    }
}

/// A checked DBC database.
#[derive(Debug, Clone, PartialEq)]
pub struct Database {
    pub messages: Vec<MessageDef>,
    pub nodes: Vec<String>,
    pub comment: Option<String>,
    /// Where it came from (a path or "embedded hexapod.dbc"), for messages.
    pub source: String,
    by_id: HashMap<(u32, bool), usize>,
}

/// Which frames of a database a bridge uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    /// The messages that are classic CAN frames.
    Classic,
    /// The messages that are CAN FD frames.
    Fd,
    /// The sensor messages beside CANopen drives (`--drives canopen`): named with the
    /// [`CANOPEN_PREFIX`]; the drives' own frames are their PDOs ([`crate::canopen`]).
    #[serde(rename = "canopen")]
    CanOpen,
}

/// The name prefix of the messages of [`Layout::CanOpen`].
pub const CANOPEN_PREFIX: &str = "CO_";

impl fmt::Display for Layout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Layout::Classic => "classic",
            Layout::Fd => "fd",
            Layout::CanOpen => "canopen",
        })
    }
}

fn numeric(v: &NumericValue) -> f64 {
    match *v {
        NumericValue::Uint(u) => u as f64,
        NumericValue::Int(i) => i as f64,
        NumericValue::Double(d) => d,
    }
}

impl Database {
    /// The layout shipped with the bridge.
    pub fn hexapod() -> Database {
        Database::parse(HEXAPOD_DBC, "embedded hexapod.dbc").expect("the embedded hexapod.dbc is checked by the tests")
    }

    /// Read and check a DBC file.
    pub fn load(path: &Path) -> Result<Database, DbcError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DbcError(format!("cannot read DBC file {}: {e}", path.display())))?;
        Database::parse(&text, &path.display().to_string())
    }

    /// Parse and check DBC text.
    pub fn parse(text: &str, source: &str) -> Result<Database, DbcError> {
        let dbc = Dbc::try_from(text).map_err(|e| DbcError(format!("{source}: not a valid DBC file: {e:?}")))?;
        let fd_choice = fd_frame_format_choices(&dbc);
        let mut messages = Vec::new();
        for m in &dbc.messages {
            let ctx = |what: String| {
                DbcError(format!("{source}: message {} ({:#x}): {what}", m.name, m.id.raw() & 0x1FFF_FFFF))
            };
            let (id, extended) = match m.id {
                MessageId::Standard(id) => (u32::from(id), false),
                MessageId::Extended(id) => (id, true),
            };
            if !extended && id > 0x7FF {
                return Err(ctx(format!("standard identifier {id:#x} is above 0x7FF")));
            }
            let fd = match dbc.resolved_message_attribute(m.id, "VFrameFormat") {
                Some(AttributeValue::Uint(v)) => fd_choice.contains(&(*v as usize)),
                Some(AttributeValue::Int(v)) => *v >= 0 && fd_choice.contains(&(*v as usize)),
                Some(AttributeValue::String(s)) => s.ends_with("CAN_FD"),
                _ => false,
            };
            let len = usize::try_from(m.size).unwrap_or(usize::MAX);
            if fd && !FD_LENGTHS.contains(&len) {
                return Err(ctx(format!("{len} bytes is not a CAN FD frame length {FD_LENGTHS:?}")));
            }
            if !fd && len > 8 {
                return Err(ctx(format!(
                    "{len} bytes does not fit a classic CAN frame (8 at most; mark it VFrameFormat StandardCAN_FD)"
                )));
            }
            let transmitter = m.transmitter.clone().ok_or_else(|| ctx("has no transmitter node".into()))?;
            let mut signals = Vec::new();
            let mut used = vec![None::<String>; len * 8];
            for s in &m.signals {
                let sctx = |what: String| ctx(format!("signal {}: {what}", s.name));
                if s.multiplexer_indicator != MultiplexIndicator::Plain {
                    return Err(sctx("multiplexed signals are not supported".into()));
                }
                if s.size == 0 || s.size > 64 {
                    return Err(sctx(format!("length {} bits is outside 1..=64", s.size)));
                }
                if !(s.factor.is_finite() && s.factor != 0.0 && s.offset.is_finite()) {
                    return Err(sctx(format!("factor {} / offset {} unusable", s.factor, s.offset)));
                }
                let mut def = SignalDef {
                    name: s.name.clone(),
                    start_bit: u16::try_from(s.start_bit).map_err(|_| sctx("start bit too large".into()))?,
                    size: s.size as u16,
                    big_endian: s.byte_order == ByteOrder::BigEndian,
                    signed: s.value_type == ValueType::Signed,
                    factor: s.factor,
                    offset: s.offset,
                    min: numeric(&s.min),
                    max: numeric(&s.max),
                    unit: s.unit.clone(),
                };
                let (rlo, rhi) = def.raw_range();
                let (plo, phi) = {
                    let a = def.offset + def.factor * rlo as f64;
                    let b = def.offset + def.factor * rhi as f64;
                    (a.min(b), a.max(b))
                };
                if def.min == 0.0 && def.max == 0.0 {
                    // [0|0] means "no range given": the raw field's range.
                    def.min = plo;
                    def.max = phi;
                }
                let slack = 1e-9 * phi.abs().max(plo.abs()).max(1.0);
                if def.min > def.max || def.min < plo - slack || def.max > phi + slack {
                    return Err(sctx(format!(
                        "physical range [{}, {}] is not inside what the raw field represents [{plo}, {phi}]",
                        def.min, def.max
                    )));
                }
                // the positions of a big-endian signal may run off the frame: check each bit
                let start = usize::from(def.start_bit);
                let in_frame = |p: usize| p < len * 8;
                if !in_frame(start) {
                    return Err(sctx(format!("start bit {start} is outside the {len}-byte frame")));
                }
                let positions = {
                    let mut ok = true;
                    let mut pos = start;
                    let mut list = Vec::new();
                    for _ in 0..def.size {
                        if !in_frame(pos) {
                            ok = false;
                            break;
                        }
                        list.push(pos);
                        pos = if def.big_endian { if pos % 8 == 0 { pos + 15 } else { pos - 1 } } else { pos + 1 };
                    }
                    if !ok {
                        return Err(sctx(format!(
                            "{} bits from bit {start} run outside the {len}-byte frame",
                            def.size
                        )));
                    }
                    list
                };
                for p in positions {
                    if let Some(other) = &used[p] {
                        return Err(sctx(format!("overlaps signal {other} at bit {p}")));
                    }
                    used[p] = Some(def.name.clone());
                }
                signals.push(def);
            }
            let find = |name: &str, bits: u16| -> Result<usize, DbcError> {
                let hits: Vec<usize> =
                    signals.iter().enumerate().filter(|(_, s)| s.name == name).map(|(i, _)| i).collect();
                match hits.as_slice() {
                    [i] => {
                        let s = &signals[*i];
                        if s.size != bits || s.signed || s.factor != 1.0 || s.offset != 0.0 {
                            Err(ctx(format!("E2E signal {name} must be {bits} bits unsigned, factor 1, offset 0")))
                        } else {
                            Ok(*i)
                        }
                    }
                    [] => Err(ctx(format!(
                        "has no E2E signal {name} (every message needs {COUNTER_SIGNAL} and {CRC_SIGNAL})"
                    ))),
                    _ => Err(ctx(format!("has signal {name} twice"))),
                }
            };
            let counter = find(COUNTER_SIGNAL, 4)?;
            let crc = find(CRC_SIGNAL, 8)?;
            let cycle_time = match dbc.resolved_message_attribute(m.id, "GenMsgCycleTime") {
                Some(AttributeValue::Uint(v)) if *v > 0 => Some(*v as f64 * 1e-3),
                Some(AttributeValue::Int(v)) if *v > 0 => Some(*v as f64 * 1e-3),
                Some(AttributeValue::Double(v)) if *v > 0.0 => Some(*v * 1e-3),
                _ => None,
            };
            messages.push(MessageDef {
                name: m.name.clone(),
                id,
                extended,
                fd,
                len,
                transmitter,
                signals,
                counter,
                crc,
                cycle_time,
                comment: dbc.message_comment(m.id).map(str::to_owned),
            });
        }
        let mut by_id = HashMap::new();
        for (i, m) in messages.iter().enumerate() {
            if let Some(j) = by_id.insert((m.id, m.extended), i) {
                return Err(DbcError(format!(
                    "{source}: messages {} and {} share the identifier {:#x}",
                    messages[j].name, m.name, m.id
                )));
            }
        }
        let comment = dbc.comments.iter().find_map(|c| match c {
            can_dbc::Comment::Plain { comment } => Some(comment.clone()),
            _ => None,
        });
        Ok(Database {
            messages,
            nodes: dbc.nodes.iter().map(|n| n.0.clone()).collect(),
            comment,
            source: source.to_owned(),
            by_id,
        })
    }

    /// The message with this identifier, if the layout has one.
    pub fn message_index(&self, id: u32, extended: bool) -> Option<usize> {
        self.by_id.get(&(id, extended)).copied()
    }

    /// The message by name.
    pub fn message_by_name(&self, name: &str) -> Option<usize> {
        self.messages.iter().position(|m| m.name == name)
    }

    /// Indices of the messages of a layout.
    pub fn layout(&self, layout: Layout) -> Vec<usize> {
        let of = |m: &MessageDef| match (m.fd, m.name.starts_with(CANOPEN_PREFIX)) {
            (true, _) => Layout::Fd,
            (false, true) => Layout::CanOpen,
            (false, false) => Layout::Classic,
        };
        (0..self.messages.len()).filter(|&i| of(&self.messages[i]) == layout).collect()
    }

    /// Find a signal among `messages`: `"Message.signal"` or a bare signal name that only one of
    /// them has (E2E signals excluded). Returns (message index, signal index).
    pub fn find_signal(&self, messages: &[usize], name: &str) -> Result<(usize, usize), String> {
        if let Some((msg, sig)) = name.split_once('.') {
            let Some(&m) = messages.iter().find(|&&m| self.messages[m].name == msg) else {
                return Err(format!("unknown message '{msg}' (in signal '{name}')"));
            };
            return self.messages[m]
                .signal_index(sig)
                .map(|s| (m, s))
                .ok_or_else(|| format!("message {msg} has no signal '{sig}'"));
        }
        let hits: Vec<(usize, usize)> = messages
            .iter()
            .filter_map(|&m| {
                let md = &self.messages[m];
                md.signal_index(name).filter(|&s| !md.is_e2e(s)).map(|s| (m, s))
            })
            .collect();
        match hits.as_slice() {
            [one] => Ok(*one),
            [] => Err(format!("unknown signal '{name}'")),
            many => Err(format!(
                "signal '{name}' is in several messages ({}): write Message.{name}",
                many.iter().map(|(m, _)| self.messages[*m].name.as_str()).collect::<Vec<_>>().join(", ")
            )),
        }
    }
}

/// The `VFrameFormat` enum choices (their indices) that mean a CAN FD frame.
fn fd_frame_format_choices(dbc: &Dbc) -> Vec<usize> {
    use can_dbc::{AttributeDefinition, AttributeValueType};
    let mut out = Vec::new();
    for def in &dbc.attribute_definitions {
        if let AttributeDefinition::Message(name, AttributeValueType::Enum(choices)) = def
            && name == "VFrameFormat"
        {
            out.extend(choices.iter().enumerate().filter(|(_, c)| c.ends_with("CAN_FD")).map(|(i, _)| i));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_layout_is_valid_and_complete() {
        let db = Database::hexapod();
        let classic = db.layout(Layout::Classic);
        let fd = db.layout(Layout::Fd);
        assert_eq!(classic.len(), 19);
        assert_eq!(fd.len(), 3);
        // the CANopen layout's identifiers are outside every COB-ID the 18 drives use
        let co = db.layout(Layout::CanOpen);
        assert_eq!(co.len(), 6);
        for &m in &co {
            let id = db.messages[m].id;
            let drive_cobs =
                (1..=18u32).flat_map(|n| [0x80 + n, 0x180 + n, 0x200 + n, 0x280 + n, 0x580 + n, 0x600 + n, 0x700 + n]);
            assert!(id > 0x80 && !drive_cobs.clone().any(|c| c == id), "{}", db.messages[m].name);
            assert_eq!(db.messages[m].cycle_time, Some(0.01));
        }
        assert_eq!(db.nodes, ["Controller", "Robot"]);
        for &m in &classic {
            assert_eq!(db.messages[m].len, 8);
            assert_eq!(db.messages[m].cycle_time, Some(0.01));
        }
        for &m in &fd {
            assert_eq!(db.messages[m].cycle_time, Some(0.001));
        }
        // the resolutions the issue asks for
        let sig = |layout: &[usize], name: &str| {
            let (m, s) = db.find_signal(layout, name).unwrap();
            db.messages[m].signals[s].clone()
        };
        for layout in [&classic, &fd] {
            for i in 1..=6 {
                for j in ["rotating", "thigh", "shank"] {
                    let c = sig(layout, &format!("leg{i}_{j}_current"));
                    assert!(c.resolution() <= 1e-3 + 1e-15 && c.min <= -10.0 && c.max >= 10.0);
                    let a = sig(layout, &format!("leg{i}_{j}_angle"));
                    assert!(a.resolution() <= 1e-4 + 1e-16);
                }
                assert!(sig(layout, &format!("leg{i}_force")).max >= 400.0);
            }
            for n in ["pitch", "roll", "yaw"] {
                assert!(sig(layout, n).resolution() <= 1e-4 + 1e-16);
            }
            assert!(sig(layout, "height").resolution() <= 1e-4 + 1e-16);
            for n in ["x", "y"] {
                let s = sig(layout, n);
                assert!(s.resolution() <= 1e-4 + 1e-16 && s.min <= -10.0 && s.max >= 10.0);
            }
        }
    }

    #[test]
    fn bad_layouts_are_refused_with_the_object_named() {
        let base = "VERSION \"\"\nNS_ :\nBS_:\nBU_: A B\n";
        let cases = [
            (
                "BO_ 1 M: 8 A\n SG_ x : 0|16@1+ (1,0) [0|0] \"\" B\n SG_ Counter : 52|4@1+ (1,0) [0|15] \"\" B\n",
                "no E2E signal CRC",
            ),
            (
                "BO_ 1 M: 8 A\n SG_ x : 0|16@1+ (1,0) [0|0] \"\" B\n SG_ y : 8|16@1+ (1,0) [0|0] \"\" B\n",
                "overlaps signal x",
            ),
            ("BO_ 1 M: 8 A\n SG_ x : 60|16@1+ (1,0) [0|0] \"\" B\n", "outside the 8-byte frame"),
            ("BO_ 1 M: 8 A\n SG_ x : 0|8@1+ (1,0) [0|300] \"\" B\n", "not inside what the raw field represents"),
            ("BO_ 1 M: 12 A\n SG_ x : 0|8@1+ (1,0) [0|0] \"\" B\n", "does not fit a classic CAN frame"),
            ("BO_ 4095 M: 8 A\n SG_ x : 0|8@1+ (1,0) [0|0] \"\" B\n", "above 0x7FF"),
        ];
        for (text, expected) in cases {
            let err = Database::parse(&format!("{base}\n{text}"), "t.dbc").unwrap_err().0;
            assert!(err.contains(expected), "{err} should say {expected}");
            assert!(err.contains("message M"), "{err}");
        }
    }

    #[test]
    fn signals_are_found_by_bare_or_qualified_name() {
        let db = Database::hexapod();
        let classic = db.layout(Layout::Classic);
        let (m, s) = db.find_signal(&classic, "yaw").unwrap();
        assert_eq!(db.messages[m].name, "LaserRange");
        assert_eq!(db.messages[m].signals[s].name, "yaw");
        assert_eq!(db.find_signal(&classic, "LaserRange.yaw").unwrap(), (m, s));
        assert!(db.find_signal(&classic, "Counter").unwrap_err().contains("unknown signal"));
        assert!(db.find_signal(&classic, "Posture.yaw").unwrap_err().contains("no signal 'yaw'"));
        assert!(db.find_signal(&classic, "nope").unwrap_err().contains("unknown signal 'nope'"));
    }

    #[test]
    fn big_endian_bit_walk_follows_the_dbc_sawtooth() {
        let s = SignalDef {
            name: "m".into(),
            start_bit: 7,
            size: 12,
            big_endian: true,
            signed: false,
            factor: 1.0,
            offset: 0.0,
            min: 0.0,
            max: 4095.0,
            unit: String::new(),
        };
        // MSB at bit 7 of byte 0 down to bit 0, then bits 15..12 of byte 1; listed LSB first
        assert_eq!(s.bit_positions(), vec![12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7]);
    }
}
