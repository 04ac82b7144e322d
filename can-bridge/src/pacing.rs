//! How a node's cycles are paced: the [`Pacing`] strategies. Cycle k runs at t_k = k * period (the
//! same arithmetic as the co-simulation master).
//!
//! - [`Lockstep`]: send this node's messages (FMU outputs at t_k, role signals), wait until one
//!   valid frame of every message the other nodes send has arrived for cycle k, then step. Both
//!   nodes doing this is exactly a Jacobi co-simulation whose exchanged values pass through the
//!   DBC's quantisation. Only frames of cycle k are taken (their freshness value, [`crate::e2e`]),
//!   so nothing replayed, late or out of order is used: a set that does not come is missing, and
//!   the next cycle takes its own set again (resynchronisation).
//! - [`Realtime`]: wake at each tick of the wall clock (receiving while it waits), take the newest
//!   valid frame of each message (holding older values; a role may wait up to half a period for a set that is late
//!   because the two clocks are out of phase), step, send the outputs. Deadline misses and the
//!   wake-up jitter are measured. A role that [waits for its peer](Role::waits_for_peer) (the
//!   controller) starts its clock only once a whole set of the peer's frames has come, half a
//!   period after it ([`Realtime::start`]). After a stall the node steps the missed cycles
//!   back to back (its catch-up), sending at most one set per period of wall time.
//!
//! Lockstep start-up: while waiting in cycles 0 and 1, a node repeats its frames of cycles 0..=k
//! every 50 ms, so the two may be started in any order (the first frames of the node that is
//! ready first may go out before the other listens).

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::role::{MissingSet, Role};
use crate::stats::{Samples, Summary, Timing};
use crate::transport::{Freshness, RxSet, Transport};

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    Lockstep,
    Realtime,
}

/// When a real-time node's clock starts (`--start`; default: the role's,
/// [`Role::waits_for_peer`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// Once a whole set of the peer's frames has come (at most `--timeout`), half a period
    /// after it.
    Peer,
    /// As soon as the FMU is loaded (and the CANopen start-up done).
    Now,
}

/// Lockstep start-up: how often the frames of cycles 0 and 1 are repeated while waiting.
const STARTUP_REPEAT: Duration = Duration::from_millis(50);
/// How often a waiting node looks at the stop flag.
const STOP_POLL: Duration = Duration::from_millis(100);

/// A flag set (by a signal handler) to end the run early.
pub type StopFlag = Option<&'static AtomicBool>;

pub fn stopping(stop: StopFlag) -> bool {
    stop.is_some_and(|s| s.load(Ordering::Relaxed))
}

/// When a node sends, waits and steps. The cycle loop ([`crate::node`]) calls, for each cycle k:
/// [`Pacing::tick`], then (unless it is the last, output-only one) [`Pacing::before_step`], the
/// FMU step, [`Pacing::after_step`] with the outputs at t_{k+1}.
pub trait Pacing {
    /// How received frames are placed in time.
    fn freshness(&self) -> Freshness;

    /// The run starts (after the FMU's initialisation): the wall clock at t = 0, or `None`
    /// when a stop was asked before it did.
    fn start(&mut self, _tp: &mut Transport, _role: &dyn Role) -> Result<Option<Instant>, String> {
        Ok(Some(Instant::now()))
    }

    /// Wait for the start of cycle `k` (taking in the frames that come meanwhile).
    fn tick(&mut self, _k: u64, _tp: &mut Transport) -> Result<(), String> {
        Ok(())
    }

    /// The frames exchanged before the step of cycle `k` (`outputs`: the FMU's at t_k), and the
    /// set the step runs on; `None` when a stop was asked while waiting.
    fn before_step(
        &mut self,
        k: u64,
        outputs: &[f64],
        tp: &mut Transport,
        role: &mut dyn Role,
    ) -> Result<Option<RxSet>, String>;

    /// After the step of cycle `k` (`outputs`: the FMU's at t_{k+1}).
    fn after_step(
        &mut self,
        _k: u64,
        _outputs: &[f64],
        _tp: &mut Transport,
        _role: &mut dyn Role,
    ) -> Result<(), String> {
        Ok(())
    }

