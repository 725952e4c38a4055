//! A part checked against its manifest, row by row, as `merge` and
//! `--resume` read it.
//!
//! A part is accepted only if, in this order:
//!
//! 1. its header is the study's (`keys`, then the result columns);
//! 2. every row has the header's field count, and no row is cut;
//! 3. its rows' grid values walk the cases of its range in order, each case
//!    in one run of rows: case `i`'s values are those its manifest's grids
//!    give it ([`crate::sweep::case_values`]);
//! 4. its row count is the manifest's `rows`;
//! 5. the SHA-256 of its content ([`ContentHash`]) is the manifest's
//!    `sha256`.
//!
//! The first failure is the message, naming the line (CSV) or row
//! (Parquet). Checks 2 and 3 name where a cut, a lost or repeated case, or
//! swapped cases begin; 4 and 5 catch what keeps the structure (a row
//! repeated within its case, an edited digit).

use super::Manifest;
use crate::Error;
use crate::output::csv;
use crate::output::parquet::{ParquetPart, rendered_grid_value};
use crate::sweep::{Grid, case_values, parse_grids};
use sha2::{Digest, Sha256};
use std::io::{BufRead, BufReader};
use std::path::Path;

/// Reads the CSV part at `path` against `manifest`, handing `each` its
/// header and then every row, as bytes, once checked. Returns its rows.
/// Nothing reaches `each` past the first failure, and a failure of the
/// last checks comes after every row: a caller writes only into a
/// transaction it commits when this succeeds.
pub fn csv_part(
    path: &Path,
    manifest: &Manifest,
    each: &mut dyn FnMut(&[u8]) -> Result<(), Error>,
) -> Result<usize, Error> {
    let refuse = |why: String| Error::Usage(format!("{}: {why}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| refuse(format!("cannot be read ({e})")))?;
    let mut records = CsvRecords::new(BufReader::with_capacity(1 << 16, file));
    let unreadable = |e: std::io::Error| refuse(format!("cannot be read ({e})"));
    let mut header = Vec::new();
    csv::write_header(&mut header, &manifest.keys).expect("writing to memory");
    match records.next().map_err(unreadable)? {
        None => return Err(refuse("is empty: a part holds at least its header".into())),
        Some(_) if records.record != header => {
            return Err(refuse(format!(
                "line 1 is not the header of its manifest's study (keys {}, then the result \
                 columns)",
                manifest.keys.join(", ")
            )));
        }
        Some(_) => {}
    }
    let fields = csv_fields(&header).len();
    let mut check =
        PartCheck::new(manifest, fields, "line", |_, v| csv::field(v)).map_err(refuse)?;
    check.header(&header);
    each(&header)?;
    let mut rows = 0;
    while let Some(record) = records.next().map_err(unreadable)? {
        let line = match record {
            Record::Whole(line) => line,
            Record::Cut(line) => {
                return Err(refuse(format!(
                    "line {line} is cut (the file ends inside it): the part was cut"
                )));
            }
        };
        check.csv_row(line, &records.record).map_err(refuse)?;
        each(&records.record)?;
        rows += 1;
    }
    check.finish().map_err(refuse)?;
    Ok(rows)
}

/// Reads the Parquet part `part` (at `path`) against its own manifest,
/// handing `each` every row, as rendered cells, once checked; as
/// [`csv_part`] does.
pub fn parquet_part(
    path: &Path,
    part: &ParquetPart,
    each: &mut dyn FnMut(&[String]) -> Result<(), Error>,
) -> Result<usize, Error> {
    let refuse = |why: String| Error::Usage(format!("{}: {why}", path.display()));
    let manifest = &part.manifest;
    let expected: Vec<String> = manifest
        .keys
        .iter()
        .cloned()
        .chain(csv::RESULT_COLUMNS.iter().map(|c| c.to_string()))
        .collect();
    if part.names != expected {
        return Err(refuse(format!(
            "its columns are not those of its manifest's study (keys {}, then the result \
             columns)",
            manifest.keys.join(", ")
        )));
    }
    let kinds = part.kinds.clone();
    let mut check = PartCheck::new(manifest, expected.len(), "row", |k, v| {
        rendered_grid_value(kinds[k], v)
    })
    .map_err(refuse)?;
    let mut failure: Option<Error> = None;
    let mut row = 0usize;
    let read = part.rows(&mut |cells| {
        row += 1;
        let outcome = check
            .cells_row(row, cells)
            .map_err(refuse)
            .and_then(|()| each(cells));
        outcome.map_err(|e| {
            let message = e.to_string();
            failure = Some(e);
            message
        })
    });
    if let Some(e) = failure {
        return Err(e);
    }
    read.map_err(|why| refuse(format!("its rows do not read ({why})")))?;
    check.finish().map_err(refuse)?;
    Ok(row)
}

/// Rows per block of [`Manifest::blocks`].
pub const BLOCK_ROWS: usize = 4096;

/// The SHA-256 of a part's content and its rows, as the sweep writes them
/// and as a reader recomputes them: a CSV's bytes as they are (its header
/// included); a Parquet file's rows, each cell's rendered text (the CSV's
/// field before quoting, empty for a null) preceded by its length as a
/// little-endian `u64`. Each block of [`BLOCK_ROWS`] rows is hashed on its
/// own too (the header in no block).
#[derive(Default)]
pub struct ContentHash {
    whole: Sha256,
    block: Sha256,
    blocks: Vec<String>,
    rows: usize,
    case_rows: Vec<[usize; 2]>,
}

/// What [`ContentHash`] found: the manifest's content fields.
pub struct Content {
    /// Rows.
    pub rows: usize,
    /// SHA-256 of the whole content, hexadecimal.
    pub sha256: String,
    /// Each block's hash ([`Manifest::blocks`]).
    pub blocks: Vec<String>,
    /// Rows per case, run-length coded ([`Manifest::case_rows`]).
    pub case_rows: Vec<[usize; 2]>,
}

impl ContentHash {
    /// A CSV's header.
    pub fn header(&mut self, bytes: &[u8]) {
        self.whole.update(bytes);
    }

    /// One CSV record, as written.
    pub fn csv_row(&mut self, bytes: &[u8]) {
        self.whole.update(bytes);
        self.block.update(bytes);
        self.end_row();
    }

    /// One Parquet row, as rendered cells.
    pub fn cells<S: AsRef<[u8]>>(&mut self, cells: &[S]) {
        for cell in cells {
            let bytes = cell.as_ref();
            let length = (bytes.len() as u64).to_le_bytes();
            for sha in [&mut self.whole, &mut self.block] {
                sha.update(length);
                sha.update(bytes);
            }
        }
        self.end_row();
    }

    /// Notes that the last `rows` rows were one case's.
    pub fn end_case(&mut self, rows: usize) {
        push_runs(&mut self.case_rows, [rows, 1]);
    }

    /// Notes the cases of a part copied whole, as its manifest codes them.
    pub fn add_case_runs(&mut self, runs: &[[usize; 2]]) {
        for &run in runs {
            push_runs(&mut self.case_rows, run);
        }
    }

    /// Rows so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    fn end_row(&mut self) {
        self.rows += 1;
        if self.rows % BLOCK_ROWS == 0 {
            self.close_block();
        }
    }

    fn close_block(&mut self) {
        let sha = std::mem::take(&mut self.block).finalize();
        self.blocks.push(hex(&sha[..8]));
    }

    /// The content seen.
    pub fn finish(mut self) -> Content {
        if self.rows % BLOCK_ROWS != 0 {
            self.close_block();
        }
        Content {
            rows: self.rows,
            sha256: hex(&self.whole.finalize()),
            blocks: self.blocks,
            case_rows: self.case_rows,
        }
    }
}

impl Content {
    /// `manifest` with this content.
    pub fn into_manifest(self, manifest: &Manifest) -> Manifest {
        Manifest {
            rows: Some(self.rows),
            sha256: Some(self.sha256),
            blocks: self.blocks,
            case_rows: self.case_rows,
            ..manifest.clone()
        }
    }
}

/// Appends the run `[rows, cases]` to `runs`, joined with the last run when
/// its rows are the same (so that the coding of a study is one, however it
/// was split).
pub fn push_runs(runs: &mut Vec<[usize; 2]>, run: [usize; 2]) {
    match runs.last_mut() {
        Some(last) if last[0] == run[0] => last[1] += run[1],
        _ => runs.push(run),
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The checks 2 to 5 of a part's rows against `manifest`, hashing them as
/// it goes.
pub struct PartCheck<'m> {
    manifest: &'m Manifest,
    grids: Vec<Grid>,
    /// A row's field count.
    fields: usize,
    /// How a case's grid value reads in a row (by its key's position).
    render: Box<dyn Fn(usize, &str) -> String + 'm>,
    /// "line" (CSV) or "row" (Parquet), for messages.
    unit: &'static str,
    /// The case of the last row, its values as rendered, and its rows
    /// still due.
    case: Option<(usize, Vec<String>)>,
    due: usize,
    /// The rows per case, expanded as the walk goes: the run and the cases
    /// of it already taken.
    run: (usize, usize),
    content: ContentHash,
    /// The line (or row) each block starts at, and the last one seen.
    block_starts: Vec<usize>,
    last: usize,
}

impl<'m> PartCheck<'m> {
    /// The check of a part whose rows have `fields` fields, whose grid values
    /// read as `render` gives them. A manifest without its content fields
    /// (an older bridgedyn's) fails here.
    pub fn new(
        manifest: &'m Manifest,
        fields: usize,
        unit: &'static str,
        render: impl Fn(usize, &str) -> String + 'm,
    ) -> Result<Self, String> {
        let (Some(rows), Some(_)) = (manifest.rows, &manifest.sha256) else {
            return Err(
                "its manifest records no row count or SHA-256 (an older bridgedyn wrote it): \
                 rerun the part (sweep --resume does)"
                    .into(),
            );
        };
        let [first, end] = manifest.cases;
        let runs = &manifest.case_rows;
        let cases: usize = runs.iter().map(|r| r[1]).sum();
        let coded: usize = runs.iter().map(|r| r[0] * r[1]).sum();
        if cases != end.saturating_sub(first) || coded != rows || runs.iter().any(|r| r[0] == 0) {
            return Err(format!(
                "its manifest does not add up: its case_rows give {cases} cases and {coded} rows \
                 where its range {first}..{end} and rows say {} and {rows}",
                end.saturating_sub(first)
            ));
        }
        let grids = parse_grids(&manifest.grids, "its manifest's grids")
            .map_err(|e| format!("its manifest does not read: {e}"))?;
        let keys: Vec<&str> = grids.iter().map(|g| g.key.as_str()).collect();
        let total = grids.iter().map(|g| g.values.len()).product::<usize>();
        if keys != manifest.keys || total != manifest.total {
            return Err(format!(
                "its manifest's grids ({}) are not its keys ({}) and {} cases",
                manifest.grids.join(" "),
                manifest.keys.join(", "),
                manifest.total
            ));
        }
        Ok(Self {
            manifest,
            grids,
            fields,
            render: Box::new(render),
            unit,
            case: None,
            due: 0,
            run: (0, 0),
            content: ContentHash::default(),
            block_starts: Vec::new(),
            last: 0,
        })
    }

    /// Checks and hashes the CSV record `record` at line `at`.
    pub fn csv_row(&mut self, at: usize, record: &[u8]) -> Result<(), String> {
        self.structure(at, &csv_fields(record))?;
        self.content.csv_row(record);
        Ok(())
    }

    /// Checks and hashes the Parquet row `cells` at row `at`.
    pub fn cells_row(&mut self, at: usize, cells: &[String]) -> Result<(), String> {
        self.structure(at, cells)?;
        self.content.cells(cells);
        Ok(())
    }

    /// Checks 2 and 3 on the row at `at`, its fields as written (a CSV's
    /// still quoted).
    fn structure<F: AsRef<[u8]>>(&mut self, at: usize, fields: &[F]) -> Result<(), String> {
        if fields.len() != self.fields {
            return Err(format!(
                "{} {at} has {} fields where the header has {}: the part was cut or edited",
                self.unit,
                fields.len(),
                self.fields
            ));
        }
        if self.content.rows() % BLOCK_ROWS == 0 {
            self.block_starts.push(at);
        }
        self.last = at;
        if self.due == 0 {
            self.next_case(at)?;
        }
        self.due -= 1;
        let (case, expected) = self.case.as_ref().expect("a case is due");
        let values = &fields[..self.grids.len()];
        if expected
            .iter()
            .zip(values)
            .all(|(e, v)| e.as_bytes() == v.as_ref())
        {
            return Ok(());
        }
        let shown: Vec<String> = values
            .iter()
            .map(|v| String::from_utf8_lossy(v.as_ref()).into_owned())
            .collect();
        Err(format!(
            "{} {at} holds the grid values ({}) where a row of case {case} ({}) is due: rows \
             are missing, repeated or out of order",
            self.unit,
            shown.join(", "),
            expected.join(", ")
        ))
    }

    /// Moves to the next case of the range, and its rows.
    fn next_case(&mut self, at: usize) -> Result<(), String> {
        let runs = &self.manifest.case_rows;
        while self.run.0 < runs.len() && self.run.1 == runs[self.run.0][1] {
            self.run = (self.run.0 + 1, 0);
        }
        let Some(&[rows, _]) = runs.get(self.run.0) else {
            return Err(format!(
                "{} {at} follows the part's last case ({}): rows were added",
                self.unit,
                self.manifest.cases[1].saturating_sub(1)
            ));
        };
        self.run.1 += 1;
        let case = self
            .case
            .as_ref()
            .map_or(self.manifest.cases[0], |(i, _)| i + 1);
        let values = case_values(&self.grids, case)
            .iter()
            .enumerate()
            .map(|(k, v)| (self.render)(k, v))
            .collect();
        self.case = Some((case, values));
        self.due = rows;
        Ok(())
    }

    /// Checks that every case was seen whole, then the row count and the
    /// hashes.
    pub fn finish(self) -> Result<(), String> {
        let [first, end] = self.manifest.cases;
        let last = self.case.as_ref().map(|(i, _)| *i);
        if self.due > 0 || (end > first && last != Some(end - 1)) {
            let from = match last {
                Some(i) if self.due > 0 => i,
                Some(i) => i + 1,
                None => first,
            };
            return Err(format!(
                "its cases {from}..{end} are missing or short (its range is {first}..{end}): \
                 the part was cut"
            ));
        }
        let (unit, last_seen, starts) = (self.unit, self.last, self.block_starts.clone());
        let content = self.content.finish();
        let manifest = self.manifest;
        let expected_rows = manifest.rows.expect("checked in new");
        if content.rows != expected_rows {
            return Err(format!(
                "it has {} rows where its manifest records {expected_rows}",
                content.rows
            ));
        }
        let edited = content
            .blocks
            .iter()
            .zip(&manifest.blocks)
            .position(|(a, b)| a != b);
        if let Some(k) = edited {
            let to = starts.get(k + 1).map_or(last_seen, |next| next - 1);
            return Err(format!(
                "its {unit}s {}..={to} are not what its sweep wrote (their block's SHA-256 is \
                 {}, its manifest's {}): a row among them was edited",
                starts[k], content.blocks[k], manifest.blocks[k]
            ));
        }
        let expected_sha = manifest.sha256.as_deref().expect("checked in new");
        if content.sha256 != expected_sha || content.blocks.len() != manifest.blocks.len() {
            return Err(format!(
                "the SHA-256 of its content ({}) is not its manifest's ({}): it was changed \
                 after the sweep wrote it, or the manifest is another part's",
                &content.sha256[..12],
                &expected_sha[..expected_sha.len().min(12)]
            ));
        }
        Ok(())
    }

    /// The header, hashed (CSV).
    pub fn header(&mut self, bytes: &[u8]) {
        self.content.header(bytes);
    }
}

/// A CSV's records read whole: a record is one line, or several when a
/// quoted field holds a line break.
pub struct CsvRecords<R> {
    reader: R,
    /// The next physical line's number, from 1.
    line: usize,
    /// The last record read, its line ending included.
    pub record: Vec<u8>,
}

/// A record read by [`CsvRecords::next`].
pub enum Record {
    /// A whole record starting at this line.
    Whole(usize),
    /// The part ends inside the record starting at this line.
    Cut(usize),
}

impl<R: BufRead> CsvRecords<R> {
    /// Records from `reader`.
    pub fn new(reader: R) -> Self {
        Self {
            reader,
            line: 1,
            record: Vec::new(),
        }
    }

    /// The next record into `self.record`, or `None` at the end.
    pub fn next(&mut self) -> std::io::Result<Option<Record>> {
        self.record.clear();
        let start = self.line;
        let mut quotes = 0usize;
        loop {
            let from = self.record.len();
            let read = self.reader.read_until(b'\n', &mut self.record)?;
            if read == 0 {
                return Ok((!self.record.is_empty()).then_some(Record::Cut(start)));
            }
            self.line += 1;
            quotes += self.record[from..].iter().filter(|&&b| b == b'"').count();
            if quotes % 2 == 0 {
                return Ok(Some(if self.record.ends_with(b"\n") {
                    Record::Whole(start)
                } else {
                    Record::Cut(start)
                }));
            }
        }
    }
}

/// The fields of a whole `record` as written (quoted ones with their
/// quotes), its line ending dropped.
pub fn csv_fields(record: &[u8]) -> Vec<&[u8]> {
    let body = record.strip_suffix(b"\n").unwrap_or(record);
    let mut fields = Vec::with_capacity(32);
    let (mut start, mut quoted) = (0, false);
    for (i, &b) in body.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b',' if !quoted => {
                fields.push(&body[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    fields.push(&body[start..]);
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_split_outside_quotes_only() {
        let fields = csv_fields(b"1,\"a,b\",,\"x\"\"y\"\n");
        assert_eq!(
            fields,
            [&b"1"[..], b"\"a,b\"", b"", b"\"x\"\"y\""],
            "{fields:?}"
        );
    }

    #[test]
    fn a_record_spans_a_quoted_line_break_and_a_missing_end_is_a_cut() {
        let text = b"a,\"one\ntwo\",c\nd,e,f\ng,h";
        let mut records = CsvRecords::new(&text[..]);
        assert!(matches!(records.next().unwrap(), Some(Record::Whole(1))));
        assert_eq!(csv_fields(&records.record).len(), 3);
        assert!(matches!(records.next().unwrap(), Some(Record::Whole(3))));
        assert!(matches!(records.next().unwrap(), Some(Record::Cut(4))));
        assert!(records.next().unwrap().is_none());
    }

    /// Two independent SHA-256s of the same cells: the length prefixes
    /// keep `("ab", "c")` and `("a", "bc")` apart.
    #[test]
    fn cell_hashes_keep_field_boundaries() {
        let hash = |cells: &[&str]| {
            let mut h = ContentHash::default();
            h.cells(cells);
            let content = h.finish();
            (content.rows, content.sha256)
        };
        assert_ne!(hash(&["ab", "c"]), hash(&["a", "bc"]));
        let (rows, hex) = hash(&["abc"]);
        let mut direct = Sha256::new();
        direct.update(3u64.to_le_bytes());
        direct.update(b"abc");
        let expected: String = direct
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!((rows, hex), (1, expected));
    }
}
