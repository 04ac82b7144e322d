//! The motor drivers as CANopen CiA 402 drives (issue 14 §3): the object dictionary of one
//! drive, written once here, and its EDS file (CiA 306) generated from it.
//!
//! This is the first part of `--drives canopen`: the dictionary, the EDS that tools read, the SDO
//! server ([`SdoServer`]) and a node with NMT and heartbeat ([`DriveNode`]; frames in, frames
//! out; `can-bridge drives` puts them on a bus). Not built yet: SYNC-driven PDOs, the CiA 402
//! state machine, EMCY, the watchdog and the robot role behind them.
//!
//! Units of the drive objects (CiA 402 leaves them to the device; ours, documented in the EDS):
//! - torque objects (0x6071 target torque, 0x6077 torque actual) in per mille of the rated
//!   torque 0x6076, which is K_t times the 10 A driver limit: 1 ‰ = 10 mA of motor current;
//! - 0x6078 current actual in per mille of the rated current 0x6075 (10 000 mA);
//! - 0x6064 position actual in 1e-5 rad, 0x606C velocity actual in 1e-5 rad/s.

use std::fmt::Write;

/// CANopen data types (CiA 301, Table 44) used here.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DataType {
    Integer8 = 0x0002,
    Integer16 = 0x0003,
    Integer32 = 0x0004,
    Unsigned8 = 0x0005,
    Unsigned16 = 0x0006,
    Unsigned32 = 0x0007,
    VisibleString = 0x0009,
}

impl DataType {
    /// Size in bits (0 for a string).
    pub fn bits(self) -> u32 {
        match self {
            DataType::Integer8 | DataType::Unsigned8 => 8,
            DataType::Integer16 | DataType::Unsigned16 => 16,
            DataType::Integer32 | DataType::Unsigned32 => 32,
            DataType::VisibleString => 0,
        }
    }
}

/// Access of an entry (CiA 306 AccessType).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Ro,
    Rw,
    Const,
}

impl Access {
    fn eds(self) -> &'static str {
        match self {
            Access::Ro => "ro",
            Access::Rw => "rw",
            Access::Const => "const",
        }
    }
}

/// One value of the dictionary: a VAR object, or a sub-index of a RECORD.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    pub name: &'static str,
    pub data_type: DataType,
    pub access: Access,
    /// The default value as the EDS writes it (`$NODEID+0x180` style allowed for COB-IDs).
    pub default: String,
    /// May be mapped into a PDO.
    pub pdo_mappable: bool,
}

/// An object: a VAR (one entry at sub-index 0) or a RECORD (sub-index 0 = number of entries).
#[derive(Debug, Clone, PartialEq)]
pub struct Object {
    pub index: u16,
    pub name: &'static str,
    /// VAR: one entry; RECORD: the entries of sub-indices 1.. (sub-index 0 is generated).
    pub entries: Vec<Entry>,
    pub record: bool,
}

impl Object {
    fn var(index: u16, e: Entry) -> Object {
        Object { index, name: e.name, entries: vec![e], record: false }
    }

    fn record(index: u16, name: &'static str, entries: Vec<Entry>) -> Object {
        Object { index, name, entries, record: true }
    }
}

fn entry(name: &'static str, data_type: DataType, access: Access, default: impl ToString) -> Entry {
    Entry { name, data_type, access, default: default.to_string(), pdo_mappable: false }
}

fn mappable(mut e: Entry) -> Entry {
    e.pdo_mappable = true;
    e
}

/// A PDO mapping entry: index, sub-index and length in bits (CiA 301 7.4.8.2).
pub fn mapping_value(index: u16, sub: u8, bits: u32) -> u32 {
    (u32::from(index) << 16) | (u32::from(sub) << 8) | bits
}

/// The driver current limit (A), the rated current of every drive.
pub const RATED_CURRENT_A: f64 = 10.0;
/// CiA 402 device type: profile 402, servo drive (additional information 0x0002).
pub const DEVICE_TYPE: u32 = 0x0002_0192;
/// Modes of operation: cyclic synchronous torque mode (CiA 402).
pub const MODE_CST: i8 = 10;

/// What a drive's PDOs carry: RPDO1 controlword + target torque; TPDO1 statusword + position
/// actual + torque actual; TPDO2 velocity actual + current actual.
pub const RPDO1: [(u16, u8, DataType); 2] = [(0x6040, 0, DataType::Unsigned16), (0x6071, 0, DataType::Integer16)];
pub const TPDO1: [(u16, u8, DataType); 3] =
    [(0x6041, 0, DataType::Unsigned16), (0x6064, 0, DataType::Integer32), (0x6077, 0, DataType::Integer16)];
