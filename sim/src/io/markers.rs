//! Reads a tracked run of the real robot (the format of `data/robot/README.md`): the marker
//! file `t_s,m0_x_m,m0_z_m,...` with empty cells where a marker was not seen, the post-force
//! record `t_s,fx_N,fz_N`, and a list of posts `x_m,z_m,r_m`.
//!
//! A bad file gets a [`ReadError`] naming the line and the column, and nothing is half-read: a
//! reader returns the whole run or an error.

use crate::experiment::free_run::Tracks;
use crate::experiment::tracked::ForceRecord;
use crate::world::Post;
use glam::DVec2;

/// The most rows a file may hold: over two hours at 120 Hz.
pub const MAX_ROWS: usize = 1_000_000;

/// The most markers a marker file may hold.
pub const MAX_MARKERS: usize = 64;

/// Why a tracked file could not be read.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ReadError {
    /// The file has no header line.
    #[error("the file is empty")]
    Empty,
    /// The header is not the format's.
    #[error("line 1, column {column}: {what}")]
    Header {
        /// 1-based column.
        column: usize,
        /// What was expected.
        what: String,
    },
    /// A row could not be parsed.
    #[error("line {line}, column {column}: {what}")]
    Cell {
        /// 1-based line number.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What was wrong.
        what: String,
    },
    /// A row has the wrong number of cells, or there are too many rows.
    #[error("line {line}: {what}")]
    Row {
        /// 1-based line number.
        line: usize,
        /// What was wrong.
        what: String,
    },
}

/// The older name of [`ReadError`].
pub type MarkerError = ReadError;

/// Parses marker CSV text into [`Tracks`], marker 0 (the head) first.
pub fn parse(text: &str) -> Result<Tracks, ReadError> {
    let mut names = vec!["t_s".to_string()];
    let header = header_cells(text)?;
    if header.len() < 3 || header.len().is_multiple_of(2) {
        return Err(ReadError::Header {
            column: header.len() + 1,
            what: format!(
                "expected t_s then an x and a z column per marker, got {} columns",
                header.len()
            ),
        });
    }
    let count = (header.len() - 1) / 2;
    if count > MAX_MARKERS {
        return Err(ReadError::Header {
            column: 2 * MAX_MARKERS + 2,
            what: format!("more than {MAX_MARKERS} markers"),
        });
    }
    for k in 0..count {
        names.push(format!("m{k}_x_m"));
        names.push(format!("m{k}_z_m"));
    }
    let rows = table(text, &names, true)?;
    let mut tracks = Tracks {
        times: Vec::with_capacity(rows.len()),
        markers: vec![Vec::with_capacity(rows.len()); count],
    };
    for row in rows {
        tracks.times.push(row[0]);
        for (k, pair) in row[1..].chunks(2).enumerate() {
            let p = DVec2::new(pair[0], pair[1]);
            tracks.markers[k].push(if p.is_finite() { p } else { DVec2::NAN });
        }
    }
    Ok(tracks)
}

/// Parses a post-force record, `t_s,fx_N,fz_N`: the force the robot exerts on the post, N.
pub fn parse_force(text: &str) -> Result<ForceRecord, ReadError> {
    let rows = table(text, &["t_s", "fx_N", "fz_N"], false)?;
    Ok(ForceRecord {
        times: rows.iter().map(|r| r[0]).collect(),
        force: rows.iter().map(|r| DVec2::new(r[1], r[2])).collect(),
    })
}

/// Parses a list of posts, `x_m,z_m,r_m`, one post a line; the radius must be positive.
pub fn parse_posts(text: &str) -> Result<Vec<Post>, ReadError> {
    let rows = table(text, &["x_m", "z_m", "r_m"], false)?;
    let mut posts = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        if !(r[2] > 0.0 && r[2] < 1.0) {
            return Err(ReadError::Cell {
                line: line_of(text, i),
                column: 3,
                what: format!("a radius is between 0 and 1 m, got {}", r[2]),
            });
        }
        posts.push(Post {
            centre: DVec2::new(r[0], r[1]),
            radius: r[2],
        });
    }
    Ok(posts)
}

/// The header's cells, trimmed.
fn header_cells(text: &str) -> Result<Vec<&str>, ReadError> {
    let first = text
        .lines()
        .find(|l| !l.trim().is_empty())
        .ok_or(ReadError::Empty)?;
    Ok(first.split(',').map(str::trim).collect())
}

/// The 1-based line of data row `i` (0-based, blank lines skipped).
fn line_of(text: &str, i: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .nth(i + 1)
        .map_or(0, |(n, _)| n + 1)
}

