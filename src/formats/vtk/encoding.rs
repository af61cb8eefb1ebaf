//! The binary data arrays of `.vtu` files: base64 (written and read), VTK's
//! byte-count and zlib block headers (UInt32 or UInt64, either byte order
//! when read) and the zlib blocks themselves. Kept apart from the XML so
//! that the byte layouts VTK defines are in one place.

use std::io::Write;

/// The size of the blocks VTK's zlib compressor cuts an array into.
const ZLIB_BLOCK: usize = 1 << 15;

/// The text of a binary data array: base64 of a UInt64 byte count and the
/// bytes; with `zlib`, base64 of VTK's block header, then base64 of the
/// compressed blocks (two streams, as VTK writes them).
pub(crate) fn binary_body(bytes: &[u8], zlib: bool) -> std::io::Result<String> {
    if !zlib {
        let mut all = (bytes.len() as u64).to_le_bytes().to_vec();
        all.extend_from_slice(bytes);
        return Ok(base64(&all));
    }
    let blocks: Vec<&[u8]> = bytes.chunks(ZLIB_BLOCK).collect();
    let mut header = vec![blocks.len() as u64, ZLIB_BLOCK as u64, (bytes.len() % ZLIB_BLOCK) as u64];
    let mut data = Vec::new();
    for b in &blocks {
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        z.write_all(b)?;
        let c = z.finish()?;
        header.push(c.len() as u64);
        data.extend_from_slice(&c);
    }
    let header: Vec<u8> = header.iter().flat_map(|h| h.to_le_bytes()).collect();
    Ok(base64(&header) + &base64(&data))
}

