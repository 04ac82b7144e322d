//! A node's side of the bus: the receive checks ([`Inbox`]), the transmit side ([`Outbox`]) and
//! the two with the bus ([`Transport`]). Frames only: what a cycle does with them is the pacing's
//! and the role's business.
//!
//! Every received frame goes through the length, checksum and counter checks first; rejected
//! frames and frames of unknown identifiers are counted, never used.

use std::collections::{HashMap, VecDeque};
use std::time::{Duration, Instant};

use crate::bus::{Bus, Frame, Kind, Received};
use crate::canopen::port::{DrivesStatus, Port};
use crate::codec::{self, Reject};
use crate::dbc::Database;
use crate::e2e;
use crate::mapping::{Link, Resolved};
use crate::protocol;
use crate::stats::{MessageStats, Summary};

/// How a node places received frames in time: the pacing's choice ([`e2e`] says what each
/// accepts).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Freshness {
    /// Only frames of the node's own current cycle ([`Inbox::set_cycle`]).
    Lockstep,
    /// Frames placed on the sender's cycle, as its heartbeat or status frames say.
    Realtime,
}

/// What became of a received frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Intake {
    /// Filed in `slot`'s queue as a frame of the sender's `cycle`.
    Accepted {
        slot: usize,
        cycle: u64,
    },
    Rejected {
        slot: usize,
        reason: Reject,
    },
    /// An identifier outside the receive set.
    Unknown,
    Remote,
    Error,
}

/// One message of the receive set: its freshness state, the accepted frames not used yet, the
/// newest values used, and its counts.
pub struct RxSlot {
    pub msg: usize,
    guard: e2e::Receiver,
    /// The signal that carries the sender's cycle in full (heartbeat, status), if any.
    carries_cycle: Option<usize>,
    /// Index of the message's sender in [`Inbox::newest`].
    sender: usize,
    pub queue: VecDeque<(Vec<f64>, Instant)>,
    pub latest: Option<Vec<f64>>,
    /// Real time: a frame was taken in a late cycle since the last cycle that kept time.
    heard_late: bool,
    pub stats: MessageStats,
}

/// The receive side of a node: every frame goes through [`Inbox::intake`], which files the
/// valid ones of the receive set and counts everything else. Never panics, whatever arrives.
pub struct Inbox<'a> {
    db: &'a Database,
    pub slots: Vec<RxSlot>,
    slot_of: HashMap<(u32, bool), usize>,
    freshness: Freshness,
    /// Lockstep: the cycle whose frames are taken.
    cycle: u64,
    /// Per sender (the DBC's transmitter): its newest cycle accepted, and the cycle of its last
    /// heartbeat or status frame accepted.
    newest: Vec<Option<u64>>,
    synced: Vec<Option<u64>>,
    /// Per sender: a message of the receive set carries its cycle.
    has_sync: Vec<bool>,
    /// Frames whose identifier is not in the receive set.
    pub unknown_id: u64,
    /// Remote (RTR) and error frames: they carry no signals.
    pub remote_frames: u64,
    pub error_frames: u64,
}

