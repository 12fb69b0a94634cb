//! Byte-level mutations of an input, as cargo-fuzz's mutator makes them: flip a bit, set a
//! byte, delete, duplicate or repeat a span, insert or overwrite with a token of the
//! target's dictionary, splice in a span of another seed, truncate.

use crate::rng::Rng;

/// The largest input a mutation grows (bytes): repeats stop here so a case stays fast.
pub const MAX_LEN: usize = 1 << 20;

/// Bytes that end or start tokens in the formats under test.
const SPECIAL_BYTES: &[u8] = b"\0\t\n\r \"'#,.-/:<=>[\\]{}\x7f\x80\xff";

/// Applies between 1 and `max` random mutations to `input`, with tokens from `dictionary`
/// and spans from `others`.
pub fn mutate(
    rng: &mut Rng,
    input: &mut Vec<u8>,
    dictionary: &[&str],
    others: &[Vec<u8>],
    max: usize,
) {
    for _ in 0..rng.small_count(max) {
        mutate_once(rng, input, dictionary, others);
    }
    input.truncate(MAX_LEN);
}

/// A random span `start..end` of `len` bytes, at most `max` long (empty when `len` is 0).
fn span(rng: &mut Rng, len: usize, max: usize) -> (usize, usize) {
    if len == 0 {
        return (0, 0);
    }
    let start = rng.below(len);
    let end = start + rng.between(1, max.min(len - start));
    (start, end)
}

fn mutate_once(rng: &mut Rng, input: &mut Vec<u8>, dictionary: &[&str], others: &[Vec<u8>]) {
    let len = input.len();
    let at = if len == 0 { 0 } else { rng.below(len + 1) };
    match rng.below(11) {
        0 if len > 0 => {
            let i = rng.below(len);
            input[i] ^= 1 << rng.below(8);
        }
        1 if len > 0 => {
            let i = rng.below(len);
            input[i] = if rng.one_in(2) {
                *rng.pick(SPECIAL_BYTES)
            } else {
                rng.next_u64() as u8
            };
        }
        2 => {
            let (start, end) = span(rng, len, 64);
            input.drain(start..end);
        }
        3 => {
            let (start, end) = span(rng, len, 256);
            let copy = input[start..end].to_vec();
            input.splice(at.min(input.len())..at.min(input.len()), copy);
        }
        4 if !dictionary.is_empty() => {
            let token = rng.pick(dictionary).as_bytes().to_vec();
            input.splice(at..at, token);
        }
        5 if !dictionary.is_empty() => {
            let (start, end) = span(rng, len, 16);
            let token = rng.pick(dictionary).as_bytes().to_vec();
            input.splice(start..end, token);
        }
        6 if !others.is_empty() => {
            let other = rng.pick(others);
            let (from, to) = span(rng, other.len(), 512);
            let (start, end) = span(rng, len, 512);
            input.splice(start..end, other[from..to].iter().copied());
        }
        7 if len > 0 => input.truncate(rng.below(len)),
        8 => {
            let bytes: Vec<u8> = (0..rng.between(1, 8))
                .map(|_| rng.next_u64() as u8)
                .collect();
            input.splice(at..at, bytes);
        }
        9 => {
            // Many copies of one span: deep nesting, long lines, many rows.
            let (start, end) = span(rng, len, 32);
            let times = rng.between(2, 2000).min(MAX_LEN / (end - start).max(1));
            let copy = input[start..end].repeat(times);
            input.splice(end..end, copy);
        }
        _ => {
            if len > 1 {
                let (a, b) = (rng.below(len), rng.below(len));
                input.swap(a, b);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutations_change_inputs_and_respect_the_length_cap() {
        let seed = b"<a b=\"1\"/>".to_vec();
        let mut changed = 0;
        for case in 0..200 {
            let mut rng = Rng::for_case(3, case);
            let mut input = seed.clone();
            mutate(
                &mut rng,
                &mut input,
                &["<", "&amp;"],
                std::slice::from_ref(&seed),
                6,
            );
            assert!(input.len() <= MAX_LEN);
            changed += usize::from(input != seed);
        }
        assert!(
            changed > 150,
            "only {changed} of 200 mutations changed the input"
        );
    }
}
