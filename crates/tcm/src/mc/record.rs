//! Per-sample records: the unit that shards are merged from (serde; the engine stores a shard's
//! records bit for bit), and the rows of `samples.csv` ([`crate::tables::samples_csv`], the
//! paper's "ΔV samples per TCM" hand-off).
//!
//! Values are in the CSV's units (m/s, km, s, deg).

use serde::{Deserialize, Serialize};

use crate::chain::TcmOutcome;

/// One TCM in one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TcmRecord {
    /// Commanded ΔV, ICRF, m/s (zero: below the minimum burn).
    pub dv_m_s: [f64; 3],
    /// Executed ΔV, ICRF, m/s.
    pub executed_m_s: [f64; 3],
    /// Delivery after the TCM relative to the aimpoint: δB·R km, δB·T km, δTCA s.
    pub delivery: [f64; 3],
    /// Entry flight-path angle deviation after the TCM, deg.
    pub dfpa_deg: f64,
}

impl TcmRecord {
    /// |commanded ΔV|, m/s.
    pub fn dv_mag_m_s(&self) -> f64 {
        let [x, y, z] = self.dv_m_s;
        (x * x + y * y + z * z).sqrt()
    }
}

impl From<&TcmOutcome> for TcmRecord {
    fn from(o: &TcmOutcome) -> Self {
        Self {
            dv_m_s: o.dv_m_s.into(),
            executed_m_s: o.executed_m_s.into(),
            delivery: [o.delivery.x / 1e3, o.delivery.y / 1e3, o.delivery.z],
            dfpa_deg: o.dfpa_rad.to_degrees(),
        }
    }
}

/// One sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleRecord {
    /// Sample index.
    pub sample: u64,
    /// Per TCM, schedule order.
    pub tcms: Vec<TcmRecord>,
    /// Perigee velocity deficit of a depleted upper stage, m/s (0: commanded shutdown;
    /// [`crate::shutdown`]).
    #[serde(default)]
    pub injection_deficit_m_s: f64,
}

impl SampleRecord {
    /// Σ |ΔV_k|, m/s.
    pub fn total_dv_m_s(&self) -> f64 {
        self.tcms.iter().map(TcmRecord::dv_mag_m_s).sum()
    }
}
