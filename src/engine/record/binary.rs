//! A compact, exact binary encoding for any `serde` type, used by checkpoints. (One concept, a
//! little over 600 lines: the serializer and the deserializer are the two halves of one format.)
//!
//! Numbers are written as their little-endian bytes (an `f64` as its 64 IEEE bits, so NaN
//! payloads, −0 and ±∞ survive), sequences, maps and strings carry a `u64` length, options a tag
//! byte, enums a `u32` variant index, and structs and tuples their fields in declaration order
//! with nothing between them. The format is not self-describing: the reader must ask for the
//! same type the writer wrote, which the checkpoint's format version guarantees.

use serde::de::{self, DeserializeSeed, IntoDeserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, ser};
use std::collections::BTreeSet;
use std::fmt;

use crate::engine::record::hash::fnv1a_64;

/// An encoding or decoding failure (a truncated or mistyped payload, an unsupported type).
#[derive(Debug, Clone, PartialEq)]
pub struct CodecError(pub String);

impl fmt::Display for CodecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CodecError {}

impl ser::Error for CodecError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CodecError(msg.to_string())
    }
}

impl de::Error for CodecError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        CodecError(msg.to_string())
    }
}

type Res<T> = std::result::Result<T, CodecError>;

/// Field names met while encoding or decoding structs. Struct names are left out: a type may
/// deserialize through a mirror of another name (`#[serde(try_from = ...)]`).
type Layout = BTreeSet<&'static str>;

/// FNV-1a of the sorted field names: a field added to, removed from or renamed in any struct of
/// the state changes it (unless another struct has a field of the same name).
fn fingerprint(layout: &Layout) -> u64 {
    let mut text = String::new();
    for f in layout {
        text.push_str(f);
        text.push('\n');
    }
    fnv1a_64(text.as_bytes())
}

/// Encodes `value` into bytes.
pub fn to_bytes<T: Serialize + ?Sized>(value: &T) -> Res<Vec<u8>> {
    Ok(to_bytes_with_layout(value)?.0)
}

/// Encodes `value` and returns the fingerprint of its struct layout (field names of every struct
/// encoded), which [`from_bytes_with_layout`] reproduces when the reader's types match.
pub fn to_bytes_with_layout<T: Serialize + ?Sized>(value: &T) -> Res<(Vec<u8>, u64)> {
    let mut enc = Encoder {
        out: Vec::new(),
        depth: 0,
        layout: Layout::new(),
    };
    value.serialize(&mut enc)?;
    Ok((enc.out, fingerprint(&enc.layout)))
}

/// Decodes a `T` from `bytes`, which must be consumed exactly.
pub fn from_bytes<'de, T: Deserialize<'de>>(bytes: &'de [u8]) -> Res<T> {
    Ok(from_bytes_with_layout(bytes)?.0)
}

/// Decodes a `T` and returns the fingerprint of the struct layout the reader's types imply.
pub fn from_bytes_with_layout<'de, T: Deserialize<'de>>(bytes: &'de [u8]) -> Res<(T, u64)> {
    let mut dec = Decoder {
        input: bytes,
        layout: Layout::new(),
    };
    let value = T::deserialize(&mut dec)?;
    if !dec.input.is_empty() {
        return Err(CodecError(format!(
            "{} unread bytes after the value",
            dec.input.len()
        )));
    }
    Ok((value, fingerprint(&dec.layout)))
}

struct Encoder {
    out: Vec<u8>,
    /// Depth of (non-variant) structs being encoded: their field names enter the layout.
    depth: usize,
    layout: Layout,
}

impl Encoder {
    fn len(&mut self, n: usize) {
        self.out.extend_from_slice(&(n as u64).to_le_bytes());
    }
}

impl ser::SerializeSeq for &mut Encoder {
    type Ok = ();
    type Error = CodecError;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Res<()> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Res<()> {
        Ok(())
    }
}

macro_rules! compound {
    ($trait:ident, $method:ident) => {
        impl ser::$trait for &mut Encoder {
            type Ok = ();
            type Error = CodecError;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Res<()> {
                v.serialize(&mut **self)
            }
            fn end(self) -> Res<()> {
                Ok(())
            }
        }
    };
}
compound!(SerializeTuple, serialize_element);
compound!(SerializeTupleStruct, serialize_field);
compound!(SerializeTupleVariant, serialize_field);

