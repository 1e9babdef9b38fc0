//! The one place that knows how tallies become bytes: bincode 2 (serde, standard config,
//! little-endian varints) with a decode limit, so a corrupt length cannot allocate without
//! bound. Swapping the encoding means changing this file and the format version.

use serde::{de::DeserializeOwned, Serialize};

/// Largest payload a reader accepts (bytes); a decode never allocates past it.
pub const DECODE_LIMIT: usize = 1 << 30;

fn config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<DECODE_LIMIT>()
}

pub fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, String> {
    bincode::serde::encode_to_vec(value, config()).map_err(|e| e.to_string())
}

/// Decode all of `bytes` (trailing bytes are an error).
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    let (v, used): (T, usize) =
        bincode::serde::decode_from_slice(bytes, config()).map_err(|e| e.to_string())?;
    if used != bytes.len() {
        return Err(format!(
            "{} bytes left after the payload",
            bytes.len() - used
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_refuses_huge_lengths() {
        let v: Vec<i128> = vec![1, -2, i128::MAX];
        let b = encode(&v).unwrap();
        assert_eq!(decode::<Vec<i128>>(&b).unwrap(), v);
        // a varint length claiming 2^40 elements must fail, not allocate
        let mut evil = vec![253u8];
        evil.extend_from_slice(&(1u64 << 40).to_le_bytes());
        assert!(decode::<Vec<i128>>(&evil).is_err());
    }
}