pub const TPDO2: [(u16, u8, DataType); 2] = [(0x606C, 0, DataType::Integer32), (0x6078, 0, DataType::Integer16)];

fn pdo_communication(cob: &str) -> Vec<Entry> {
    use Access::*;
    use DataType::*;
    vec![
        entry("COB-ID", Unsigned32, Rw, cob),
        // 1: synchronous, every SYNC (the control period)
        entry("Transmission type", Unsigned8, Rw, 1),
    ]
}

fn pdo_mapping(objects: &[(u16, u8, DataType)]) -> Vec<Entry> {
    const NAMES: [&str; 8] = [
        "Mapped object 1",
        "Mapped object 2",
        "Mapped object 3",
        "Mapped object 4",
        "Mapped object 5",
        "Mapped object 6",
        "Mapped object 7",
        "Mapped object 8",
    ];
    objects
        .iter()
        .zip(NAMES)
        .map(|(&(i, s, t), name)| {
            entry(name, DataType::Unsigned32, Access::Rw, format!("0x{:08X}", mapping_value(i, s, t.bits())))
        })
        .collect()
}

/// The object dictionary of one drive whose motor has torque constant `kt` (N m/A).
pub fn dictionary(kt: f64) -> Vec<Object> {
    use Access::*;
    use DataType::*;
    let rated_torque_mnm = (kt * RATED_CURRENT_A * 1000.0).round() as u32;
    vec![
        Object::var(0x1000, entry("Device type", Unsigned32, Ro, format!("0x{DEVICE_TYPE:08X}"))),
        Object::var(0x1001, entry("Error register", Unsigned8, Ro, 0)),
        Object::var(0x1008, entry("Manufacturer device name", VisibleString, Const, "hexapod-fmu drive")),
        Object::var(0x1017, entry("Producer heartbeat time", Unsigned16, Rw, 100)),
        Object::record(
            0x1018,
            "Identity object",
            vec![
                entry("Vendor-ID", Unsigned32, Ro, 0),
                entry("Product code", Unsigned32, Ro, "0x00000402"),
                entry("Revision number", Unsigned32, Ro, "0x00010000"),
                entry("Serial number", Unsigned32, Ro, 0),
            ],
        ),
        Object::record(0x1400, "RPDO1 communication parameter", pdo_communication("$NODEID+0x200")),
        Object::record(0x1600, "RPDO1 mapping parameter", pdo_mapping(&RPDO1)),
        Object::record(0x1800, "TPDO1 communication parameter", pdo_communication("$NODEID+0x180")),
        Object::record(0x1801, "TPDO2 communication parameter", pdo_communication("$NODEID+0x280")),
        Object::record(0x1A00, "TPDO1 mapping parameter", pdo_mapping(&TPDO1)),
        Object::record(0x1A01, "TPDO2 mapping parameter", pdo_mapping(&TPDO2)),
        Object::var(0x6040, mappable(entry("Controlword", Unsigned16, Rw, 0))),
        Object::var(0x6041, mappable(entry("Statusword", Unsigned16, Ro, 0))),
        Object::var(0x6060, entry("Modes of operation", Integer8, Rw, MODE_CST)),
        Object::var(0x6061, entry("Modes of operation display", Integer8, Ro, MODE_CST)),
        Object::var(0x6064, mappable(entry("Position actual value", Integer32, Ro, 0))),
        Object::var(0x606C, mappable(entry("Velocity actual value", Integer32, Ro, 0))),
        Object::var(0x6071, mappable(entry("Target torque", Integer16, Rw, 0))),
        Object::var(0x6075, entry("Motor rated current", Unsigned32, Ro, (RATED_CURRENT_A * 1000.0) as u32)),
        Object::var(0x6076, entry("Motor rated torque", Unsigned32, Ro, rated_torque_mnm)),
        Object::var(0x6077, mappable(entry("Torque actual value", Integer16, Ro, 0))),
        Object::var(0x6078, mappable(entry("Current actual value", Integer16, Ro, 0))),
    ]
}