impl<'a> Inbox<'a> {
    /// The receive set `messages`, placed in time as `freshness` says.
    pub fn new(db: &'a Database, messages: &[usize], freshness: Freshness) -> Inbox<'a> {
        let mut senders: Vec<&str> = Vec::new();
        let slots: Vec<RxSlot> = messages
            .iter()
            .map(|&m| {
                let msg = &db.messages[m];
                let sender = senders.iter().position(|&t| t == msg.transmitter).unwrap_or_else(|| {
                    senders.push(&msg.transmitter);
                    senders.len() - 1
                });
                let carries_cycle = msg.signals.iter().position(|s| protocol::CARRIES_CYCLE.contains(&s.name.as_str()));
                RxSlot {
                    msg: m,
                    guard: e2e::Receiver::default(),
                    carries_cycle,
                    sender,
                    queue: VecDeque::new(),
                    latest: None,
                    heard_late: false,
                    stats: MessageStats::default(),
                }
            })
            .collect();
        let slot_of =
            slots.iter().enumerate().map(|(i, s)| ((db.messages[s.msg].id, db.messages[s.msg].extended), i)).collect();
        let has_sync =
            (0..senders.len()).map(|i| slots.iter().any(|s| s.sender == i && s.carries_cycle.is_some())).collect();
        Inbox {
            db,
            slots,
            slot_of,
            freshness,
            cycle: 0,
            newest: vec![None; senders.len()],
            synced: vec![None; senders.len()],
            has_sync,
            unknown_id: 0,
            remote_frames: 0,
            error_frames: 0,
        }
    }

    /// Lockstep: from now on take the frames of cycle `k` only.
    pub fn set_cycle(&mut self, k: u64) {
        self.cycle = k;
    }

    /// Real time: the senders whose receive set has no message carrying their cycle in full:
    /// their frames could never be placed.
    pub fn unplaceable_senders(&self) -> Vec<&str> {
        self.sender_names(|i| !self.has_sync[i])
    }

    /// The nodes the receive set comes from (the DBC's transmitters), in the set's order.
    pub fn senders(&self) -> Vec<&str> {
        self.sender_names(|_| true)
    }

    /// The names of the senders (by their index in [`Inbox::newest`]) that `keep` keeps.
    fn sender_names(&self, keep: impl Fn(usize) -> bool) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for s in self.slots.iter().filter(|s| keep(s.sender)) {
            let sender = self.db.messages[s.msg].transmitter.as_str();
            if !out.contains(&sender) {
                out.push(sender);
            }
        }
        out
    }

    /// Check and file one received frame.
    pub fn intake(&mut self, r: Received) -> Intake {
        match r.kind {
            Kind::Data => {}
            Kind::Remote => {
                self.remote_frames += 1;
                return Intake::Remote;
            }
            Kind::Error => {
                self.error_frames += 1;
                return Intake::Error;
            }
        }
        let f = &r.frame;
        let Some(&i) = self.slot_of.get(&(f.id, f.extended)) else {
            self.unknown_id += 1;
            return Intake::Unknown;
        };
        let slot = &mut self.slots[i];
        let msg = &self.db.messages[slot.msg];
        let newest = &mut self.newest[slot.sender];
        let synced = &mut self.synced[slot.sender];
        let has_sync = self.has_sync[slot.sender];
        let (freshness, cycle) = (self.freshness, self.cycle);
        let checked = (|| {
            if f.fd != msg.fd {
                return Err(Reject::WrongLength);
            }
            let counter = codec::peek_counter(msg, &f.data)?;
            let carried = slot.carries_cycle.map(|c| codec::peek_raw(msg, &f.data, c)).transpose()?;
            let expect = match freshness {
                Freshness::Lockstep => e2e::Expect::Cycle {
                    k: cycle,
                    carried,
                    synced: carried.is_some() || !has_sync || *synced == Some(cycle),
                },
                Freshness::Realtime => e2e::Expect::Sender { carried, newest: *newest },
            };
            let fv = e2e::freshness(counter, expect, slot.guard.last)?;
            let d = codec::decode_message(msg, &f.data, fv)?;
            let age_reference = if freshness == Freshness::Realtime { *newest } else { None };
            let lost = slot.guard.accept(fv, age_reference)?;
            Ok((d, fv, lost))
        })();
        match checked {
            Ok((d, fv, lost)) => {
                *newest = Some(newest.map_or(fv, |n| n.max(fv)));
                if slot.carries_cycle.is_some() {
                    *synced = Some(fv);
                }
                slot.stats.accepted += 1;
                slot.stats.lost += lost;
                slot.queue.push_back((d.values, r.at));
                Intake::Accepted { slot: i, cycle: fv }
            }
            Err(reason) => {
                slot.stats.count(reason);
                Intake::Rejected { slot: i, reason }
            }
        }
    }

