//! The PDOs' configuration in a drive's dictionary (CiA 301 7.4.8): what each PDO carries,
//! read from its mapping parameter, and the rules for a master that maps other objects by SDO
//! (dynamic mapping). CiA 301's procedure, which python-canopen's `PdoMap.save`, CANopenNode
//! and the usual masters follow:
//!
//! 1. make the PDO invalid: bit 31 of its COB-ID (communication parameter sub-index 1);
//! 2. set the mapping's sub-index 0 (the number of mapped objects) to 0;
//! 3. write the entries (index << 16 | sub-index << 8 | length in bits);
//! 4. set sub-index 0 to their number: the drive checks them here;
//! 5. make the PDO valid again.
//!
//! What is refused, and with which SDO abort code: a mapping written while its PDO is valid,
//! or an entry while sub-index 0 is not 0 (0x06010000 unsupported access); an entry naming an
//! object that does not exist, may not be mapped, has another length, or (RPDO) cannot be
//! written (0x06040041); more than 8 entries or more than 64 bits (0x06040042); a COB-ID that
//! changes while the PDO is valid, or a 29-bit one (0x06090030). Only synchronous
//! transmission is implemented, so the transmission types are read-only (as the EDS says).

use super::od::{Access, mapping_value};
use super::sdo::{SdoServer, abort};

/// The drive's PDOs: (communication parameter, mapping parameter).
pub const RPDOS: [(u16, u16); 1] = [(0x1400, 0x1600)];
pub const TPDOS: [(u16, u16); 2] = [(0x1800, 0x1A00), (0x1801, 0x1A01)];
/// Entries of a mapping parameter (sub-indices 1..=8).
pub const MAX_MAPPED: u8 = 8;

/// One mapped object: index, sub-index and its size in bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Mapped {
    pub index: u16,
    pub sub: u8,
    pub bytes: usize,
}

impl Mapped {
    fn of(entry: u32) -> Mapped {
        Mapped { index: (entry >> 16) as u16, sub: (entry >> 8) as u8, bytes: (entry & 0xFF) as usize / 8 }
    }
}

/// The objects the PDO whose mapping parameter is `mapping` carries, in order.
pub fn mapped(sdo: &SdoServer, mapping: u16) -> Vec<Mapped> {
    let n = (sdo.get_u32(mapping, 0) as u8).min(MAX_MAPPED);
    (1..=n).map(|s| Mapped::of(sdo.get_u32(mapping, s))).collect()
}

/// The length of a PDO's frame, bytes.
pub fn length(sdo: &SdoServer, mapping: u16) -> usize {
    mapped(sdo, mapping).iter().map(|m| m.bytes).sum()
}

/// What the drive's PDOs carry, read from the dictionary once per change of a mapping (not per
/// frame).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Maps {
    pub rpdo: Vec<Mapped>,
    /// The RPDO's length, bytes.
    pub rpdo_length: usize,
    pub tpdo: [Vec<Mapped>; 2],
}

impl Maps {
    pub fn of(sdo: &SdoServer) -> Maps {
        let rpdo = mapped(sdo, RPDOS[0].1);
        let rpdo_length = rpdo.iter().map(|m| m.bytes).sum();
        Maps { rpdo, rpdo_length, tpdo: TPDOS.map(|(_, mapping)| mapped(sdo, mapping)) }
    }

    /// Is `index` one of the mapping parameters (a write to it may change what a PDO carries)?
    pub fn is_mapping(index: u16) -> bool {
        RPDOS.iter().chain(&TPDOS).any(|&(_, mapping)| mapping == index)
    }
}

fn is_valid(cob_id: u32) -> bool {
    cob_id & 0x8000_0000 == 0
}

/// May `entry` be mapped into an RPDO (`receive`) or a TPDO?
fn mappable(sdo: &SdoServer, entry: u32, receive: bool) -> bool {
    let m = Mapped::of(entry);
    sdo.entry(m.index, m.sub).is_some_and(|(t, access, pdo)| {
        pdo && mapping_value(m.index, m.sub, t.bits()) == entry && (!receive || access == Access::Rw)
    })
}