/// The EDS (CiA 306) of the drive dictionary `objects`.
pub fn eds(objects: &[Object]) -> String {
    let mut out = String::new();
    let w = &mut out;
    let _ =
        writeln!(w, "; Generated by can-bridge (can-bridge/src/canopen.rs); do not edit. `can-bridge eds` writes it.");
    let _ = writeln!(
        w,
        "; Units: torque objects in per mille of 0x6076 (K_t x 10 A), 0x6078 in per mille of 0x6075, 0x6064 in 1e-5 rad, 0x606C in 1e-5 rad/s."
    );
    let _ = writeln!(w, "\n[FileInfo]\nFileName=HexapodDrive.eds\nFileVersion=1\nFileRevision=0\nEDSVersion=4.0");
    let _ = writeln!(w, "Description=Motor driver of the hexapod robot as a CiA 402 drive (cyclic synchronous torque)");
    let _ = writeln!(w, "CreatedBy=hexapod-fmu developers");
    let _ = writeln!(
        w,
        "\n[DeviceInfo]\nVendorName=hexapod-fmu\nVendorNumber=0\nProductName=HexapodDrive\nProductNumber=0x402\nRevisionNumber=0x00010000"
    );
    let _ = writeln!(w, "BaudRate_10=0\nBaudRate_20=0\nBaudRate_50=0\nBaudRate_125=1\nBaudRate_250=1\nBaudRate_500=1");
    let _ = writeln!(w, "BaudRate_800=0\nBaudRate_1000=1\nSimpleBootUpMaster=0\nSimpleBootUpSlave=1\nGranularity=8");
    let _ = writeln!(w, "DynamicChannelsSupported=0\nGroupMessaging=0\nNrOfRXPDO=1\nNrOfTXPDO=2\nLSS_Supported=0");
    let _ = writeln!(
        w,
        "\n[DummyUsage]\nDummy0001=0\nDummy0002=0\nDummy0003=0\nDummy0004=0\nDummy0005=0\nDummy0006=0\nDummy0007=0"
    );
    for group in ["MandatoryObjects", "OptionalObjects", "ManufacturerObjects"] {
        let list: Vec<u16> = objects.iter().map(|o| o.index).filter(|&i| group_of(i) == group).collect();
        let _ = writeln!(w, "\n[{group}]\nSupportedObjects={}", list.len());
        for (k, i) in list.iter().enumerate() {
            let _ = writeln!(w, "{}=0x{i:04X}", k + 1);
        }
    }
    for o in objects {
        if o.record {
            let _ = writeln!(
                w,
                "\n[{:04X}]\nParameterName={}\nObjectType=0x9\nSubNumber={}",
                o.index,
                o.name,
                o.entries.len() + 1
            );
            let n = entry("Highest sub-index supported", DataType::Unsigned8, Access::Ro, o.entries.len());
            write_entry(w, &format!("{:04X}sub0", o.index), &n, 0x7);
            for (k, e) in o.entries.iter().enumerate() {
                write_entry(w, &format!("{:04X}sub{:X}", o.index, k + 1), e, 0x7);
            }
        } else {
            write_entry(w, &format!("{:04X}", o.index), &o.entries[0], 0x7);
        }
    }
    out
}

/// The EDS section an object is listed in (CiA 306 4.5.2).
fn group_of(index: u16) -> &'static str {
    match index {
        0x1000 | 0x1001 | 0x1018 => "MandatoryObjects",
        0x2000..=0x5FFF => "ManufacturerObjects",
        _ => "OptionalObjects",
    }
}

fn write_entry(w: &mut String, section: &str, e: &Entry, object_type: u8) {
    let _ = writeln!(
        w,
        "\n[{section}]\nParameterName={}\nObjectType=0x{object_type:X}\nDataType=0x{:04X}\nAccessType={}\nDefaultValue={}\nPDOMapping={}",
        e.name,
        e.data_type as u16,
        e.access.eds(),
        e.default,
        u8::from(e.pdo_mappable)
    );
}

/// SDO abort codes (CiA 301, Table 22) the server gives.
pub mod abort {
    /// Toggle bit not alternated.
    pub const TOGGLE: u32 = 0x0503_0000;
    /// Client/server command specifier not valid or unknown.
    pub const COMMAND: u32 = 0x0504_0001;
    /// Attempt to read a write-only object.
    pub const WRITE_ONLY: u32 = 0x0601_0001;
    /// Attempt to write a read-only object.
    pub const READ_ONLY: u32 = 0x0601_0002;
    /// Object does not exist in the object dictionary.
    pub const NO_OBJECT: u32 = 0x0602_0000;
    /// Data type does not match, length of service parameter does not match.
    pub const LENGTH: u32 = 0x0607_0010;
    /// Sub-index does not exist.
    pub const NO_SUB_INDEX: u32 = 0x0609_0011;
}