    /// The run ended in cycle `k` (its set not sent: the sets are numbered by the cycle whose
    /// step computed them): send the role's last set as cycle `k` ([`Role::farewell`]), with the
    /// FMU's last `outputs`. Real time only: in lockstep the peer takes only frames of its own
    /// cycles, and the pair ends together.
    fn farewell(&mut self, _k: u64, _outputs: &[f64], _tp: &mut Transport, _role: &mut dyn Role) -> Result<(), String> {
        Ok(())
    }

    /// Flush the log row of cycle `k` to the file at once.
    fn flush_row(&self, k: u64) -> bool;

    /// The pacing's figures into the summary.
    fn summarize(&self, s: &mut Summary);
}

/// The pacing of `mode`.
pub fn new(mode: Mode, period: f64, timeout: Duration, stop: StopFlag, start: Option<Start>) -> Box<dyn Pacing> {
    match mode {
        Mode::Lockstep => Box::new(Lockstep::new(period, timeout, stop)),
        Mode::Realtime => Box::new(Realtime::new(period, timeout, stop, start)),
    }
}

/// Send this node's messages of cycle `k`: the mapped outputs, then the role's signals.
fn send(k: u64, outputs: &[f64], peer_seen: bool, tp: &mut Transport, role: &mut dyn Role) -> Result<(), String> {
    tp.put_outputs(outputs)?;
    role.fill(k, peer_seen, &mut tp.outbox);
    tp.send(k)?;
    role.sent(k, Instant::now());
    Ok(())
}

fn now_to(deadline: Instant) -> Duration {
    deadline.saturating_duration_since(Instant::now())
}

/// Step when the whole set of the cycle has arrived: deterministic, as fast as the two go.
pub struct Lockstep {
    period: f64,
    /// Longest wait for a cycle's frames before the peer counts as lost.
    timeout: Duration,
    stop: StopFlag,
    /// The last cycle's set did not come (the role rode it out): wait one period only.
    peer_lost: bool,
    startup_repeats: u64,
    peer_timeouts: u64,
}

impl Lockstep {
    pub fn new(period: f64, timeout: Duration, stop: StopFlag) -> Lockstep {
        Lockstep { period, timeout, stop, peer_lost: false, startup_repeats: 0, peer_timeouts: 0 }
    }

    /// Wait until every receive slot holds a frame (or the time runs out). `false`: no complete
    /// set (stop asked, or the role rode out the missing set).
    fn wait_for_set(&mut self, k: u64, tp: &mut Transport, role: &mut dyn Role) -> Result<bool, String> {
        let limit = if self.peer_lost { Duration::from_secs_f64(self.period) } else { self.timeout };
        let deadline = Instant::now() + limit;
        let mut next_repeat = Instant::now() + STARTUP_REPEAT;
        while !tp.complete() {
            if stopping(self.stop) {
                return Ok(false);
            }
            // start-up: the other node may not have listened when our first frames went out.
            // While waiting in cycles 0 and 1, repeat the frames of cycles 0..=k every 50 ms
            // (same bytes, same counters: a receiver that has them already drops the copies as
            // repeated or stale). The other node's cycle-1 set shows it had our cycle 0; from
            // cycle 2 on nothing is repeated.
            let startup = k <= 1;
            if startup && Instant::now() >= next_repeat {
                tp.resend(k == 1)?;
                self.startup_repeats += 1;
                next_repeat = Instant::now() + STARTUP_REPEAT;
            }
            let wait = now_to(deadline).min(if startup { now_to(next_repeat) } else { STOP_POLL });
            // the deadline holds however many other frames keep coming (a flood must not keep
            // a node waiting past it)
            tp.receive(wait)?;
            if tp.complete() || Instant::now() < deadline {
                continue;
            }
            let missing = tp.missing();
            let m = MissingSet { cycle: k, waited: limit, messages: &missing, first: !self.peer_lost };
            if role.ride_out(&m) {
                self.peer_lost = true;
                self.peer_timeouts += 1;
                return Ok(false);
            }
            return Err(format!(
                "cycle {k}: no complete set of frames within {:.3} s; missing {} (is the other node running on {}?)",
                limit.as_secs_f64(),
                missing.join(", "),
                tp.bus_name()
            ));
        }
        self.peer_lost = false;
        Ok(true)
    }
}

