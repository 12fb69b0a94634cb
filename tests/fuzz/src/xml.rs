//! Structure-aware mutations of XML text: change, rename, drop or add an attribute; delete,
//! duplicate, swap or nest an element. The text is scanned, not parsed, so mutated text
//! (which may no longer be XML) can be mutated again.

use std::ops::Range;

use crate::rng::Rng;

/// The byte ranges of every double-quoted attribute value (`name="value"`, quotes
/// excluded).
pub fn attribute_values(text: &str) -> Vec<Range<usize>> {
    let mut values = Vec::new();
    let mut from = 0;
    while let Some(found) = text[from..].find("=\"") {
        let start = from + found + 2;
        let Some(length) = text[start..].find('"') else {
            break;
        };
        values.push(start..start + length);
        from = start + length + 1;
    }
    values
}

/// The byte range of the attribute name before the value at `value` (`name` of
/// `name="value"`).
fn attribute_name(text: &str, value: &Range<usize>) -> Range<usize> {
    let end = value.start - 2;
    let start = text[..end]
        .rfind(|c: char| c.is_ascii_whitespace() || c == '<')
        .map_or(0, |i| i + 1);
    start..end
}

/// The byte ranges of every element, from `<name` to its matching `</name>` or `/>`.
pub fn elements(text: &str) -> Vec<Range<usize>> {
    let bytes = text.as_bytes();
    let mut found = Vec::new();
    for (start, _) in text.match_indices('<') {
        let name_end = text[start + 1..]
            .find(|c: char| c.is_ascii_whitespace() || c == '>' || c == '/')
            .map(|i| start + 1 + i);
        let Some(name_end) = name_end else { continue };
        let name = &text[start + 1..name_end];
        if name.is_empty() || name.starts_with(['?', '!', '/']) {
            continue;
        }
        let Some(tag_end) = text[name_end..].find('>').map(|i| name_end + i) else {
            continue;
        };
        if bytes[tag_end - 1] == b'/' {
            found.push(start..tag_end + 1);
            continue;
        }
        if let Some(end) = matching_end(text, name, tag_end + 1) {
            found.push(start..end);
        }
    }
    found
}

/// Where the element `name` opened before `from` ends: just past its `</name>`.
fn matching_end(text: &str, name: &str, from: usize) -> Option<usize> {
    let open = format!("<{name}");
    let close = format!("</{name}>");
    let mut depth = 1;
    let mut at = from;
    loop {
        let next_close = text[at..].find(&close)? + at;
        let nested_open = text[at..next_close].match_indices(&open).find(|(i, _)| {
            text[at + i + open.len()..]
                .starts_with(|c: char| c.is_ascii_whitespace() || c == '>' || c == '/')
        });
        match nested_open {
            Some((i, _)) => {
                let inner = at + i;
                let inner_tag_end = text[inner..].find('>')? + inner;
                if text.as_bytes()[inner_tag_end - 1] != b'/' {
                    depth += 1;
                }
                at = inner_tag_end + 1;
            }
            None => {
                depth -= 1;
                at = next_close + close.len();
                if depth == 0 {
                    return Some(at);
                }
            }
        }
    }
}

/// An XML input from `text`: up to six structure-aware mutations ([`mutate`], three times in
/// four), then byte-level ones ([`crate::mutate::mutate`] with `tokens` and `others`, one time
/// in three).
pub fn mutated_document(
    rng: &mut Rng,
    mut text: String,
    value: &mut dyn FnMut(&mut Rng) -> String,
    names: &[&str],
    tokens: &[&str],
    others: &[Vec<u8>],
) -> Vec<u8> {
    if !rng.one_in(4) {
        for _ in 0..rng.small_count(6) {
            mutate(rng, &mut text, value, names);
        }
    }
    let mut bytes = text.into_bytes();
    if rng.one_in(3) {
        crate::mutate::mutate(rng, &mut bytes, tokens, others, 4);
    }
    bytes
}

/// Applies one structural mutation to `text`. `value` makes attribute values, `names`
/// gives attribute names to rename to or add.
pub fn mutate(
    rng: &mut Rng,
    text: &mut String,
    value: &mut dyn FnMut(&mut Rng) -> String,
    names: &[&str],
) {
    let values = attribute_values(text);
    let elements = elements(text);
    match rng.below(8) {
        0..=2 if !values.is_empty() => {
            let range = rng.pick(&values).clone();
            text.replace_range(range, &value(rng));
        }
        3 if !values.is_empty() && !names.is_empty() => {
            let range = attribute_name(text, rng.pick(&values));
            let name = names[rng.below(names.len())];
            text.replace_range(range, name);
        }
        4 if !values.is_empty() => {
            let value = rng.pick(&values).clone();
            let name = attribute_name(text, &value);
            text.replace_range(name.start..value.end + 1, "");
        }
        5 if !elements.is_empty() && !names.is_empty() => {
            let element = rng.pick(&elements);
            let tag_name_end = text[element.start..]
                .find(|c: char| c.is_ascii_whitespace() || c == '>' || c == '/')
                .map_or(element.start, |i| element.start + i);
            let attribute = format!(" {}=\"{}\"", rng.pick(names), value(rng));
            text.insert_str(tag_name_end, &attribute);
        }
        6 if !elements.is_empty() => {
            let element = rng.pick(&elements).clone();
            if rng.one_in(2) {
                text.replace_range(element, "");
            } else {
                let copy = text[element.clone()].to_owned();
                let times = if rng.one_in(8) {
                    rng.between(2, 300)
                } else {
                    1
                };
                text.insert_str(element.end, &copy.repeat(times));
            }
        }
        _ if elements.len() >= 2 => {
            let a = rng.pick(&elements).clone();
            let b = rng.pick(&elements).clone();
            let copy = text[a].to_owned();
            if rng.one_in(2) {
                // Nest a copy of `a` right inside `b`'s start tag.
                if let Some(tag_end) = text[b.clone()].find('>') {
                    let at = b.start + tag_end + 1;
                    if at <= b.end && text.as_bytes()[at - 2] != b'/' {
                        text.insert_str(at, &copy);
                    }
                }
            } else {
                text.replace_range(b, &copy);
            }
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<a x="1"><b y="2"/><c><c z="3"></c></c></a>"#;

    #[test]
    fn values_and_elements_are_found_with_nesting() {
        let values: Vec<&str> = attribute_values(XML).into_iter().map(|r| &XML[r]).collect();
        assert_eq!(values, ["1", "2", "3"]);
        let elements: Vec<&str> = elements(XML).into_iter().map(|r| &XML[r]).collect();
        assert_eq!(
            elements,
            [
                XML,
                r#"<b y="2"/>"#,
                r#"<c><c z="3"></c></c>"#,
                r#"<c z="3"></c>"#
            ]
        );
        assert_eq!(&XML[attribute_name(XML, &attribute_values(XML)[1])], "y");
    }
}
