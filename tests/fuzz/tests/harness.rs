//! The harness itself must catch what it claims to: a panic (with its message and
//! location), a hang, a file left in the temporary directory, a broken property, and a
//! child process that dies; each failing input is left behind.

use std::path::{Path, PathBuf};
use std::time::Duration;

use fuzz::harness::{Failure, Plan, RunFiles, Target, Verdict, run};
use fuzz::rng::Rng;

/// A toy target: one byte of input picks what its check does; the generator makes
/// harmless inputs and, one time in five, the byte `FAIL`.
struct Toy<const FAIL: u8> {
    temp: PathBuf,
}

const HARMLESS: u8 = 0;
const PANIC: u8 = 1;
const HANG: u8 = 2;
const LEAK: u8 = 3;
const BREAK: u8 = 4;
const ABORT: u8 = 5;

impl<const FAIL: u8> Target for Toy<FAIL> {
    const NAME: &'static str = "toy";
    const EXTENSION: &'static str = "bin";

    fn new(work: &Path) -> Result<Self, String> {
        Ok(Self {
            temp: work
                .parent()
                .expect("the work dir has a parent")
                .join("tmp"),
        })
    }

    fn generate(&mut self, rng: &mut Rng) -> Vec<u8> {
        vec![if rng.one_in(5) { FAIL } else { HARMLESS }]
    }

    fn check(&mut self, input: &[u8]) -> Result<Verdict, String> {
        match input.first().copied() {
            Some(PANIC) => panic!("the toy panics on byte {PANIC}"),
            Some(HANG) => loop {
                std::thread::sleep(Duration::from_millis(10));
            },
            Some(LEAK) => {
                std::fs::write(self.temp.join("left-behind"), "x").map_err(|e| e.to_string())?;
                Ok(Verdict::Accepted)
            }
            Some(BREAK) => Err("the toy's property broke".into()),
            Some(ABORT) => std::process::abort(),
            _ => Ok(Verdict::Refused),
        }
    }
}

fn files(name: &str) -> RunFiles {
    let run = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("harness-test")
        .join(name);
    let _ = std::fs::remove_dir_all(&run);
    let files = RunFiles {
        work: run.join("work"),
        current: run.join("current.bin"),
        temp: run.join("tmp"),
    };
    std::fs::create_dir_all(&files.work).unwrap();
    std::fs::create_dir_all(&files.temp).unwrap();
    files
}

/// Replays the one-byte input `byte` in-process and returns the failure it causes.
fn failure_of(byte: u8, name: &str) -> (Failure, RunFiles) {
    let files = files(name);
    let input = files.work.join("input.bin");
    std::fs::write(&input, [byte]).unwrap();
    let plan = Plan::Replay(vec![input]);
    let failure = run::<Toy<HARMLESS>>(plan, Duration::from_millis(500), &files)
        .expect_err("the toy fails on this byte");
    (failure, files)
}

#[test]
fn a_panic_is_caught_with_its_message_and_location() {
    let (failure, files) = failure_of(PANIC, "panic");
    assert_eq!(failure.kind, "panic");
    assert!(
        failure.details.contains("the toy panics on byte 1"),
        "{}",
        failure.details
    );
    assert!(
        failure.details.contains("tests/harness.rs"),
        "{}",
        failure.details
    );
    assert_eq!(std::fs::read(&files.current).unwrap(), [PANIC]);
}

#[test]
fn a_hang_is_reported_past_the_limit() {
    let (failure, files) = failure_of(HANG, "hang");
    assert_eq!(failure.kind, "hang");
    assert_eq!(std::fs::read(&files.current).unwrap(), [HANG]);
}

#[test]
fn a_file_left_in_the_temporary_directory_is_a_leak() {
    let (failure, files) = failure_of(LEAK, "leak");
    assert_eq!(failure.kind, "leak");
    assert!(
        failure.details.contains("left-behind"),
        "{}",
        failure.details
    );
    assert_eq!(std::fs::read_dir(&files.temp).unwrap().count(), 0);
}

#[test]
fn a_broken_property_is_reported() {
    let (failure, _) = failure_of(BREAK, "property");
    assert_eq!(failure.kind, "property");
    assert_eq!(failure.details, "the toy's property broke");
}

/// Generated cases run until one fails, and that case's number and the seed give its input
/// again.
#[test]
fn a_generated_failure_replays_from_its_seed_and_case() {
    let files = files("generated");
    let plan = Plan::Fuzz {
        seconds: 30.0,
        seed: 8,
    };
    let failure =
        run::<Toy<PANIC>>(plan, Duration::from_secs(5), &files).expect_err("the toy panics");
    assert_eq!(failure.kind, "panic");
    let case: u64 = failure.case.parse().expect("a case number");
    let mut toy = Toy::<PANIC>::new(&files.work).unwrap();
    let again = toy.generate(&mut Rng::for_case(8, case));
    assert_eq!(again, std::fs::read(&files.current).unwrap());
    assert_eq!(again, [PANIC]);
    let earlier: Vec<Vec<u8>> = (0..case)
        .map(|c| toy.generate(&mut Rng::for_case(8, c)))
        .collect();
    assert!(
        earlier.iter().all(|input| input == &[HARMLESS]),
        "{earlier:?}"
    );
}

#[test]
fn a_clean_run_counts_its_cases() {
    let files = files("clean");
    std::fs::write(files.work.join("a.bin"), [HARMLESS]).unwrap();
    std::fs::write(files.work.join("b.bin"), [HARMLESS]).unwrap();
    let plan = Plan::Replay(vec![files.work.join("a.bin"), files.work.join("b.bin")]);
    let summary =
        run::<Toy<HARMLESS>>(plan, Duration::from_secs(5), &files).expect("harmless inputs pass");
    assert_eq!((summary.cases, summary.accepted), (2, 0));
}

/// In a child process: the failure report and the saved input reach the parent's panic.
#[test]
#[should_panic(expected = "panic in case")]
fn an_isolated_panic_fails_the_test() {
    fuzz::isolate::fuzz::<Toy<PANIC>>(
        "an_isolated_panic_fails_the_test",
        Path::new(env!("CARGO_TARGET_TMPDIR")),
    );
}

/// In a child process that aborts, with no report: the parent still fails and names the
/// input of the last case.
#[test]
#[should_panic(expected = "without a report")]
fn an_isolated_abort_fails_the_test() {
    fuzz::isolate::fuzz::<Toy<ABORT>>(
        "an_isolated_abort_fails_the_test",
        Path::new(env!("CARGO_TARGET_TMPDIR")),
    );
}
