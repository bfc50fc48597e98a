//! A fixed team of threads for the explicit loop's parallel passes.
//!
//! A step of the face assembly is one or two short parallel passes
//! (about half a millisecond on Case 4), thousands of times a second. A
//! fork-join pool puts its idle workers to sleep and wakes them for the
//! next pass; the team's workers stay with the loop instead: between
//! passes they spin, then yield, and they park only when the loop has
//! not called them for a while (output, checks, the end of a run).
//!
//! No round waits for a worker that has not joined it. A worker joins a
//! round through its *gate* (the round's number, a closed flag and the
//! count of workers inside); the caller does its share, then closes the
//! gate and waits only for the workers inside. The items of a round are
//! claimed one at a time by whoever comes, so a worker that the system
//! has descheduled (another process on its core) costs the round nothing
//! unless it holds an item: on a loaded machine the caller then does the
//! work alone, at the speed of one thread, instead of waiting a time
//! slice for a worker to wake up at every pass.
//!
//! The team changes who computes, never what: [`Team::map`] hands out
//! whole items (the model's parts) and returns their results in item
//! order, so the results are bitwise those of a serial loop on any number
//! of threads.
//!
//! Each member has a home range of the items (member `m` of `n`: items
//! `m len / n .. (m + 1) len / n`) and takes its own first, then helps
//! the others with what is left of theirs. A part then stays on one core
//! from step to step while the load is even (its nodes, written in one
//! step, are read in the next from that core's cache, not fetched from
//! the other core's), and a member whose home is cheaper (no damage
//! there) still shares the rest.

// The job of a round is shared with the workers with its lifetime erased.
#![allow(unsafe_code)]

use std::panic::{self, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{self, JoinHandle};

/// Spin-loop hints of a waiting member before it starts yielding.
const SPIN: u32 = 1 << 12;

/// Yields of an idle worker before it parks.
const YIELD: u32 = 1 << 10;

/// A job: what every member runs once per [`Team::run`], given the
/// member's index (0: the caller).
type Job = dyn Fn(usize) + Sync;

/// The job of the current round, its lifetime erased (see [`Team::run`]).
struct JobRef(*const Job);

// SAFETY: the pointee is `Sync`, and `Team::run` keeps it alive until
// every worker has finished with it.
unsafe impl Send for JobRef {}

/// The gate's closed flag: no worker may join the round any more.
const CLOSED: u64 = 1 << 31;
/// The gate's count of workers inside the round.
const INSIDE: u64 = CLOSED - 1;

/// The gate of a round: its number (low 32 bits) in the high half, then
/// [`CLOSED`], then the workers inside ([`INSIDE`]).
fn gate(round: u64) -> u64 {
    (round & 0xffff_ffff) << 32
}

/// What the members share.
struct Shared {
    /// Round counter: a worker may join each round once.
    round: AtomicU64,
    /// The current round's job.
    job: Mutex<Option<JobRef>>,
    /// The current round's gate (see [`gate`]).
    gate: AtomicU64,
    /// A worker's job panicked in the current round.
    panicked: AtomicBool,
    /// The team is being dropped.
    stop: AtomicBool,
}

/// The calling thread and `threads - 1` workers (see the module docs).
pub struct Team {
    shared: Arc<Shared>,
    workers: Vec<JoinHandle<()>>,
}

impl core::fmt::Debug for Team {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Team").field("threads", &self.threads()).finish()
    }
}

impl Team {
    /// A team of `threads` (at least 1: the caller alone).
    pub fn new(threads: usize) -> Self {
        let shared = Arc::new(Shared {
            round: AtomicU64::new(0),
            job: Mutex::new(None),
            gate: AtomicU64::new(gate(0) | CLOSED),
            panicked: AtomicBool::new(false),
            stop: AtomicBool::new(false),
        });
        let workers = (1..threads.max(1))
            .map_while(|i| {
                let s = Arc::clone(&shared);
                thread::Builder::new()
                    .name(format!("hfdem-team-{i}"))
                    .spawn(move || work(&s, i))
                    .ok()
            })
            .collect();
        Team { shared, workers }
    }

