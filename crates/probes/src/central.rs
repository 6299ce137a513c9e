//! The central landing site: where the undispersed entry state lands, and the downrange frame
//! about it that every target of the design, the Fig. 3 demonstration and the Fig. 4 study is
//! placed in (lifted out of [`crate::design`] so that the design, the demonstration and the
//! linearity study share it without importing each other).

use marsnet_dynamics::loads::FlightLoads;
use serde::Serialize;

use crate::delivery::{Delivery, Outcome};
use crate::downrange::{DownrangeAxis, DownrangeFrame};
use crate::error::TargetError;

/// The central landing site and its downrange frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Central {
    /// Downrange frame at the central site.
    pub frame: DownrangeFrame,
    /// Impact time of the central trajectory, s after entry.
    pub impact_s: f64,
    /// Entry loads of the central trajectory.
    pub loads: FlightLoads,
}

/// Fly the central entry state to the surface and set up the downrange frame.
pub fn central(d: &Delivery<'_>, axis: DownrangeAxis) -> Result<Central, TargetError> {
    match d.fly(0.0, d.entry_state())? {
        Outcome::Landed {
            t_s,
            site,
            ground_track_rad,
            loads,
            ..
        } => Ok(Central {
            frame: DownrangeFrame {
                center: site,
                azimuth_rad: match axis {
                    DownrangeAxis::EntryHeading => d.entry().heading_rad,
                    DownrangeAxis::GroundTrack => ground_track_rad,
                },
                radius_m: d.models().body.radius_m,
            },
            impact_s: t_s,
            loads,
        }),
        Outcome::Missed {
            periapsis_altitude_m,
        } => Err(TargetError::Missed {
            what: "the central entry trajectory".into(),
            periapsis_altitude_km: periapsis_altitude_m / 1000.0,
        }),
    }
}

/// A landing site in `summary.json`: latitude and longitude, deg, the impact time, s after
/// entry, and the flight's entry loads beside them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SiteSummary {
    /// Latitude, deg.
    pub lat_deg: f64,
    /// Longitude, deg.
    pub lon_deg: f64,
    /// Impact time, s after entry.
    pub impact_s: f64,
    /// Entry loads of the flight.
    #[serde(flatten)]
    pub loads: FlightLoads,
}
