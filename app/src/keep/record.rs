//! One kept trial as one line of text: its [`Summary`] as JSON, a tab, and the map pixels its
//! head crossed, compactly.
//!
//! The pixels are sorted and distinct, so they are written as the gaps between them (the
//! first from 0), each gap in base 32 with the least significant digit first, one character
//! per 5 bits: characters `A`..`Z`, `a`..`f` end a gap, `g`..`z`, `0`..`9`, `-`, `_` say that
//! more digits follow. A head path of some 1,500 pixels takes some 2 kB this way, against
//! 9 kB as a JSON list of numbers. The summary's JSON is exactly what
//! [`sim::Ensemble::fingerprint`] hashes (floats round-trip), so a trial read back counts the
//! same as the trial that was run.

use sim::experiment::ensemble::Summary;

/// The 64 characters of the pixel code: the first 32 end a gap, the others go on.
const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";

/// One trial's line: its summary and its pixels (in any order, repeats ignored).
pub fn encode(summary: &Summary, pixels: &[u32]) -> String {
    let json = serde_json::to_string(summary).unwrap_or_default();
    let mut sorted = pixels.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut line = String::with_capacity(json.len() + 1 + 2 * sorted.len());
    line.push_str(&json);
    line.push('\t');
    let mut last = 0u32;
    for (k, &p) in sorted.iter().enumerate() {
        let mut gap = if k == 0 { p } else { p - last };
        last = p;
        loop {
            let digit = (gap & 31) as usize;
            gap >>= 5;
            if gap == 0 {
                line.push(DIGITS[digit] as char);
                break;
            }
            line.push(DIGITS[32 + digit] as char);
        }
    }
    line
}

/// Reads one trial's line back, or says why it cannot.
pub fn decode(line: &str) -> Result<(Summary, Vec<u32>), String> {
    let (json, code) = line
        .split_once('\t')
        .ok_or("a kept trial has no pixels part")?;
    let summary: Summary =
        serde_json::from_str(json).map_err(|e| format!("a kept trial's summary: {e}"))?;
    Ok((summary, decode_pixels(code)?))
}

/// The pixels of a line's code.
fn decode_pixels(code: &str) -> Result<Vec<u32>, String> {
    let mut pixels = Vec::with_capacity(code.len());
    let (mut gap, mut shift) = (0u64, 0u32);
    let mut last: Option<u32> = None;
    for byte in code.bytes() {
        let digit = DIGITS
            .iter()
            .position(|&d| d == byte)
            .ok_or_else(|| format!("a kept trial's pixels have a stray {:?}", byte as char))?
            as u64;
        if shift > 30 {
            return Err("a kept trial's pixel gap is too long".into());
        }
        gap |= (digit & 31) << shift;
        shift += 5;
        if digit >= 32 {
            continue;
        }
        let pixel = match last {
            None => gap,
            Some(_) if gap == 0 => return Err("a kept trial repeats a pixel".into()),
            Some(p) => u64::from(p) + gap,
        };
        let pixel = u32::try_from(pixel).map_err(|_| "a kept trial's pixel is out of range")?;
        pixels.push(pixel);
        last = Some(pixel);
        (gap, shift) = (0, 0);
    }
    if shift != 0 {
        return Err("a kept trial's pixels end mid-gap".into());
    }
    Ok(pixels)
}

#[cfg(test)]
mod tests {
    use super::super::keeper::tests::summary;
    use super::*;
    use sim::stats::Stream;

    #[test]
    fn pixels_round_trip_sorted_and_distinct() {
        let mut stream = Stream::new(17);
        for case in 0..2_000 {
            let n = (stream.next_u64() % 300) as usize;
            let spread = [80_000u64, 1 << 20, u64::from(u32::MAX) + 1][case % 3];
            let pixels: Vec<u32> = (0..n)
                .map(|_| (stream.next_u64() % spread) as u32)
                .collect();
            let mut want = pixels.clone();
            want.sort_unstable();
            want.dedup();
            let summary = summary(case as u64);
            let line = encode(&summary, &pixels);
            assert!(!line.contains('\n'), "one line");
            assert_eq!(decode(&line), Ok((summary, want)), "case {case}");
        }
    }

    #[test]
    fn a_damaged_line_is_an_error() {
        let summary = summary(3);
        let good = encode(&summary, &[0, 1, 2, 500, 80_000]);
        let (json, code) = good.split_once('\t').expect("a tab");
        for bad in [
            String::new(),
            json.to_string(),
            format!("{json}\t{code}g"),
            format!("{json}\t{code}*"),
            format!("{json}\tBA"),
            format!("{json}\t{}", "g".repeat(8) + "B"),
            format!("{}\t{code}", &json[1..]),
            format!("{{}}\t{code}"),
        ] {
            assert!(decode(&bad).is_err(), "{bad:?} was read");
        }
    }
}
