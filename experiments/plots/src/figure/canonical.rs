//! PDFs rewritten so that the same drawing always gives the same bytes. svg2pdf numbers and
//! orders some objects (the font programs, resource entries) in hash-map order, which changes
//! from run to run; [`canonical`] sorts dictionary entries, renumbers the objects in the order a
//! walk from the trailer first meets them and writes them in that order with a new xref table.
//! Streams are copied as they are: their contents name resources, never object numbers.

use std::collections::{HashMap, VecDeque};
use std::ops::Range;

/// The in-use objects of a PDF from its xref table, as (offset, number) in file order.
pub(super) fn object_offsets(bytes: &[u8]) -> Result<Vec<(usize, usize)>, String> {
    let text = String::from_utf8_lossy(bytes);
    let tail = text.trim_end();
    let start = tail.rfind("startxref").ok_or("no startxref")?;
    let offset: usize = tail[start + "startxref".len()..]
        .split_whitespace()
        .next()
        .and_then(|t| t.parse().ok())
        .ok_or("startxref gives no offset")?;
    let xref = bytes.get(offset..).ok_or("startxref points past the end")?;
    if !xref.starts_with(b"xref") {
        return Err(format!("startxref {offset} does not point at a xref table"));
    }
    let table = String::from_utf8_lossy(&xref[4..]);
    let mut tokens = table.split_whitespace();
    let mut objects = Vec::new();
    loop {
        let Some(first) = tokens.next() else {
            return Err("the xref table has no trailer".into());
        };
        if first == "trailer" {
            break;
        }
        let first: usize = first.parse().map_err(|_| "a bad xref subsection")?;
        let count: usize = tokens
            .next()
            .and_then(|t| t.parse().ok())
            .ok_or("a bad xref subsection")?;
        for number in first..first + count {
            let (Some(at), Some(_generation), Some(kind)) =
                (tokens.next(), tokens.next(), tokens.next())
            else {
                return Err("a short xref table".into());
            };
            if kind == "n" {
                let at: usize = at.parse().map_err(|_| "a bad xref offset")?;
                objects.push((at, number));
            }
        }
    }
    objects.sort_unstable();
    Ok(objects)
}

/// Where `text` holds indirect references `N 0 R` (whole tokens): each number's span and value.
fn reference_spans(text: &str) -> Vec<(Range<usize>, usize)> {
    let bytes = text.as_bytes();
    let mut found = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts_number = bytes[i].is_ascii_digit()
            && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.'));
        if !starts_number {
            i += 1;
            continue;
        }
        let end = i + bytes[i..].iter().take_while(|b| b.is_ascii_digit()).count();
        let is_reference = bytes[end..].starts_with(b" 0 R")
            && bytes
                .get(end + 4)
                .is_none_or(|b| !b.is_ascii_alphanumeric());
        if let (true, Ok(n)) = (is_reference, text[i..end].parse()) {
            found.push((i..end, n));
        }
        i = end;
    }
    found
}

/// The references of `text` in the order they appear.
fn references(text: &str) -> Vec<usize> {
    reference_spans(text).into_iter().map(|(_, n)| n).collect()
}

/// `text` with every indirect reference renumbered by `map`.
fn renumber(text: &str, map: &HashMap<usize, usize>) -> String {
    let mut out = String::with_capacity(text.len());
    let mut last = 0;
    for (span, n) in reference_spans(text) {
        out.push_str(&text[last..span.start]);
        out.push_str(&map.get(&n).copied().unwrap_or(n).to_string());
        last = span.end;
    }
    out.push_str(&text[last..]);
    out
}

/// Each run of dictionary lines that are all `/Name N 0 R`, sorted by its text (the order of a
/// dictionary's keys means nothing in PDF).
fn sorted_reference_runs(dict: &str) -> String {
    let is_entry = |line: &str| {
        let mut parts = line.split_whitespace();
        matches!(
            (parts.next(), parts.next(), parts.next(), parts.next(), parts.next()),
            (Some(name), Some(n), Some("0"), Some("R"), None)
                if name.starts_with('/') && n.parse::<usize>().is_ok()
        )
    };
    let lines: Vec<&str> = dict.split('\n').collect();
    let mut out: Vec<&str> = Vec::with_capacity(lines.len());
    let mut i = 0;
    while i < lines.len() {
        let run = lines[i..].iter().take_while(|l| is_entry(l)).count();
        if run > 0 {
            let mut entries = lines[i..i + run].to_vec();
            entries.sort_unstable();
            out.extend(entries);
            i += run;
        } else {
            out.push(lines[i]);
            i += 1;
        }
    }
    out.join("\n")
}

fn find(haystack: &[u8], needle: &[u8], from: usize) -> Option<usize> {
    haystack
        .get(from..)?
        .windows(needle.len())
        .position(|w| w == needle)
        .map(|i| i + from)
}

