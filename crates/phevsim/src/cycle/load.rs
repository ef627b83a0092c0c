//! Cycle file loaders. Three formats are detected from the first line:
//!
//! - phevsim CSV: header `time_s` plus one of `speed_mps`, `speed_kmph`,
//!   `speed_mph`, and optionally `grade_percent`;
//! - FASTSim cycle CSV: `cycSecs,cycMps[,cycGrade,…]` (grade as a fraction);
//! - EPA's text format, recognised by a header naming time and mph (after an
//!   optional title line), then time in s and speed in mph, tab or comma
//!   separated, with a possible UTF-8 byte-order mark and quoted headers.
//!
//! Anything else is refused with the headers each format expects. Lines
//! whose first non-blank character is `#` are comments in every format.
//! Every error names the file, the line and the problem. No input panics.

use std::path::Path;

use super::{check_sample, DriveCycle};
use crate::error::{Error, Result};
use crate::units;

/// Loads a cycle file of any supported format; the name is the file stem.
pub fn load_path(path: &Path) -> Result<DriveCycle> {
    let bytes = crate::input::read_limited(path, crate::input::MAX_CYCLE_BYTES)?;
    let label = path.display().to_string();
    let text = std::str::from_utf8(&bytes)
        .map_err(|error| Error::Format { path: label.clone(), message: format!("not UTF-8 text ({error})") })?;
    let name = path.file_stem().map_or_else(|| label.clone(), |stem| stem.to_string_lossy().into_owned());
    parse_text(&name, &label, text)
}

/// Whether a line is a comment (`#` first), in every format.
fn is_comment(line: &str) -> bool {
    line.trim_start().starts_with('#')
}

/// The formats and what each expects, for a refusal.
const EXPECTED_FORMATS: &str = "expected a phevsim CSV header (time_s, one of speed_mps, speed_kmph, speed_mph, \
     optionally grade_percent), a FASTSim header (cycSecs, cycMps, …), or EPA's text format (an optional \
     title line, then a header naming the time in secs and the speed in mph)";

/// Parses cycle text; `label` names the source in error messages.
pub fn parse_text(name: &str, label: &str, text: &str) -> Result<DriveCycle> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut content = text.lines().map(str::trim).filter(|line| !line.is_empty() && !is_comment(line));
    let first_line = content
        .next()
        .ok_or_else(|| Error::Format { path: label.to_string(), message: "file is empty".to_string() })?;
    let lowered = first_line.to_ascii_lowercase();
    let columns = if lowered.contains("cycsecs") {
        parse_csv(label, text, &FASTSIM_LAYOUT)?
    } else if lowered.split(',').any(|field| field.trim().trim_matches('"') == "time_s") {
        parse_csv(label, text, &PHEVSIM_LAYOUT)?
    } else if is_epa_header(&lowered)
        || content.next().is_some_and(|second| is_epa_header(&second.to_ascii_lowercase()))
    {
        parse_epa(label, text)?
    } else {
        return Err(Error::Format {
            path: label.to_string(),
            message: format!("unrecognised cycle format at `{}`: {EXPECTED_FORMATS}", truncate(first_line)),
        });
    };
    columns.into_cycle(name, label)
}

/// EPA's column header, lower-cased: it names the time and the speed in mph.
fn is_epa_header(lowered: &str) -> bool {
    lowered.contains("time") && lowered.contains("mph")
}

/// Parsed columns before the whole-cycle checks.
struct Columns {
    time_s: Vec<f64>,
    speed_mps: Vec<f64>,
    grade_fraction: Option<Vec<f64>>,
    /// Line of each sample, for error messages.
    lines: Vec<usize>,
}

impl Columns {
    fn new(has_grade: bool) -> Self {
        Columns {
            time_s: Vec::new(),
            speed_mps: Vec::new(),
            grade_fraction: has_grade.then(Vec::new),
            lines: Vec::new(),
        }
    }

    fn push(&mut self, label: &str, line: usize, time_s: f64, speed_mps: f64, grade: f64) -> Result<()> {
        let previous = self.time_s.last().copied().zip(self.speed_mps.last().copied());
        check_sample(previous, time_s, speed_mps, grade).map_err(|message| Error::Parse {
            path: label.to_string(),
            line,
            message,
        })?;
        self.time_s.push(time_s);
        self.speed_mps.push(speed_mps);
        if let Some(grades) = self.grade_fraction.as_mut() {
            grades.push(grade);
        }
        self.lines.push(line);
        Ok(())
    }

