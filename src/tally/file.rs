//! The tally file (format documented in docs/tally-format.md): magic, format version,
//! payload length, a payload (header + run tally, see `codec`), and an FNV-1a 64 checksum of
//! everything before it. Written atomically; read with every check before use, and every
//! refusal names the file and the reason.

use super::codec;
use super::RunTally;
use crate::error::Error;
use crate::io::fnv::fnv1a;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const MAGIC: &[u8; 8] = b"FLUORAYT";
pub const FORMAT_VERSION: u32 = 1;
const PREFIX: usize = 8 + 4 + 8;
const SUFFIX: usize = 8;
/// The largest tally file: the largest payload the decoder accepts, with prefix and checksum.
const MAX_FILE_BYTES: u64 = (PREFIX + codec::DECODE_LIMIT + SUFFIX) as u64;

/// What a tally is of: enough to check compatibility and to rebuild the scene for reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TallyHeader {
    pub fluoray_version: String,
    pub scene_name: String,
    /// Digest of the built scene (grid, media, geometry, sources, detectors).
    pub scene_hash: String,
    /// The config as resolved (overrides applied), and the directory its data paths use.
    pub config_toml: String,
    pub config_dir: String,
    pub grid_lo_nm: f64,
    pub grid_hi_nm: f64,
    pub grid_bins: usize,
    /// Detector names and layout, and its digest.
    pub detectors: Vec<String>,
    pub layout_digest: String,
    pub seed: u64,
    /// Photons of the whole run (every shard); packet weights are power / this.
    pub photons_total: u64,
    pub batch_size: u32,
    pub estimator: String,
    pub engine: String,
    pub shard_index: u64,
    pub shard_count: u64,
    /// The batches this shard was assigned (a full run: all of them).
    pub assigned_batches: (u64, u64),
    pub photons_traced: u64,
    pub wall_s: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TallyFile {
    pub header: TallyHeader,
    pub tally: RunTally,
}

impl TallyHeader {
    /// Why two tallies cannot be added, if they cannot.
    pub fn incompatibility(&self, o: &TallyHeader) -> Option<String> {
        let checks: [(&str, bool); 8] = [
            ("scene (its hash)", self.scene_hash == o.scene_hash),
            (
                "spectral grid",
                (self.grid_lo_nm, self.grid_hi_nm, self.grid_bins)
                    == (o.grid_lo_nm, o.grid_hi_nm, o.grid_bins),
            ),
            ("detector layout", self.layout_digest == o.layout_digest),
            ("seed", self.seed == o.seed),
            ("total photon count", self.photons_total == o.photons_total),
            ("batch size", self.batch_size == o.batch_size),
            ("estimator", self.estimator == o.estimator),
            ("engine", self.engine == o.engine),
        ];
        checks
            .iter()
            .find(|(_, ok)| !ok)
            .map(|(what, _)| format!("a different {what}"))
    }
}

impl TallyFile {
    pub fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let payload = codec::encode(self)?;
        let mut out = Vec::with_capacity(PREFIX + payload.len() + SUFFIX);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        let sum = fnv1a(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        Ok(out)
    }

    /// Parse and check bytes; the error is the reason (the caller names the file).
    pub fn from_bytes(b: &[u8]) -> Result<Self, String> {
        if b.len() < 8 || &b[..8] != MAGIC {
            return Err("not a fluoray tally file (wrong magic)".into());
        }
        if b.len() < PREFIX + SUFFIX {
            return Err(format!(
                "truncated: {} bytes, shorter than any tally file",
                b.len()
            ));
        }
        let version = u32::from_le_bytes(b[8..12].try_into().expect("4 bytes"));
        if version > FORMAT_VERSION {
            return Err(format!("format version {version} is newer than this fluoray reads ({FORMAT_VERSION}); upgrade fluoray"));
        }
        if version == 0 {
            return Err("format version 0 is not a valid version".into());
        }
        let len = u64::from_le_bytes(b[12..20].try_into().expect("8 bytes"));
        // checked: a corrupt length near 2^64 must read as truncation, not wrap around
        let expect = match len.checked_add((PREFIX + SUFFIX) as u64) {
            Some(n) if n <= b.len() as u64 => n,
            _ => {
                return Err(format!(
                    "truncated: the header claims {len} bytes of payload, the file has {} bytes ({} of them header and checksum)",
                    b.len(),
                    PREFIX + SUFFIX
                ))
            }
        };
        if (b.len() as u64) > expect {
            return Err(format!(
                "{} bytes after the end of the tally",
                b.len() as u64 - expect
            ));
        }
        let body = &b[..b.len() - SUFFIX];
        let stored = u64::from_le_bytes(b[b.len() - SUFFIX..].try_into().expect("8 bytes"));
        if fnv1a(body) != stored {
            return Err("checksum mismatch: the file is corrupt".into());
        }
        let f: TallyFile =
            codec::decode(&body[PREFIX..]).map_err(|e| format!("undecodable payload: {e}"))?;
        f.check()?;
        Ok(f)
    }

    /// Internal consistency of a decoded file.
    fn check(&self) -> Result<(), String> {
        let (h, t) = (&self.header, &self.tally);
        if t.bins != h.grid_bins
            || t.bins == 0
            || t.sum.len() % t.bins != 0
            || t.sum.len() != t.sum_sq_per_n.len()
        {
            return Err("payload does not match its header's spectral grid".into());
        }
        if t.figures.values.len() != t.figures.figures * super::COMPONENTS * super::FIGURE_GROUPS
            || t.figures.photons.len() != super::FIGURE_GROUPS
        {
            return Err("payload's figure groups are malformed".into());
        }
        if t.photons != h.photons_traced || t.photons > h.photons_total {
            return Err(format!(
                "payload holds {} photons, header says {} of {}",
                t.photons, h.photons_traced, h.photons_total
            ));
        }
        for w in t.batch_ranges.windows(2) {
            if w[0].1 >= w[1].0 {
                return Err("payload's batch ranges overlap or are unsorted".into());
            }
        }
        if t.batch_ranges
            .iter()
            .any(|r| r.0 >= r.1 || r.0 < h.assigned_batches.0 || r.1 > h.assigned_batches.1)
        {
            return Err("payload holds batches outside the assigned range".into());
        }
        if h.shard_count == 0 || h.shard_index >= h.shard_count {
            return Err(format!(
                "shard {} of {} is not a valid shard",
                h.shard_index, h.shard_count
            ));
        }
        Ok(())
    }

    /// Write atomically.
    pub fn write(&self, path: &Path) -> Result<(), Error> {
        let bytes = self
            .to_bytes()
            .map_err(|e| Error::runtime(format!("{}: cannot encode tally: {e}", path.display())))?;
        crate::io::write_atomic(path, &bytes)
    }

    /// Read and check; any failure is bad input naming the file (exit code 2).
    pub fn read(path: &Path) -> Result<Self, Error> {
        let bytes = crate::io::read_bounded(path, "tally", MAX_FILE_BYTES).map_err(Error::input)?;
        Self::from_bytes(&bytes).map_err(|e| Error::input(format!("{}: {e}", path.display())))
    }

    /// Whether every assigned batch is present.
    pub fn complete(&self) -> bool {
        self.tally.batch_ranges == [self.header.assigned_batches]
    }
}