    /// Threads, the caller's included.
    pub fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Runs `job` on the caller (index 0) and on every worker (index
    /// 1..) that joins the round before the caller has done its share,
    /// and returns when those have finished: `job` must do the whole work
    /// in any member alone (as [`Team::map`]'s does). A panic in any
    /// member is resumed here.
    fn run(&mut self, job: &(dyn Fn(usize) + Sync)) {
        if self.workers.is_empty() {
            job(0);
            return;
        }
        let s = &*self.shared;
        // SAFETY: only the lifetime is erased. A worker uses the pointer
        // only between joining the round through its open gate and
        // leaving it, and this function does not return (or unwind)
        // before it has closed the gate, seen no worker inside and cleared
        // the pointer, so `job` outlives every use. `&mut self` keeps
        // rounds from overlapping.
        let erased: *const Job =
            unsafe { core::mem::transmute::<*const (dyn Fn(usize) + Sync + '_), *const Job>(job) };
        *s.job.lock().unwrap_or_else(PoisonError::into_inner) = Some(JobRef(erased));
        let round = s.round.load(Ordering::Relaxed) + 1;
        s.gate.store(gate(round), Ordering::SeqCst);
        s.round.store(round, Ordering::SeqCst);
        for w in &self.workers {
            w.thread().unpark();
        }
        let mine = panic::catch_unwind(AssertUnwindSafe(|| job(0)));
        let mut g = s.gate.fetch_or(CLOSED, Ordering::AcqRel) | CLOSED;
        let mut waits = 0u32;
        while g & INSIDE != 0 {
            idle(&mut waits, false);
            g = s.gate.load(Ordering::Acquire);
        }
        *s.job.lock().unwrap_or_else(PoisonError::into_inner) = None;
        if let Err(p) = mine {
            panic::resume_unwind(p);
        }
        if s.panicked.swap(false, Ordering::SeqCst) {
            panic!("a thread of the explicit loop's team panicked");
        }
    }

    /// `f` of every item, the items handed out to the members one at a
    /// time, each member's home range first (see the module docs); the
    /// results in item order, whoever computed them.
    pub fn map<W: Send, R: Send>(&mut self, items: Vec<W>, f: impl Fn(W) -> R + Sync) -> Vec<R> {
        if self.workers.is_empty() || items.len() < 2 {
            return items.into_iter().map(f).collect();
        }
        let slots: Vec<Mutex<(Option<W>, Option<R>)>> =
            items.into_iter().map(|w| Mutex::new((Some(w), None))).collect();
        let members = self.threads();
        let home = |m: usize| m * slots.len() / members;
        // Next unclaimed item of each member's home range.
        let next: Vec<AtomicUsize> = (0..members).map(|m| AtomicUsize::new(home(m))).collect();
        self.run(&|me| {
            for k in 0..members {
                let m = (me + k) % members;
                loop {
                    let i = next[m].fetch_add(1, Ordering::Relaxed);
                    if i >= home(m + 1) {
                        break;
                    }
                    let Some(slot) = slots.get(i) else { break };
                    let item = slot.lock().unwrap_or_else(PoisonError::into_inner).0.take();
                    if let Some(w) = item {
                        let r = f(w);
                        slot.lock().unwrap_or_else(PoisonError::into_inner).1 = Some(r);
                    }
                }
            }
        });
        slots
            .into_iter()
            .filter_map(|s| s.into_inner().unwrap_or_else(PoisonError::into_inner).1)
            .collect()
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        for w in &self.workers {
            w.thread().unpark();
        }
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// One wait of a member for the others: spin, then yield; a worker
/// (`park`) then parks until [`Team::run`] or the drop unparks it (both
/// do after the change it waits for, so no wake-up is lost).
fn idle(waits: &mut u32, park: bool) {
    *waits = waits.saturating_add(1);
    if *waits < SPIN {
        core::hint::spin_loop();
    } else if *waits < SPIN + YIELD || !park {
        thread::yield_now();
    } else {
        thread::park();
    }
}

/// Worker `me`: runs each round's job once, until the team stops.
fn work(s: &Shared, me: usize) {
    let mut seen = 0u64;
    loop {
        let mut waits = 0u32;
        loop {
            if s.stop.load(Ordering::Acquire) {
                return;
            }
            let r = s.round.load(Ordering::Acquire);
            if r != seen {
                seen = r;
                break;
            }
            idle(&mut waits, true);
        }
        if !join(s, seen) {
            continue;
        }
        let job = s
            .job
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .as_ref()
            .map(|j| j.0);
        if let Some(job) = job {
            // SAFETY: `Team::run` keeps the job alive until it has closed
            // the gate and seen no worker inside, which needs this
            // worker's leaving below.
            let ok = panic::catch_unwind(AssertUnwindSafe(|| unsafe { (*job)(me) }));
            if ok.is_err() {
                s.panicked.store(true, Ordering::SeqCst);
            }
        }
        s.gate.fetch_sub(1, Ordering::AcqRel);
    }
}

/// A worker enters `round` if its gate is still open; false if the
/// caller has closed it (or begun another round): the round is done
/// without this worker.
fn join(s: &Shared, round: u64) -> bool {
    let mut g = s.gate.load(Ordering::Acquire);
    loop {
        if g & !(CLOSED | INSIDE) != gate(round) || g & CLOSED != 0 {
            return false;
        }
        match s
            .gate
            .compare_exchange_weak(g, g + 1, Ordering::AcqRel, Ordering::Acquire)
        {
            Ok(_) => return true,
            Err(now) => g = now,
        }
    }
}

/// A model's team, made when first needed with the thread count of the
/// pool the model runs in (see [`TeamSlot::get`]); cloning a model gives
/// the clone none.
#[derive(Debug, Default)]
pub struct TeamSlot(Option<(usize, Team)>);

impl Clone for TeamSlot {
    fn clone(&self) -> Self {
        TeamSlot(None)
    }
}

impl TeamSlot {
    /// The team asked for with `threads` threads, made (or remade) if it
    /// was asked for with another count. (A team whose threads could not
    /// all be started runs with those it has.)
    pub fn get(&mut self, threads: usize) -> &mut Team {
        if self.0.as_ref().is_some_and(|(n, _)| *n != threads) {
            self.0 = None;
        }
        &mut self.0.get_or_insert_with(|| (threads, Team::new(threads))).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_keeps_item_order_on_any_team() {
        for threads in [1, 2, 3] {
            let mut team = Team::new(threads);
            for round in 0..200 {
                let items: Vec<usize> = (0..25).collect();
                let out = team.map(items, |i| i * i + round);
                assert_eq!(out, (0..25).map(|i| i * i + round).collect::<Vec<_>>());
            }
        }
    }

    #[test]
    fn items_with_borrows_are_written_once() {
        let mut team = Team::new(2);
        let mut data = vec![0u64; 1000];
        let items: Vec<&mut [u64]> = data.chunks_mut(40).collect();
        let sums = team.map(items, |c| {
            for x in c.iter_mut() {
                *x += 1;
            }
            c.len()
        });
        assert_eq!(sums.iter().sum::<usize>(), 1000);
        assert!(data.iter().all(|x| *x == 1));
    }

    #[test]
    fn a_busy_members_home_is_shared() {
        // Item 0 (the caller's home) waits until item 11, the last of the
        // caller's home, is done: only a member that helps with the
        // caller's range can do it while the caller waits.
        let mut team = Team::new(2);
        let done = AtomicBool::new(false);
        let out = team.map((0..24).collect(), |i: usize| {
            if i == 0 {
                let start = std::time::Instant::now();
                while !done.load(Ordering::Acquire) {
                    if start.elapsed().as_secs() > 20 {
                        return false;
                    }
                    thread::yield_now();
                }
            }
            if i == 11 {
                done.store(true, Ordering::Release);
            }
            true
        });
        assert!(out.iter().all(|ok| *ok), "item 11 was left to the busy caller");
    }

    #[test]
    fn a_worker_panic_reaches_the_caller() {
        let mut team = Team::new(2);
        let r = panic::catch_unwind(AssertUnwindSafe(|| {
            team.map((0..8).collect(), |i: i32| {
                assert!(i != 5, "item 5");
                i
            })
        }));
        assert!(r.is_err());
        // The team still works afterwards.
        assert_eq!(team.map(vec![1, 2, 3], |i| i + 1), vec![2, 3, 4]);
    }
}