    /// Does every message hold an accepted frame not used yet?
    pub fn all_queued(&self) -> bool {
        self.slots.iter().all(|s| !s.queue.is_empty())
    }

    /// Has every message been used at least once (real time)?
    pub fn all_seen(&self) -> bool {
        self.slots.iter().all(|s| s.latest.is_some())
    }

    /// Drop the frames queued so far (they stay counted as accepted).
    pub fn forget_queued(&mut self) {
        self.slots.iter_mut().for_each(|s| s.queue.clear());
    }

    /// The arrival of the newest queued frame.
    pub fn newest_queued_arrival(&self) -> Option<Instant> {
        self.slots.iter().filter_map(|s| s.queue.back().map(|&(_, at)| at)).max()
    }

    /// The names of the messages without a queued frame.
    pub fn missing(&self) -> Vec<&str> {
        self.slots.iter().filter(|s| s.queue.is_empty()).map(|s| self.db.messages[s.msg].name.as_str()).collect()
    }

    /// Lockstep: the oldest queued frame of each message when every message has one (`complete`),
    /// else an incomplete set that uses nothing.
    pub fn take_oldest(&mut self, complete: bool) -> Vec<Option<Vec<f64>>> {
        self.slots.iter_mut().map(|s| if complete { s.queue.pop_front().map(|(v, _)| v) } else { None }).collect()
    }

    /// Real time: the newest queued frame of each message becomes its latest values (older ones
    /// are dropped); a message without one keeps its latest. Returns the values; whether every
    /// message had a frame in this cycle or, in a `late` one, since the last cycle that kept
    /// time ([`crate::pacing`]: the cycles of a catch-up are short, so a sender's set may come
    /// split over several of them); and the arrival of the newest frame.
    pub fn take_newest(&mut self, late: bool) -> (Vec<Option<Vec<f64>>>, bool, Option<Instant>) {
        let mut values = Vec::with_capacity(self.slots.len());
        let mut fresh = true;
        let mut newest_arrival: Option<Instant> = None;
        for s in &mut self.slots {
            let newest = s.queue.drain(..).next_back();
            fresh &= newest.is_some() || s.heard_late;
            s.heard_late = late && (s.heard_late || newest.is_some());
            if let Some((v, at)) = newest {
                s.latest = Some(v);
                newest_arrival = Some(newest_arrival.map_or(at, |a| a.max(at)));
            }
            values.push(s.latest.clone());
        }
        (values, fresh, newest_arrival)
    }

    /// The reception counts into the summary.
    pub fn summarize(&self, s: &mut Summary) {
        s.unknown_id = self.unknown_id;
        s.remote_frames = self.remote_frames;
        s.error_frames = self.error_frames;
        for slot in &self.slots {
            s.rejected_total += slot.stats.rejected();
            s.messages.insert(self.db.messages[slot.msg].name.clone(), slot.stats.clone());
        }
    }
}

/// Where a signal of the receive set is: its slot in the [`Inbox`] and its index in the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RxSignal {
    pub slot: usize,
    pub signal: usize,
}

/// Where a signal this node sends is: its message's index in the [`Outbox`] and the signal's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TxSignal {
    pub message: usize,
    pub signal: usize,
}

impl RxSignal {
    /// The receive-set position of `(message, signal)` of `res` (slots are in `rx_messages`
    /// order).
    pub fn find(res: &Resolved, (message, signal): (usize, usize)) -> Option<RxSignal> {
        res.rx_messages.iter().position(|&m| m == message).map(|slot| RxSignal { slot, signal })
    }

    /// The receive-set position of a role signal, when the layout has it.
    pub fn role(res: &Resolved, name: &str) -> Option<RxSignal> {
        res.role_rx.get(name).and_then(|&ms| RxSignal::find(res, ms))
    }
}

