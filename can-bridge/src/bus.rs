//! Bus backends: SocketCAN (vcan0, can0; classic and FD frames) and an in-process bus for tests.
//!
//! Both deliver every frame sent by another endpoint, with its arrival time; an endpoint does not
//! receive its own frames. The SocketCAN backend reads in a thread of its own into an unbounded
//! queue, so a node busy stepping its FMU cannot lose frames to a full socket buffer however fast
//! other nodes (or a flood) send: a real bus's bit rate bounds how fast that queue can grow.
//! The in-process bus has no bit rate, so its queues are bounded instead
//! ([`IN_PROCESS_QUEUE`] frames per endpoint, the overflow dropped and counted, like a socket's
//! receive buffer): a test's flood cannot exhaust the memory.

use std::io;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A CAN or CAN FD data frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// 11- or 29-bit identifier (no flags).
    pub id: u32,
    pub extended: bool,
    /// Sent as a CAN FD frame.
    pub fd: bool,
    pub data: Vec<u8>,
}

/// What a received frame is: a data frame (classic or FD), or one that carries no signals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Kind {
    #[default]
    Data,
    /// A remote (RTR) frame: `frame.data` is empty.
    Remote,
    /// An error frame of the controller (SocketCAN's CAN_ERR_FLAG): `frame.id` is its error class.
    Error,
}

/// A received frame with its arrival time on this host.
#[derive(Debug, Clone)]
pub struct Received {
    pub frame: Frame,
    pub at: Instant,
    pub kind: Kind,
}

/// A CAN bus endpoint.
pub trait Bus: Send {
    /// Send one frame.
    fn send(&mut self, frame: &Frame) -> io::Result<()>;
    /// The next frame from another endpoint, waiting at most `timeout` (`None`: forever).
    /// `Ok(None)` when the time ran out.
    fn recv(&mut self, timeout: Option<Duration>) -> io::Result<Option<Received>>;
    /// A short description (interface name) for messages.
    fn name(&self) -> &str;
}

// ---------------------------------------------------------------------------------------------
// In-process bus

/// How many frames an in-process endpoint holds before further frames for it are dropped.
pub const IN_PROCESS_QUEUE: usize = 1 << 16;

/// An endpoint of a hub as its senders see it: its number, its queue and its count of frames
/// dropped because the queue was full.
struct Endpoint {
    id: usize,
    tx: SyncSender<Received>,
    dropped: Arc<AtomicU64>,
}

/// A bus inside one process: every [`InProcessBus`] endpoint made from the same hub receives what
/// the others send.
#[derive(Clone, Default)]
pub struct InProcessHub {
    endpoints: Arc<Mutex<Vec<Endpoint>>>,
    next: Arc<Mutex<usize>>,
}

impl InProcessHub {
    pub fn new() -> InProcessHub {
        InProcessHub::default()
    }

    /// A new endpoint on this bus.
    pub fn endpoint(&self, name: &str) -> InProcessBus {
        let (tx, rx) = mpsc::sync_channel(IN_PROCESS_QUEUE);
        let mut next = self.next.lock().unwrap_or_else(|e| e.into_inner());
        let me = *next;
        *next += 1;
        let dropped = Arc::new(AtomicU64::new(0));
        self.endpoints.lock().unwrap_or_else(|e| e.into_inner()).push(Endpoint {
            id: me,
            tx,
            dropped: dropped.clone(),
        });
        InProcessBus { hub: self.clone(), me, rx, dropped, name: name.to_owned() }
    }
}

/// One endpoint of an [`InProcessHub`].
pub struct InProcessBus {
    hub: InProcessHub,
    me: usize,
    rx: Receiver<Received>,
    dropped: Arc<AtomicU64>,
    name: String,
}

impl InProcessBus {
    /// Frames for this endpoint dropped because its queue held [`IN_PROCESS_QUEUE`] already.
    pub fn dropped(&self) -> u64 {
        self.dropped.load(Ordering::Relaxed)
    }
}

impl Bus for InProcessBus {
    fn send(&mut self, frame: &Frame) -> io::Result<()> {
        let at = Instant::now();
        let mut eps = self.hub.endpoints.lock().unwrap_or_else(|e| e.into_inner());
        // endpoints that were dropped are removed; a full queue loses the frame (counted)
        eps.retain(|ep| {
            ep.id == self.me
                || match ep.tx.try_send(Received { frame: frame.clone(), at, kind: Kind::Data }) {
                    Ok(()) => true,
                    Err(TrySendError::Full(_)) => {
                        ep.dropped.fetch_add(1, Ordering::Relaxed);
                        true
                    }
                    Err(TrySendError::Disconnected(_)) => false,
                }
        });
        Ok(())
    }

