//! The field names of a config type, read from its serde derive (the list serde itself checks
//! unknown fields against), so that `--set` can tell which object a short path means without
//! a second, hand-kept list of fields.

use serde::de::{self, Deserialize, Deserializer, Visitor};
use std::cell::Cell;

/// A deserializer that answers nothing: it records the field list a struct asks for.
struct FieldProbe<'a>(&'a Cell<&'static [&'static str]>);

impl<'de> Deserializer<'de> for FieldProbe<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, Self::Error> {
        self.0.set(fields);
        Err(de::Error::custom("fields recorded"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}

/// The fields of the struct `T` as written in a config file (empty if `T` is no struct).
pub fn field_names<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    let fields = Cell::new(&[][..]);
    let _ = T::deserialize(FieldProbe(&fields));
    fields.get()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{SourceConfig, SurfaceConfig};

    #[test]
    fn reads_the_fields_serde_accepts() {
        let surface = field_names::<SurfaceConfig>();
        assert!(surface.contains(&"reflectance") && surface.contains(&"priority"));
        let source = field_names::<SourceConfig>();
        assert!(source.contains(&"spectrum") && !source.contains(&"reflectance"));
        assert!(field_names::<f64>().is_empty());
    }
}
