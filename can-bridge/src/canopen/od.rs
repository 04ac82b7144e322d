//! The object dictionary of one drive, written once here, and its EDS file (CiA 306) generated
//! from it. Everything else (the SDO server, the PDOs, the bridge's EDS check) reads this table.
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
    /// VAR: one entry; RECORD: the entries of sub-indices 1 and up.
    pub entries: Vec<Entry>,
    pub record: bool,
    /// A RECORD's sub-index 0 when it is not the generated "highest sub-index supported" (a PDO
    /// mapping's number of mapped objects, which a master writes).
    count: Option<Entry>,
}

impl Object {
    fn var(index: u16, e: Entry) -> Object {
        Object { index, name: e.name, entries: vec![e], record: false, count: None }
    }

    fn record(index: u16, name: &'static str, entries: Vec<Entry>) -> Object {
        Object { index, name, entries, record: true, count: None }
    }

    /// A RECORD's sub-index 0.
    pub fn sub0(&self) -> Entry {
        self.count.clone().unwrap_or_else(|| {
            entry("Highest sub-index supported", DataType::Unsigned8, Access::Ro, self.entries.len())
        })
    }
}

pub(crate) fn entry(name: &'static str, data_type: DataType, access: Access, default: impl ToString) -> Entry {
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

/// The rated current of every drive (A): the driver's 10 A limit.
pub const RATED_CURRENT_A: f64 = 10.0;
/// One per mille of the rated torque or current, in A of motor current (10 mA).
pub const AMPS_PER_MILLE: f64 = RATED_CURRENT_A / 1000.0;
/// 0x6064 position actual: rad per increment.
pub const RAD_PER_INC: f64 = 1e-5;

/// 0x6072 max torque of a drive limited to `current_limit` A (per mille of the rated torque).
pub fn max_torque_per_mille(current_limit: f64) -> u16 {
    (current_limit.clamp(0.0, RATED_CURRENT_A) / AMPS_PER_MILLE).round() as u16
}
/// CiA 402 device type: profile 402, servo drive (additional information 0x0002).
pub const DEVICE_TYPE: u32 = 0x0002_0192;
/// Modes of operation: cyclic synchronous torque mode (CiA 402).
pub const MODE_CST: i8 = 10;
/// 0x6502 supported drive modes: cyclic synchronous torque only (bit 9).
pub const SUPPORTED_DRIVE_MODES: u32 = 1 << 9;

/// What a drive's PDOs carry: RPDO1 controlword + target torque; TPDO1 statusword + position
/// actual + torque actual; TPDO2 velocity actual + current actual.
pub const RPDO1: [(u16, u8, DataType); 2] = [(0x6040, 0, DataType::Unsigned16), (0x6071, 0, DataType::Integer16)];
pub const TPDO1: [(u16, u8, DataType); 3] =
    [(0x6041, 0, DataType::Unsigned16), (0x6064, 0, DataType::Integer32), (0x6077, 0, DataType::Integer16)];
pub const TPDO2: [(u16, u8, DataType); 2] = [(0x606C, 0, DataType::Integer32), (0x6078, 0, DataType::Integer16)];

/// TPDO2 (velocity and current actual, read by no FMU input) goes with every tenth SYNC.
pub const TPDO2_EVERY: u8 = 10;
/// The producer heartbeat time 0x1017, s.
pub const HEARTBEAT_TIME_S: f64 = 0.1;

/// A PDO's communication parameter: its COB-ID and its transmission type, synchronous with
/// every `every`-th SYNC (CiA 301: types 1..=240; the drive implements only these).
fn pdo_communication(cob: &str, every: u8) -> Vec<Entry> {
    use Access::*;
    use DataType::*;
    vec![
        // bit 31 set: the PDO is not valid (not sent, not taken)
        entry("COB-ID", Unsigned32, Rw, cob),
        entry("Transmission type", Unsigned8, Ro, every),
    ]
}

/// A PDO's mapping parameter (CiA 301 7.4.8.2): eight entries, the first ones `objects` and
/// the others empty, and sub-index 0 their number. All writable: a master may map other
/// objects (the rules: [`super::pdo`]).
fn pdo_mapping(index: u16, name: &'static str, objects: &[(u16, u8, DataType)]) -> Object {
    const NAMES: [&str; super::pdo::MAX_MAPPED as usize] = [
        "Mapped object 1",
        "Mapped object 2",
        "Mapped object 3",
        "Mapped object 4",
        "Mapped object 5",
        "Mapped object 6",
        "Mapped object 7",
        "Mapped object 8",
    ];
    let entries = NAMES
        .iter()
        .enumerate()
        .map(|(k, &name)| {
            let value = objects.get(k).map_or(0, |&(i, s, t)| mapping_value(i, s, t.bits()));
            entry(name, DataType::Unsigned32, Access::Rw, format!("0x{value:08X}"))
        })
        .collect();
    let count = entry("Number of mapped objects", DataType::Unsigned8, Access::Rw, objects.len());
    Object { index, name, entries, record: true, count: Some(count) }
}

/// The object dictionary of one drive whose motor has torque constant `kt` (N m/A) and whose
/// current is limited to `current_limit` (A; the mapping's driver limit, at most the rated
/// 10 A): the max torque 0x6072 in per mille of the rated torque.
pub fn dictionary(kt: f64, current_limit: f64) -> Vec<Object> {
    use Access::*;
    use DataType::*;
    let rated_torque_mnm = (kt * RATED_CURRENT_A * 1000.0).round() as u32;
    let max_torque = max_torque_per_mille(current_limit);
    vec![
        Object::var(0x1000, entry("Device type", Unsigned32, Ro, format!("0x{DEVICE_TYPE:08X}"))),
        Object::var(0x1001, entry("Error register", Unsigned8, Ro, 0)),
        Object::var(0x1008, entry("Manufacturer device name", VisibleString, Const, "hexapod-fmu drive")),
        Object::var(0x1017, entry("Producer heartbeat time", Unsigned16, Rw, (HEARTBEAT_TIME_S * 1e3) as u16)),
        // 0: SYNC without a counter; 2..=240: the SYNC carries a counter 1..=value, checked
        Object::var(0x1019, entry("Synchronous counter overflow value", Unsigned8, Rw, 0)),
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
        Object::record(0x1400, "RPDO1 communication parameter", pdo_communication("$NODEID+0x200", 1)),
        pdo_mapping(0x1600, "RPDO1 mapping parameter", &RPDO1),
        Object::record(0x1800, "TPDO1 communication parameter", pdo_communication("$NODEID+0x180", 1)),
        Object::record(0x1801, "TPDO2 communication parameter", pdo_communication("$NODEID+0x280", TPDO2_EVERY)),
        pdo_mapping(0x1A00, "TPDO1 mapping parameter", &TPDO1),
        pdo_mapping(0x1A01, "TPDO2 mapping parameter", &TPDO2),
        Object::var(0x603F, mappable(entry("Error code", Unsigned16, Ro, 0))),
        Object::var(0x6040, mappable(entry("Controlword", Unsigned16, Rw, 0))),
        Object::var(0x6041, mappable(entry("Statusword", Unsigned16, Ro, 0x0040))),
        // 6: on a quick stop the torque goes to zero at once and the drive stays in quick stop
        // active until enable operation or disable voltage
        Object::var(0x605A, entry("Quick stop option code", Integer16, Ro, 6)),
        Object::var(0x6060, entry("Modes of operation", Integer8, Rw, MODE_CST)),
        Object::var(0x6061, entry("Modes of operation display", Integer8, Ro, MODE_CST)),
        Object::var(0x6064, mappable(entry("Position actual value", Integer32, Ro, 0))),
        Object::var(0x606C, mappable(entry("Velocity actual value", Integer32, Ro, 0))),
        Object::var(0x6071, mappable(entry("Target torque", Integer16, Rw, 0))),
        Object::var(0x6072, entry("Max torque", Unsigned16, Ro, max_torque)),
        Object::var(0x6075, entry("Motor rated current", Unsigned32, Ro, (RATED_CURRENT_A * 1000.0) as u32)),
        Object::var(0x6076, entry("Motor rated torque", Unsigned32, Ro, rated_torque_mnm)),
        Object::var(0x6077, mappable(entry("Torque actual value", Integer16, Ro, 0))),
        Object::var(0x6078, mappable(entry("Current actual value", Integer16, Ro, 0))),
        // bit 9: cyclic synchronous torque, the one mode built (CiA 402's bit assignment)
        Object::var(0x6502, entry("Supported drive modes", Unsigned32, Ro, format!("0x{SUPPORTED_DRIVE_MODES:08X}"))),
    ]
}

/// `objects` with its PDO mappings fixed (read-only, as some drives have them), for tests of a
/// master against such a drive; `tpdo1` replaces TPDO1's default objects.
#[cfg(test)]
pub(crate) fn with_fixed_mappings(mut objects: Vec<Object>, tpdo1: &[(u16, u8, DataType)]) -> Vec<Object> {
    for o in objects.iter_mut().filter(|o| o.count.is_some()) {
        if o.index == 0x1A00 {
            *o = pdo_mapping(o.index, o.name, tpdo1);
        }
        if let Some(count) = o.count.as_mut() {
            count.access = Access::Ro;
        }
        for e in &mut o.entries {
            e.access = Access::Ro;
        }
    }
    objects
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
            write_entry(w, &format!("{:04X}sub0", o.index), &o.sub0(), 0x7);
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

/// The shipped EDS (K_t = 1 N m/A, Sec. 5's torque constant and the plant's default; the 10 A
/// limit of the shipped mappings).
pub const SHIPPED_EDS: &str = include_str!("../../eds/HexapodDrive.eds");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_eds_is_what_the_dictionary_generates() {
        // as modelDescription/ is for the FMUs: `can-bridge eds --out can-bridge/eds/HexapodDrive.eds`
        assert_eq!(SHIPPED_EDS, eds(&dictionary(1.0, 10.0)), "can-bridge/eds/HexapodDrive.eds is stale");
    }

    #[test]
    fn pdo_mappings_fit_their_frames_and_name_mappable_objects() {
        let od = dictionary(1.0, 10.0);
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
}
