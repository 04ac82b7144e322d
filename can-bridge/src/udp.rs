//! python-can's `udp_multicast` bus: CAN frames as msgpack maps in UDP datagrams to a multicast
//! group, so hosts without SocketCAN (containers, WSL, macOS) can run the bridge pair and talk
//! to python-can clients (`can.Bus(interface="udp_multicast", channel="239.74.163.2")`).
//!
//! Wire format (python-can 4.x, `can/interfaces/udp_multicast/utils.py`): one msgpack map per
//! datagram with the keys timestamp, arbitration_id, is_extended_id, is_remote_frame,
//! is_error_frame, channel, dlc, data (bin), is_fd, bitrate_switch, error_state_indicator.
//! Only IPv4 groups. Every endpoint receives every datagram sent to the group (its own too):
//! this bus sends from a socket of its own and drops what comes from that socket's port.

use std::io;
use std::net::{Ipv4Addr, SocketAddr, SocketAddrV4, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

use crate::bus::{Bus, Frame, Kind, ReaderThread, Received};

/// python-can's default IPv4 group and port.
pub const DEFAULT_GROUP: Ipv4Addr = Ipv4Addr::new(239, 74, 163, 2);
pub const DEFAULT_PORT: u16 = 43113;

/// A msgpack value, as far as python-can's messages need.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Nil,
    Bool(bool),
    Int(i128),
    Float(f64),
    Str(String),
    Bin(Vec<u8>),
}

fn put_str(out: &mut Vec<u8>, s: &str) {
    let b = s.as_bytes();
    debug_assert!(b.len() < 32);
    out.push(0xA0 | b.len() as u8);
    out.extend_from_slice(b);
}

fn put_uint(out: &mut Vec<u8>, v: u64) {
    match v {
        0..=0x7F => out.push(v as u8),
        0x80..=0xFF => out.extend([0xCC, v as u8]),
        0x100..=0xFFFF => {
            out.push(0xCD);
            out.extend((v as u16).to_be_bytes());
        }
        0x1_0000..=0xFFFF_FFFF => {
            out.push(0xCE);
            out.extend((v as u32).to_be_bytes());
        }
        _ => {
            out.push(0xCF);
            out.extend(v.to_be_bytes());
        }
    }
}

/// The datagram python-can's `pack_message` makes of a frame.
pub fn pack(frame: &Frame, timestamp: f64) -> Vec<u8> {
    let mut out = Vec::with_capacity(160 + frame.data.len());
    out.push(0x80 | 11);
    put_str(&mut out, "timestamp");
    out.push(0xCB);
    out.extend(timestamp.to_be_bytes());
    put_str(&mut out, "arbitration_id");
    put_uint(&mut out, u64::from(frame.id));
    for (key, v) in [("is_extended_id", frame.extended), ("is_remote_frame", false), ("is_error_frame", false)] {
        put_str(&mut out, key);
        out.push(if v { 0xC3 } else { 0xC2 });
    }
    put_str(&mut out, "channel");
    out.push(0xC0);
    put_str(&mut out, "dlc");
    put_uint(&mut out, frame.data.len() as u64);
    put_str(&mut out, "data");
    out.extend([0xC4, frame.data.len() as u8]);
    out.extend_from_slice(&frame.data);
    for (key, v) in [("is_fd", frame.fd), ("bitrate_switch", frame.fd), ("error_state_indicator", false)] {
        put_str(&mut out, key);
        out.push(if v { 0xC3 } else { 0xC2 });
    }
    out
}

