//! The SDO server of a drive (CiA 301 7.2.4.3) and the few client requests the master sends.

use std::collections::BTreeMap;

use super::od::{Access, DataType, Entry, Object};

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
    /// Unsupported access to an object (a valid PDO's mapping, or a mapping entry while the
    /// number of mapped objects is not 0).
    pub const UNSUPPORTED_ACCESS: u32 = 0x0601_0000;
    /// Object cannot be mapped to the PDO.
    pub const NOT_MAPPABLE: u32 = 0x0604_0041;
    /// The number and length of the objects to be mapped would exceed the PDO length.
    pub const MAPPING_LENGTH: u32 = 0x0604_0042;
    /// Invalid value for the parameter (download only).
    pub const VALUE_RANGE: u32 = 0x0609_0030;
}

/// One value of a node's dictionary.
#[derive(Debug, Clone, PartialEq)]
struct Slot {
    data_type: DataType,
    access: Access,
    pdo_mappable: bool,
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
    values: BTreeMap<(u16, u8), Slot>,
    upload: Option<Upload>,
    /// The entry the last request wrote, for the drive to act on (a controlword by SDO).
    written: Option<(u16, u8)>,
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
        let mut values = BTreeMap::new();
        let slot = |e: &Entry| {
            let bytes = match e.data_type {
                DataType::VisibleString => e.default.as_bytes().to_vec(),
                t => {
                    let v = parse_default(&e.default, node).unwrap_or(0);
                    v.to_le_bytes()[..(t.bits() / 8) as usize].to_vec()
                }
            };
            Slot { data_type: e.data_type, access: e.access, pdo_mappable: e.pdo_mappable, bytes }
        };
        for o in objects {
            if o.record {
                values.insert((o.index, 0), slot(&o.sub0()));
                for (k, e) in o.entries.iter().enumerate() {
                    values.insert((o.index, k as u8 + 1), slot(e));
                }
            } else {
                values.insert((o.index, 0), slot(&o.entries[0]));
            }
        }
        SdoServer { values, upload: None, written: None }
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

    /// Take the values of the entries whose index is in `range` from `other` (a reset).
    pub fn copy_range_from(&mut self, other: &SdoServer, range: std::ops::RangeInclusive<u16>) {
        for (key, slot) in &other.values {
            if range.contains(&key.0) {
                self.values.insert(*key, slot.clone());
            }
        }
    }

    /// The entry written by the requests since the last call, if any.
    pub fn take_written(&mut self) -> Option<(u16, u8)> {
        self.written.take()
    }

    /// An unsigned value of up to 4 bytes (0 for an unknown entry).
    pub fn get_u32(&self, index: u16, sub: u8) -> u32 {
        self.get(index, sub).map_or(0, |b| {
            let mut x = [0u8; 4];
            x[..b.len().min(4)].copy_from_slice(&b[..b.len().min(4)]);
            u32::from_le_bytes(x)
        })
    }

    fn find(&self, index: u16, sub: u8) -> Result<&Slot, u32> {
        match self.values.get(&(index, sub)) {
            Some(s) => Ok(s),
            None if self.values.keys().any(|&(i, _)| i == index) => Err(abort::NO_SUB_INDEX),
            None => Err(abort::NO_OBJECT),
        }
    }

    /// An entry's data type, access and whether a PDO may map it.
    pub fn entry(&self, index: u16, sub: u8) -> Option<(DataType, Access, bool)> {
        self.values.get(&(index, sub)).map(|s| (s.data_type, s.access, s.pdo_mappable))
    }

    /// Answer one request.
    pub fn request(&mut self, req: &[u8; 8]) -> [u8; 8] {
        self.request_checked(req, |_, _, _, _| Ok(()))
    }

    /// Answer one request; a download that the dictionary's types and access allow is also
    /// put to `check` (the device's rules for the value, e.g. [`super::pdo::check_write`]),
    /// whose abort code refuses it.
    pub fn request_checked(
        &mut self,
        req: &[u8; 8],
        check: impl Fn(&SdoServer, u16, u8, &[u8]) -> Result<(), u32>,
    ) -> [u8; 8] {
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
                if let Err(code) = check(self, index, sub, &data) {
                    return abort_with(code);
                }
                self.upload = None;
                if let Some(s) = self.values.get_mut(&(index, sub)) {
                    s.bytes = data;
                    self.written = Some((index, sub));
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

/// The client's expedited download request of `data` (1..=4 bytes) into `index`/`sub`.
pub fn download_request(index: u16, sub: u8, data: &[u8]) -> [u8; 8] {
    debug_assert!((1..=4).contains(&data.len()));
    let i = index.to_le_bytes();
    let mut r = [0x23 | (((4 - data.len()) as u8) << 2), i[0], i[1], sub, 0, 0, 0, 0];
    r[4..4 + data.len()].copy_from_slice(data);
    r
}

/// The client's upload request of `index`/`sub`.
pub fn upload_request(index: u16, sub: u8) -> [u8; 8] {
    let i = index.to_le_bytes();
    [0x40, i[0], i[1], sub, 0, 0, 0, 0]
}

/// What a server answered to a request on `index`/`sub`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    /// A download was confirmed.
    Written,
    /// An expedited upload: the value (little-endian, zero-extended).
    Value(u32),
    /// The server aborted with this code.
    Aborted(u32),
}

/// The server's response `r`, if it is one to a request on `index`/`sub` (else `None`: another
/// transfer's, or a segmented upload, which the master never asks for).
pub fn parse_response(r: &[u8], index: u16, sub: u8) -> Option<Response> {
    let r: &[u8; 8] = r.try_into().ok()?;
    if u16::from_le_bytes([r[1], r[2]]) != index || r[3] != sub {
        return None;
    }
    let word = u32::from_le_bytes([r[4], r[5], r[6], r[7]]);
    match r[0] {
        0x60 => Some(Response::Written),
        0x80 => Some(Response::Aborted(word)),
        c if c >> 5 == 2 && c & 0x03 == 0x03 => {
            let n = 4 - usize::from((c >> 2) & 0x03);
            let mut x = [0u8; 4];
            x[..n].copy_from_slice(&r[4..4 + n]);
            Some(Response::Value(u32::from_le_bytes(x)))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::canopen::od::{DEVICE_TYPE, MODE_CST, dictionary};

    fn server() -> SdoServer {
        SdoServer::new(&dictionary(1.0, 10.0), 5)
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
}

#[cfg(test)]
mod client_tests {
    use super::*;
    use crate::canopen::od::dictionary;

    #[test]
    fn the_client_requests_are_what_the_server_answers() {
        let mut s = SdoServer::new(&dictionary(1.0, 10.0), 3);
        assert_eq!(
            parse_response(&s.request(&download_request(0x6040, 0, &[0x06, 0])), 0x6040, 0),
            Some(Response::Written)
        );
        assert_eq!(s.take_written(), Some((0x6040, 0)));
        assert_eq!(s.take_written(), None);
        assert_eq!(parse_response(&s.request(&upload_request(0x6040, 0)), 0x6040, 0), Some(Response::Value(6)));
        assert_eq!(parse_response(&s.request(&upload_request(0x1400, 1)), 0x1400, 1), Some(Response::Value(0x203)));
        let r = s.request(&download_request(0x6041, 0, &[0, 0]));
        assert_eq!(parse_response(&r, 0x6041, 0), Some(Response::Aborted(abort::READ_ONLY)));
        assert_eq!(parse_response(&r, 0x6040, 0), None, "another object's response");
        assert_eq!(s.take_written(), None);
    }
}