impl Pacing for Lockstep {
    fn freshness(&self) -> Freshness {
        Freshness::Lockstep
    }

    fn before_step(
        &mut self,
        k: u64,
        outputs: &[f64],
        tp: &mut Transport,
        role: &mut dyn Role,
    ) -> Result<Option<RxSet>, String> {
        // the set of cycle k is complete by construction: the peer is always there
        tp.set_cycle(k);
        send(k, outputs, true, tp, role)?;
        let complete = self.wait_for_set(k, tp, role)?;
        if stopping(self.stop) {
            return Ok(None);
        }
        let slots = tp.inbox.take_oldest(complete);
        Ok(Some(tp.rx_set(k, slots, complete, true, None, false)?))
    }

    fn flush_row(&self, k: u64) -> bool {
        k.is_multiple_of(100)
    }

    fn summarize(&self, s: &mut Summary) {
        s.startup_repeats = self.startup_repeats;
        s.peer_timeouts = self.peer_timeouts;
    }
}

/// Paced by the wall clock.
pub struct Realtime {
    period: f64,
    /// The wall clock at t = 0.
    wall0: Instant,
    jitter: Samples,
    deadline_misses: u64,
    /// The current cycle is [late](KeptTime::begin).
    late: bool,
    kept_time: KeptTime,
    /// The start: when (`None`: the role's choice), the longest wait for the peer, and the
    /// stop flag.
    start: Option<Start>,
    timeout: Duration,
    stop: StopFlag,
    /// When the last set went out, and the catch-up cycles whose set did not
    /// ([`Pacing::after_step`]).
    last_send: Option<Instant>,
    sets_not_sent: u64,
}

/// Which cycles of a real-time node are its own catch-up. A cycle whose tick had passed when
/// the previous one ended does not wait: it runs right after it. When it begins within a period
/// of the last cycle that kept time (a cycle begins when its wait ends), it is late: catching up after a stall runs many cycles in
/// little wall time, in which no peer can have sent a new set for each. The cycles of a node
/// that overruns every period are each a period apart, and each keeps time.
#[derive(Debug, Clone, Copy)]
struct KeptTime {
    period: Duration,
    /// When the last cycle that kept time began.
    last: Option<Instant>,
}

impl KeptTime {
    /// A cycle begins its work at `start`, after it `waited` for its tick or not (its tick had
    /// passed): is it late? The time is the one after the wait, so that a node stalled while it
    /// waited for a tick takes the cycle it resumes in as its last that kept time.
    fn begin(&mut self, start: Instant, waited: bool) -> bool {
        let late = !waited && self.last.is_some_and(|t| start.duration_since(t) < self.period);
        if !late {
            self.last = Some(start);
        }
        late
    }
}

impl Realtime {
    pub fn new(period: f64, timeout: Duration, stop: StopFlag, start: Option<Start>) -> Realtime {
        Realtime {
            period,
            wall0: Instant::now(),
            jitter: Samples::default(),
            deadline_misses: 0,
            late: false,
            kept_time: KeptTime { period: Duration::from_secs_f64(period), last: None },
            start,
            timeout,
            stop,
            last_send: None,
            sets_not_sent: 0,
        }
    }

    /// Wait (at most the timeout) for a whole set of the peer's frames that comes now: the
    /// frames that came before, while the FMU was loaded, are dropped (their set may be
    /// incomplete or old, and their arrival says nothing of the peer's phase). Returns the
    /// arrival of the frame that completed the set, or `None` when a stop was asked.
    fn await_peer(&mut self, tp: &mut Transport) -> Result<Option<Instant>, String> {
        let deadline = Instant::now() + self.timeout;
        tp.drain()?;
        tp.inbox.forget_queued();
        while !tp.inbox.all_queued() {
            if stopping(self.stop) {
                return Ok(None);
            }
            if Instant::now() >= deadline {
                return Err(format!(
                    "real-time start: no whole set of frames from {} within {:.1} s; missing {} (is it running on {}? \
                     --timeout sets the wait)",
                    tp.inbox.senders().join(" and "),
                    self.timeout.as_secs_f64(),
                    tp.inbox.missing().join(", "),
                    tp.bus_name()
                ));
            }
            tp.receive(now_to(deadline).min(STOP_POLL))?;
        }
        Ok(tp.inbox.newest_queued_arrival())
    }