    fn recv(&mut self, timeout: Option<Duration>) -> io::Result<Option<Received>> {
        match timeout {
            None => Ok(self.rx.recv().ok()),
            Some(t) => match self.rx.recv_timeout(t) {
                Ok(r) => Ok(Some(r)),
                Err(RecvTimeoutError::Timeout) => Ok(None),
                Err(RecvTimeoutError::Disconnected) => Ok(None),
            },
        }
    }

    fn name(&self) -> &str {
        &self.name
    }
}

impl Drop for InProcessBus {
    fn drop(&mut self) {
        let mut eps = self.hub.endpoints.lock().unwrap_or_else(|e| e.into_inner());
        eps.retain(|ep| ep.id != self.me);
    }
}

// ---------------------------------------------------------------------------------------------
// SocketCAN

/// A SocketCAN interface (raw socket with CAN FD frames enabled, so it carries both kinds).
pub struct SocketCanBus {
    socket: Arc<socketcan::CanFdSocket>,
    reader: ReaderThread<io::Result<Received>>,
    name: String,
}

impl SocketCanBus {
    /// Open an interface (`vcan0`, `can0`, ...). The error names the interface.
    pub fn open(iface: &str) -> io::Result<SocketCanBus> {
        use socketcan::Socket;
        let socket = socketcan::CanFdSocket::open(iface)
            .map_err(|e| io::Error::new(e.kind(), format!("cannot open CAN interface '{iface}': {e}")))?;
        // the reader thread wakes up this often to see whether it should stop
        socket.set_read_timeout(Duration::from_millis(100))?;
        let socket = Arc::new(socket);
        let reader = {
            let socket = Arc::clone(&socket);
            ReaderThread::spawn(format!("can-rx-{iface}"), move |tx, stop| read_loop(&socket, &tx, stop))?
        };
        Ok(SocketCanBus { socket, reader, name: iface.to_owned() })
    }
}

fn read_loop(socket: &socketcan::CanFdSocket, tx: &Sender<io::Result<Received>>, stop: &AtomicBool) {
    use socketcan::{CanAnyFrame, EmbeddedFrame, Socket};
    while !stop.load(Ordering::Relaxed) {
        let item = match socket.read_frame() {
            Ok(frame) => {
                let at = Instant::now();
                // remote and error frames carry no signals: passed on as such, to be counted
                let (id, extended, fd, data, kind) = match &frame {
                    CanAnyFrame::Normal(f) => (f.id(), f.is_extended(), false, f.data().to_vec(), Kind::Data),
                    CanAnyFrame::Fd(f) => (f.id(), f.is_extended(), true, f.data().to_vec(), Kind::Data),
                    CanAnyFrame::Remote(f) => (f.id(), f.is_extended(), false, Vec::new(), Kind::Remote),
                    CanAnyFrame::Error(f) => (f.id(), false, false, Vec::new(), Kind::Error),
                };
                let id = match id {
                    socketcan::Id::Standard(s) => u32::from(s.as_raw()),
                    socketcan::Id::Extended(e) => e.as_raw(),
                };
                Ok(Received { frame: Frame { id, extended, fd, data }, at, kind })
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut | io::ErrorKind::Interrupted
                ) =>
            {
                continue;
            }
            Err(e) => Err(e),
        };
        let failed = item.is_err();
        if tx.send(item).is_err() || failed {
            return;
        }
    }
}

impl Bus for SocketCanBus {
    fn send(&mut self, frame: &Frame) -> io::Result<()> {
        use socketcan::{CanDataFrame, CanFdFrame, EmbeddedFrame, ExtendedId, Id, Socket, StandardId};
        let id: Id = if frame.extended {
            ExtendedId::new(frame.id).map(Id::Extended)
        } else {
            StandardId::new(frame.id as u16).map(Id::Standard)
        }
        .ok_or_else(|| {
            io::Error::new(io::ErrorKind::InvalidInput, format!("invalid CAN identifier {:#x}", frame.id))
        })?;
        let bad = || {
            io::Error::new(io::ErrorKind::InvalidInput, format!("cannot make a frame of {} bytes", frame.data.len()))
        };
        // a full transmit queue (ENOBUFS on real controllers) is retried for up to 1 s
        let deadline = Instant::now() + Duration::from_secs(1);
        loop {
            let result = if frame.fd {
                let f = CanFdFrame::new(id, &frame.data).ok_or_else(bad)?;
                self.socket.write_frame(&f)
            } else {
                let f = CanDataFrame::new(id, &frame.data).ok_or_else(bad)?;
                self.socket.write_frame(&f)
            };
            match result {
                Ok(()) => return Ok(()),
                Err(e) if e.raw_os_error() == Some(105 /* ENOBUFS */) && Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_micros(200));
                }
                Err(e) => return Err(io::Error::new(e.kind(), format!("cannot send on {}: {e}", self.name))),
            }
        }
    }

    fn recv(&mut self, timeout: Option<Duration>) -> io::Result<Option<Received>> {
        match self.reader.recv(timeout, &self.name)? {
            Some(Err(e)) => Err(io::Error::new(e.kind(), format!("reading {} failed: {e}", self.name))),
            Some(Ok(r)) => Ok(Some(r)),
            None => Ok(None),
        }
    }

    fn name(&self) -> &str {
        &self.name
    }
}