fn rfind(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).rposition(|w| w == needle)
}

/// `bytes`, a PDF as pdf-writer lays it out (one object after another, then the xref table and
/// the trailer), rewritten canonically.
pub fn canonical(bytes: &[u8]) -> Result<Vec<u8>, String> {
    let offsets = object_offsets(bytes)?;
    let xref_at = rfind(bytes, b"\nxref\n").ok_or("no xref table")? + 1;
    let trailer_at = find(bytes, b"trailer", xref_at).ok_or("no trailer")?;
    let startxref_at = find(bytes, b"startxref", trailer_at).ok_or("no startxref")?;
    let trailer = std::str::from_utf8(&bytes[trailer_at..startxref_at])
        .map_err(|_| "the trailer is not text")?;
    // Each object by old number: its dictionary (text) and the rest (a stream, binary).
    let mut objects: HashMap<usize, (String, &[u8])> = HashMap::new();
    for (k, &(at, number)) in offsets.iter().enumerate() {
        let end = offsets.get(k + 1).map_or(xref_at, |&(next, _)| next);
        let object = bytes.get(at..end).ok_or("an object past the end")?;
        let header = format!("{number} 0 obj\n");
        let body = object
            .strip_prefix(header.as_bytes())
            .ok_or_else(|| format!("object {number} does not start where the xref says"))?;
        let body_end =
            rfind(body, b"endobj").ok_or_else(|| format!("object {number} has no endobj"))?;
        let body = &body[..body_end];
        let dict_end = find(body, b"\nstream\n", 0).unwrap_or(body.len());
        let dict = std::str::from_utf8(&body[..dict_end])
            .map_err(|_| format!("object {number}'s dictionary is not text"))?;
        objects.insert(number, (sorted_reference_runs(dict), &body[dict_end..]));
    }
    // New numbers in the order a breadth-first walk from the trailer meets the objects.
    let mut order: Vec<usize> = Vec::with_capacity(offsets.len());
    let mut queue: VecDeque<usize> = references(trailer).into();
    while let Some(n) = queue.pop_front() {
        if order.contains(&n) || !objects.contains_key(&n) {
            continue;
        }
        order.push(n);
        queue.extend(references(&objects[&n].0));
    }
    for &(_, n) in &offsets {
        if !order.contains(&n) {
            order.push(n); // unreachable objects keep their place after the rest
        }
    }
    let map: HashMap<usize, usize> = order.iter().enumerate().map(|(i, &n)| (n, i + 1)).collect();
    let first = offsets.first().map_or(xref_at, |o| o.0);
    let mut out: Vec<u8> = bytes[..first].to_vec();
    let mut new_offsets = Vec::with_capacity(order.len());
    for (i, n) in order.iter().enumerate() {
        let (dict, rest) = &objects[n];
        new_offsets.push(out.len());
        out.extend_from_slice(format!("{} 0 obj\n", i + 1).as_bytes());
        out.extend_from_slice(renumber(dict, &map).as_bytes());
        out.extend_from_slice(rest);
        out.extend_from_slice(b"endobj\n\n");
    }
    let xref = out.len();
    out.extend_from_slice(
        format!("xref\n0 {}\n0000000000 65535 f\r\n", order.len() + 1).as_bytes(),
    );
    for at in new_offsets {
        out.extend_from_slice(format!("{at:010} 00000 n\r\n").as_bytes());
    }
    let size = order.len() + 1;
    let trailer: Vec<String> = renumber(trailer, &map)
        .split('\n')
        .map(|line| {
            if line.trim_start().starts_with("/Size ") {
                format!("  /Size {size}")
            } else {
                line.to_string()
            }
        })
        .collect();
    out.extend_from_slice(trailer.join("\n").as_bytes());
    out.extend_from_slice(format!("startxref\n{xref}\n%%EOF").as_bytes());
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_are_renumbered_as_whole_tokens() {
        let map: HashMap<usize, usize> = [(5, 1), (12, 2)].into();
        assert_eq!(
            renumber("/Kids [5 0 R] /A 12 0 R /B 1.5 0 R /C 512 0 RG", &map),
            "/Kids [1 0 R] /A 2 0 R /B 1.5 0 R /C 512 0 RG"
        );
        assert_eq!(
            references("/A 3 0 R /B [4 0 R 7 0 R] 15 0 obj"),
            vec![3, 4, 7]
        );
        assert_eq!(
            sorted_reference_runs("<<\n  /xo1 11 0 R\n  /xo0 9 0 R\n  /Type /Page\n>>"),
            "<<\n  /xo0 9 0 R\n  /xo1 11 0 R\n  /Type /Page\n>>"
        );
    }
}