/// One value of a node's dictionary.
#[derive(Debug, Clone, PartialEq)]
struct Slot {
    data_type: DataType,
    access: Access,
    /// The value, little-endian, as many bytes as the type has (a string: its bytes).
    bytes: Vec<u8>,
}

/// A segmented upload in progress.
#[derive(Debug, Clone, PartialEq)]
struct Upload {
    data: Vec<u8>,
    sent: usize,
    toggle: bool,
}

/// The SDO server of one node (CiA 301 7.2.4.3): expedited upload and download, segmented
/// upload (for values longer than 4 bytes), and the abort codes of [`abort`]. It answers each
/// 8-byte request of the client with one 8-byte response; the bus is the caller's.
#[derive(Debug, Clone)]
pub struct SdoServer {
    values: std::collections::BTreeMap<(u16, u8), Slot>,
    upload: Option<Upload>,
}

/// A default value as the EDS writes it, for node `node`: decimal, 0x-hex, or `$NODEID+...`.
fn parse_default(text: &str, node: u8) -> Option<i64> {
    let (base, rest) = match text.strip_prefix("$NODEID+") {
        Some(rest) => (i64::from(node), rest),
        None => (0, text),
    };
    let v = match rest.strip_prefix("0x") {
        Some(hex) => i64::from_str_radix(hex, 16).ok()?,
        None => rest.parse().ok()?,
    };
    Some(base + v)
}

impl SdoServer {
    /// The server of node `node` (1..=127) with the dictionary `objects` at its defaults.
    pub fn new(objects: &[Object], node: u8) -> SdoServer {
        let mut values = std::collections::BTreeMap::new();
        let slot = |e: &Entry| {
            let bytes = match e.data_type {
                DataType::VisibleString => e.default.as_bytes().to_vec(),
                t => {
                    let v = parse_default(&e.default, node).unwrap_or(0);
                    v.to_le_bytes()[..(t.bits() / 8) as usize].to_vec()
                }
            };
            Slot { data_type: e.data_type, access: e.access, bytes }
        };
        for o in objects {
            if o.record {
                let n = entry("Highest sub-index supported", DataType::Unsigned8, Access::Ro, o.entries.len());
                values.insert((o.index, 0), slot(&n));
                for (k, e) in o.entries.iter().enumerate() {
                    values.insert((o.index, k as u8 + 1), slot(e));
                }
            } else {
                values.insert((o.index, 0), slot(&o.entries[0]));
            }
        }
        SdoServer { values, upload: None }
    }

    /// The value of an entry, little-endian bytes.
    pub fn get(&self, index: u16, sub: u8) -> Option<&[u8]> {
        self.values.get(&(index, sub)).map(|s| s.bytes.as_slice())
    }

    /// The server's side of an entry (a drive updating its actual values): `bytes` must have
    /// the entry's size. Returns whether it was set.
    pub fn set(&mut self, index: u16, sub: u8, bytes: &[u8]) -> bool {
        match self.values.get_mut(&(index, sub)) {
            Some(s) if s.bytes.len() == bytes.len() => {
                s.bytes.copy_from_slice(bytes);
                true
            }
            _ => false,
        }
    }

    fn find(&self, index: u16, sub: u8) -> Result<&Slot, u32> {
        match self.values.get(&(index, sub)) {
            Some(s) => Ok(s),
            None if self.values.keys().any(|&(i, _)| i == index) => Err(abort::NO_SUB_INDEX),
            None => Err(abort::NO_OBJECT),
        }
    }

