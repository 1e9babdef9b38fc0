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
/// Version 2 added the run identity (bounce limit, roulette, block size, config hash) and the
/// trace parts (threads and wall time of every process); version 3 the two ledger terms of
/// fluorescent surfaces (15 in all); version 4 the count of dispersion collapses and the five
/// terms of the loss split (21). Older files are refused.
pub const FORMAT_VERSION: u32 = 4;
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
    /// FNV-1a 64 of `config_toml`.
    pub config_hash: String,
    pub seed: u64,
    /// Photons of the whole run (every shard); packet weights are power / this.
    pub photons_total: u64,
    pub batch_size: u32,
    /// Photons per statistical block (`tally::moments::block_photons` of the batch size).
    pub block_photons: u64,
    pub estimator: String,
    /// Path cut-off and Russian roulette (`run.max_bounces`, `run.roulette_weight`,
    /// `run.roulette_survival`): they change the physics, so tallies differing in them
    /// never mix.
    pub max_bounces: u32,
    pub roulette_weight: f64,
    pub roulette_survival: f64,
    pub engine: String,
    pub shard_index: u64,
    pub shard_count: u64,
    /// The batches this shard was assigned (a full run: all of them).
    pub assigned_batches: (u64, u64),
    pub photons_traced: u64,
    /// Wall time of the tracing, s: of this run or shard (a resumed run: every session's); of
    /// a merged tally, the longest of its parts (the elapsed time if they ran at once).
    pub wall_s: f64,
    /// The processes whose tallies make this one: one for a run or shard, one per input of
    /// a merge.
    pub parts: Vec<TracePart>,
}

/// One process's share of a tally: which shard, on how many threads, for how long.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TracePart {
    pub shard_index: u64,
    pub shard_count: u64,
    pub threads: u64,
    pub wall_s: f64,
    pub photons: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TallyFile {
    pub header: TallyHeader,
    pub tally: RunTally,
}

impl TallyHeader {
    /// Why this tally cannot be added to `o` (or resumed as the run `o` describes), if it
    /// cannot: the first setting of the run's identity that differs, as "a different
    /// {setting} ({this file's}, not {o's})".
    pub fn incompatibility(&self, o: &TallyHeader) -> Option<String> {
        let grid = |h: &TallyHeader| {
            format!(
                "{}..{} nm in {} bins",
                h.grid_lo_nm, h.grid_hi_nm, h.grid_bins
            )
        };
        let text = |what: &'static str, a: &dyn ToString, b: &dyn ToString| {
            (what, a.to_string(), b.to_string(), None)
        };
        // floats compare by bit pattern: 0.1 and 0.1000000001 are different runs
        let float = |what: &'static str, a: f64, b: f64| {
            (
                what,
                a.to_string(),
                b.to_string(),
                Some(a.to_bits() == b.to_bits()),
            )
        };
        let checks: [(&str, String, String, Option<bool>); 13] = [
            text("scene (its hash)", &self.scene_hash, &o.scene_hash),
            text("spectral grid", &grid(self), &grid(o)),
            text("detector layout", &self.layout_digest, &o.layout_digest),
            text("seed", &self.seed, &o.seed),
            text("total photon count", &self.photons_total, &o.photons_total),
            text("batch size", &self.batch_size, &o.batch_size),
            text(
                "statistical block size",
                &self.block_photons,
                &o.block_photons,
            ),
            text("estimator", &self.estimator, &o.estimator),
            text("run.max_bounces", &self.max_bounces, &o.max_bounces),
            float(
                "run.roulette_weight",
                self.roulette_weight,
                o.roulette_weight,
            ),
            float(
                "run.roulette_survival",
                self.roulette_survival,
                o.roulette_survival,
            ),
            text("engine", &self.engine, &o.engine),
            // last: any other difference of the config (the named settings above are in it)
            text("config (its hash)", &self.config_hash, &o.config_hash),
        ];
        checks
            .into_iter()
            .find(|(_, a, b, same)| !same.unwrap_or(a == b))
            .map(|(what, a, b, _)| format!("a different {what} ({a}, not {b})"))
    }
}

/// FNV-1a 64 of a config's text, as the header's `config_hash`.
pub fn config_hash(config_toml: &str) -> String {
    format!("{:016x}", fnv1a(config_toml.as_bytes()))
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
        if version < FORMAT_VERSION {
            let lacks = match version {
                1 => "the run identity (bounce limit, roulette, config hash) that resume and merge check",
                2 => "the ledger terms of fluorescent surfaces",
                _ => "the ledger terms of dispersion collapses and of the loss split",
            };
            return Err(format!(
                "format version {version} was written by an older fluoray and lacks {lacks}; \
                 re-trace it, or report it with the fluoray that wrote it"
            ));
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

    /// Whether every assigned batch is present (a shard assigned no batches is complete
    /// when it holds none).
    pub fn complete(&self) -> bool {
        let (a, b) = self.header.assigned_batches;
        if a == b {
            self.tally.batch_ranges.is_empty()
        } else {
            self.tally.batch_ranges == [(a, b)]
        }
    }
}