impl ser::SerializeMap for &mut Encoder {
    type Ok = ();
    type Error = CodecError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Res<()> {
        k.serialize(&mut **self)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Res<()> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Res<()> {
        Ok(())
    }
}

impl ser::SerializeStruct for &mut Encoder {
    type Ok = ();
    type Error = CodecError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Res<()> {
        if self.depth > 0 {
            self.layout.insert(key);
        }
        v.serialize(&mut **self)
    }
    fn end(self) -> Res<()> {
        self.depth -= 1;
        Ok(())
    }
}

impl ser::SerializeStructVariant for &mut Encoder {
    type Ok = ();
    type Error = CodecError;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, _: &'static str, v: &T) -> Res<()> {
        v.serialize(&mut **self)
    }
    fn end(self) -> Res<()> {
        Ok(())
    }
}

impl ser::Serializer for &mut Encoder {
    type Ok = ();
    type Error = CodecError;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    fn serialize_bool(self, v: bool) -> Res<()> {
        self.out.push(v as u8);
        Ok(())
    }
    fn serialize_i8(self, v: i8) -> Res<()> {
        self.serialize_i64(v.into())
    }
    fn serialize_i16(self, v: i16) -> Res<()> {
        self.serialize_i64(v.into())
    }
    fn serialize_i32(self, v: i32) -> Res<()> {
        self.serialize_i64(v.into())
    }
    fn serialize_i64(self, v: i64) -> Res<()> {
        self.out.extend_from_slice(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_u8(self, v: u8) -> Res<()> {
        self.serialize_u64(v.into())
    }
    fn serialize_u16(self, v: u16) -> Res<()> {
        self.serialize_u64(v.into())
    }
    fn serialize_u32(self, v: u32) -> Res<()> {
        self.serialize_u64(v.into())
    }
    fn serialize_u64(self, v: u64) -> Res<()> {
        self.out.extend_from_slice(&v.to_le_bytes());
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Res<()> {
        self.out.extend_from_slice(&v.to_bits().to_le_bytes());
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Res<()> {
        self.out.extend_from_slice(&v.to_bits().to_le_bytes());
        Ok(())
    }
    fn serialize_char(self, v: char) -> Res<()> {
        self.serialize_u64(u64::from(v))
    }
    fn serialize_str(self, v: &str) -> Res<()> {
        self.serialize_bytes(v.as_bytes())
    }
    fn serialize_bytes(self, v: &[u8]) -> Res<()> {
        self.len(v.len());
        self.out.extend_from_slice(v);
        Ok(())
    }
    fn serialize_none(self) -> Res<()> {
        self.out.push(0);
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Res<()> {
        self.out.push(1);
        v.serialize(self)
    }
    fn serialize_unit(self) -> Res<()> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Res<()> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, index: u32, _: &'static str) -> Res<()> {
        self.serialize_u32(index)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(self, _: &'static str, v: &T) -> Res<()> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        v: &T,
    ) -> Res<()> {
        self.serialize_u32(index)?;
        v.serialize(self)
    }
    fn serialize_seq(self, len: Option<usize>) -> Res<Self> {
        let n = len.ok_or_else(|| CodecError("sequence of unknown length".into()))?;
        self.len(n);
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Res<Self> {
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Res<Self> {
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        _: usize,
    ) -> Res<Self> {
        self.serialize_u32(index)?;
        Ok(self)
    }
    fn serialize_map(self, len: Option<usize>) -> Res<Self> {
        let n = len.ok_or_else(|| CodecError("map of unknown length".into()))?;
        self.len(n);
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Res<Self> {
        self.depth += 1;
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        index: u32,
        _: &'static str,
        _: usize,
    ) -> Res<Self> {
        self.serialize_u32(index)?;
        Ok(self)
    }
}

struct Decoder<'de> {
    input: &'de [u8],
    layout: Layout,
}

impl<'de> Decoder<'de> {
    fn take(&mut self, n: usize) -> Res<&'de [u8]> {
        if self.input.len() < n {
            return Err(CodecError(format!(
                "payload ends early: {n} bytes needed, {} left",
                self.input.len()
            )));
        }
        let (head, rest) = self.input.split_at(n);
        self.input = rest;
        Ok(head)
    }
    fn u64(&mut self) -> Res<u64> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(u64::from_le_bytes(a))
    }
    fn len(&mut self) -> Res<usize> {
        let n = self.u64()?;
        // Every element takes at least one byte, except unit-like ones which this crate's
        // state never sequences; a longer length than the bytes left is corruption.
        if n > self.input.len() as u64 {
            return Err(CodecError(format!(
                "length {n} exceeds the {} bytes left",
                self.input.len()
            )));
        }
        Ok(n as usize)
    }
    fn small<T: TryFrom<u64>>(&mut self, what: &str) -> Res<T> {
        let v = self.u64()?;
        T::try_from(v).map_err(|_| CodecError(format!("{what} value {v} out of range")))
    }
    fn signed<T: TryFrom<i64>>(&mut self, what: &str) -> Res<T> {
        let v = self.u64()? as i64;
        T::try_from(v).map_err(|_| CodecError(format!("{what} value {v} out of range")))
    }
}

struct Counted<'a, 'de> {
    dec: &'a mut Decoder<'de>,
    left: usize,
}

impl<'de> SeqAccess<'de> for Counted<'_, 'de> {
    type Error = CodecError;
    fn next_element_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Res<Option<T::Value>> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.dec).map(Some)
    }
    fn size_hint(&self) -> Option<usize> {
        Some(self.left)
    }
}

impl<'de> de::MapAccess<'de> for Counted<'_, 'de> {
    type Error = CodecError;
    fn next_key_seed<K: DeserializeSeed<'de>>(&mut self, seed: K) -> Res<Option<K::Value>> {
        if self.left == 0 {
            return Ok(None);
        }
        self.left -= 1;
        seed.deserialize(&mut *self.dec).map(Some)
    }
    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Res<V::Value> {
        seed.deserialize(&mut *self.dec)
    }
}

impl<'de> de::EnumAccess<'de> for &mut Decoder<'de> {
    type Error = CodecError;
    type Variant = Self;
    fn variant_seed<V: DeserializeSeed<'de>>(self, seed: V) -> Res<(V::Value, Self)> {
        let index: u32 = self.small("variant index")?;
        let v = seed.deserialize(index.into_deserializer())?;
        Ok((v, self))
    }
}