    /// The wall-clock time of simulated time `t`.
    fn at(&self, t: f64) -> Instant {
        self.wall0 + Duration::from_secs_f64(t)
    }
}

impl Pacing for Realtime {
    fn freshness(&self) -> Freshness {
        Freshness::Realtime
    }

    /// Now, or for a role that waits for its peer half a period after the peer's first whole
    /// set came: the peer's later sets then come half a period before this node's ticks, so
    /// either may be late or early by up to half a period before a set is missed (the largest
    /// margin both ways); and the answer reaches the peer half a period after its set.
    fn start(&mut self, tp: &mut Transport, role: &dyn Role) -> Result<Option<Instant>, String> {
        let peer = self.start.map_or(role.waits_for_peer(), |s| s == Start::Peer);
        self.wall0 = if peer {
            let Some(at) = self.await_peer(tp)? else { return Ok(None) };
            at + Duration::from_secs_f64(0.5 * self.period)
        } else {
            Instant::now()
        };
        Ok(Some(self.wall0))
    }

    fn tick(&mut self, k: u64, tp: &mut Transport) -> Result<(), String> {
        let tick = self.at(k as f64 * self.period);
        let waited = Instant::now() <= tick;
        wait_until(tick, tp)?;
        let start = Instant::now();
        self.late = self.kept_time.begin(start, waited);
        self.jitter.push(start.saturating_duration_since(tick).as_secs_f64());
        Ok(())
    }

    /// The newest frame of each message at the tick. A role that [awaits a late
    /// set](Role::awaits_late_set) waits until half a period after the tick, once it has heard
    /// its peer ([`Transport::peer_heard`]; before, there is no set to wait for, and waiting would only
    /// delay its own frames by half a period: the phase a peer that waits for it takes).
    fn before_step(
        &mut self,
        k: u64,
        _outputs: &[f64],
        tp: &mut Transport,
        role: &mut dyn Role,
    ) -> Result<Option<RxSet>, String> {
        tp.drain()?;
        if role.awaits_late_set() && tp.peer_heard() {
            let grace = self.at(k as f64 * self.period + 0.5 * self.period);
            while !tp.complete() && Instant::now() < grace {
                if !tp.receive(now_to(grace))? {
                    break;
                }
            }
        }
        let (slots, fresh, newest_arrival) = tp.inbox.take_newest(self.late);
        Ok(Some(tp.rx_set(k, slots, fresh, false, newest_arrival, self.late)?))
    }

    /// Send the set of cycle `k`, but in a catch-up at most one set per period of wall time:
    /// a late cycle whose next tick has passed too (the catch-up goes on) sends nothing when a
    /// set went out less than a period ago; the catch-up's first cycle (it keeps time) and its
    /// last (the next cycle waits for its tick) always send. The peer takes only the newest
    /// set, and every missed cycle's set back to back is a burst on the bus (30 sets after a
    /// 0.3 s stall, about 1100 frames with CANopen drives: 0.15 s of a 1 Mbit/s bus, more than
    /// a SocketCAN transmit queue holds), while one set per period keeps the peer's watchdog
    /// fed as the cycles come.
    fn after_step(&mut self, k: u64, outputs: &[f64], tp: &mut Transport, role: &mut dyn Role) -> Result<(), String> {
        let next_tick = self.at((k + 1) as f64 * self.period);
        let now = Instant::now();
        let period = self.kept_time.period;
        if self.late && now > next_tick && self.last_send.is_some_and(|t| now.duration_since(t) < period) {
            self.sets_not_sent += 1;
        } else {
            // enable the peer only once every message of it has been received
            let peer_seen = tp.inbox.all_seen();
            send(k, outputs, peer_seen, tp, role)?;
            self.last_send = Some(Instant::now());
        }
        if Instant::now() > next_tick {
            self.deadline_misses += 1;
        }
        Ok(())
    }