/// The rules of CiA 301 for a master's SDO write of `data` into `index`/`sub` (the module's
/// doc); the abort code of a write that breaks one. Other objects pass.
pub fn check_write(sdo: &SdoServer, index: u16, sub: u8, data: &[u8]) -> Result<(), u32> {
    let mut le = [0u8; 4];
    le[..data.len().min(4)].copy_from_slice(&data[..data.len().min(4)]);
    let value = u32::from_le_bytes(le);
    let pdos = || RPDOS.iter().map(|p| (p, true)).chain(TPDOS.iter().map(|p| (p, false)));
    if let Some(((comm, _), _)) = pdos().find(|((comm, _), _)| *comm == index) {
        let old = sdo.get_u32(*comm, 1);
        let changed = value & 0x7FF != old & 0x7FF;
        if sub == 1 && (value & (1 << 29) != 0 || (is_valid(old) && is_valid(value) && changed)) {
            return Err(abort::VALUE_RANGE);
        }
        return Ok(());
    }
    let Some(((comm, mapping), receive)) = pdos().find(|((_, mapping), _)| *mapping == index) else {
        return Ok(());
    };
    if is_valid(sdo.get_u32(*comm, 1)) {
        return Err(abort::UNSUPPORTED_ACCESS);
    }
    if sub != 0 {
        if sdo.get_u32(*mapping, 0) != 0 {
            return Err(abort::UNSUPPORTED_ACCESS);
        }
        // an empty entry (0) may be written; it is checked once it is counted
        return if value == 0 || mappable(sdo, value, receive) { Ok(()) } else { Err(abort::NOT_MAPPABLE) };
    }
    if value > u32::from(MAX_MAPPED) {
        return Err(abort::MAPPING_LENGTH);
    }
    let entries: Vec<u32> = (1..=value as u8).map(|s| sdo.get_u32(*mapping, s)).collect();
    if !entries.iter().all(|&e| mappable(sdo, e, receive)) {
        return Err(abort::NOT_MAPPABLE);
    }
    if entries.iter().map(|&e| Mapped::of(e).bytes).sum::<usize>() > 8 {
        return Err(abort::MAPPING_LENGTH);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::od::dictionary;
    use super::super::sdo::download_request;
    use super::*;

    /// The server's answer to a checked download: `None` when written, else the abort code.
    fn write(sdo: &mut SdoServer, index: u16, sub: u8, data: &[u8]) -> Option<u32> {
        let r = sdo.request_checked(&download_request(index, sub, data), check_write);
        (r[0] == 0x80).then(|| u32::from_le_bytes([r[4], r[5], r[6], r[7]]))
    }

    #[test]
    fn the_default_mappings_are_the_drive_s_pdos() {
        let sdo = SdoServer::new(&dictionary(1.0, 10.0), 5);
        let objects = |m| mapped(&sdo, m).iter().map(|m| m.index).collect::<Vec<_>>();
        assert_eq!(objects(0x1600), [0x6040, 0x6071]);
        assert_eq!(objects(0x1A00), [0x6041, 0x6064, 0x6077]);
        assert_eq!((length(&sdo, 0x1600), length(&sdo, 0x1A00), length(&sdo, 0x1A01)), (4, 8, 6));
    }

    #[test]
    fn cia_301_s_procedure_remaps_a_pdo_and_each_broken_rule_is_refused() {
        let mut sdo = SdoServer::new(&dictionary(1.0, 10.0), 5);
        let u32le = |v: u32| v.to_le_bytes();
        // the PDO is valid: its mapping may not be touched, nor its COB-ID changed
        assert_eq!(write(&mut sdo, 0x1A00, 0, &[0]), Some(abort::UNSUPPORTED_ACCESS));
        assert_eq!(write(&mut sdo, 0x1800, 1, &u32le(0x186)), Some(abort::VALUE_RANGE));
        assert_eq!(write(&mut sdo, 0x1800, 1, &u32le(0x2000_0185)), Some(abort::VALUE_RANGE), "29-bit");
        // 1. invalid (python-canopen also sets bit 30, no RTR)
        assert_eq!(write(&mut sdo, 0x1800, 1, &u32le(0xC000_0185)), None);
        // an entry while the count is not 0
        assert_eq!(write(&mut sdo, 0x1A00, 1, &u32le(0x6041_0010)), Some(abort::UNSUPPORTED_ACCESS));
        // 2. count 0, 3. entries: statusword and velocity actual; a wrong length, an object
        // that may not be mapped and one that does not exist are refused
        assert_eq!(write(&mut sdo, 0x1A00, 0, &[0]), None);
        assert_eq!(write(&mut sdo, 0x1A00, 1, &u32le(0x6041_0020)), Some(abort::NOT_MAPPABLE));
        assert_eq!(write(&mut sdo, 0x1A00, 1, &u32le(0x6072_0010)), Some(abort::NOT_MAPPABLE));
        assert_eq!(write(&mut sdo, 0x1A00, 1, &u32le(0x2000_0010)), Some(abort::NOT_MAPPABLE));
        assert_eq!(write(&mut sdo, 0x1A00, 1, &u32le(0x6041_0010)), None);
        assert_eq!(write(&mut sdo, 0x1A00, 2, &u32le(0x606C_0020)), None);
        // 4. the count (a mapping has 8 entries at most)
        assert_eq!(write(&mut sdo, 0x1A00, 0, &[9]), Some(abort::MAPPING_LENGTH));
        assert_eq!(write(&mut sdo, 0x1A00, 0, &[2]), None);
        assert_eq!(
            mapped(&sdo, 0x1A00).iter().map(|m| (m.index, m.bytes)).collect::<Vec<_>>(),
            [(0x6041, 2), (0x606C, 4)]
        );
        // 5. valid again, with its COB-ID
        assert_eq!(write(&mut sdo, 0x1800, 1, &u32le(0x4000_0185)), None);
        // more than 64 bits: four 32-bit objects
        write(&mut sdo, 0x1801, 1, &u32le(0x8000_0285));
        write(&mut sdo, 0x1A01, 0, &[0]);
        for s in 1..=3 {
            assert_eq!(write(&mut sdo, 0x1A01, s, &u32le(0x606C_0020)), None);
        }
        assert_eq!(write(&mut sdo, 0x1A01, 0, &[3]), Some(abort::MAPPING_LENGTH));
        // an RPDO maps only what a master may write: not the statusword
        write(&mut sdo, 0x1400, 1, &u32le(0x8000_0205));
        write(&mut sdo, 0x1600, 0, &[0]);
        assert_eq!(write(&mut sdo, 0x1600, 1, &u32le(0x6041_0010)), Some(abort::NOT_MAPPABLE));
        assert_eq!(write(&mut sdo, 0x1600, 1, &u32le(0x6071_0010)), None);
    }
}
