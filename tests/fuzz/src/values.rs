//! Values that sit on the edges readers get wrong: number texts at the limits of `f64`,
//! `i32` and `u32` (and past them), spellings of infinity and NaN that some parsers take,
//! and strings with separators, quotes, escapes and characters outside ASCII.

use crate::rng::Rng;

/// Number texts: zeros, extremes, subnormals, overflow, NaN and infinity spellings, integer
/// limits and one past them, and near-numbers.
pub const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "1",
    "-1",
    "0.5",
    "2",
    "10",
    "0.001",
    "1e-9",
    "1e-300",
    "5e-324",
    "-5e-324",
    "2.2250738585072014e-308",
    "1e300",
    "-1e308",
    "1e308",
    "1.7976931348623157e308",
    "-1.7976931348623157e308",
    "1e309",
    "-1e309",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "Infinity",
    "nan",
    "NaN",
    "-nan",
    "2147483647",
    "2147483648",
    "-2147483648",
    "-2147483649",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "18446744073709551616",
    "1e",
    ".",
    "-",
    "+",
    "",
    " 1 ",
    "0x10",
    "1_000",
    "1.0.0",
    "00001",
    "+1",
    "1,5",
    "\u{661}",
    "true",
    "false",
];

/// Name-like strings: empty, dotted, path-like, quoted, escaped, control and non-ASCII.
pub const STRINGS: &[&str] = &[
    "",
    " ",
    "a",
    ".",
    "..",
    "a.b",
    "a..b",
    ".a",
    "a.",
    "../x",
    "/abs",
    "C:x",
    "a\\b",
    "\"",
    "'",
    "\\",
    "\\\"",
    "\n",
    "\r\n",
    "\t",
    "\u{0}",
    "\u{1}",
    "\u{7f}",
    "\u{e9}",
    "\u{1d11e}",
    "\u{feff}",
    "\u{fffd}",
    "&amp;",
    "&",
    "<",
    "]]>",
    "${x}",
    "%s%n",
];

/// A number text: mostly from [`NUMBERS`], sometimes any `f64` as Rust writes it, or an
/// integer in a small range (valid indices and references).
pub fn number(rng: &mut Rng) -> String {
    match rng.below(4) {
        0 => rng.any_f64().to_string(),
        1 => rng.between(0, 20).to_string(),
        _ => rng.pick(NUMBERS).to_string(),
    }
}

/// A string: mostly from [`STRINGS`], sometimes random printable text, rarely long text
/// (70,000 characters, past a 16-bit length).
pub fn string(rng: &mut Rng) -> String {
    match rng.below(8) {
        0 => (0..rng.between(1, 12))
            .map(|_| char::from(b' ' + rng.below(95) as u8))
            .collect(),
        1 if rng.one_in(8) => "x".repeat(70_000),
        _ => rng.pick(STRINGS).to_string(),
    }
}