    fn farewell(&mut self, k: u64, outputs: &[f64], tp: &mut Transport, role: &mut dyn Role) -> Result<(), String> {
        if role.farewell() {
            tp.farewell();
            // the last set disables the peer whatever it has seen
            send(k, outputs, false, tp, role)?;
        }
        Ok(())
    }

    fn flush_row(&self, _k: u64) -> bool {
        true
    }

    fn summarize(&self, s: &mut Summary) {
        let j = self.jitter.spread();
        s.timing = Some(Timing {
            deadline_misses: self.deadline_misses,
            sets_not_sent: self.sets_not_sent,
            jitter_mean_s: j.mean,
            jitter_p99_s: j.p99,
            jitter_max_s: j.max,
            ..Timing::default()
        });
    }
}

/// Wait until `deadline`: receiving frames (the checks file them; the CANopen side answers at
/// once, as a drive answers an SDO request or a SYNC) until about 1 ms before, then a short spin.
fn wait_until(deadline: Instant, tp: &mut Transport) -> Result<(), String> {
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Ok(());
        }
        if left > Duration::from_millis(1) {
            tp.receive(left - Duration::from_millis(1))?;
        } else {
            std::thread::yield_now();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kept(period_ms: u64) -> KeptTime {
        KeptTime { period: Duration::from_millis(period_ms), last: None }
    }

    #[test]
    fn cycles_that_wait_for_their_tick_keep_time() {
        let (t0, p) = (Instant::now(), Duration::from_millis(10));
        let mut k = kept(10);
        for i in 0..10 {
            assert!(!k.begin(t0 + p * i + Duration::from_micros(20), true), "cycle {i}");
        }
    }

    #[test]
    fn a_catch_up_after_a_stall_is_late_but_its_first_cycle() {
        // stalled from cycle 5 to 35: on resume, cycles 5..35 run 50 us apart
        let (t0, p) = (Instant::now(), Duration::from_millis(10));
        let mut k = kept(10);
        assert!(!k.begin(t0, true));
        let resume = t0 + p * 35;
        let late: Vec<bool> = (5..35).map(|i| k.begin(resume + Duration::from_micros(50) * (i - 5), false)).collect();
        assert!(!late[0] && late[1..].iter().all(|&l| l), "{late:?}");
        // cycle 35's tick passed during the catch-up, too; cycle 36's is waited for again
        assert!(k.begin(resume + Duration::from_micros(1500), false));
        assert!(!k.begin(t0 + p * 36 + Duration::from_micros(20), true));
    }

    #[test]
    fn a_stall_while_waiting_makes_the_cycle_it_resumes_in_the_one_that_kept_time() {
        // stopped while cycle 5 waited for its tick, resumed 300 ms later: cycle 5 begins then
        // (it waited), and the cycles after it run back to back: late (CI, 2026-12-25: they
        // counted as kept when the time was taken before the wait)
        let (t0, p) = (Instant::now(), Duration::from_millis(10));
        let mut k = kept(10);
        assert!(!k.begin(t0 + p * 4, true));
        let resume = t0 + p * 35;
        assert!(!k.begin(resume, true));
        assert!(k.begin(resume + Duration::from_micros(50), false), "cycle 6");
        assert!(k.begin(resume + Duration::from_micros(100), false), "cycle 7");
    }

    #[test]
    fn a_node_that_overruns_every_period_keeps_time() {
        // each cycle takes 1.5 periods: every tick has passed, but the cycles are a period apart
        let (t0, p) = (Instant::now(), Duration::from_millis(10));
        let mut k = kept(10);
        for i in 0..20u32 {
            assert!(!k.begin(t0 + p * 3 * i / 2, i == 0), "cycle {i}");
        }
    }
}