/// A backend's reader thread: it queues what it reads until it is told to stop, which dropping
/// this does (the thread checks the flag after each read timeout).
pub(crate) struct ReaderThread<T> {
    rx: Receiver<T>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl<T: Send + 'static> ReaderThread<T> {
    /// Start `read(tx, stop)` on a thread called `name`.
    pub(crate) fn spawn(
        name: String,
        read: impl FnOnce(Sender<T>, &AtomicBool) + Send + 'static,
    ) -> io::Result<ReaderThread<T>> {
        let (tx, rx) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let flag = Arc::clone(&stop);
        let thread = std::thread::Builder::new().name(name).spawn(move || read(tx, &flag))?;
        Ok(ReaderThread { rx, stop, thread: Some(thread) })
    }

    /// The next item the thread queued, waiting at most `timeout` (`None`: forever); `Ok(None)`
    /// when the time ran out, an error naming the bus `name` when the thread has stopped.
    pub(crate) fn recv(&self, timeout: Option<Duration>, name: &str) -> io::Result<Option<T>> {
        let item = match timeout {
            None => self.rx.recv().map_err(|_| RecvTimeoutError::Disconnected),
            Some(t) => self.rx.recv_timeout(t),
        };
        match item {
            Ok(x) => Ok(Some(x)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(io::Error::other(format!("the reader of {name} stopped"))),
        }
    }
}

impl<T> Drop for ReaderThread<T> {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(h) = self.thread.take() {
            let _ = h.join();
        }
    }
}

/// Open a bus by name: `udp_multicast[:GROUP[:PORT]]` (python-can's UDP multicast bus), else a
/// SocketCAN interface.
pub fn open(name: &str) -> io::Result<Box<dyn Bus>> {
    match crate::udp::parse_spec(name) {
        Some(Ok((group, port))) => Ok(Box::new(crate::udp::UdpMulticastBus::open(group, port)?)),
        Some(Err(e)) => Err(io::Error::new(io::ErrorKind::InvalidInput, e)),
        None => Ok(Box::new(SocketCanBus::open(name)?)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_process_bus_delivers_to_others_only() {
        let hub = InProcessHub::new();
        let mut a = hub.endpoint("a");
        let mut b = hub.endpoint("b");
        let mut c = hub.endpoint("c");
        let f = Frame { id: 0x123, extended: false, fd: false, data: vec![1, 2, 3] };
        a.send(&f).unwrap();
        assert_eq!(b.recv(Some(Duration::from_millis(10))).unwrap().unwrap().frame, f);
        assert_eq!(c.recv(Some(Duration::from_millis(10))).unwrap().unwrap().frame, f);
        assert!(a.recv(Some(Duration::from_millis(10))).unwrap().is_none());
        drop(c);
        b.send(&f).unwrap();
        assert!(a.recv(Some(Duration::from_millis(10))).unwrap().is_some());
    }

    #[test]
    fn a_full_in_process_queue_drops_and_counts_the_overflow() {
        let hub = InProcessHub::new();
        let mut a = hub.endpoint("a");
        let mut b = hub.endpoint("b");
        let f = |i: usize| Frame { id: 0x100, extended: false, fd: false, data: i.to_le_bytes().to_vec() };
        for i in 0..IN_PROCESS_QUEUE + 10 {
            a.send(&f(i)).unwrap();
        }
        assert_eq!(b.dropped(), 10);
        // the queue keeps the oldest frames, in order
        assert_eq!(b.recv(Some(Duration::ZERO)).unwrap().unwrap().frame, f(0));
        let mut n = 1;
        while let Some(r) = b.recv(Some(Duration::ZERO)).unwrap() {
            assert_eq!(r.frame, f(n));
            n += 1;
        }
        assert_eq!(n, IN_PROCESS_QUEUE);
        assert_eq!(a.dropped(), 0);
    }

    #[test]
    fn opening_a_missing_interface_names_it() {
        let err = SocketCanBus::open("nosuchcan7").err().expect("no such interface");
        assert!(err.to_string().contains("nosuchcan7"), "{err}");
    }
}
