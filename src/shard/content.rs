//! What a part holds, as its manifest records it: the SHA-256 of its
//! content, the CRC-32 of each block of [`BLOCK_ROWS`] rows, and its rows
//! per case.
//!
//! - **CSV:** the file's bytes as they are, the header included (in no
//!   block).
//! - **Parquet:** each row's cells as rendered text (the CSV's field before
//!   quoting, empty for a null), each preceded by its length as a
//!   little-endian `u64`, so that no two rows of cells hash alike.
//!
//! The sweep hashes as it writes ([`ContentHash`]), and a reader checking
//! a part recomputes the same; both hash on one thread of the process's
//! own, beside the work that reads or writes the rows.

use super::Manifest;
use super::records::SharedRows;
use sha2::{Digest, Sha256};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Mutex, OnceLock};

/// Rows per block of [`Manifest::blocks`].
pub const BLOCK_ROWS: usize = 4096;

/// The SHA-256 of a part's content and its rows, as the sweep writes them
/// and as a reader recomputes them: a CSV's bytes as they are (its header
/// included); a Parquet file's rows, each cell's rendered text (the CSV's
/// field before quoting, empty for a null) preceded by its length as a
/// little-endian `u64`. Each block of [`BLOCK_ROWS`] rows also gets its
/// CRC-32 (IEEE), which locates an edit the SHA-256 finds. The hashing is
/// done by one thread for the whole process, fed in chunks of rows, so
/// that a merge's reading and writing hash while it copies.
pub struct ContentHash {
    /// Rows not handed over yet, and where each ends in `buffer`.
    buffer: Vec<u8>,
    ends: Vec<usize>,
    stream: Stream,
    rows: usize,
    case_rows: Vec<[usize; 2]>,
}

impl Default for ContentHash {
    fn default() -> Self {
        Self {
            buffer: Vec::with_capacity(CHUNK),
            ends: Vec::new(),
            stream: Stream::default(),
            rows: 0,
            case_rows: Vec::new(),
        }
    }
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
    /// A CSV's header: in the whole hash, in no block.
    pub fn header(&mut self, bytes: &[u8]) {
        self.hand_over();
        self.stream.send(Piece::Header(bytes.to_vec()));
    }

    /// One CSV record, as written.
    pub fn csv_row(&mut self, bytes: &[u8]) {
        self.buffer.extend_from_slice(bytes);
        self.end_row();
    }

    /// One Parquet row, as rendered cells.
    pub fn cells<S: AsRef<[u8]>>(&mut self, cells: &[S]) {
        for cell in cells {
            let bytes = cell.as_ref();
            self.buffer
                .extend_from_slice(&(bytes.len() as u64).to_le_bytes());
            self.buffer.extend_from_slice(bytes);
        }
        self.end_row();
    }

    /// The rows of a shared block from byte `from` on (a header before
    /// `rows.header` goes in the whole hash only), hashed without a copy.
    pub fn shared(&mut self, rows: &SharedRows, from: usize) {
        self.hand_over();
        self.rows += rows.ends.len();
        self.stream.send(Piece::Shared(rows.clone(), from));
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

    fn end_row(&mut self) {
        self.rows += 1;
        self.ends.push(self.buffer.len());
        if self.buffer.len() >= CHUNK {
            self.hand_over();
        }
    }

    fn hand_over(&mut self) {
        if self.ends.is_empty() {
            return;
        }
        let bytes = std::mem::replace(&mut self.buffer, Vec::with_capacity(CHUNK));
        let ends = std::mem::take(&mut self.ends);
        self.stream.send(Piece::Rows(bytes, ends));
    }

    /// The content seen.
    pub fn finish(mut self) -> Content {
        self.hand_over();
        let mut hashes = self.stream.finish();
        if hashes.in_block > 0 {
            hashes.close_block();
        }
        Content {
            rows: self.rows,
            sha256: hex(&hashes.whole.finalize()),
            blocks: hashes.blocks,
            case_rows: self.case_rows,
        }
    }
}

/// Bytes of rows handed to the hashing thread at a time.
const CHUNK: usize = 1 << 15;

/// What the hashing thread is handed for a stream: bytes in the whole hash
/// only, or rows (their bytes and where each ends).
enum Piece {
    Header(Vec<u8>),
    Rows(Vec<u8>, Vec<usize>),
    Shared(SharedRows, usize),
}

/// One stream's hashes, as the hashing thread keeps them.
#[derive(Default)]
struct Hashes {
    whole: Sha256,
    block: crc32fast::Hasher,
    in_block: usize,
    blocks: Vec<String>,
}

impl Hashes {
    fn take(&mut self, piece: Piece) {
        match piece {
            Piece::Header(bytes) => self.whole.update(&bytes),
            Piece::Rows(bytes, ends) => {
                self.whole.update(&bytes);
                self.rows_after(&bytes, 0, &ends);
            }
            Piece::Shared(rows, from) => {
                self.whole.update(&rows.bytes[from..]);
                self.rows_after(&rows.bytes, rows.header.max(from), &rows.ends);
            }
        }
    }

