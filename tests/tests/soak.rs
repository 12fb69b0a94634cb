//! Soak: each packaged product FMU instantiated, initialized, stepped, terminated and freed
//! [`CYCLES`] times in one process, with the process's resident memory (VmRSS) and malloc's
//! bytes in use read after a warm-up and at the end. An FMU that keeps anything of an
//! instance past fmi2FreeInstance grows both by that much every cycle; the growth must stay
//! under [`RSS_GROWTH_BOUND_KIB`] and [`HEAP_GROWTH_BOUND_KIB`].
//!
//! One test runs the three FMUs one after the other: both figures are the whole process's, so
//! nothing else may run beside the measurement.

use std::time::Instant;

use e2e::artifacts::{flow_fmu, oscillator_fmu, vehicle_fmu};
use e2e::fmu::LoadedFmu;
use e2e::host::{COARSE_BEAM, Instance, instantiate};
use fmi2::ffi::*;

/// Measured instantiate/step/free cycles of each FMU.
const CYCLES: usize = 1000;
/// Cycles run before the first reading, so the allocator's arenas, the FMU's lazily built
/// tables and the flow solver's thread pool reach their steady size first.
const WARMUP_CYCLES: usize = 50;
/// The largest VmRSS growth (KiB) allowed over [`CYCLES`] cycles of one FMU. A correct FMU
/// frees everything, so what remains is allocator noise: a few 4 KiB pages when the heap
/// happens to extend once, whatever the cycle count. A leaked instance of any of the FMUs
/// (its variable table, names and state: half a kilobyte for the Oscillator, the smallest)
/// adds several times this bound. Smaller leaks can hide from RSS at first, in free heap
/// memory that is already resident; [`HEAP_GROWTH_BOUND_KIB`] catches those.
const RSS_GROWTH_BOUND_KIB: u64 = 128;
/// The largest growth (KiB) of malloc's bytes in use allowed over [`CYCLES`] cycles of one
/// FMU. A correct FMU returns every byte; the noise is the few chunks that glibc's
/// per-thread caches happen to hold at one reading and not at the other (they count as in
/// use), kilobytes. A leak of 33 bytes or more a cycle (32 KiB / 1000 cycles) fails: any
/// allocation of 25 bytes or more, which malloc serves from a chunk of 48 bytes or more.
const HEAP_GROWTH_BOUND_KIB: u64 = 32;

/// The process's resident set size (KiB), VmRSS in /proc/self/status.
fn rss_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    status
        .lines()
        .find_map(|line| line.strip_prefix("VmRSS:"))
        .and_then(|value| value.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap_or_else(|| panic!("no VmRSS in /proc/self/status:\n{status}"))
}

/// glibc's `struct mallinfo2` (malloc.h): ten `size_t` totals over all the allocator's
/// arenas, in declaration order.
#[repr(C)]
struct Mallinfo2([usize; 10]);

impl Mallinfo2 {
    /// `hblkhd`: bytes in blocks mapped with mmap.
    const MAPPED: usize = 4;
    /// `uordblks`: bytes handed out from the arenas.
    const IN_ARENAS: usize = 7;
}

/// malloc's bytes handed out and not yet freed, the FMUs' and the host's alike (Rust's
/// default allocator is malloc): glibc's `mallinfo2`, looked up in the running process.
struct Heap {
    mallinfo2: unsafe extern "C" fn() -> Mallinfo2,
}

impl Heap {
    /// Finds `mallinfo2`; fails the test with the reason if the C library has none.
    fn find() -> Self {
        let process = libloading::os::unix::Library::this();
        // SAFETY: glibc declares `struct mallinfo2 mallinfo2(void)`, and the process's own
        // C library stays loaded.
        let symbol = unsafe { process.get::<unsafe extern "C" fn() -> Mallinfo2>(b"mallinfo2") }
            .unwrap_or_else(|e| {
                panic!("the heap is measured with glibc's mallinfo2 (glibc 2.33 or later): {e}")
            });
        Self { mallinfo2: *symbol }
    }

    /// Bytes in use (B).
    fn in_use(&self) -> u64 {
        // SAFETY: mallinfo2 takes nothing and reads the allocator's counters.
        let info = unsafe { (self.mallinfo2)() };
        (info.0[Mallinfo2::IN_ARENAS] + info.0[Mallinfo2::MAPPED]) as u64
    }
}

/// One FMU's soak: how it is set up and stepped in each cycle.
struct Soak {
    /// The FMU's model identifier, for the report.
    name: &'static str,
    /// The packaged FMU, loaded once.
    fmu: LoadedFmu,
    /// Sets the parameters of a fresh instance before its initialization.
    configure: fn(&Instance),
    /// The communication step (s).
    step: f64,
    /// Steps per cycle.
    steps: usize,
}

