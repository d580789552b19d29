//! Recovery of an unfinished MCAP log (a killed run, a lost power supply): the records that
//! are complete are copied, in order, to a new file that gets a summary and a footer; reading
//! stops at the first record that is cut short or does not parse (the chunk the writer had
//! open when it died), and everything from there on is dropped.
//!
//! MCAP records are `opcode: u8, length: u64 LE, body` (mcap.dev/spec); an open chunk still
//! has the writer's placeholder length (`u64::MAX`), so it never reads as complete.

use mcap::records::{ChunkHeader, Metadata, Record};
use serde::Serialize;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read};
use std::path::{Path, PathBuf};

/// Why a log could not be recovered.
#[derive(Debug, thiserror::Error)]
pub enum RecoverError {
    /// The input could not be read.
    #[error("{path}: {message}")]
    Input {
        /// The input log.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// The output could not be written (or is the input).
    #[error("{path}: {message}")]
    Output {
        /// The output log.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// What a recovery kept and dropped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recovery {
    /// True if the input had its data-end record (it was finished; nothing was lost).
    pub complete: bool,
    /// Messages copied.
    pub messages: u64,
    /// Chunks of the input copied.
    pub chunks: u64,
    /// Attachments copied.
    pub attachments: u64,
    /// Metadata records copied.
    pub metadata: u64,
    /// Bytes of the input read as complete records from its start (all of a finished file,
    /// whose summary is rebuilt).
    pub kept_bytes: u64,
    /// Bytes of the input dropped after them.
    pub dropped_bytes: u64,
    /// Why reading stopped before the data-end record, if it did.
    pub stopped: Option<String>,
    /// Log time of the first and last message copied (s), if any.
    pub log_time: Option<[f64; 2]>,
}

/// Copies the complete records of the MCAP log `input` to a new, finished log `output`
/// (created or overwritten; it must not be `input`).
///
/// # Errors
/// [`RecoverError::Input`] if `input` cannot be read or is not an MCAP file (no magic, no
/// header record); [`RecoverError::Output`] if `output` cannot be written.
pub fn recover(input: &Path, output: &Path) -> Result<Recovery, RecoverError> {
    let in_err = |message: String| RecoverError::Input {
        path: input.to_path_buf(),
        message,
    };
    let out_err = |e: mcap::McapError| RecoverError::Output {
        path: output.to_path_buf(),
        message: e.to_string(),
    };
    let file = File::open(input).map_err(|e| in_err(e.to_string()))?;
    let len = file.metadata().map_err(|e| in_err(e.to_string()))?.len();
    if let (Ok(a), Ok(b)) = (input.canonicalize(), output.canonicalize())
        && a == b
    {
        return Err(RecoverError::Output {
            path: output.to_path_buf(),
            message: "is the input: recover writes a new file".to_owned(),
        });
    }
    let mut records = Records {
        input: BufReader::new(file),
        pos: 0,
        len,
    };
    let mut magic = [0u8; 8];
    if records.read_exact(&mut magic).is_err() || magic != mcap::MAGIC {
        return Err(in_err("not an MCAP file (no MCAP magic)".to_owned()));
    }
    let header = match records.next() {
        Next::Record(op, body) => match mcap::parse_record(op, &body) {
            Ok(Record::Header(h)) => h,
            _ => return Err(in_err("not an MCAP file (no header record)".to_owned())),
        },
        _ => return Err(in_err("not an MCAP file (no header record)".to_owned())),
    };
    let out = File::create(output).map_err(|e| RecoverError::Output {
        path: output.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut writer = mcap::WriteOptions::new()
        .profile(header.profile)
        .library(header.library)
        .create(BufWriter::new(out))
        .map_err(out_err)?;
    let mut r = Recovery {
        complete: false,
        messages: 0,
        chunks: 0,
        attachments: 0,
        metadata: 0,
        kept_bytes: records.pos,
        dropped_bytes: 0,
        stopped: None,
        log_time: None,
    };
    let mut times: Option<(u64, u64)> = None;
    'records: loop {
        let start = records.pos;
        let (op, body) = match records.next() {
            Next::Record(op, body) => (op, body),
            Next::End => {
                r.stopped = Some(format!("the file ends at byte {start} without a data end"));
                break;
            }
            Next::Partial(why) => {
                r.stopped = Some(format!("{why} at byte {start}"));
                break;
            }
        };
        let record = match mcap::parse_record(op, &body) {
            Ok(record) => record,
            Err(e) => {
                r.stopped = Some(format!("record 0x{op:02x} at byte {start}: {e}"));
                break;
            }
        };
        // A chunk is copied only whole: its records are decoded (and its CRC checked) first.
        let inner = match record {
            // The summary that follows is rebuilt: nothing of the input is lost.
            Record::DataEnd(_) | Record::Footer(_) => {
                r.complete = true;
                r.kept_bytes = len;
                break;
            }
            Record::Chunk { header, data } => {
                let decoded = verified_chunk(&header, &data).and_then(|(plain, header)| {
                    mcap::read::ChunkReader::new(header, &plain[..])
                        .and_then(|chunk| {
                            chunk
                                .map(|r| r.map(Record::into_owned))
                                .collect::<Result<Vec<_>, _>>()
                        })
                        .map_err(|e| e.to_string())
                });
                match decoded {
                    Ok(inner) => {
                        r.chunks += 1;
                        inner
                    }
                    Err(e) => {
                        r.stopped = Some(format!("chunk at byte {start}: {e}"));
                        break;
                    }
                }
            }
            other => vec![other.into_owned()],
        };
        for record in inner {
            match copy(&mut writer, record, &mut r, &mut times) {
                Ok(()) => {}
                Err(e @ mcap::McapError::Io(_)) => return Err(out_err(e)),
                // An inconsistent input (a message of a channel never defined, a schema
                // redefined): the records before it are kept.
                Err(e) => {
                    r.stopped = Some(format!("the record at byte {start}: {e}"));
                    break 'records;
                }
            }
        }
        r.kept_bytes = records.pos;
    }
    r.dropped_bytes = len - r.kept_bytes;
    r.log_time = times.map(|(a, b)| [a as f64 * 1e-9, b as f64 * 1e-9]);
    writer.finish().map_err(out_err)?;
    drop(writer);
    Ok(r)
}

/// Writes one data record of the input to `writer` (index and summary records are rebuilt by
/// the writer, so they are skipped).
fn copy<W: std::io::Write + std::io::Seek>(
    writer: &mut mcap::Writer<W>,
    record: Record<'_>,
    r: &mut Recovery,
    times: &mut Option<(u64, u64)>,
) -> Result<(), mcap::McapError> {
    match record {
        Record::Schema { header, data } => {
            writer.add_schema_with_id(header.id, &header.name, &header.encoding, &data)?;
        }
        Record::Channel(c) => {
            writer.add_channel_with_id(
                c.id,
                c.schema_id,
                &c.topic,
                &c.message_encoding,
                &c.metadata,
            )?;
        }
        Record::Message { header, data } => {
            writer.write_to_known_channel(&header, &data)?;
            r.messages += 1;
            let t = header.log_time;
            *times = Some(times.map_or((t, t), |(a, b)| (a.min(t), b.max(t))));
        }
        Record::Attachment { header, data, .. } => {
            writer.attach(&mcap::Attachment {
                log_time: header.log_time,
                create_time: header.create_time,
                name: header.name,
                media_type: header.media_type,
                data,
            })?;
            r.attachments += 1;
        }
        Record::Metadata(Metadata { name, metadata }) => {
            writer.write_metadata(&Metadata { name, metadata })?;
            r.metadata += 1;
        }
        _ => {}
    }
    Ok(())
}

/// The input's records, read one at a time.
struct Records {
    input: BufReader<File>,
    /// Bytes consumed so far.
    pos: u64,
    /// The file's length.
    len: u64,
}

enum Next {
    /// A whole record: opcode and body.
    Record(u8, Vec<u8>),
    /// The file ends exactly here.
    End,
    /// The file ends inside a record (the reason).
    Partial(String),
}

impl Records {
    fn read_exact(&mut self, buf: &mut [u8]) -> std::io::Result<()> {
        self.input.read_exact(buf)?;
        self.pos += buf.len() as u64;
        Ok(())
    }

    fn next(&mut self) -> Next {
        let left = self.len - self.pos;
        if left == 0 {
            return Next::End;
        }
        let mut head = [0u8; 9];
        if left < 9 || self.read_exact(&mut head).is_err() {
            return Next::Partial("a record header cut short".to_owned());
        }
        let op = head[0];
        let mut n = [0u8; 8];
        n.copy_from_slice(&head[1..]);
        let n = u64::from_le_bytes(n);
        if n == u64::MAX {
            return Next::Partial(format!("record 0x{op:02x} still open (placeholder length)"));
        }
        if n > left - 9 {
            return Next::Partial(format!(
                "record 0x{op:02x} of {n} bytes with {} left",
                left - 9
            ));
        }
        // n fits in memory: it is at most the file's length.
        let mut body = vec![0u8; n as usize];
        if let Err(e) = self.read_exact(&mut body) {
            return Next::Partial(format!("record 0x{op:02x}: {e}"));
        }
        Next::Record(op, body)
    }
}
/// The largest chunk a recovery decompresses (bytes): the recorder writes chunks of about a
/// second (tens of kB); a header that claims more is damage, and is not allocated.
const MAX_CHUNK_BYTES: u64 = 64 << 20;

/// A chunk's data decompressed, with its size and CRC checked, and the header that describes
/// it uncompressed: a damaged chunk is an error here, before mcap's record reader, which
/// trusts the record lengths it finds (a flipped byte could ask it for petabytes).
fn verified_chunk(header: &ChunkHeader, data: &[u8]) -> Result<(Vec<u8>, ChunkHeader), String> {
    let size = header.uncompressed_size;
    if size > MAX_CHUNK_BYTES {
        return Err(format!(
            "claims {size} bytes uncompressed, over the {MAX_CHUNK_BYTES}-byte limit"
        ));
    }
    let plain = match header.compression.as_str() {
        "" => data.to_vec(),
        "zstd" => zstd::bulk::decompress(data, size as usize).map_err(|e| format!("zstd: {e}"))?,
        other => return Err(format!("compression `{other}` is not supported")),
    };
    if plain.len() as u64 != size {
        return Err(format!(
            "{} bytes uncompressed, the header says {size}",
            plain.len()
        ));
    }
    // A CRC of 0 means "not computed" (MCAP specification, Chunk record).
    if header.uncompressed_crc != 0 && crc32fast::hash(&plain) != header.uncompressed_crc {
        return Err("uncompressed data does not match its CRC".to_owned());
    }
    let plain_header = ChunkHeader {
        compression: String::new(),
        compressed_size: size,
        ..header.clone()
    };
    Ok((plain, plain_header))
}