    fn into_cycle(self, name: &str, label: &str) -> Result<DriveCycle> {
        if self.time_s.len() < 2 {
            return Err(Error::Format {
                path: label.to_string(),
                message: format!("has {} data rows; a cycle needs at least 2", self.time_s.len()),
            });
        }
        DriveCycle::new(name, self.time_s, self.speed_mps, self.grade_fraction)
    }
}

/// How a CSV dialect names its columns and scales them to SI.
struct CsvLayout {
    format: &'static str,
    time: &'static [(&'static str, f64)],
    speed: &'static [(&'static str, f64)],
    grade: &'static [(&'static str, f64)],
    /// Whether columns other than the known ones are an error.
    strict: bool,
}

const PHEVSIM_LAYOUT: CsvLayout = CsvLayout {
    format: "phevsim CSV",
    time: &[("time_s", 1.0)],
    speed: &[("speed_mps", 1.0), ("speed_kmph", 1.0 / 3.6), ("speed_mph", units::MILE_M / units::HOUR_S)],
    grade: &[("grade_percent", 0.01)],
    strict: true,
};

const FASTSIM_LAYOUT: CsvLayout = CsvLayout {
    format: "FASTSim CSV",
    time: &[("cycSecs", 1.0)],
    speed: &[("cycMps", 1.0)],
    grade: &[("cycGrade", 1.0)],
    strict: false,
};

/// Finds the single column of `headers` among `choices`; returns its index
/// and scale factor.
fn find_column(
    label: &str,
    layout: &CsvLayout,
    headers: &[String],
    choices: &[(&str, f64)],
    required: bool,
) -> Result<Option<(usize, f64)>> {
    let found: Vec<(usize, f64)> = headers
        .iter()
        .enumerate()
        .filter_map(|(index, header)| choices.iter().find(|(name, _)| name == header).map(|(_, scale)| (index, *scale)))
        .collect();
    let names = choices.iter().map(|(name, _)| *name).collect::<Vec<_>>().join(" or ");
    match found.as_slice() {
        [] if required => Err(Error::Parse {
            path: label.to_string(),
            line: 1,
            message: format!("{} header has no {names} column", layout.format),
        }),
        [] => Ok(None),
        [single] => Ok(Some(*single)),
        _ => Err(Error::Parse {
            path: label.to_string(),
            line: 1,
            message: format!("{} header has more than one {names} column", layout.format),
        }),
    }
}

fn parse_csv(label: &str, text: &str, layout: &CsvLayout) -> Result<Columns> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    // Lines come from byte offsets, through a table of line ends built once:
    // with CRLF line ends csv starts a record at the '\n' of the line
    // before, so its own line count is one short.
    let bytes = text.as_bytes();
    let line_ends: Vec<usize> =
        bytes.iter().enumerate().filter(|(_, byte)| **byte == b'\n').map(|(at, _)| at).collect();
    let line_at = |byte: u64| {
        let mut start = usize::try_from(byte).unwrap_or(usize::MAX).min(bytes.len());
        while start < bytes.len() && matches!(bytes[start], b'\r' | b'\n') {
            start += 1;
        }
        line_ends.partition_point(|end| *end < start) + 1
    };
    let csv_error = |error: csv::Error| {
        let line = error.position().map_or(1, |position| line_at(position.byte()));
        Error::Parse { path: label.to_string(), line, message: format!("malformed CSV: {error}") }
    };
    let headers: Vec<String> =
        reader.headers().map_err(csv_error)?.iter().map(|header| header.trim_matches('"').to_string()).collect();
    if layout.strict {
        let known = |header: &String| {
            [layout.time, layout.speed, layout.grade]
                .iter()
                .any(|choices| choices.iter().any(|(name, _)| name == header))
        };
        if let Some(unknown) = headers.iter().find(|header| !known(header)) {
            return Err(Error::Parse {
                path: label.to_string(),
                line: 1,
                message: format!(
                    "unknown column `{unknown}` (expected time_s, one of speed_mps, speed_kmph, speed_mph, and optionally grade_percent)"
                ),
            });
        }
    }
    let time = find_column(label, layout, &headers, layout.time, true)?;
    let speed = find_column(label, layout, &headers, layout.speed, true)?;
    let grade = find_column(label, layout, &headers, layout.grade, false)?;
    let (Some((time_index, time_scale)), Some((speed_index, speed_scale))) = (time, speed) else {
        unreachable!("required columns are found or an error was returned")
    };
    let mut columns = Columns::new(grade.is_some());
    for record in reader.records() {
        let record = record.map_err(csv_error)?;
        let line = record.position().map_or(0, |position| line_at(position.byte()));
        if record.iter().all(str::is_empty) {
            continue;
        }
        if record.len() != headers.len() {
            return Err(Error::Parse {
                path: label.to_string(),
                line,
                message: format!("has {} fields; the header has {}", record.len(), headers.len()),
            });
        }
        let field = |index: usize, what: &str| -> Result<f64> { parse_number(label, line, &record[index], what) };
        let time_s = field(time_index, &headers[time_index])? * time_scale;
        let speed_mps = field(speed_index, &headers[speed_index])? * speed_scale;
        let grade_fraction = match grade {
            Some((index, scale)) => field(index, &headers[index])? * scale,
            None => 0.0,
        };
        columns.push(label, line, time_s, speed_mps, grade_fraction)?;
    }
    Ok(columns)
}