    /// Answer one request.
    pub fn request(&mut self, req: &[u8; 8]) -> [u8; 8] {
        let index = u16::from_le_bytes([req[1], req[2]]);
        let sub = req[3];
        let abort_with = |code: u32| {
            let mut r = [0x80, req[1], req[2], req[3], 0, 0, 0, 0];
            r[4..].copy_from_slice(&code.to_le_bytes());
            r
        };
        match req[0] >> 5 {
            // initiate download
            1 => {
                let expedited = req[0] & 0x02 != 0;
                let sized = req[0] & 0x01 != 0;
                let slot = match self.find(index, sub) {
                    Ok(s) => s,
                    Err(code) => return abort_with(code),
                };
                if slot.access != Access::Rw {
                    return abort_with(abort::READ_ONLY);
                }
                if !expedited {
                    // no object of ours takes more than 4 bytes: a segmented download is never needed
                    return abort_with(abort::LENGTH);
                }
                let n = if sized { 4 - usize::from((req[0] >> 2) & 0x03) } else { slot.bytes.len() };
                if n != slot.bytes.len() {
                    return abort_with(abort::LENGTH);
                }
                let data = req[4..4 + n].to_vec();
                self.upload = None;
                if let Some(s) = self.values.get_mut(&(index, sub)) {
                    s.bytes = data;
                }
                [0x60, req[1], req[2], req[3], 0, 0, 0, 0]
            }
            // initiate upload
            2 => {
                let slot = match self.find(index, sub) {
                    Ok(s) => s,
                    Err(code) => return abort_with(code),
                };
                let data = slot.bytes.clone();
                let mut r = [0u8, req[1], req[2], req[3], 0, 0, 0, 0];
                if data.len() <= 4 {
                    r[0] = 0x43 | (((4 - data.len()) as u8) << 2);
                    r[4..4 + data.len()].copy_from_slice(&data);
                    self.upload = None;
                } else {
                    r[0] = 0x41;
                    r[4..].copy_from_slice(&(data.len() as u32).to_le_bytes());
                    self.upload = Some(Upload { data, sent: 0, toggle: false });
                }
                r
            }
            // upload segment
            3 => {
                let toggle = req[0] & 0x10 != 0;
                let Some(up) = self.upload.as_mut() else { return abort_with(abort::COMMAND) };
                if toggle != up.toggle {
                    self.upload = None;
                    return abort_with(abort::TOGGLE);
                }
                let chunk = (up.data.len() - up.sent).min(7);
                let last = up.sent + chunk == up.data.len();
                let mut r = [0u8; 8];
                r[0] = (u8::from(toggle) << 4) | (((7 - chunk) as u8) << 1) | u8::from(last);
                r[1..1 + chunk].copy_from_slice(&up.data[up.sent..up.sent + chunk]);
                up.sent += chunk;
                up.toggle = !up.toggle;
                if last {
                    self.upload = None;
                }
                r
            }
            // abort from the client: nothing to answer but drop the transfer
            4 => {
                self.upload = None;
                [0; 8]
            }
            _ => abort_with(abort::COMMAND),
        }
    }
}

/// NMT states of a node (CiA 301 7.3.2), with the byte its heartbeat carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NmtState {
    PreOperational = 0x7F,
    Operational = 0x05,
    Stopped = 0x04,
}

/// COB-IDs of the predefined connection set.
pub const NMT_COB: u32 = 0x000;
pub const SDO_RX_COB: u32 = 0x600;
pub const SDO_TX_COB: u32 = 0x580;
pub const HEARTBEAT_COB: u32 = 0x700;

/// One drive node on the bus: NMT slave, heartbeat producer and SDO server (the PDOs and the
/// CiA 402 state machine are not built yet). Frames in, frames out: the bus is the caller's.
#[derive(Debug, Clone)]
pub struct DriveNode {
    pub id: u8,
    pub state: NmtState,
    objects: Vec<Object>,
    pub sdo: SdoServer,
}

impl DriveNode {
    /// A node after power-on; [`DriveNode::boot`] gives its boot-up message.
    pub fn new(objects: &[Object], id: u8) -> DriveNode {
        DriveNode { id, state: NmtState::PreOperational, objects: objects.to_vec(), sdo: SdoServer::new(objects, id) }
    }

    /// The boot-up message (CiA 301: the heartbeat COB-ID with state 0), after which the node
    /// is pre-operational.
    pub fn boot(&mut self) -> (u32, Vec<u8>) {
        self.state = NmtState::PreOperational;
        (HEARTBEAT_COB + u32::from(self.id), vec![0])
    }

    /// The heartbeat frame now.
    pub fn heartbeat(&self) -> (u32, Vec<u8>) {
        (HEARTBEAT_COB + u32::from(self.id), vec![self.state as u8])
    }

    /// The producer heartbeat time (0x1017), s; 0: none.
    pub fn heartbeat_period(&self) -> f64 {
        self.sdo.get(0x1017, 0).map_or(0.0, |b| f64::from(u16::from_le_bytes([b[0], b[1]])) * 1e-3)
    }