/// What one FMU's soak measured: the seconds its [`CYCLES`] took, VmRSS (KiB) and malloc's
/// bytes in use (B) before and after them.
struct Measured {
    seconds: f64,
    rss_kib: [u64; 2],
    heap_bytes: [u64; 2],
}

impl Measured {
    /// VmRSS growth (KiB); negative when it shrank.
    fn rss_growth_kib(&self) -> i64 {
        self.rss_kib[1] as i64 - self.rss_kib[0] as i64
    }

    /// Growth of the bytes in use (B).
    fn heap_growth_bytes(&self) -> i64 {
        self.heap_bytes[1] as i64 - self.heap_bytes[0] as i64
    }
}

impl Soak {
    /// Instantiates, initializes, steps, terminates and frees one instance, asserting that
    /// every call succeeds.
    fn cycle(&self, n: usize) {
        let instance = instantiate(&self.fmu, &format!("{}-{n}", self.name));
        (self.configure)(&instance);
        instance.initialize(0.0, None);
        for k in 0..self.steps {
            assert_eq!(
                instance.do_step(k as f64 * self.step, self.step),
                fmi2Status::OK,
                "{} cycle {n}, step {k}: {:#?}",
                self.name,
                instance.log.records()
            );
        }
        assert_eq!(
            instance.terminate(),
            fmi2Status::OK,
            "{} cycle {n}",
            self.name
        );
        // Dropping the instance calls fmi2FreeInstance.
    }

    /// The warm-up, then [`CYCLES`] measured cycles between two readings.
    fn run(&self, heap: &Heap) -> Measured {
        for n in 0..WARMUP_CYCLES {
            self.cycle(n);
        }
        let heap_before = heap.in_use();
        let rss_before = rss_kib();
        let start = Instant::now();
        for n in 0..CYCLES {
            self.cycle(WARMUP_CYCLES + n);
        }
        let seconds = start.elapsed().as_secs_f64();
        Measured {
            seconds,
            rss_kib: [rss_before, rss_kib()],
            heap_bytes: [heap_before, heap.in_use()],
        }
    }
}

fn no_parameters(_: &Instance) {}

/// The Flow FMU's cheapest run that still builds its lattice: [`COARSE_BEAM`], without the
/// warm-up cache on disk.
fn coarse_beam(instance: &Instance) {
    const CACHE_DIR: u32 = 2;
    assert_eq!(instance.set_string(&[CACHE_DIR], &["off"]), fmi2Status::OK);
    instance.set_reals(&COARSE_BEAM);
}

#[test]
fn a_thousand_cycles_of_each_fmu_leave_the_memory_where_it_was() {
    let soaks = [
        Soak {
            name: "Oscillator",
            fmu: LoadedFmu::load(&oscillator_fmu()),
            configure: no_parameters,
            step: 0.01,
            steps: 5,
        },
        Soak {
            name: "Vehicle",
            fmu: LoadedFmu::load(&vehicle_fmu()),
            configure: no_parameters,
            step: 0.005,
            steps: 5,
        },
        Soak {
            name: "Flow",
            fmu: LoadedFmu::load(&flow_fmu()),
            configure: coarse_beam,
            step: 0.005,
            steps: 2,
        },
    ];
    let heap = Heap::find();
    let measured: Vec<Measured> = soaks.iter().map(|soak| soak.run(&heap)).collect();

    println!(
        "{CYCLES} cycles of each FMU after {WARMUP_CYCLES} of warm-up; bounds: VmRSS \
         {RSS_GROWTH_BOUND_KIB} KiB, malloc in use {HEAP_GROWTH_BOUND_KIB} KiB"
    );
    println!("FMU          seconds   VmRSS before   after        growth   malloc in use: growth");
    let mut failures = Vec::new();
    for (soak, m) in soaks.iter().zip(&measured) {
        let (rss, heap) = (m.rss_growth_kib(), m.heap_growth_bytes());
        println!(
            "{:<12} {:>7.3}   {:>8} KiB   {:>8} KiB  {rss:>+5} KiB   {heap:>+8} B",
            soak.name, m.seconds, m.rss_kib[0], m.rss_kib[1]
        );
        if rss > RSS_GROWTH_BOUND_KIB as i64 {
            failures.push(format!(
                "{}: VmRSS grew {rss} KiB over {CYCLES} cycles (bound {RSS_GROWTH_BOUND_KIB} KiB)",
                soak.name
            ));
        }
        if heap > (HEAP_GROWTH_BOUND_KIB * 1024) as i64 {
            failures.push(format!(
                "{}: malloc's bytes in use grew {heap} B over {CYCLES} cycles (bound {HEAP_GROWTH_BOUND_KIB} KiB)",
                soak.name
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