const BASE64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with `=` padding.
fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n =
            (u32::from(c[0]) << 16) | (u32::from(*c.get(1).unwrap_or(&0)) << 8) | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                out.push(BASE64[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Decodes base64 text, white space ignored, in groups of four characters,
/// each of which may end in padding: so two streams written one after the
/// other (VTK's header and data) decode as their bytes one after the other.
fn unbase64(text: &str) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(text.len() / 4 * 3);
    let mut group = [0u8; 4];
    let mut k = 0;
    for (at, c) in text.bytes().enumerate().filter(|(_, c)| !c.is_ascii_whitespace()) {
        group[k] = c;
        k += 1;
        if k < 4 {
            continue;
        }
        k = 0;
        let pad = group.iter().rev().take_while(|&&c| c == b'=').count();
        if pad > 2 {
            return Err(format!("not base64 at character {at}"));
        }
        let mut n = 0u32;
        for &c in &group[..4 - pad] {
            let v = match c {
                b'A'..=b'Z' => c - b'A',
                b'a'..=b'z' => c - b'a' + 26,
                b'0'..=b'9' => c - b'0' + 52,
                b'+' => 62,
                b'/' => 63,
                _ => return Err(format!("not base64: {:?} at character {at}", c as char)),
            };
            n = (n << 6) | u32::from(v);
        }
        n <<= 6 * pad as u32;
        out.extend_from_slice(&n.to_be_bytes()[1..4 - pad]);
    }
    if k != 0 {
        return Err(format!("base64 text ends in a partial group of {k} characters"));
    }
    Ok(out)
}

/// How a binary data array is stored: its VTK type, and from the
/// `<VTKFile>` element the header type, the compressor and the byte order.
#[derive(Clone, Debug)]
pub(super) struct Binary {
    pub(super) kind: String,
    pub(super) header64: bool,
    pub(super) zlib: bool,
    pub(super) big_endian: bool,
}

/// A value of a binary array.
#[derive(Clone, Copy)]
pub(super) enum Num {
    Int(i64),
    Real(f64),
}

impl Binary {
    /// The values of the body `text` (base64; with zlib, VTK's block header
    /// and the compressed blocks).
    pub(super) fn decode(&self, text: &str) -> Result<Vec<Num>, String> {
        self.decode_raw(&unbase64(text)?, true)
    }

    /// The values of the bytes `raw` (VTK's header, then the data or the
    /// compressed blocks); with `whole`, `raw` must end with the data, else
    /// (appended data, where the next array follows) it may go on.
    pub(super) fn decode_raw(&self, raw: &[u8], whole: bool) -> Result<Vec<Num>, String> {
        let h = if self.header64 { 8 } else { 4 };
        let mut at = 0;
        let mut header = |raw: &[u8]| -> Result<u64, String> {
            let b = raw.get(at..at + h).ok_or_else(|| "the data ends inside its header".to_string())?;
            at += h;
            let mut x = [0u8; 8];
            if self.big_endian {
                x[8 - h..].copy_from_slice(b);
                Ok(u64::from_be_bytes(x))
            } else {
                x[..h].copy_from_slice(b);
                Ok(u64::from_le_bytes(x))
            }
        };
        let bytes = if !self.zlib {
            let n = header(raw)?;
            let data = &raw[at..];
            let data = if whole { data } else { &data[..data.len().min(usize::try_from(n).unwrap_or(usize::MAX))] };
            if n != data.len() as u64 {
                return Err(format!("the header gives {n} bytes, the data has {}", data.len()));
            }
            data.to_vec()
        } else {
            let (blocks, size, last) = (header(raw)?, header(raw)?, header(raw)?);
            if blocks > raw.len() as u64 || size == 0 || last > size {
                return Err(format!("bad compression header ({blocks} blocks of {size} bytes, the last {last})"));
            }
            let sizes: Vec<u64> = (0..blocks).map(|_| header(raw)).collect::<Result<_, _>>()?;
            let mut out = Vec::new();
            let mut pos = at as u64;
            for (k, &c) in sizes.iter().enumerate() {
                let end = pos.checked_add(c).filter(|&e| e <= raw.len() as u64);
                let end = end.ok_or_else(|| format!("compressed block {k} of {c} bytes runs past the data"))?;
                let want = if k + 1 == sizes.len() && last != 0 { last } else { size };
                let mut block = Vec::new();
                let z = flate2::read::ZlibDecoder::new(&raw[pos as usize..end as usize]);
                std::io::Read::read_to_end(&mut std::io::Read::take(z, want + 1), &mut block)
                    .map_err(|e| format!("compressed block {k}: {e}"))?;
                if block.len() as u64 != want {
                    return Err(format!("compressed block {k} holds {} bytes, expected {want}", block.len()));
                }
                out.extend_from_slice(&block);
                pos = end;
            }
            out
        };
        let (width, int, signed) = match self.kind.as_str() {
            "Int8" => (1, true, true),
            "UInt8" => (1, true, false),
            "Int16" => (2, true, true),
            "UInt16" => (2, true, false),
            "Int32" => (4, true, true),
            "UInt32" => (4, true, false),
            "Int64" => (8, true, true),
            "UInt64" => (8, true, false),
            "Float32" => (4, false, true),
            "Float64" => (8, false, true),
            k => return Err(format!("type {k:?} is not a VTK data type")),
        };
        if bytes.len() % width != 0 {
            return Err(format!("{} bytes are no whole number of {} values", bytes.len(), self.kind));
        }
        bytes
            .chunks_exact(width)
            .map(|c| {
                let mut x = [0u8; 8];
                if self.big_endian {
                    x[..width].copy_from_slice(&c.iter().rev().copied().collect::<Vec<u8>>());
                } else {
                    x[..width].copy_from_slice(c);
                }
                let u = u64::from_le_bytes(x);
                Ok(match (int, signed, width) {
                    (true, true, _) => Num::Int(((u << (64 - 8 * width)) as i64) >> (64 - 8 * width)),
                    (true, false, _) => Num::Int(i64::try_from(u).map_err(|_| format!("UInt64 value {u} too large"))?),
                    (false, _, 4) => Num::Real(f64::from(f32::from_bits(u as u32))),
                    _ => Num::Real(f64::from_bits(u)),
                })
            })
            .collect()
    }
}
