//! The record file of a shard: `records.msgpack`, every trial as `(index, record)` in index
//! order, as one MessagePack array written through `rmp-serde`.
//!
//! MessagePack keeps every f64 and f32 bit for bit (NaN included), nests (per-probe sites,
//! per-TCM rows, per-asset traces) and reads back from Python with the `msgpack` package.
//! The file's SHA-256 goes into the shard manifest, so `merge` detects an edited record.

use serde::Serialize;
use serde::de::DeserializeOwned;

/// File name of the records in a shard folder.
pub const RECORDS_FILE: &str = "records.msgpack";

/// Encode `(index, record)` pairs.
pub(crate) fn encode<R: Serialize>(
    indices: &[u64],
    records: &[R],
) -> Result<Vec<u8>, rmp_serde::encode::Error> {
    let pairs: Vec<(u64, &R)> = indices.iter().copied().zip(records).collect();
    rmp_serde::to_vec(&pairs)
}

/// Decode what [`encode`] wrote.
pub(crate) fn decode<R: DeserializeOwned>(
    bytes: &[u8],
) -> Result<Vec<(u64, R)>, rmp_serde::decode::Error> {
    rmp_serde::from_slice(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip_keeps_every_bit_nan_included() {
        let recs = vec![(1.0_f64 / 3.0, vec![f32::MIN_POSITIVE]), (f64::NAN, vec![])];
        let bytes = encode(&[4, 9], &recs).expect("encode");
        let back: Vec<(u64, (f64, Vec<f32>))> = decode(&bytes).expect("decode");
        assert_eq!(back[0].0, 4);
        assert_eq!(back[1].0, 9);
        assert_eq!(back[0].1.0.to_bits(), (1.0_f64 / 3.0).to_bits());
        assert!(back[1].1.0.is_nan());
        assert_eq!(back[0].1.1, vec![f32::MIN_POSITIVE]);
    }
}