/// The rows of a CSV with exactly the columns `names`, as numbers. Where the first column is
/// `t_s`, its cells must be present and increasing. With `gaps`, any other empty cell is
/// `NaN`; without, it is an error.
fn table(text: &str, names: &[impl AsRef<str>], gaps: bool) -> Result<Vec<Vec<f64>>, ReadError> {
    let header = header_cells(text)?;
    for (column, name) in names.iter().enumerate() {
        let name = name.as_ref();
        match header.get(column) {
            Some(&got) if got == name => {}
            Some(&got) => {
                return Err(ReadError::Header {
                    column: column + 1,
                    what: format!("expected {name}, got {got:?}"),
                });
            }
            None => {
                return Err(ReadError::Header {
                    column: column + 1,
                    what: format!("expected {name}, the line ends"),
                });
            }
        }
    }
    if header.len() > names.len() {
        return Err(ReadError::Header {
            column: names.len() + 1,
            what: format!("expected {} columns, got {}", names.len(), header.len()),
        });
    }
    let timed = names[0].as_ref() == "t_s";
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .skip(1);
    for (n, line) in lines {
        let line_no = n + 1;
        if rows.len() == MAX_ROWS {
            return Err(ReadError::Row {
                line: line_no,
                what: format!("more than {MAX_ROWS} rows"),
            });
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != names.len() {
            return Err(ReadError::Row {
                line: line_no,
                what: format!("{} cells, expected {}", cells.len(), names.len()),
            });
        }
        let mut row = Vec::with_capacity(cells.len());
        for (c, cell) in cells.iter().enumerate() {
            let bad = |what: String| ReadError::Cell {
                line: line_no,
                column: c + 1,
                what,
            };
            let value = if cell.is_empty() {
                if !gaps || (timed && c == 0) {
                    return Err(bad(format!("{} is missing", names[c].as_ref())));
                }
                f64::NAN
            } else {
                let v: f64 = cell
                    .parse()
                    .map_err(|_| bad(format!("{cell:?} is not a number")))?;
                if !v.is_finite() {
                    return Err(bad(format!("{cell:?} is not a finite number")));
                }
                v
            };
            row.push(value);
        }
        if timed
            && let Some(last) = rows.last()
            && row[0] <= last[0]
        {
            return Err(ReadError::Cell {
                line: line_no,
                column: 1,
                what: format!("the time {} s does not come after {} s", row[0], last[0]),
            });
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(ReadError::Row {
            line: 2,
            what: "no data rows after the header".into(),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "t_s,m0_x_m,m0_z_m,m1_x_m,m1_z_m";

    #[test]
    fn parses_gaps_as_nan() {
        let text = format!("{HEADER}\n0.0,1,2,,\n0.1,1.5,2.5,3,4\n");
        let tracks = parse(&text).expect("valid");
        assert_eq!(tracks.times, vec![0.0, 0.1]);
        assert!(tracks.markers[1][0].is_nan());
        assert_eq!(tracks.markers[1][1], DVec2::new(3.0, 4.0));
    }

    fn error(text: &str) -> String {
        parse(text).expect_err("a bad file").to_string()
    }

    #[test]
    fn a_bad_file_is_named_by_line_and_column() {
        assert_eq!(error(""), "the file is empty");
        assert_eq!(error("\n\n"), "the file is empty");
        assert_eq!(
            error("t_s,m0_z_m,m0_x_m\n0,1,2\n"),
            "line 1, column 2: expected m0_x_m, got \"m0_z_m\""
        );
        assert_eq!(
            error("time,x,z\n"),
            "line 1, column 1: expected t_s, got \"time\""
        );
        assert_eq!(
            error(&format!("{HEADER}\n0.0,abc,1,2,3\n")),
            "line 2, column 2: \"abc\" is not a number"
        );
        assert_eq!(
            error(&format!("{HEADER}\n0.0,1,2,3,4\n0.1,1,2\n")),
            "line 3: 3 cells, expected 5"
        );
        assert_eq!(
            error(&format!("{HEADER}\n0.0,1,2,3,4\n,1,2,3,4\n")),
            "line 3, column 1: t_s is missing"
        );
        assert_eq!(
            error(&format!("{HEADER}\n0.1,1,2,3,4\n0.0,1,2,3,4\n")),
            "line 3, column 1: the time 0 s does not come after 0.1 s"
        );
        assert_eq!(
            error(&format!("{HEADER}\n0.1,1,NaN,3,4\n")),
            "line 2, column 3: \"NaN\" is not a finite number"
        );
        assert_eq!(
            error(&format!("{HEADER}\n")),
            "line 2: no data rows after the header"
        );
    }

    #[test]
    fn a_truncated_file_names_its_last_line() {
        let mut text = format!("{HEADER}\n");
        for i in 0..50 {
            text.push_str(&format!("{}.0,1,2,3,4\n", i));
        }
        text.push_str("50.0,1,2,3");
        assert_eq!(error(&text), "line 52: 4 cells, expected 5");
    }

    #[test]
    fn a_huge_file_is_refused_at_the_row_limit() {
        let mut text = String::from("t_s,fx_N,fz_N\n");
        for i in 0..=MAX_ROWS {
            text.push_str(&format!("{i},0,0\n"));
        }
        let err = parse_force(&text).expect_err("too many rows").to_string();
        assert_eq!(
            err,
            format!("line {}: more than {MAX_ROWS} rows", MAX_ROWS + 2)
        );
    }

    #[test]
    fn force_and_post_files_read_and_check_their_columns() {
        let force = parse_force("t_s,fx_N,fz_N\n0,1,2\n0.01,3,4\n").expect("valid");
        assert_eq!(force.force[1], DVec2::new(3.0, 4.0));
        let err = parse_force("t_s,fz_N,fx_N\n0,1,2\n").expect_err("shuffled");
        assert_eq!(
            err.to_string(),
            "line 1, column 2: expected fx_N, got \"fz_N\""
        );
        let err = parse_force("t_s,fx_N,fz_N\n0,,2\n").expect_err("a gap");
        assert_eq!(err.to_string(), "line 2, column 2: fx_N is missing");
        let posts = parse_posts("x_m,z_m,r_m\n0.0086,0.4971,0.0222\n").expect("valid");
        assert_eq!(posts[0].centre, DVec2::new(0.0086, 0.4971));
        let err = parse_posts("x_m,z_m,r_m\n0,0,0.02\n0,1,-1\n").expect_err("bad radius");
        assert_eq!(
            err.to_string(),
            "line 3, column 3: a radius is between 0 and 1 m, got -1"
        );
    }
}
