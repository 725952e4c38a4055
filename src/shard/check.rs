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
//! 5. the SHA-256 of its content ([`super::content`]) is the manifest's
//!    `sha256`.
//!
//! The first failure is the message, naming the line (CSV) or row
//! (Parquet). Checks 2 and 3 name where a cut, a lost or repeated case, or
//! swapped cases begin; 4 and 5 catch what keeps the structure (a row
//! repeated within its case, an edited digit), the blocks' CRC-32 naming
//! the lines an edit is in.

use super::Manifest;
use super::content::{BLOCK_ROWS, ContentHash};
use super::records::{Block, RecordBlocks, SharedRows, csv_fields, field_count};
use crate::Error;
use crate::output::csv;
use crate::output::parquet::{ParquetPart, rendered_grid_value};
use crate::sweep::{Grid, case_values, parse_grids};
use std::path::Path;
use std::sync::Arc;

/// Reads the CSV part at `path` against `manifest`, handing `each` its
/// bytes in blocks of whole records once they are checked (the header at
/// the start of the first block). Returns its rows. Nothing reaches `each`
/// past the first failure, and a failure of the last checks comes after
/// every row: a caller writes only into a transaction it commits when
/// this succeeds.
pub fn csv_part(
    path: &Path,
    manifest: &Manifest,
    each: &mut dyn FnMut(&SharedRows) -> Result<(), Error>,
) -> Result<usize, Error> {
    let refuse = |why: String| Error::Usage(format!("{}: {why}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| refuse(format!("cannot be read ({e})")))?;
    let mut blocks = RecordBlocks::new(file);
    let unreadable = |e: std::io::Error| refuse(format!("cannot be read ({e})"));
    let mut check: Option<PartCheck> = None;
    let mut rows = 0;
    while let Some(block) = blocks.next_block().map_err(unreadable)? {
        let block = block.map_err(|line| {
            refuse(format!(
                "line {line} is cut (the file ends inside it): the part was cut"
            ))
        })?;
        let header = match check {
            Some(_) => 0,
            None => {
                let (made, header) = header_check(manifest, &block).map_err(refuse)?;
                check = Some(made);
                header
            }
        };
        let check = check.as_mut().expect("made with the first block");
        let records = &block.records[usize::from(header > 0)..];
        let mut start = header;
        for &(line, end) in records {
            check
                .record(line, &block.bytes[start..end])
                .map_err(refuse)?;
            start = end;
        }
        let shared = SharedRows {
            bytes: Arc::new(block.bytes),
            header,
            ends: Arc::new(records.iter().map(|&(_, end)| end).collect()),
        };
        check.content.shared(&shared, 0);
        each(&shared)?;
        rows += records.len();
    }
    let Some(check) = check else {
        return Err(refuse("is empty: a part holds at least its header".into()));
    };
    check.finish(&refuse)?;
    Ok(rows)
}

/// The check of a part whose first block is `block`: its first record must
/// be the header of the manifest's study. Returns the header's end.
fn header_check<'m>(
    manifest: &'m Manifest,
    block: &Block,
) -> Result<(PartCheck<'m>, usize), String> {
    let mut header = Vec::new();
    csv::write_header(&mut header, &manifest.keys).expect("writing to memory");
    let end = block.records[0].1;
    if block.bytes[..end] != header[..] {
        return Err(format!(
            "line 1 is not the header of its manifest's study (keys {}, then the result \
             columns)",
            manifest.keys.join(", ")
        ));
    }
    let fields = csv_fields(&header).len();
    let check = PartCheck::new(manifest, fields, "line", |_, v| csv::field(v))?;
    Ok((check, end))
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
    let render = |k: usize, v: &str| rendered_grid_value(kinds[k], v);
    let mut check = PartCheck::new(manifest, expected.len(), "row", render).map_err(refuse)?;
    let mut row = 0usize;
    part.rows(
        &mut |cells| {
            row += 1;
            check.cells_row(row, cells).map_err(refuse)?;
            each(cells)
        },
        &|why| refuse(format!("its rows do not read ({why})")),
    )?;
    check.finish(&refuse)?;
    Ok(row)
}

/// How a case's grid value reads in a row, by its key's position.
type Render<'m> = Box<dyn Fn(usize, &str) -> String + 'm>;

/// The checks 2 to 5 of a part's rows against `manifest`, hashing them as
/// it goes.
pub struct PartCheck<'m> {
    manifest: &'m Manifest,
    grids: Vec<Grid>,
    /// A row's field count.
    fields: usize,
    /// How a case's grid value reads in a row (by its key's position).
    render: Render<'m>,
    /// "line" (CSV) or "row" (Parquet), for messages.
    unit: &'static str,
    /// The case of the last row, its values as rendered, and its rows
    /// still due.
    case: Option<(usize, Vec<String>)>,
    due: usize,
    /// The case's values as a CSV row begins: `v1,v2,`.
    leading: Vec<u8>,
    /// The rows per case, expanded as the walk goes: the run and the cases
    /// of it already taken.
    run: (usize, usize),
    content: ContentHash,
    /// The rows seen, the line (or row) each block starts at, and the last
    /// one seen.
    seen: usize,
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
            leading: Vec::new(),
            run: (0, 0),
            content: ContentHash::default(),
            seen: 0,
            block_starts: Vec::new(),
            last: 0,
        })
    }

    /// Checks the CSV record `record` at line `at` (its block is hashed
    /// whole): its field count, and its grid values against its case's as
    /// the row's first bytes (`v1,v2,` as the sweep writes them).
    fn record(&mut self, at: usize, record: &[u8]) -> Result<(), String> {
        self.count(at, field_count(record))?;
        self.take_row(at)?;
        if !record.starts_with(&self.leading) {
            let fields = csv_fields(record);
            return Err(self.misplaced(at, &fields[..self.grids.len()]));
        }
        Ok(())
    }

    /// Checks and hashes the Parquet row `cells` at row `at`.
    pub fn cells_row(&mut self, at: usize, cells: &[String]) -> Result<(), String> {
        self.structure(at, cells)?;
        self.content.cells(cells);
        Ok(())
    }

    /// Checks 2 and 3 on the row at `at`, its fields as rendered.
    fn structure(&mut self, at: usize, fields: &[String]) -> Result<(), String> {
        self.count(at, fields.len())?;
        self.take_row(at)?;
        let (_, expected) = self.case.as_ref().expect("a case is due");
        let values = &fields[..self.grids.len()];
        if expected.iter().zip(values).all(|(e, v)| e == v) {
            return Ok(());
        }
        Err(self.misplaced(at, values))
    }

    fn count(&self, at: usize, fields: usize) -> Result<(), String> {
        if fields == self.fields {
            return Ok(());
        }
        Err(format!(
            "{} {at} has {fields} fields where the header has {}: the part was cut or edited",
            self.unit, self.fields
        ))
    }

    /// Counts the row at `at` into its block and its case.
    fn take_row(&mut self, at: usize) -> Result<(), String> {
        if self.seen.is_multiple_of(BLOCK_ROWS) {
            self.block_starts.push(at);
        }
        self.seen += 1;
        self.last = at;
        if self.due == 0 {
            self.next_case(at)?;
        }
        self.due -= 1;
        Ok(())
    }

    /// The message of a row at `at` whose grid values are not its case's.
    fn misplaced<F: AsRef<[u8]>>(&self, at: usize, values: &[F]) -> String {
        let (case, expected) = self.case.as_ref().expect("a case is due");
        let shown: Vec<String> = values
            .iter()
            .map(|v| String::from_utf8_lossy(v.as_ref()).into_owned())
            .collect();
        format!(
            "{} {at} holds the grid values ({}) where a row of case {case} ({}) is due: rows \
             are missing, repeated or out of order",
            self.unit,
            shown.join(", "),
            expected.join(", ")
        )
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
        let values: Vec<String> = case_values(&self.grids, case)
            .iter()
            .enumerate()
            .map(|(k, v)| (self.render)(k, v))
            .collect();
        self.leading = values
            .iter()
            .flat_map(|v: &String| v.bytes().chain([b',']))
            .collect();
        self.case = Some((case, values));
        self.due = rows;
        Ok(())
    }

    /// Checks that every case was seen whole, then the row count and the
    /// hashes.
    fn finish(self, refuse: &dyn Fn(String) -> Error) -> Result<(), Error> {
        let [first, end] = self.manifest.cases;
        let last = self.case.as_ref().map(|(i, _)| *i);
        if self.due > 0 || (end > first && last != Some(end - 1)) {
            let from = match last {
                Some(i) if self.due > 0 => i,
                Some(i) => i + 1,
                None => first,
            };
            return Err(refuse(format!(
                "its cases {from}..{end} are missing or short (its range is {first}..{end}): \
                 the part was cut"
            )));
        }
        let manifest = self.manifest;
        let content = self.content.finish();
        let expected_rows = manifest.rows.expect("checked in new");
        if content.rows != expected_rows {
            return Err(refuse(format!(
                "it has {} rows where its manifest records {expected_rows}",
                content.rows
            )));
        }
        let expected_sha = manifest.sha256.as_deref().expect("checked in new");
        let edited = content
            .blocks
            .iter()
            .zip(&manifest.blocks)
            .position(|(a, b)| a != b);
        if let Some(k) = edited {
            let starts = &self.block_starts;
            let to = starts.get(k + 1).map_or(self.last, |next| next - 1);
            return Err(refuse(format!(
                "its {}s {}..={to} are not what its sweep wrote (their block's CRC-32 is {}, \
                 its manifest's {}): a row among them was edited",
                self.unit, starts[k], content.blocks[k], manifest.blocks[k]
            )));
        }
        if content.sha256 == expected_sha && content.blocks.len() == manifest.blocks.len() {
            return Ok(());
        }
        Err(refuse(format!(
            "the SHA-256 of its content ({}) is not its manifest's ({}): it was changed after \
             the sweep wrote it, or the manifest is another part's",
            &content.sha256[..12],
            &expected_sha[..expected_sha.len().min(12)]
        )))
    }
}
