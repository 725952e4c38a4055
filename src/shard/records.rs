//! A CSV part read as bytes in blocks of whole records ([`RecordBlocks`];
//! a quoted field may hold a line break), each record with the line it
//! starts at, split into its fields as written (RFC 4180 quoting). A block
//! is checked in place and shared, uncopied, with the writer and the
//! hashing thread ([`SharedRows`]).

use std::io::Read;
use std::sync::Arc;

/// Bytes read from a part at a time.
const READ: usize = 1 << 20;
/// The longest record read: a sweep's row is a few hundred bytes, so a
/// longer one is not a part's (and is not held in memory whole).
const LONGEST: usize = 64 << 20;

/// A block of a part's bytes cut at a record's end, shared (by `Arc`)
/// between whoever writes it and the hashing thread, so that it is never
/// copied: the header first when the block starts the file.
#[derive(Clone)]
pub struct SharedRows {
    /// The bytes, whole records only.
    pub bytes: Arc<Vec<u8>>,
    /// The header's end in `bytes` (0: the block holds no header).
    pub header: usize,
    /// Where each row after the header ends in `bytes`.
    pub ends: Arc<Vec<usize>>,
}

/// A block read by [`RecordBlocks::next_block`]: its bytes, and per record its
/// first line and its end.
pub struct Block {
    pub bytes: Vec<u8>,
    pub records: Vec<(usize, usize)>,
}

/// A CSV part read in blocks of whole records: the part of a record a read
/// cuts is carried to the next block.
pub struct RecordBlocks<R> {
    reader: R,
    carry: Vec<u8>,
    /// The line the carried bytes start at.
    line: usize,
    ended: bool,
}

impl<R: Read> RecordBlocks<R> {
    /// Blocks from `reader`.
    pub fn new(reader: R) -> Self {
        Self {
            reader,
            carry: Vec::new(),
            line: 1,
            ended: false,
        }
    }

    /// The next block; `Err(line)` when the file ends inside the record
    /// starting at `line`; `None` at the end.
    pub fn next_block(&mut self) -> std::io::Result<Option<Result<Block, usize>>> {
        let mut bytes = std::mem::take(&mut self.carry);
        loop {
            if self.ended {
                return Ok((!bytes.is_empty()).then_some(Err(self.line)));
            }
            let before = bytes.len();
            bytes.resize(before + READ, 0);
            let read = read_fully(&mut self.reader, &mut bytes[before..])?;
            bytes.truncate(before + read);
            self.ended = read == 0;
            let (records, end, line) = whole_records(&bytes, self.line);
            if !records.is_empty() {
                self.carry = bytes.split_off(end);
                self.line = line;
                return Ok(Some(Ok(Block { bytes, records })));
            }
            if bytes.len() > LONGEST {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!(
                        "line {} runs past {} MiB without ending: not a sweep's CSV",
                        self.line,
                        LONGEST >> 20
                    ),
                ));
            }
        }
    }
}