impl TxSignal {
    /// The outbox position of `(message, signal)` of `res` (messages are in `tx_messages` order).
    pub fn find(res: &Resolved, (message, signal): (usize, usize)) -> Option<TxSignal> {
        res.tx_messages.iter().position(|&m| m == message).map(|message| TxSignal { message, signal })
    }

    /// The outbox position of a role signal, when the layout has it.
    pub fn role(res: &Resolved, name: &str) -> Option<TxSignal> {
        res.role_tx.get(name).and_then(|&ms| TxSignal::find(res, ms))
    }
}

/// The received values one cycle runs on.
#[derive(Debug, Clone)]
pub struct RxSet {
    /// Per receive slot: the values used this cycle (`None`: nothing to use).
    pub slots: Vec<Option<Vec<f64>>>,
    /// Per rx link of the mapping: its signal's value (`None`: nothing to use).
    pub data: Vec<Option<f64>>,
    /// Lockstep: the set of the cycle is complete; real time: every message is fresh.
    pub valid: bool,
    /// Lockstep: the values belong to this very cycle (the counters say so).
    pub synchronous: bool,
    /// Real time: arrival of the newest frame used.
    pub newest_arrival: Option<Instant>,
    /// Real time: this node ran the cycle right after its previous one, its tick past, within a
    /// period of its last cycle that kept time (catching up after its own stall): an incomplete
    /// set is then not the sender's silence.
    pub late: bool,
    /// `--drives canopen`, robot: what the drives did this period.
    pub drives: Option<DrivesStatus>,
}

impl RxSet {
    /// The value of a signal of the receive set this cycle.
    pub fn get(&self, at: RxSignal) -> Option<f64> {
        self.slots.get(at.slot)?.as_ref()?.get(at.signal).copied()
    }
}

/// The transmit side: the values of each message this node sends and the frames of the current
/// and the previous cycle (lockstep start-up repeats them).
pub struct Outbox {
    messages: Vec<usize>,
    /// The order of sending: indices into `messages`.
    order: Vec<usize>,
    values: Vec<Vec<f64>>,
    sent: Vec<Frame>,
    prev_sent: Vec<Frame>,
}

impl Outbox {
    /// The messages `messages` (a [`TxSignal`]'s index is into them), sent with those that carry
    /// the node's cycle (heartbeat, status) first: a lockstep receiver takes the other frames of
    /// a cycle only after them.
    pub fn new(db: &Database, messages: &[usize]) -> Outbox {
        let carries =
            |m: usize| db.messages[m].signals.iter().any(|s| protocol::CARRIES_CYCLE.contains(&s.name.as_str()));
        let mut order: Vec<usize> = (0..messages.len()).collect();
        order.sort_by_key(|&j| !carries(messages[j]));
        Outbox {
            messages: messages.to_vec(),
            order,
            values: messages.iter().map(|&m| vec![0.0; db.messages[m].signals.len()]).collect(),
            sent: Vec::new(),
            prev_sent: Vec::new(),
        }
    }

    /// Set the value of one signal for the next frames.
    pub fn set(&mut self, at: TxSignal, value: f64) {
        if let Some(v) = self.values.get_mut(at.message).and_then(|m| m.get_mut(at.signal)) {
            *v = value;
        }
    }

    /// Encode every message as a frame of cycle `k` (its freshness value: the counter is k's
    /// low 4 bits, the checksum covers k) and send it.
    pub fn send(&mut self, db: &Database, bus: &mut dyn Bus, k: u64) -> Result<(), String> {
        self.prev_sent = std::mem::take(&mut self.sent);
        for &j in &self.order {
            let msg = &db.messages[self.messages[j]];
            let data = codec::encode_message(msg, &self.values[j], k)
                .map_err(|e| format!("cycle {k}: {e} (is an FMU output not finite?)"))?;
            let frame = Frame { id: msg.id, extended: msg.extended, fd: msg.fd, data };
            bus.send(&frame).map_err(|e| e.to_string())?;
            self.sent.push(frame);
        }
        Ok(())
    }