    /// The blocks of rows of `bytes` from `start`, ending at `ends`.
    fn rows_after(&mut self, bytes: &[u8], mut start: usize, ends: &[usize]) {
        for &end in ends {
            self.block.update(&bytes[start..end]);
            start = end;
            self.in_block += 1;
            if self.in_block == BLOCK_ROWS {
                self.close_block();
            }
        }
    }

    fn close_block(&mut self) {
        let crc = std::mem::take(&mut self.block).finalize();
        self.blocks.push(format!("{crc:08x}"));
        self.in_block = 0;
    }
}

/// A stream of pieces for the hashing thread, hashed in the order sent;
/// hashed in line when the thread cannot start.
struct Stream {
    hashes: Arc<Mutex<Hashes>>,
    sender: Option<SyncSender<Job>>,
}

impl Default for Stream {
    fn default() -> Self {
        Self {
            hashes: Arc::default(),
            sender: hasher().cloned(),
        }
    }
}

/// Work for the hashing thread: a piece of a stream, or a stream's end,
/// answered once every piece before it is hashed.
enum Job {
    Piece(Arc<Mutex<Hashes>>, Piece),
    End(SyncSender<()>),
}

/// The process's hashing thread, started on first use (`None` if it could
/// not start).
fn hasher() -> Option<&'static SyncSender<Job>> {
    static HASHER: OnceLock<Option<SyncSender<Job>>> = OnceLock::new();
    HASHER
        .get_or_init(|| {
            let (sender, jobs) = std::sync::mpsc::sync_channel::<Job>(4);
            std::thread::Builder::new()
                .name("bridgedyn-sha256".into())
                .spawn(move || {
                    for job in jobs {
                        match job {
                            Job::Piece(hashes, piece) => lock(&hashes).take(piece),
                            Job::End(done) => {
                                let _ = done.send(());
                            }
                        }
                    }
                })
                .ok()
                .map(|_| sender)
        })
        .as_ref()
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

impl Stream {
    fn send(&mut self, piece: Piece) {
        match &self.sender {
            Some(sender) => sender
                .send(Job::Piece(self.hashes.clone(), piece))
                .expect("the hashing thread runs for the whole process"),
            None => lock(&self.hashes).take(piece),
        }
    }

    fn finish(self) -> Hashes {
        if let Some(sender) = &self.sender {
            let (done, wait) = std::sync::mpsc::sync_channel(1);
            sender
                .send(Job::End(done))
                .expect("the hashing thread runs for the whole process");
            wait.recv().expect("the hashing thread answers");
        }
        std::mem::take(&mut *lock(&self.hashes))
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

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Rows fed through the hashing thread hash as the bytes do at once,
    /// and each block's CRC-32 is the CRC-32 of its rows' bytes.
    #[test]
    fn the_threads_hashes_are_the_hashes_of_the_bytes() {
        let rows: Vec<Vec<u8>> = (0..2 * BLOCK_ROWS + 17)
            .map(|i| format!("{i},{},x\n", i * 7919 % 104729).into_bytes())
            .collect();
        let mut content = ContentHash::default();
        content.header(b"a,b,c\n");
        for row in &rows {
            content.csv_row(row);
        }
        let found = content.finish();
        let mut all = b"a,b,c\n".to_vec();
        rows.iter().for_each(|r| all.extend_from_slice(r));
        assert_eq!(found.sha256, hex(&Sha256::digest(&all)));
        assert_eq!(found.rows, rows.len());
        let blocks: Vec<String> = rows
            .chunks(BLOCK_ROWS)
            .map(|block| format!("{:08x}", crc32fast::hash(&block.concat())))
            .collect();
        assert_eq!(found.blocks, blocks);
    }
}