impl<'de> de::VariantAccess<'de> for &mut Decoder<'de> {
    type Error = CodecError;
    fn unit_variant(self) -> Res<()> {
        Ok(())
    }
    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Res<T::Value> {
        seed.deserialize(self)
    }
    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Res<V::Value> {
        visitor.visit_seq(Counted {
            dec: self,
            left: len,
        })
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Res<V::Value> {
        visitor.visit_seq(Counted {
            dec: self,
            left: fields.len(),
        })
    }
}

impl<'de> de::Deserializer<'de> for &mut Decoder<'de> {
    type Error = CodecError;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Res<V::Value> {
        Err(CodecError(
            "the checkpoint encoding is not self-describing".into(),
        ))
    }
    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        match self.take(1)?[0] {
            0 => visitor.visit_bool(false),
            1 => visitor.visit_bool(true),
            b => Err(CodecError(format!("invalid bool byte {b}"))),
        }
    }
    fn deserialize_i8<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_i8(self.signed("i8")?)
    }
    fn deserialize_i16<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_i16(self.signed("i16")?)
    }
    fn deserialize_i32<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_i32(self.signed("i32")?)
    }
    fn deserialize_i64<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_i64(self.u64()? as i64)
    }
    fn deserialize_u8<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_u8(self.small("u8")?)
    }
    fn deserialize_u16<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_u16(self.small("u16")?)
    }
    fn deserialize_u32<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_u32(self.small("u32")?)
    }
    fn deserialize_u64<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_u64(self.u64()?)
    }
    fn deserialize_f32<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let b = self.take(4)?;
        let bits = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        visitor.visit_f32(f32::from_bits(bits))
    }
    fn deserialize_f64<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_f64(f64::from_bits(self.u64()?))
    }
    fn deserialize_char<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let v: u32 = self.small("char")?;
        let c = char::from_u32(v).ok_or_else(|| CodecError(format!("invalid char {v}")))?;
        visitor.visit_char(c)
    }
    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let n = self.len()?;
        let b = self.take(n)?;
        let s = std::str::from_utf8(b).map_err(|e| CodecError(format!("invalid UTF-8: {e}")))?;
        visitor.visit_borrowed_str(s)
    }
    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        self.deserialize_str(visitor)
    }
    fn deserialize_bytes<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let n = self.len()?;
        visitor.visit_borrowed_bytes(self.take(n)?)
    }
    fn deserialize_byte_buf<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        self.deserialize_bytes(visitor)
    }
    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        match self.take(1)?[0] {
            0 => visitor.visit_none(),
            1 => visitor.visit_some(self),
            b => Err(CodecError(format!("invalid option tag {b}"))),
        }
    }
    fn deserialize_unit<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        visitor.visit_unit()
    }
    fn deserialize_unit_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Res<V::Value> {
        v.visit_unit()
    }
    fn deserialize_newtype_struct<V: Visitor<'de>>(self, _: &'static str, v: V) -> Res<V::Value> {
        v.visit_newtype_struct(self)
    }
    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let left = self.len()?;
        visitor.visit_seq(Counted { dec: self, left })
    }
    fn deserialize_tuple<V: Visitor<'de>>(self, len: usize, visitor: V) -> Res<V::Value> {
        visitor.visit_seq(Counted {
            dec: self,
            left: len,
        })
    }
    fn deserialize_tuple_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        len: usize,
        visitor: V,
    ) -> Res<V::Value> {
        self.deserialize_tuple(len, visitor)
    }
    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Res<V::Value> {
        let left = self.len()?;
        visitor.visit_map(Counted { dec: self, left })
    }
    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Res<V::Value> {
        self.layout.extend(fields.iter().copied());
        self.deserialize_tuple(fields.len(), visitor)
    }
    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _: &'static str,
        _: &'static [&'static str],
        visitor: V,
    ) -> Res<V::Value> {
        visitor.visit_enum(self)
    }
    fn deserialize_identifier<V: Visitor<'de>>(self, _: V) -> Res<V::Value> {
        Err(CodecError("identifiers are not encoded".into()))
    }
    fn deserialize_ignored_any<V: Visitor<'de>>(self, _: V) -> Res<V::Value> {
        Err(CodecError("cannot skip a value without its type".into()))
    }
    fn is_human_readable(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    enum Shape {
        Dot,
        Ball { r: f64 },
        Pair(u32, i16),
    }

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct Sample {
        x: Vec<Vector3<f64>>,
        shapes: Vec<Shape>,
        maybe: Option<String>,
        none: Option<u8>,
        flag: bool,
        pairs: Vec<(u32, u32)>,
    }

    #[test]
    fn round_trip_keeps_every_bit() {
        let s = Sample {
            x: vec![
                Vector3::new(-0.0, f64::INFINITY, 1e-310),
                Vector3::repeat(0.1),
            ],
            shapes: vec![Shape::Dot, Shape::Ball { r: 2.5 }, Shape::Pair(7, -3)],
            maybe: Some("ok".into()),
            none: None,
            flag: true,
            pairs: vec![(1, 2)],
        };
        let bytes = to_bytes(&s).unwrap();
        let back: Sample = from_bytes(&bytes).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.x[0].x.to_bits(), (-0.0f64).to_bits());
        // Every strict prefix is refused, never a panic.
        for n in 0..bytes.len() {
            assert!(from_bytes::<Sample>(&bytes[..n]).is_err(), "prefix {n}");
        }
    }

    #[test]
    fn nan_payload_survives() {
        let nan = f64::from_bits(0x7ff8_dead_beef_0001);
        let back: f64 = from_bytes(&to_bytes(&nan).unwrap()).unwrap();
        assert_eq!(back.to_bits(), nan.to_bits());
    }
}
