//! Reads a tracked run of the real robot: `t_s,m0_x_m,m0_z_m,...` with empty cells where a
//! marker was not seen (see SPEC §2, `data/free_run_markers.csv`).

use crate::experiment::free_run::Tracks;
use glam::DVec2;

/// Why a marker file could not be read.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MarkerError {
    /// The header is not `t_s` followed by `x`, `z` column pairs.
    #[error("bad header: {0}")]
    Header(String),
    /// A row could not be parsed.
    #[error("line {line}: {what}")]
    Row {
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        what: String,
    },
}

/// Parses marker CSV text into [`Tracks`], marker 0 first.
pub fn parse(text: &str) -> Result<Tracks, MarkerError> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| MarkerError::Header("empty file".into()))?
        .split(',')
        .map(str::trim)
        .collect();
    if header.first() != Some(&"t_s") || header.len() < 3 || header.len().is_multiple_of(2) {
        return Err(MarkerError::Header(
            "expected t_s followed by x,z column pairs".into(),
        ));
    }
    for (k, pair) in header[1..].chunks(2).enumerate() {
        let (x, z) = (format!("m{k}_x_m"), format!("m{k}_z_m"));
        if pair != [x.as_str(), z.as_str()] {
            return Err(MarkerError::Header(format!(
                "expected {x},{z}, got {pair:?}"
            )));
        }
    }
    let count = (header.len() - 1) / 2;
    let mut tracks = Tracks {
        times: Vec::new(),
        markers: vec![Vec::new(); count],
    };
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let row = |what: String| MarkerError::Row { line: i + 2, what };
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != header.len() {
            return Err(row(format!(
                "{} cells, expected {}",
                cells.len(),
                header.len()
            )));
        }
        let value = |s: &str| -> Result<f64, MarkerError> {
            if s.is_empty() {
                Ok(f64::NAN)
            } else {
                s.parse::<f64>().map_err(|e| row(format!("{s:?}: {e}")))
            }
        };
        let t = value(cells[0])?;
        if !t.is_finite() {
            return Err(row("missing time".into()));
        }
        tracks.times.push(t);
        for (k, pair) in cells[1..].chunks(2).enumerate() {
            let p = DVec2::new(value(pair[0])?, value(pair[1])?);
            tracks.markers[k].push(if p.is_finite() { p } else { DVec2::NAN });
        }
    }
    Ok(tracks)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_gaps_as_nan() {
        let text = "t_s,m0_x_m,m0_z_m,m1_x_m,m1_z_m\n0.0,1,2,,\n0.1,1.5,2.5,3,4\n";
        let tracks = parse(text).expect("valid");
        assert_eq!(tracks.times, vec![0.0, 0.1]);
        assert!(tracks.markers[1][0].is_nan());
        assert_eq!(tracks.markers[1][1], DVec2::new(3.0, 4.0));
    }

    #[test]
    fn rejects_a_bad_header_and_a_bad_cell() {
        assert!(parse("time,x,z\n").is_err());
        let err = parse("t_s,m0_x_m,m0_z_m\n0.0,abc,1\n").expect_err("bad cell");
        assert!(err.to_string().contains("line 2"), "{err}");
    }
}
