//! How a bag's MCAP file is laid out: [`BagOptions`] (chunk compression, level, chunk size,
//! message indexes) and their translation into the mcap crate's write options.

/// Chunk compression of the MCAP file (both Python readers and `ros2 bag play` decode each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChunkCompression {
    /// Uncompressed chunks.
    None,
    /// LZ4 frames: fast, larger.
    Lz4,
    /// Zstandard: small (the default).
    Zstd,
}

/// How a bag's MCAP file is laid out. The default makes small, byte-reproducible files:
/// zstd level 6 on one thread, 4 MiB chunks, message indexes on.
///
/// Message index records cost 16 bytes per message *uncompressed* (a 6-run T-maze bag:
/// 6.2 MB of its 11.7 MB with the mcap crate's defaults), but rosbags finds a chunk's
/// messages through them (without them it reads no message at all), so they stay on.
///
/// ```
/// let o = snn_bag::BagOptions::default();
/// assert_eq!((o.compression, o.level, o.message_indexes), (snn_bag::ChunkCompression::Zstd, 6, true));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BagOptions {
    /// Chunk compression.
    pub compression: ChunkCompression,
    /// Compression level (zstd 1..=22, lz4 0..=12; 0 = the library default).
    pub level: u32,
    /// Target uncompressed chunk size, bytes.
    pub chunk_size: u64,
    /// Whether to write a message index record per channel and chunk.
    pub message_indexes: bool,
}

impl Default for BagOptions {
    fn default() -> Self {
        BagOptions {
            compression: ChunkCompression::Zstd,
            level: 6,
            chunk_size: 4 << 20,
            message_indexes: true,
        }
    }
}

impl BagOptions {
    pub(crate) fn mcap(&self) -> mcap::WriteOptions {
        let compression = match self.compression {
            ChunkCompression::None => None,
            ChunkCompression::Lz4 => Some(mcap::Compression::Lz4),
            ChunkCompression::Zstd => Some(mcap::Compression::Zstd),
        };
        mcap::WriteOptions::new()
            .compression(compression)
            .compression_level(self.level)
            .compression_threads(0)
            .chunk_size(Some(self.chunk_size.max(1)))
            .emit_message_indexes(self.message_indexes)
    }
}