fn parse_number(label: &str, line: usize, text: &str, what: &str) -> Result<f64> {
    text.trim().trim_matches('"').parse::<f64>().map_err(|_| Error::Parse {
        path: label.to_string(),
        line,
        message: format!("{what}: `{text}` is not a number"),
    })
}

/// EPA schedules: at most two header lines, then `time_s<TAB>speed_mph`.
fn parse_epa(label: &str, text: &str) -> Result<Columns> {
    const MAX_HEADER_LINES: usize = 2;
    let mut columns = Columns::new(false);
    let mut header_lines = 0;
    for (index, raw_line) in text.lines().enumerate() {
        let line_number = index + 1;
        let line = raw_line.trim();
        if line.is_empty() || is_comment(line) {
            continue;
        }
        let mut fields: Vec<&str> = line
            .split(['\t', ','])
            .map(|field| field.trim().trim_matches('"').trim())
            .filter(|field| !field.is_empty())
            .collect();
        if fields.len() == 1 {
            fields = line.split_whitespace().collect();
        }
        let first_is_number = fields.first().is_some_and(|field| field.parse::<f64>().is_ok());
        if !first_is_number && columns.time_s.is_empty() {
            header_lines += 1;
            if header_lines > MAX_HEADER_LINES {
                return Err(Error::Parse {
                    path: label.to_string(),
                    line: line_number,
                    message: format!(
                        "expected data (time s, speed mph) after at most {MAX_HEADER_LINES} header lines, found `{}`",
                        truncate(line)
                    ),
                });
            }
            continue;
        }
        if fields.len() != 2 {
            return Err(Error::Parse {
                path: label.to_string(),
                line: line_number,
                message: format!("expected 2 fields (time s, speed mph), found {}: `{}`", fields.len(), truncate(line)),
            });
        }
        let time_s = parse_number(label, line_number, fields[0], "time")?;
        let speed_mph = parse_number(label, line_number, fields[1], "speed")?;
        columns.push(label, line_number, time_s, units::mps_from_mph(speed_mph), 0.0)?;
    }
    Ok(columns)
}