    /// A received frame; returns the frames to send.
    pub fn on_frame(&mut self, cob: u32, data: &[u8]) -> Vec<(u32, Vec<u8>)> {
        if cob == NMT_COB && data.len() == 2 && (data[1] == 0 || data[1] == self.id) {
            match data[0] {
                0x01 => self.state = NmtState::Operational,
                0x02 => self.state = NmtState::Stopped,
                0x80 => self.state = NmtState::PreOperational,
                // reset node: the dictionary back to its defaults; reset communication: only the
                // communication objects, which here are all the writable ones but the drive's
                0x81 => {
                    self.sdo = SdoServer::new(&self.objects, self.id);
                    return vec![self.boot()];
                }
                0x82 => return vec![self.boot()],
                _ => {}
            }
            return Vec::new();
        }
        // SDO in pre-operational and operational only
        if cob == SDO_RX_COB + u32::from(self.id) && self.state != NmtState::Stopped {
            let Ok(req) = <[u8; 8]>::try_from(data) else { return Vec::new() };
            let r = self.sdo.request(&req);
            if r == [0; 8] && req[0] >> 5 == 4 {
                return Vec::new(); // the client's abort is not answered
            }
            return vec![(SDO_TX_COB + u32::from(self.id), r.to_vec())];
        }
        Vec::new()
    }
}