    /// Send again the frames of the previous cycle (when `with_previous`) and of this one:
    /// the same bytes and counters.
    pub fn resend(&self, bus: &mut dyn Bus, with_previous: bool) -> Result<(), String> {
        let earlier: &[Frame] = if with_previous { &self.prev_sent } else { &[] };
        for f in earlier.iter().chain(&self.sent) {
            bus.send(f).map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// The bus with this node's inbox and outbox, the CANopen side (`--drives canopen`), and the
/// mapping's links to the FMU variables.
pub struct Transport<'a> {
    db: &'a Database,
    bus: Box<dyn Bus>,
    pub inbox: Inbox<'a>,
    pub outbox: Outbox,
    pub port: Option<Port>,
    /// Frames the port answered, to be sent.
    answers: Vec<Frame>,
    /// Per rx link: where its signal is received.
    rx_links: Vec<RxSignal>,
    /// Per tx link: where its signal is sent.
    tx_links: Vec<TxSignal>,
}

impl<'a> Transport<'a> {
    pub fn new(
        db: &'a Database,
        res: &Resolved,
        bus: Box<dyn Bus>,
        freshness: Freshness,
        port: Option<Port>,
    ) -> Result<Transport<'a>, String> {
        let outside = |what: &str, l: &Link| {
            format!("{what} link of '{}': its message is not in the node's {what} set", l.variable.name)
        };
        let rx_links = res
            .rx
            .iter()
            .map(|l| RxSignal::find(res, (l.message, l.signal)).ok_or_else(|| outside("rx", l)))
            .collect::<Result<_, _>>()?;
        let tx_links = res
            .tx
            .iter()
            .map(|l| TxSignal::find(res, (l.message, l.signal)).ok_or_else(|| outside("tx", l)))
            .collect::<Result<_, _>>()?;
        Ok(Transport {
            db,
            bus,
            inbox: Inbox::new(db, &res.rx_messages, freshness),
            outbox: Outbox::new(db, &res.tx_messages),
            port,
            answers: Vec::new(),
            rx_links,
            tx_links,
        })
    }

    /// Before the first cycle: the CANopen side's start-up (the drives' boot-up messages; the
    /// master's NMT and SDO sequence, waiting at most `timeout`).
    pub fn start(&mut self, timeout: Duration) -> Result<(), String> {
        match &mut self.port {
            Some(p) => p.start(self.bus.as_mut(), timeout),
            None => Ok(()),
        }
    }

    /// Lockstep: from now on take the frames of cycle `k` only.
    pub fn set_cycle(&mut self, k: u64) {
        self.inbox.set_cycle(k);
        if let Some(p) = &mut self.port {
            p.set_cycle(k);
        }
    }

    /// Has the whole receive set of the cycle come (DBC messages and the CANopen side's)?
    pub fn complete(&self) -> bool {
        self.inbox.all_queued() && self.port.as_ref().is_none_or(Port::complete)
    }

    /// Has every message of the receive set been used at least once, and the CANopen side
    /// heard its peer?
    pub fn peer_heard(&self) -> bool {
        self.inbox.all_seen() && self.port.as_ref().is_none_or(Port::heard)
    }

    /// What of the receive set has not come.
    pub fn missing(&self) -> Vec<String> {
        let mut m: Vec<String> = self.inbox.missing().into_iter().map(str::to_owned).collect();
        m.extend(self.port.iter().flat_map(Port::missing));
        m
    }

    /// Put the FMU outputs into the outgoing messages: one per tx link, then the CANopen
    /// side's ([`crate::mapping::Resolved::port_outputs`]).
    pub fn put_outputs(&mut self, outputs: &[f64]) -> Result<(), String> {
        let (mapped, port) = outputs.split_at(self.tx_links.len().min(outputs.len()));
        for (&at, &v) in self.tx_links.iter().zip(mapped) {
            self.outbox.set(at, v);
        }
        match &mut self.port {
            Some(p) => p.put_outputs(port),
            None => Ok(()),
        }
    }

    /// The run has ended: the next frames are this node's last ([`crate::role::Role::farewell`]).
    pub fn farewell(&mut self) {
        if let Some(p) = &mut self.port {
            p.farewell();
        }
    }

    /// Encode and send this node's messages for cycle `k`, then the CANopen side's frames.
    pub fn send(&mut self, k: u64) -> Result<(), String> {
        self.outbox.send(self.db, self.bus.as_mut(), k)?;
        if let Some(p) = &mut self.port {
            p.frames(k, &mut self.answers);
        }
        self.flush_answers()
    }

    fn flush_answers(&mut self) -> Result<(), String> {
        for f in self.answers.drain(..) {
            self.bus.send(&f).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Send the frames of this cycle (and of the previous one) again.
    pub fn resend(&mut self, with_previous: bool) -> Result<(), String> {
        self.outbox.resend(self.bus.as_mut(), with_previous)
    }

    /// Wait at most `wait` for one frame and take it in (a frame of the CANopen side goes to
    /// it, and its answers out). Returns whether one came.
    pub fn receive(&mut self, wait: Duration) -> Result<bool, String> {
        Ok(self.receive_one(wait)?.is_some())
    }

    /// [`Transport::receive`], returning the frame's arrival time.
    fn receive_one(&mut self, wait: Duration) -> Result<Option<Instant>, String> {
        if let Some(p) = &mut self.port {
            p.poll(&mut self.answers);
            self.flush_answers()?;
        }
        match self.bus.recv(Some(wait)).map_err(|e| e.to_string())? {
            Some(r) => {
                let at = r.at;
                match &mut self.port {
                    Some(p) if r.kind == Kind::Data && !r.frame.extended && !r.frame.fd && p.claims(r.frame.id) => {
                        p.intake(&r.frame, &mut self.answers);
                        self.flush_answers()?;
                    }
                    _ => {
                        self.inbox.intake(r);
                    }
                }
                Ok(Some(at))
            }
            None => Ok(None),
        }
    }

    /// Take in everything that has arrived, without waiting. It ends at the first frame that
    /// arrived after the call (or an empty queue): frames that keep coming faster than they are
    /// taken in (a flood) cannot keep it going.
    pub fn drain(&mut self) -> Result<(), String> {
        let start = Instant::now();
        while let Some(at) = self.receive_one(Duration::ZERO)? {
            if at > start {
                break;
            }
        }
        Ok(())
    }

    /// Cycle `k`'s set from the slots' values and the CANopen side's (one value per rx link,
    /// then the port's inputs, [`crate::mapping::Resolved::port_inputs`]).
    pub fn rx_set(
        &mut self,
        k: u64,
        slots: Vec<Option<Vec<f64>>>,
        valid: bool,
        synchronous: bool,
        newest_arrival: Option<Instant>,
        late: bool,
    ) -> Result<RxSet, String> {
        let mut data: Vec<Option<f64>> = self
            .rx_links
            .iter()
            .map(|at| slots.get(at.slot).and_then(|v| v.as_ref()).and_then(|v| v.get(at.signal)).copied())
            .collect();
        let mut drives = None;
        if let Some(p) = &mut self.port {
            let (values, status) = p.take(k, synchronous, late, &mut self.answers);
            data.extend(values);
            drives = status;
            self.flush_answers()?;
        }
        Ok(RxSet { slots, data, valid, synchronous, newest_arrival, late, drives })
    }

    /// The reception counts and the CANopen side's into the summary.
    pub fn summarize(&self, s: &mut Summary) {
        self.inbox.summarize(s);
        s.canopen = self.port.as_ref().map(|p| p.stats().clone());
        if let Some(f) = self.port.as_ref().and_then(Port::fault_stats) {
            s.drive_faults = Some(f.clone());
        }
    }

    /// The CANopen master: why the run is to end now (`--on-drive-fault stop`), if it is.
    pub fn stop_reason(&self) -> Option<&str> {
        self.port.as_ref()?.fault_stop()
    }

    pub fn bus_name(&self) -> &str {
        self.bus.name()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    #[test]
    fn remote_and_error_frames_are_counted_and_never_filed() {
        let db = Database::hexapod();
        let heartbeat = db.messages.iter().position(|m| m.name == "Heartbeat").unwrap();
        let mut inbox = Inbox::new(&db, &[heartbeat], Freshness::Realtime);
        let id = db.messages[heartbeat].id;
        let frame = Frame { id, extended: false, fd: false, data: Vec::new() };
        for kind in [Kind::Remote, Kind::Remote, Kind::Error] {
            inbox.intake(Received { frame: frame.clone(), at: Instant::now(), kind });
        }
        assert_eq!((inbox.remote_frames, inbox.error_frames, inbox.unknown_id), (2, 1, 0));
        assert!(!inbox.all_queued());
        assert_eq!(inbox.slots[0].stats.rejected(), 0);
        let mut s = Summary::default();
        inbox.summarize(&mut s);
        assert_eq!((s.remote_frames, s.error_frames), (2, 1));
    }

    #[test]
    fn a_set_split_over_late_cycles_is_fresh_once_every_message_came() {
        let db = Database::hexapod();
        let two: Vec<usize> = ["Heartbeat", "MotorCmd_L1"]
            .iter()
            .map(|n| db.messages.iter().position(|m| &m.name == n).unwrap())
            .collect();
        let mut inbox = Inbox::new(&db, &two, Freshness::Realtime);
        let put = |inbox: &mut Inbox, slot: usize| inbox.slots[slot].queue.push_back((vec![1.0], Instant::now()));
        put(&mut inbox, 0);
        put(&mut inbox, 1);
        assert!(inbox.take_newest(false).1, "a whole set in a cycle that kept time");
        // a catch-up: the next set comes split over two late cycles
        put(&mut inbox, 0);
        assert!(!inbox.take_newest(true).1);
        put(&mut inbox, 1);
        assert!(inbox.take_newest(true).1, "every message came since the last cycle that kept time");
        assert!(inbox.take_newest(false).1, "nor is the cycle that keeps time again told otherwise");
        // the window starts again there: nothing new is not fresh
        assert!(!inbox.take_newest(false).1);
        put(&mut inbox, 0);
        assert!(!inbox.take_newest(false).1, "on time, the set must come whole");
    }

    /// A bus that always has one more frame (an endless flood, faster than any taker); past a
    /// million frames taken the drain counts as endless.
    struct Endless(u64);

    impl Bus for Endless {
        fn send(&mut self, _: &Frame) -> std::io::Result<()> {
            Ok(())
        }
        fn recv(&mut self, _: Option<Duration>) -> std::io::Result<Option<Received>> {
            self.0 += 1;
            assert!(self.0 < 1_000_000, "the drain does not end");
            let frame = Frame { id: 0x7FF, extended: false, fd: false, data: vec![0; 8] };
            Ok(Some(Received { frame, at: Instant::now(), kind: Kind::Data }))
        }
        fn name(&self) -> &str {
            "endless"
        }
    }

    #[test]
    fn a_drain_ends_although_frames_keep_coming() {
        let db = Database::hexapod();
        let res = Resolved {
            node: "robot".into(),
            role: crate::protocol::RoleKind::Robot,
            rx_messages: Vec::new(),
            tx_messages: Vec::new(),
            rx: Vec::new(),
            tx: Vec::new(),
            role_tx: HashMap::new(),
            role_rx: HashMap::new(),
            drives: None,
        };
        let mut tp = Transport::new(&db, &res, Box::new(Endless(0)), Freshness::Realtime, None).unwrap();
        // every frame arrives after the drain began: it takes the first in and ends
        tp.drain().unwrap();
        assert_eq!(tp.inbox.unknown_id, 1);
    }
}