/// Shortens a line for an error message, on a character boundary.
fn truncate(line: &str) -> String {
    const MAX_CHARS: usize = 60;
    if line.chars().count() <= MAX_CHARS {
        line.to_string()
    } else {
        format!("{}…", line.chars().take(MAX_CHARS).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn error_of(text: &str) -> String {
        parse_text("x", "bad.csv", text).unwrap_err().to_string()
    }

    #[test]
    fn phevsim_csv_in_each_speed_unit() {
        let mps = parse_text("a", "a", "time_s,speed_mps\n0,0\n1,2.5\n").unwrap();
        assert_relative_eq!(mps.speed_mps()[1], 2.5);
        let kmph = parse_text("a", "a", "time_s,speed_kmph,grade_percent\n0,0,0\n1,36,2\n").unwrap();
        assert_relative_eq!(kmph.speed_mps()[1], 10.0);
        assert_relative_eq!(kmph.grade_fraction()[1], 0.02);
        assert!(kmph.has_grade());
        let mph = parse_text("a", "a", "time_s,speed_mph\r\n0,0\r\n10,60\r\n").unwrap();
        assert_relative_eq!(mph.speed_mps()[1], 26.8224, max_relative = 1e-12);
    }

    /// Regression (issue "Reliability", item 3): unknown headers fell
    /// through to the EPA reader, which read the numbers as mph.
    #[test]
    fn unrecognised_headers_are_refused_and_comments_are_skipped_everywhere() {
        for text in ["foo,bar\n0,0\n1,10\n", "time,speed_mps\n0,0\n1,10\n", "0\t0\n1\t10\n"] {
            let message = error_of(text);
            assert!(message.contains("unrecognised cycle format"), "{text:?}: {message}");
            assert!(message.contains("time_s") && message.contains("cycSecs") && message.contains("mph"), "{message}");
        }
        // A comment is skipped, so 10 m/s stays 10 m/s, in each format.
        let csv = parse_text("a", "a", "# my cycle\ntime_s,speed_mps\n0,0\n# mid-file note\n1,10\n").unwrap();
        assert_eq!(csv.speed_mps(), &[0.0, 10.0]);
        let fastsim = parse_text("a", "a", "# note\ncycSecs,cycMps\n0,0\n1,10\n").unwrap();
        assert_eq!(fastsim.speed_mps(), &[0.0, 10.0]);
        let epa =
            parse_text("a", "a", "# note\nUDDS.TXT\tUrban\nTest Time, secs Target Speed, mph\n0\t0\n# x\n1\t10\n")
                .unwrap();
        assert_relative_eq!(epa.speed_mps()[1], 4.4704, max_relative = 1e-12);
    }

    /// Regression (item 10, item 2): 1e308 m/s gave NaN statistics, and a
    /// 1 ns step asked for 10⁹ rows a second.
    #[test]
    fn absurd_speeds_accelerations_and_steps_are_refused_with_their_line() {
        assert!(error_of("time_s,speed_mps\n0,0\n1,1e308\n").contains("bad.csv:3: speed 1e308 m/s is above 150 m/s"));
        assert!(error_of("time_s,speed_mps\n0,0\n1,151\n").contains("speed 151 m/s is above"));
        assert!(error_of("time_s,speed_mps\n0,0\n1,30\n").contains("bad.csv:3: speed changes at 30.0 m/s²"));
        assert!(error_of("time_s,speed_mps\n0,0\n0.000000001,0\n").contains("bad.csv:3: time step 1e-9 s"));
    }

    /// Regression (item 17): lines were counted from the start of the file
    /// for every record (100 k rows took 22 s, so 1 M would take 40 min).
    /// A 1 M-row file parses, and a late error still names its line; the
    /// time per row is measured by `cargo bench --bench cycle_load`.
    #[test]
    fn a_million_row_file_parses_and_a_late_error_names_its_line() {
        let mut text = String::from("time_s,speed_mps\n");
        for second in 0..1_000_000 {
            text.push_str(&format!("{second},1\n"));
        }
        assert_eq!(parse_text("a", "a", &text).unwrap().len(), 1_000_000);
        text.push_str("1000000,x\n");
        assert!(error_of(&text).contains("bad.csv:1000002: "), "{}", error_of(&text));
    }

    #[test]
    fn epa_format_with_title_bom_quotes_and_commas() {
        let tab = parse_text("u", "u", "UDDS.TXT\tUrban\nTest Time, secs Target Speed, mph\n0\t0\n1\t10\n").unwrap();
        assert_relative_eq!(tab.speed_mps()[1], 4.4704, max_relative = 1e-12);
        let quoted = parse_text("s", "s", "\u{feff}\"Test Time, secs\",\"Target Speed, mph\"\n0,0\n1,10\n").unwrap();
        assert_eq!(quoted.len(), 2);
        let us06 =
            parse_text("s", "s", "US06.TXT\tUS06\n\"Test Time, secs Target Speed, mph\"\t\n0\t0\n1\t1\n").unwrap();
        assert_eq!(us06.len(), 2);
    }

    #[test]
    fn fastsim_csv_reads_grade_as_fraction() {
        let cycle = parse_text("f", "f", "cycSecs,cycMps,cycGrade,cycRoadType\n0,0,0,0\n1,1,0.01,0\n").unwrap();
        assert_relative_eq!(cycle.grade_fraction()[1], 0.01);
    }

    #[test]
    fn errors_name_file_line_and_problem() {
        assert_eq!(
            error_of("time_s,speed_mps\n0,0\n41,1\n40,1\n"),
            "bad.csv:4: time 40.0 s is not after the previous 41.0 s"
        );
        assert_eq!(error_of(""), "bad.csv: file is empty");
        assert_eq!(error_of("time_s,speed_mps\n"), "bad.csv: has 0 data rows; a cycle needs at least 2");
        assert_eq!(error_of("time_s,speed_mps\n0,abc\n"), "bad.csv:2: speed_mps: `abc` is not a number");
        assert_eq!(error_of("time_s,speed_mps\n0,NaN\n"), "bad.csv:2: speed NaN m/s is not a finite number");
        assert_eq!(error_of("time_s,speed_mps\n0,-1\n"), "bad.csv:2: speed -1 m/s is negative");
        assert_eq!(error_of("time_s,speed_mps\n0,1e400\n"), "bad.csv:2: speed inf m/s is not a finite number");
        assert!(error_of("time_s,speed_mps,wind_mps\n0,0,0\n").contains("unknown column `wind_mps`"));
        assert!(error_of("time_s\n0\n").contains("no speed_mps or speed_kmph or speed_mph column"));
        assert!(error_of("time_s,speed_mps,speed_kmph\n0,0,0\n").contains("more than one"));
        assert!(error_of("time_s,speed_mps\n0,0\n1\n").starts_with("bad.csv:3: has 1 fields"));
        assert!(error_of("a\nb\nc\n0 0\n").starts_with("bad.csv: unrecognised cycle format at `a`"));
        assert!(error_of("Title\nTime, secs Speed, mph\nmore\n0 0\n").starts_with("bad.csv:3: expected data"));
        assert!(error_of("Time, mph\n0\t0\t0\n").starts_with("bad.csv:2: expected 2 fields"));
        assert!(error_of("time_s,speed_mps,grade_percent\n0,0,40\n").contains("outside ±30 %"));
    }

    const VALID_EPA: &str =
        "UDDS.TXT\tUrban\nTest Time, secs Target Speed, mph\n0\t0\n1\t3.5\n2\t7.0\n3\t12.25\n4\t0\n";

    fn check_invariants(result: Result<DriveCycle>) {
        if let Ok(cycle) = result {
            assert!(cycle.len() >= 2);
            assert!(cycle.time_s().windows(2).all(|pair| pair[1] > pair[0]));
            assert!(cycle.speed_mps().iter().all(|v| v.is_finite() && *v >= 0.0));
        }
    }

    proptest! {
        #[test]
        fn random_text_never_panics(text in "\\PC*") {
            check_invariants(parse_text("p", "p", &text));
        }

        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
            if let Ok(text) = std::str::from_utf8(&bytes) {
                check_invariants(parse_text("p", "p", text));
            }
        }

        #[test]
        fn mutated_valid_files_never_panic(
            edits in proptest::collection::vec((0usize..200, prop::sample::select(vec!["", "-", ".", ",", "\t", "\n", "e9", "\"", "x", "NaN", "\u{feff}", "9"])), 1..6),
            which in 0usize..3,
        ) {
            let base = match which {
                0 => VALID_EPA.to_string(),
                1 => "time_s,speed_kmph,grade_percent\n0,0,0\n1,10,1\n2,20,-1\n".to_string(),
                _ => "cycSecs,cycMps,cycGrade\n0,0,0\n1,1,0\n2,2,0.01\n".to_string(),
            };
            let mut text = base;
            for (position, insert) in edits {
                let mut at = position.min(text.len());
                while !text.is_char_boundary(at) { at -= 1; }
                text.insert_str(at, insert);
            }
            check_invariants(parse_text("p", "p", &text));
        }
    }
}