/// The shipped EDS (K_t = 1 N m/A, Sec. 5's torque constant and the plant's default).
pub const SHIPPED_EDS: &str = include_str!("../eds/HexapodDrive.eds");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_eds_is_what_the_dictionary_generates() {
        // as modelDescription/ is for the FMUs: `can-bridge eds --out can-bridge/eds/HexapodDrive.eds`
        assert_eq!(SHIPPED_EDS, eds(&dictionary(1.0)), "can-bridge/eds/HexapodDrive.eds is stale");
    }

    #[test]
    fn pdo_mappings_fit_their_frames_and_name_mappable_objects() {
        let od = dictionary(1.0);
        for pdo in [&RPDO1[..], &TPDO1[..], &TPDO2[..]] {
            let bits: u32 = pdo.iter().map(|(_, _, t)| t.bits()).sum();
            assert!(bits <= 64, "{bits} bits");
            for (i, _, t) in pdo {
                let o = od.iter().find(|o| o.index == *i).expect("mapped object in the dictionary");
                assert!(o.entries[0].pdo_mappable && o.entries[0].data_type == *t, "{i:04X}");
            }
        }
        assert_eq!(mapping_value(0x6040, 0, 16), 0x6040_0010);
        let rated = od.iter().find(|o| o.index == 0x6076).unwrap();
        assert_eq!(rated.entries[0].default, "10000");
    }

    fn server() -> SdoServer {
        SdoServer::new(&dictionary(1.0), 5)
    }

    fn req(cmd: u8, index: u16, sub: u8, data: [u8; 4]) -> [u8; 8] {
        let i = index.to_le_bytes();
        [cmd, i[0], i[1], sub, data[0], data[1], data[2], data[3]]
    }

    fn abort_code(r: &[u8; 8]) -> Option<u32> {
        (r[0] == 0x80).then(|| u32::from_le_bytes([r[4], r[5], r[6], r[7]]))
    }

    #[test]
    fn expedited_upload_and_download() {
        let mut s = server();
        // 0x1000, 4 bytes: scs 2, expedited, size indicated, n = 0
        let r = s.request(&req(0x40, 0x1000, 0, [0; 4]));
        assert_eq!(r[0], 0x43);
        assert_eq!(u32::from_le_bytes([r[4], r[5], r[6], r[7]]), DEVICE_TYPE);
        // 0x6060 (INTEGER8): one byte, n = 3
        assert_eq!(s.request(&req(0x40, 0x6060, 0, [0; 4]))[..5], [0x4F, 0x60, 0x60, 0, MODE_CST as u8]);
        // RPDO1's COB-ID for node 5
        let r = s.request(&req(0x40, 0x1400, 1, [0; 4]));
        assert_eq!(u32::from_le_bytes([r[4], r[5], r[6], r[7]]), 0x205);
        // write the controlword (2 bytes: 0x2B) and read it back
        assert_eq!(s.request(&req(0x2B, 0x6040, 0, [0x0F, 0, 0, 0]))[0], 0x60);
        assert_eq!(s.get(0x6040, 0), Some(&[0x0F, 0][..]));
        assert_eq!(s.request(&req(0x40, 0x6040, 0, [0; 4]))[..6], [0x4B, 0x40, 0x60, 0, 0x0F, 0]);
    }

    #[test]
    fn segmented_upload_of_the_device_name() {
        let mut s = server();
        let r = s.request(&req(0x40, 0x1008, 0, [0; 4]));
        assert_eq!(r[0], 0x41);
        let size = u32::from_le_bytes([r[4], r[5], r[6], r[7]]) as usize;
        let mut text = Vec::new();
        let mut toggle = 0u8;
        loop {
            let r = s.request(&[0x60 | toggle << 4, 0, 0, 0, 0, 0, 0, 0]);
            assert_eq!(r[0] >> 5, 0, "upload segment response");
            assert_eq!((r[0] >> 4) & 1, toggle);
            let n = 7 - usize::from((r[0] >> 1) & 0x07);
            text.extend_from_slice(&r[1..1 + n]);
            toggle ^= 1;
            if r[0] & 1 == 1 {
                break;
            }
        }
        assert_eq!(text.len(), size);
        assert_eq!(String::from_utf8(text).unwrap(), "hexapod-fmu drive");
        // a segment request without an upload in progress
        assert_eq!(abort_code(&s.request(&[0x60, 0, 0, 0, 0, 0, 0, 0])), Some(abort::COMMAND));
    }

    #[test]
    fn bad_requests_are_aborted_with_their_codes() {
        let mut s = server();
        assert_eq!(abort_code(&s.request(&req(0x40, 0x2000, 0, [0; 4]))), Some(abort::NO_OBJECT));
        assert_eq!(abort_code(&s.request(&req(0x40, 0x1018, 9, [0; 4]))), Some(abort::NO_SUB_INDEX));
        // the statusword is read-only; a 4-byte write into the 2-byte controlword is refused
        assert_eq!(abort_code(&s.request(&req(0x2B, 0x6041, 0, [1, 0, 0, 0]))), Some(abort::READ_ONLY));
        assert_eq!(abort_code(&s.request(&req(0x23, 0x6040, 0, [1, 0, 0, 0]))), Some(abort::LENGTH));
        assert_eq!(s.get(0x6040, 0), Some(&[0, 0][..]), "nothing written");
        assert_eq!(abort_code(&s.request(&req(0xE0, 0x1000, 0, [0; 4]))), Some(abort::COMMAND));
        // a toggle bit that does not alternate ends the transfer
        s.request(&req(0x40, 0x1008, 0, [0; 4]));
        s.request(&[0x60, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(abort_code(&s.request(&[0x60, 0, 0, 0, 0, 0, 0, 0])), Some(abort::TOGGLE));
    }

    #[test]
    fn nmt_states_heartbeat_and_sdo_of_a_node() {
        let mut n = DriveNode::new(&dictionary(1.0), 5);
        assert_eq!(n.boot(), (0x705, vec![0]));
        assert_eq!(n.heartbeat(), (0x705, vec![0x7F]));
        assert_eq!(n.heartbeat_period(), 0.1);
        // start all nodes, then stop node 5
        assert!(n.on_frame(NMT_COB, &[0x01, 0]).is_empty());
        assert_eq!(n.state, NmtState::Operational);
        let up = req(0x40, 0x1000, 0, [0; 4]);
        assert_eq!(n.on_frame(0x605, &up)[0].0, 0x585);
        assert!(n.on_frame(NMT_COB, &[0x02, 6]).is_empty() && n.state == NmtState::Operational);
        n.on_frame(NMT_COB, &[0x02, 5]);
        assert_eq!(n.state, NmtState::Stopped);
        assert!(n.on_frame(0x605, &up).is_empty(), "no SDO when stopped");
        // a written heartbeat time, then reset node: defaults and a boot-up message
        n.on_frame(NMT_COB, &[0x80, 5]);
        n.on_frame(0x605, &req(0x2B, 0x1017, 0, [0xF4, 0x01, 0, 0]));
        assert_eq!(n.heartbeat_period(), 0.5);
        assert_eq!(n.on_frame(NMT_COB, &[0x81, 5]), vec![(0x705, vec![0])]);
        assert_eq!((n.state, n.heartbeat_period()), (NmtState::PreOperational, 0.1));
    }
}