/// Reads until `buffer` is full or the reader ends; the bytes read.
fn read_fully(reader: &mut impl Read, buffer: &mut [u8]) -> std::io::Result<usize> {
    let mut filled = 0;
    while filled < buffer.len() {
        match reader.read(&mut buffer[filled..]) {
            Ok(0) => break,
            Ok(n) => filled += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(filled)
}

/// The whole records at the start of `bytes` (the first at `line`): per
/// record its first line and its end; where they end; the line after them.
fn whole_records(bytes: &[u8], mut line: usize) -> (Vec<(usize, usize)>, usize, usize) {
    let mut records = Vec::new();
    let (mut start, mut search) = (0, 0);
    while let Some(at) = memchr::memchr(b'\n', &bytes[search..]) {
        let end = search + at + 1;
        let record = &bytes[start..end];
        search = end;
        if memchr::memchr(b'"', record).is_none() {
            records.push((line, end));
            line += 1;
            start = end;
        } else if memchr::memchr_iter(b'"', record).count().is_multiple_of(2) {
            records.push((line, end));
            line += memchr::memchr_iter(b'\n', record).count();
            start = end;
        }
    }
    (records, start, line)
}

/// The number of fields of a whole `record`: its commas outside quotes,
/// plus one.
pub fn field_count(record: &[u8]) -> usize {
    let body = record.strip_suffix(b"\n").unwrap_or(record);
    match memchr::memchr(b'"', body) {
        None => memchr::memchr_iter(b',', body).count() + 1,
        Some(_) => csv_fields(record).len(),
    }
}

/// The fields of a whole `record` as written (quoted ones with their
/// quotes), its line ending dropped.
pub fn csv_fields(record: &[u8]) -> Vec<&[u8]> {
    let body = record.strip_suffix(b"\n").unwrap_or(record);
    let mut fields = Vec::with_capacity(32);
    if memchr::memchr(b'"', body).is_none() {
        let mut start = 0;
        for comma in memchr::memchr_iter(b',', body) {
            fields.push(&body[start..comma]);
            start = comma + 1;
        }
        fields.push(&body[start..]);
        return fields;
    }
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
        let record = b"1,\"a,b\",,\"x\"\"y\"\n";
        assert_eq!(field_count(record), 4);
        assert_eq!(field_count(b"1,2,,\n"), 4);
        let fields = csv_fields(record);
        assert_eq!(
            fields,
            [&b"1"[..], b"\"a,b\"", b"", b"\"x\"\"y\""],
            "{fields:?}"
        );
    }

    /// Blocks cut at records whatever the read size: the same records as
    /// read one by one, and a cut at the end.
    #[test]
    fn blocks_hold_whole_records() {
        let text = b"a,\"one\ntwo\",c\nd,e,f\ng,h";
        let (records, end, line) = whole_records(text, 1);
        assert_eq!(records, [(1, 14), (3, 20)]);
        assert_eq!((end, line), (20, 4));
        let mut blocks = RecordBlocks::new(&text[..]);
        let block = blocks.next_block().unwrap().unwrap().ok().unwrap();
        assert_eq!(block.records, [(1, 14), (3, 20)]);
        assert!(matches!(blocks.next_block().unwrap(), Some(Err(4))));
        assert!(blocks.next_block().unwrap().is_none());
    }

    /// Over three reads' worth of records, some with a quoted line break:
    /// the blocks are the text, each cut at a record's end, and give every
    /// record's line as counting the text's own lines does.
    #[test]
    fn blocks_carry_the_record_a_read_cuts() {
        let mut text = Vec::new();
        let mut starts = Vec::new();
        let mut line = 1;
        for i in 0..120_000 {
            starts.push(line);
            let record = if i % 7 == 0 {
                line += 2;
                format!("{i},\"a\nb\",{}\n", i * 31)
            } else {
                line += 1;
                format!("{i},plain,{}\n", i * 31)
            };
            text.extend_from_slice(record.as_bytes());
        }
        assert!(text.len() > 2 * READ);
        let mut blocks = RecordBlocks::new(&text[..]);
        let (mut joined, mut lines) = (Vec::new(), Vec::new());
        while let Some(block) = blocks.next_block().unwrap() {
            let block = block.ok().unwrap();
            let mut start = 0;
            for &(line, end) in &block.records {
                assert_eq!(field_count(&block.bytes[start..end]), 3);
                lines.push(line);
                start = end;
            }
            assert_eq!(start, block.bytes.len());
            joined.extend_from_slice(&block.bytes);
        }
        assert!(joined == text);
        assert_eq!(lines, starts);
    }

    /// A file with no line end in its first 64 MiB is refused, not read
    /// into memory whole.
    #[test]
    fn a_record_longer_than_any_row_is_refused() {
        let endless = std::io::repeat(b'x').take(LONGEST as u64 + 2 * READ as u64);
        let error = RecordBlocks::new(endless)
            .next_block()
            .err()
            .expect("refused");
        assert!(
            error.to_string().contains("line 1 runs past 64 MiB"),
            "{error}"
        );
    }
}
