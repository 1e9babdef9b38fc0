//! How `run.seed` is written: seeds are any u64, but TOML integers are i64, so a seed above
//! 9223372036854775807 is written as a decimal string (`seed = "18446744073709551615"`).
//! Both forms are read; a seed is written as an integer where TOML has one.

use serde::de::{self, Visitor};
use serde::{Deserializer, Serializer};
use std::fmt;

struct SeedVisitor;

impl Visitor<'_> for SeedVisitor {
    type Value = u64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a whole number from 0 to 18446744073709551615 (above 9223372036854775807 as a string of digits)")
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<u64, E> {
        Ok(v)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<u64, E> {
        u64::try_from(v).map_err(|_| E::invalid_value(de::Unexpected::Signed(v), &self))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<u64, E> {
        let digits = v.trim();
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return Err(E::invalid_value(de::Unexpected::Str(v), &self));
        }
        digits
            .parse()
            .map_err(|_| E::invalid_value(de::Unexpected::Str(v), &self))
    }
}

pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    d.deserialize_any(SeedVisitor)
}

pub fn serialize<S: Serializer>(seed: &u64, s: S) -> Result<S::Ok, S::Error> {
    if i64::try_from(*seed).is_ok() {
        s.serialize_u64(*seed)
    } else {
        s.serialize_str(&seed.to_string())
    }
}

#[cfg(test)]
mod tests {
    #[derive(serde::Deserialize, serde::Serialize)]
    struct Run {
        #[serde(with = "super")]
        seed: u64,
    }

    fn read(text: &str) -> Result<u64, String> {
        toml::from_str::<Run>(text)
            .map(|r| r.seed)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn reads_integers_and_strings_of_digits() {
        assert_eq!(read("seed = 7"), Ok(7));
        assert_eq!(read("seed = 9223372036854775807"), Ok(i64::MAX as u64));
        assert_eq!(read("seed = \"18446744073709551615\""), Ok(u64::MAX));
        for bad in [
            "seed = -1",
            "seed = \"18446744073709551616\"",
            "seed = \"12a\"",
            "seed = 1.5",
        ] {
            let e = read(bad).unwrap_err();
            assert!(e.contains("18446744073709551615"), "{bad}: {e}");
        }
    }

    #[test]
    fn writes_what_it_reads() {
        for seed in [0, 1, i64::MAX as u64, i64::MAX as u64 + 1, u64::MAX] {
            let text = toml::to_string(&Run { seed }).unwrap();
            assert_eq!(read(&text), Ok(seed), "{text}");
        }
    }
}