struct Reader<'a> {
    b: &'a [u8],
    i: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        let s = self.b.get(self.i..self.i.checked_add(n)?)?;
        self.i += n;
        Some(s)
    }
    fn byte(&mut self) -> Option<u8> {
        self.take(1).map(|s| s[0])
    }
    fn be(&mut self, n: usize) -> Option<u64> {
        Some(self.take(n)?.iter().fold(0u64, |a, &x| (a << 8) | u64::from(x)))
    }
    fn value(&mut self) -> Option<Value> {
        let t = self.byte()?;
        Some(match t {
            0x00..=0x7F => Value::Int(i128::from(t)),
            0xE0..=0xFF => Value::Int(i128::from(t as i8)),
            0xA0..=0xBF => self.string(usize::from(t & 0x1F))?,
            0xC0 => Value::Nil,
            0xC2 => Value::Bool(false),
            0xC3 => Value::Bool(true),
            0xC4 => {
                let n = self.be(1)? as usize;
                Value::Bin(self.take(n)?.to_vec())
            }
            0xC5 => {
                let n = self.be(2)? as usize;
                Value::Bin(self.take(n)?.to_vec())
            }
            0xCA => Value::Float(f64::from(f32::from_bits(self.be(4)? as u32))),
            0xCB => Value::Float(f64::from_bits(self.be(8)?)),
            0xCC => Value::Int(i128::from(self.be(1)?)),
            0xCD => Value::Int(i128::from(self.be(2)?)),
            0xCE => Value::Int(i128::from(self.be(4)?)),
            0xCF => Value::Int(i128::from(self.be(8)?)),
            0xD0 => Value::Int(i128::from(self.be(1)? as u8 as i8)),
            0xD1 => Value::Int(i128::from(self.be(2)? as u16 as i16)),
            0xD2 => Value::Int(i128::from(self.be(4)? as u32 as i32)),
            0xD3 => Value::Int(i128::from(self.be(8)? as i64)),
            0xD9 => {
                let n = self.be(1)? as usize;
                self.string(n)?
            }
            0xDA => {
                let n = self.be(2)? as usize;
                self.string(n)?
            }
            _ => return None, // arrays, maps, ext: not in python-can's messages
        })
    }
    fn string(&mut self, n: usize) -> Option<Value> {
        Some(Value::Str(String::from_utf8(self.take(n)?.to_vec()).ok()?))
    }
}

/// A frame from a python-can datagram and what it is (a data, remote or error frame); `None`
/// for anything malformed.
pub fn unpack(datagram: &[u8]) -> Option<(Frame, Kind)> {
    let mut r = Reader { b: datagram, i: 0 };
    let t = r.byte()?;
    let n = match t {
        0x80..=0x8F => usize::from(t & 0x0F),
        0xDE => r.be(2)? as usize,
        _ => return None,
    };
    let (mut id, mut ext, mut fd, mut data, mut kind) = (None, false, false, None, Kind::Data);
    for _ in 0..n {
        let Value::Str(key) = r.value()? else { return None };
        let v = r.value()?;
        match (key.as_str(), v) {
            ("arbitration_id", Value::Int(i)) => id = u32::try_from(i).ok(),
            ("is_extended_id", Value::Bool(b)) => ext = b,
            ("is_fd", Value::Bool(b)) => fd = b,
            ("data", Value::Bin(d)) => data = Some(d),
            ("is_remote_frame", Value::Bool(true)) => kind = Kind::Remote,
            ("is_error_frame", Value::Bool(true)) => kind = Kind::Error,
            _ => {}
        }
    }
    let (id, data) = (id?, data?);
    let limit = if ext { 0x1FFF_FFFF } else { 0x7FF };
    if id > limit || data.len() > if fd { 64 } else { 8 } || r.i != datagram.len() {
        return None;
    }
    let data = if kind == Kind::Data { data } else { Vec::new() };
    Some((Frame { id, extended: ext, fd, data }, kind))
}

/// An endpoint on a python-can udp_multicast bus.
pub struct UdpMulticastBus {
    send: UdpSocket,
    dest: SocketAddrV4,
    reader: ReaderThread<Received>,
    name: String,
}

impl UdpMulticastBus {
    /// Join `group:port` (python-can's defaults: 239.74.163.2:43113).
    pub fn open(group: Ipv4Addr, port: u16) -> io::Result<UdpMulticastBus> {
        use socket2::{Domain, Protocol, Socket, Type};
        let name = format!("udp_multicast:{group}:{port}");
        let ctx = |e: io::Error| io::Error::new(e.kind(), format!("cannot open {name}: {e}"));
        if !group.is_multicast() {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{group} is not a multicast group address"),
            ));
        }
        let recv = Socket::new(Domain::IPV4, Type::DGRAM, Some(Protocol::UDP)).map_err(ctx)?;
        recv.set_reuse_address(true).map_err(ctx)?;
        recv.set_reuse_port(true).map_err(ctx)?;
        recv.bind(&SocketAddr::from((Ipv4Addr::UNSPECIFIED, port)).into()).map_err(ctx)?;
        recv.join_multicast_v4(&group, &Ipv4Addr::UNSPECIFIED).map_err(ctx)?;
        recv.set_read_timeout(Some(Duration::from_millis(100))).map_err(ctx)?;
        let _ = recv.set_recv_buffer_size(8 << 20);
        let recv: UdpSocket = recv.into();
        let send = UdpSocket::bind((Ipv4Addr::UNSPECIFIED, 0)).map_err(ctx)?;
        send.set_multicast_loop_v4(true).map_err(ctx)?;
        send.set_multicast_ttl_v4(1).map_err(ctx)?;
        let own_port = send.local_addr().map_err(ctx)?.port();
        let reader =
            ReaderThread::spawn("can-rx-udp".into(), move |tx, stop| udp_read_loop(&recv, own_port, &tx, stop))
                .map_err(ctx)?;
        Ok(UdpMulticastBus { send, dest: SocketAddrV4::new(group, port), reader, name })
    }
}

fn udp_read_loop(sock: &UdpSocket, own_port: u16, tx: &Sender<Received>, stop: &AtomicBool) {
    let mut buf = vec![0u8; 4096];
    while !stop.load(Ordering::Relaxed) {
        match sock.recv_from(&mut buf) {
            Ok((n, from)) => {
                if from.port() == own_port {
                    continue; // our own frame, looped back
                }
                if let Some((frame, kind)) = unpack(&buf[..n])
                    && tx.send(Received { frame, at: Instant::now(), kind }).is_err()
                {
                    return;
                }
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut | io::ErrorKind::Interrupted
                ) => {}
            Err(_) => return,
        }
    }
}

impl Bus for UdpMulticastBus {
    fn send(&mut self, frame: &Frame) -> io::Result<()> {
        let ts = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64());
        self.send
            .send_to(&pack(frame, ts), self.dest)
            .map(|_| ())
            .map_err(|e| io::Error::new(e.kind(), format!("cannot send on {}: {e}", self.name)))
    }

    fn recv(&mut self, timeout: Option<Duration>) -> io::Result<Option<Received>> {
        self.reader.recv(timeout, &self.name)
    }

    fn name(&self) -> &str {
        &self.name
    }
}

/// Parse `udp_multicast[:GROUP[:PORT]]`.
pub fn parse_spec(spec: &str) -> Option<Result<(Ipv4Addr, u16), String>> {
    let rest = spec.strip_prefix("udp_multicast")?;
    let rest = match rest.strip_prefix(':') {
        Some(r) => r,
        None if rest.is_empty() => return Some(Ok((DEFAULT_GROUP, DEFAULT_PORT))),
        None => return None,
    };
    let (g, p) = rest.split_once(':').unwrap_or((rest, ""));
    let group = match g.parse::<Ipv4Addr>() {
        Ok(a) => a,
        Err(_) => return Some(Err(format!("'{spec}': '{g}' is not an IPv4 multicast group"))),
    };
    let port = if p.is_empty() {
        DEFAULT_PORT
    } else {
        match p.parse() {
            Ok(p) => p,
            Err(_) => return Some(Err(format!("'{spec}': '{p}' is not a port"))),
        }
    };
    Some(Ok((group, port)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_unpack_round_trip_and_garbage() {
        for f in [
            Frame { id: 0x123, extended: false, fd: false, data: vec![1, 2, 3, 4, 5, 6, 7, 8] },
            Frame { id: 0x1ABC_DEF0, extended: true, fd: false, data: vec![] },
            Frame { id: 0x290, extended: false, fd: true, data: (0..64).collect() },
        ] {
            let d = pack(&f, 1.5e9);
            assert_eq!(unpack(&d), Some((f.clone(), Kind::Data)));
            for cut in 0..d.len() {
                assert_eq!(unpack(&d[..cut]), None);
            }
        }
        assert_eq!(unpack(&[0xFF, 0x00]), None);
    }

    #[test]
    fn specs() {
        assert_eq!(parse_spec("udp_multicast"), Some(Ok((DEFAULT_GROUP, DEFAULT_PORT))));
        assert_eq!(parse_spec("udp_multicast:239.1.2.3:5000"), Some(Ok((Ipv4Addr::new(239, 1, 2, 3), 5000))));
        assert!(matches!(parse_spec("udp_multicast:nope"), Some(Err(_))));
        assert_eq!(parse_spec("vcan0"), None);
    }
}
