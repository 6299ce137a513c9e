//! JPL planetary ephemerides from NAIF SPK (`.bsp`) kernels, read and evaluated by `anise`.
//!
//! # What an SPK is
//!
//! An SPK ("Spacecraft and Planet Kernel") is a NAIF DAF, a *Double precision Array File*: a
//! 1024-byte file record (format `DAF/SPK`, `LTL-IEEE` or `BIG-IEEE` byte order), a comment
//! area, then linked summary and name records describing *segments*, and the segments' arrays
//! of doubles. Each segment gives the state of one *target* relative to one *centre* (NAIF
//! integer ids) in one reference *frame* over a time span, in one of several data types. Time
//! is TDB seconds past J2000 (2000-01-01T12:00:00 TDB), which SPICE calls "ET"; units are km
//! and km/s.
//!
//! JPL's DE planetary kernels (DE421 here: Folkner, Williams & Boggs 2009, IPN Progress Report
//! 42-178) hold type 2 segments: the position is a Chebyshev series per coordinate on
//! fixed-length intervals (each record: interval midpoint, half-length, then the x, y and z
//! coefficients), and the velocity is the derivative of that series. In DE421: 13
//! coefficients per coordinate on 16-day intervals for the Earth–Moon barycentre, 11 on 16
//! days for the Sun, 11 on 32 days for Mars, 8 on 32 days for Jupiter, 13 on 4 days for the
//! Earth and Moon about their barycentre. DE421's 15 segments are the barycentres 1–9 and the
//! Sun (10) wrt the solar-system barycentre (0), the Moon (301) and Earth (399) wrt the
//! Earth–Moon barycentre (3), and Mercury (199), Venus (299), Mars (499) wrt their system
//! barycentres, all in NAIF frame 1 (J2000, which for the DE4xx series is the ICRF), covering
//! 1899-07-29 to 2053-10-09.
//!
//! `anise` (0.10, default features off: no network, no meta-almanac downloads) parses the DAF
//! (file, summary and name records; zero-copy access to the arrays) and evaluates the
//! segments: it finds the record covering the epoch, normalises the time to [−1, 1] and runs
//! the Clenshaw recurrence for the value and its derivative (anise evaluates SPK types 1, 2, 3,
//! 8, 9, 12 and 13; others are refused at open). [`SpkEphemeris`] asks it for geometric states with
//! `Almanac::translate` (SPICE `spkezr` without light time or stellar aberration), which adds
//! the segments along each body's chain to the common root (the SSB) and subtracts the Sun's.
//!
//! # Bodies (NAIF ids), frame, time
//!
//! * Earth = **399**, the planet (chain 399 → 3 → 0), not the Earth–Moon barycentre 3.
//!   JPL builds DE421's 399-wrt-3 segment as −Moon_geocentric / (1 + EMRAT) from the same
//!   Chebyshev data that `scripts/de421/make_reference.py` combines by hand, so both give the
//!   same Earth (to 0.1 mm, below).
//! * Mars = **499** (the planet) when the kernel has a 499 segment, otherwise **4** (the Mars
//!   system barycentre); [`SpkEphemeris::naif_id`] says which. DE421 has both, and its
//!   499-wrt-4 segment is identically zero (no Phobos/Deimos in the integration), so the two are
//!   the same to the bit there; `tests/data/de421_earth_mars.csv` tabulates body 4. In a
//!   satellite kernel the planet sits ≲ 0.2 m from the barycentre (Phobos and Deimos).
//! * Jupiter = **5**, the Jupiter system barycentre (what third-body point-mass gravity
//!   wants; DE421 has no 599).
//! * Sun = **10**, the origin: [`Body::Sun`] gives zeros without a query.
//! * Frame: every segment on these chains must be in NAIF frame 1 (J2000 = ICRF for the DE
//!   kernels); [`SpkEphemeris::open`] refuses a kernel where one is not, since the translation
//!   adds the vectors without rotating them. Positions km → m, velocities km/s → m/s.
//! * Time: the trait's TDB seconds past J2000 are passed to the SPK as its time argument
//!   (SPICE's ET *is* TDB), as a hifitime `Epoch` in the `ET` scale built to the nearest
//!   nanosecond ([`spk_epoch`]; ≤ 15 µm of Earth motion). Not `Epoch::from_tdb_seconds`:
//!   anise reads its argument back with `to_et_seconds`, and hifitime's ET (the SPICE-style
//!   model) and TDB (the ESA model) are two approximations of TDB that drift apart, by up to
//!   9.3 µs over 2000–2030 (measured in the unit tests): 0.28 m of Earth motion. Nor
//!   `Epoch::from_et_seconds`, which forms `seconds × 1e9` in an `f64` and so quantizes epochs
//!   ±31 years from J2000 to ≈ 120 ns (≈ 4 mm of Earth motion).
//! * Coverage: from the segment summaries at [`SpkEphemeris::open`], the intersection of the
//!   spans of every segment on the body's and the Sun's chains ([`SpkEphemeris::span_s`]);
//!   epochs outside give [`EphemerisError::OutOfRange`]. A gap inside that span (not in the DE
//!   kernels) surfaces as anise's message in [`EphemerisError::Spk`].
//!
//! # Accuracy and cost
//!
//! Against the DE421 reference table (jplephem on the JPL export-format coefficients of the
//! PyPI `de421` package; `tests/spk_de421.rs`, 44 epochs 2000–2030), measured worst
//! differences: Earth 0.08 mm and 1.5e-11 m/s, Mars 0.12 mm and 1.2e-11 m/s, i.e. a few
//! units in the last place of the heliocentric coordinates: both evaluate the same
//! polynomials.
//!
//! Cost (release build, this 2-core machine): `state_icrf` ≈ 1.1 µs for the Earth (three
//! segments: 399→3, 3→0 and the Sun's 10→0), ≈ 1.0 µs for Mars (499→4, 4→0, 10→0), ≈ 0.7 µs
//! for Jupiter (5→0, 10→0);
//! [`SpkEphemeris::open`] on `de421.bsp` ≈ 20 ms (the whole 16.8 MB file is read into
//! memory). [`super::TabulatedEphemeris`] at 0.5-day nodes on top of it is cheaper still, at
//! ≈ 5 m of interpolation error for the Earth.
//!
//! # Threads
//!
//! `anise::almanac::Almanac` owns its bytes (`BytesMut`) and index (`HashMap`, `IndexMap`)
//! and has no interior mutability, so it is `Send + Sync`; queries take `&self`.
//! [`SpkEphemeris`] can be shared across threads (e.g. in an `Arc`) as the trait requires.
//!
//! Sources: NAIF "SPK Required Reading" and "DAF Required Reading" (SPICE toolkit N0067);
//! anise 0.10 source (`Almanac::translate`, `naif::daf`); Folkner et al. (2009) for DE421.

use std::path::{Path, PathBuf};

use anise::almanac::Almanac;
use anise::constants::frames::SUN_J2000;
use anise::naif::SPK;
use anise::naif::daf::{DafDataType, NAIFSummaryRecord};
use anise::naif::spk::summary::SPKSummaryRecord;
use anise::prelude::Frame;
use hifitime::{Duration, Epoch};
use nalgebra::Vector6;

use super::{Body, Ephemeris, EphemerisError, sun_or_bad_epoch, within_span};

/// NAIF id of the Sun.
pub const NAIF_SUN: i32 = 10;
/// NAIF id of the Earth (the planet).
pub const NAIF_EARTH: i32 = 399;
/// NAIF id of Mars (the planet).
pub const NAIF_MARS: i32 = 499;
/// NAIF id of the Mars system barycentre (used for Mars when the kernel has no 499).
pub const NAIF_MARS_BARYCENTER: i32 = 4;
/// NAIF id of the Jupiter system barycentre.
pub const NAIF_JUPITER_BARYCENTER: i32 = 5;
/// NAIF frame id of J2000 (ICRF for the DE kernels).
pub const NAIF_FRAME_J2000: i32 = 1;

/// Longest target → root chain followed (anise's own limit, `MAX_TREE_DEPTH`).
const MAX_CHAIN: usize = 8;

/// What [`SpkEphemeris`] resolved for one body at load time.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Target {
    /// NAIF id queried.
    naif_id: i32,
    /// Covered span, TDB seconds past J2000.
    min_s: f64,
    /// End of the covered span, TDB seconds past J2000.
    max_s: f64,
}

/// Heliocentric ICRF states of the Earth, Mars and Jupiter from a JPL SPK kernel (e.g.
/// `de421.bsp`). See the [module docs](self) for the bodies, frames and time handling.
///
/// Immutable after [`SpkEphemeris::open`]. `Clone` copies the kernel's bytes (16.8 MB for
/// DE421): to share one between threads, put it in an `Arc`.
#[derive(Clone)]
pub struct SpkEphemeris {
    almanac: Almanac,
    path: PathBuf,
    /// Earth, Mars, Jupiter (in that order); `None` where the kernel cannot give the body.
    targets: [Option<Target>; 3],
}

impl std::fmt::Debug for SpkEphemeris {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpkEphemeris")
            .field("path", &self.path)
            .field("targets", &self.targets)
            .finish_non_exhaustive()
    }
}

impl SpkEphemeris {
    /// Loads the SPK kernel at `path` (read whole into memory; nothing is downloaded) and
    /// resolves the NAIF ids, chains and coverage of the Earth, Mars and Jupiter.
    ///
    /// # Errors
    /// [`EphemerisError::Spk`], with the path in the message, when the file cannot be read, is
    /// not a DAF/SPK, has a segment on a needed chain outside the J2000 frame or of a data type
    /// anise cannot evaluate, or gives none of the three bodies relative to the Sun.
    pub fn open(path: &Path) -> Result<Self, EphemerisError> {
        let fail = |problem: SpkProblem| EphemerisError::Spk {
            path: path.to_path_buf(),
            problem,
        };
        let bytes = std::fs::read(path).map_err(|e| {
            fail(SpkProblem::Read {
                reason: e.to_string(),
            })
        })?;
        let spk = SPK::parse(bytes.as_slice()).map_err(|e| {
            fail(SpkProblem::NotDaf {
                reason: e.to_string(),
            })
        })?;
        drop(bytes);
        let kind = spk.file_record.identification().map_err(|e| {
            fail(SpkProblem::FileRecord {
                reason: e.to_string(),
            })
        })?;
        if kind != "SPK" {
            return Err(fail(SpkProblem::NotSpk {
                kind: kind.to_string(),
            }));
        }
        let (nd, ni) = (spk.file_record.nd(), spk.file_record.ni());
        if (nd, ni) != (2, 6) {
            return Err(fail(SpkProblem::SummaryFormat { nd, ni }));
        }
        let almanac = Almanac::default().with_spk_as(spk, Some(path.display().to_string()));

        let sun = chain(&almanac, NAIF_SUN).map_err(&fail)?;
        let has_499 = !segments(&almanac, NAIF_MARS).is_empty();
        let ids = [
            NAIF_EARTH,
            if has_499 {
                NAIF_MARS
            } else {
                NAIF_MARS_BARYCENTER
            },
            NAIF_JUPITER_BARYCENTER,
        ];
        let mut targets = [None; 3];
        for (slot, naif_id) in targets.iter_mut().zip(ids) {
            let body = chain(&almanac, naif_id).map_err(&fail)?;
            if body.nodes.is_empty() || body.root != sun.root {
                continue; // not in this kernel, or on a tree disjoint from the Sun's
            }
            let (mut min_s, mut max_s) = (f64::NEG_INFINITY, f64::INFINITY);
            for &(lo, hi) in body.spans.iter().chain(&sun.spans) {
                min_s = min_s.max(lo);
                max_s = max_s.min(hi);
            }
            if min_s <= max_s {
                *slot = Some(Target {
                    naif_id,
                    min_s,
                    max_s,
                });
            }
        }
        if targets.iter().all(Option::is_none) {
            return Err(fail(SpkProblem::NoBodies));
        }
        Ok(Self {
            almanac,
            path: path.to_path_buf(),
            targets,
        })
    }

    /// The kernel's path, as given to [`SpkEphemeris::open`].
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The NAIF id queried for `body` (399, 499 or 4, 5; 10 for the Sun), or `None` if the
    /// kernel cannot give it.
    #[must_use]
    pub fn naif_id(&self, body: Body) -> Option<i32> {
        match body {
            Body::Sun => Some(NAIF_SUN),
            _ => self.target(body).map(|t| t.naif_id),
        }
    }

    /// The span where `body` is covered, TDB seconds past J2000 (unbounded for the Sun), or
    /// `None` if the kernel cannot give it.
    #[must_use]
    pub fn span_s(&self, body: Body) -> Option<(f64, f64)> {
        match body {
            Body::Sun => Some((f64::NEG_INFINITY, f64::INFINITY)),
            _ => self.target(body).map(|t| (t.min_s, t.max_s)),
        }
    }

    fn target(&self, body: Body) -> Option<&Target> {
        let index = match body {
            Body::Sun => return None,
            Body::Earth => 0,
            Body::Mars => 1,
            Body::Jupiter => 2,
        };
        self.targets[index].as_ref()
    }
}

impl Ephemeris for SpkEphemeris {
    fn state_icrf(&self, body: Body, tdb_s: f64) -> Result<Vector6<f64>, EphemerisError> {
        if let Some(origin) = sun_or_bad_epoch(body, tdb_s)? {
            return Ok(origin);
        }
        let target = self
            .target(body)
            .ok_or(EphemerisError::BodyNotAvailable { body })?;
        within_span(body, tdb_s, (target.min_s, target.max_s))?;
        let state = self
            .almanac
            .translate(
                Frame::from_ephem_j2000(target.naif_id),
                SUN_J2000,
                spk_epoch(tdb_s),
                None,
            )
            .map_err(|e| EphemerisError::Spk {
                path: self.path.clone(),
                problem: SpkProblem::Evaluate {
                    body,
                    naif_id: target.naif_id,
                    tdb_s,
                    reason: e.to_string(),
                },
            })?;
        let r = state.radius_km * 1e3;
        let v = state.velocity_km_s * 1e3;
        Ok(Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z))
    }
}

/// The hifitime epoch whose `to_et_seconds()` is `tdb_s` (finite), to the nearest nanosecond.
///
/// Whole and fractional seconds are converted separately: `Epoch::from_et_seconds` forms
/// `tdb_s × 1e9` in an `f64`, which near 9e17 ns (2030) resolves only 128 ns.
#[must_use]
pub fn spk_epoch(tdb_s: f64) -> Epoch {
    let whole = tdb_s.trunc();
    let frac_ns = ((tdb_s - whole) * 1e9).round();
    Epoch::from_et_duration(Duration::from_total_nanoseconds(
        whole as i128 * 1_000_000_000 + frac_ns as i128,
    ))
}

/// Why an SPK kernel could not be loaded or evaluated ([`EphemerisError::Spk`]); the texts of
/// foreign errors (I/O, anise) are kept as their messages.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum SpkProblem {
    /// The file could not be read.
    #[error("cannot read: {reason}")]
    Read {
        /// The I/O error's message.
        reason: String,
    },
    /// anise could not parse the bytes as a DAF/SPK.
    #[error("not a readable DAF/SPK file: {reason}")]
    NotDaf {
        /// anise's message.
        reason: String,
    },
    /// The DAF file record is unreadable.
    #[error("not a DAF/SPK file: file record {reason}")]
    FileRecord {
        /// anise's message.
        reason: String,
    },
    /// A DAF of another kind (e.g. a PCK).
    #[error("a DAF/{kind} file, not an SPK")]
    NotSpk {
        /// The DAF kind found.
        kind: String,
    },
    /// The summary format is not an SPK's.
    #[error("DAF summary format ND = {nd}, NI = {ni}, an SPK has ND = 2, NI = 6")]
    SummaryFormat {
        /// Number of double components of a summary.
        nd: usize,
        /// Number of integer components of a summary.
        ni: usize,
    },
    /// A body has segments relative to more than one centre.
    #[error(
        "NAIF {naif_id} has segments relative to both {centre} and {other}; one centre per \
         body is supported"
    )]
    MixedCentres {
        /// The body.
        naif_id: i32,
        /// The centre of its first segment.
        centre: i32,
        /// Another centre.
        other: i32,
    },
    /// A segment is in another frame than J2000/ICRF.
    #[error(
        "segment {naif_id} wrt {centre} is in NAIF frame {frame}, only J2000/ICRF \
         ({NAIF_FRAME_J2000}) is supported"
    )]
    NotJ2000 {
        /// The body.
        naif_id: i32,
        /// Its centre.
        centre: i32,
        /// The segment's NAIF frame id.
        frame: i32,
    },
    /// A segment is of an SPK data type anise does not evaluate.
    #[error(
        "segment {naif_id} wrt {centre} is of SPK data type {data_type}, which anise does not \
         evaluate"
    )]
    UnsupportedType {
        /// The body.
        naif_id: i32,
        /// Its centre.
        centre: i32,
        /// The SPK data type number.
        data_type: i32,
    },
    /// A segment is relative to its own target.
    #[error("segment {naif_id} is relative to itself")]
    SelfCentred {
        /// The body.
        naif_id: i32,
    },
    /// The chain of centres does not reach a root.
    #[error("the chain from NAIF {naif_id} to its root is longer than {MAX_CHAIN} segments")]
    ChainTooLong {
        /// The body the chain starts from.
        naif_id: i32,
    },
    /// None of the three bodies is given relative to the Sun.
    #[error(
        "no Earth ({NAIF_EARTH}), Mars ({NAIF_MARS} or {NAIF_MARS_BARYCENTER}) or Jupiter \
         barycentre ({NAIF_JUPITER_BARYCENTER}) relative to the Sun ({NAIF_SUN}) over a common \
         span"
    )]
    NoBodies,
    /// anise failed to evaluate a state.
    #[error("{body} (NAIF {naif_id}) at {tdb_s} s TDB past J2000: {reason}")]
    Evaluate {
        /// The body asked for.
        body: Body,
        /// Its NAIF id.
        naif_id: i32,
        /// The epoch, TDB seconds past J2000.
        tdb_s: f64,
        /// anise's message.
        reason: String,
    },
}

/// A body's path to the root of the kernel's tree.
struct Chain {
    /// Ids with segments, from the body up (excluding the root).
    nodes: Vec<i32>,
    /// The first id without a segment of its own (the SSB for the DE kernels).
    root: i32,
    /// Covered span of each node's segments, TDB seconds past J2000.
    spans: Vec<(f64, f64)>,
}

/// Non-empty segment summaries of `id` (anise also returns the zero-filled unused slots of a
/// summary record, whose target reads as 0).
fn segments(almanac: &Almanac, id: i32) -> Vec<SPKSummaryRecord> {
    almanac
        .spk_summaries(id)
        .map(|all| all.into_iter().filter(|s| !s.is_empty()).collect())
        .unwrap_or_default()
}

/// Follows `id` → centre → … until an id with no segment. Each node's segments must share one
/// centre, be in J2000 and be of a type anise evaluates.
fn chain(almanac: &Almanac, id: i32) -> Result<Chain, SpkProblem> {
    let mut out = Chain {
        nodes: Vec::new(),
        root: id,
        spans: Vec::new(),
    };
    let mut current = id;
    for _ in 0..MAX_CHAIN {
        let segs = segments(almanac, current);
        let Some(first) = segs.first() else {
            out.root = current;
            return Ok(out);
        };
        let centre = first.center_id;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &segs {
            if s.center_id != centre {
                return Err(SpkProblem::MixedCentres {
                    naif_id: current,
                    centre,
                    other: s.center_id,
                });
            }
            if s.frame_id != NAIF_FRAME_J2000 {
                return Err(SpkProblem::NotJ2000 {
                    naif_id: current,
                    centre,
                    frame: s.frame_id,
                });
            }
            match s.data_type() {
                Ok(
                    DafDataType::Type1ModifiedDifferenceArray
                    | DafDataType::Type2ChebyshevTriplet
                    | DafDataType::Type3ChebyshevSextuplet
                    | DafDataType::Type8LagrangeEqualStep
                    | DafDataType::Type9LagrangeUnequalStep
                    | DafDataType::Type12HermiteEqualStep
                    | DafDataType::Type13HermiteUnequalStep,
                ) => {}
                _ => {
                    return Err(SpkProblem::UnsupportedType {
                        naif_id: current,
                        centre,
                        data_type: s.data_type_i,
                    });
                }
            }
            lo = lo.min(s.start_epoch_et_s);
            hi = hi.max(s.end_epoch_et_s);
        }
        out.nodes.push(current);
        out.spans.push((lo, hi));
        if centre == current {
            return Err(SpkProblem::SelfCentred { naif_id: current });
        }
        current = centre;
    }
    Err(SpkProblem::ChainTooLong { naif_id: id })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    /// Bytes of a little-endian DAF/SPK with type 2 segments, one summary record.
    /// Each segment: (target, centre, frame, init s, interval s, records of
    /// `[mid, radius, x coeffs.., y coeffs.., z coeffs..]`).
    type Segment = (i32, i32, i32, f64, f64, Vec<Vec<f64>>);

    fn write_spk(segments: &[Segment]) -> Vec<u8> {
        const RECORD: usize = 1024;
        let mut data: Vec<f64> = Vec::new();
        let mut summaries: Vec<u8> = Vec::new();
        let first_address = 3 * 128 + 1; // data start in record 4 (1-based double words)
        for (target, centre, frame, init, intlen, records) in segments {
            let start = first_address + data.len();
            let rsize = records[0].len();
            for r in records {
                data.extend_from_slice(r);
            }
            data.extend_from_slice(&[*init, *intlen, rsize as f64, records.len() as f64]);
            let end = first_address + data.len() - 1;
            let t_end = init + intlen * records.len() as f64;
            summaries.extend_from_slice(&init.to_le_bytes());
            summaries.extend_from_slice(&t_end.to_le_bytes());
            for i in [*target, *centre, *frame, 2, start as i32, end as i32] {
                summaries.extend_from_slice(&i.to_le_bytes());
            }
        }
        let mut file = vec![0u8; 3 * RECORD];
        file[0..8].copy_from_slice(b"DAF/SPK ");
        file[8..12].copy_from_slice(&2u32.to_le_bytes());
        file[12..16].copy_from_slice(&6u32.to_le_bytes());
        file[16..24].copy_from_slice(b"marsnet ");
        file[76..80].copy_from_slice(&2u32.to_le_bytes()); // forward: summary record 2
        file[80..84].copy_from_slice(&2u32.to_le_bytes()); // backward
        let free = (first_address + data.len()) as u32;
        file[84..88].copy_from_slice(&free.to_le_bytes());
        file[88..96].copy_from_slice(b"LTL-IEEE");
        // Summary record (record 2): next = 0, previous = 0, count; then the summaries.
        let s = RECORD;
        file[s + 16..s + 24].copy_from_slice(&(segments.len() as f64).to_le_bytes());
        file[s + 24..s + 24 + summaries.len()].copy_from_slice(&summaries);
        // Name record (record 3).
        for (i, _) in segments.iter().enumerate() {
            let n = 2 * RECORD + 40 * i;
            file[n..n + 4].copy_from_slice(b"SEG ");
        }
        for x in data {
            file.extend_from_slice(&x.to_le_bytes());
        }
        file.resize(file.len().div_ceil(RECORD) * RECORD, 0);
        file
    }

    /// A temporary file that removes itself.
    struct TempFile(PathBuf);

    impl TempFile {
        fn new(name: &str, bytes: &[u8]) -> Self {
            let path =
                std::env::temp_dir().join(format!("marsnet-spk-{}-{name}", std::process::id()));
            std::fs::write(&path, bytes).unwrap();
            Self(path)
        }
    }

    impl Drop for TempFile {
        fn drop(&mut self) {
            let _ = std::fs::remove_file(&self.0);
        }
    }

    /// One degree-1 Chebyshev record on [t0, t0 + 2 radius]: p(τ) = a + b τ per axis (km).
    fn linear_record(t0: f64, radius: f64, a: [f64; 3], b: [f64; 3]) -> Vec<f64> {
        vec![t0 + radius, radius, a[0], b[0], a[1], b[1], a[2], b[2]]
    }

    const T0: f64 = 1.0e8;
    const INTLEN: f64 = 86_400.0;

    /// Sun, Earth–Moon barycentre and Earth (wrt 3), Mars barycentre only, no Jupiter.
    fn small_kernel(earth_frame: i32) -> Vec<u8> {
        let r = INTLEN / 2.0;
        let two = |a: [f64; 3], b: [f64; 3]| {
            vec![
                linear_record(T0, r, a, b),
                linear_record(T0 + INTLEN, r, a, b),
            ]
        };
        write_spk(&[
            (10, 0, 1, T0, INTLEN, two([1.0, 2.0, 3.0], [0.0; 3])),
            (
                3,
                0,
                1,
                T0,
                INTLEN,
                two([1.5e8, 0.0, 0.0], [0.0, 1296.0, 0.0]),
            ),
            (
                399,
                3,
                earth_frame,
                T0,
                INTLEN,
                two([-4000.0, 0.0, 0.0], [0.0; 3]),
            ),
            (
                4,
                0,
                1,
                T0,
                INTLEN,
                two([0.0, 2.0e8, 0.0], [-1036.8, 0.0, 0.0]),
            ),
        ])
    }

    #[test]
    fn synthetic_kernel_chains_coverage_and_fallbacks() {
        let file = TempFile::new("small.bsp", &small_kernel(1));
        let eph = SpkEphemeris::open(&file.0).unwrap();
        assert_eq!(eph.naif_id(Body::Earth), Some(NAIF_EARTH));
        assert_eq!(eph.naif_id(Body::Mars), Some(NAIF_MARS_BARYCENTER));
        assert_eq!(eph.naif_id(Body::Jupiter), None);
        assert_eq!(eph.span_s(Body::Earth), Some((T0, T0 + 2.0 * INTLEN)));
        assert_eq!(eph.path(), file.0.as_path());

        // Mid-first-interval plus a quarter: τ = 0.5.
        let t = T0 + 0.75 * INTLEN;
        let s = eph.state_icrf(Body::Earth, t).unwrap();
        // EMB + Earth-wrt-EMB − Sun, km → m; velocity b / radius.
        let expected_r = [1.5e8 - 4000.0 - 1.0, 0.5 * 1296.0 - 2.0, -3.0];
        let expected_v = [0.0, 1296.0 / (INTLEN / 2.0), 0.0];
        for i in 0..3 {
            assert!((s[i] - expected_r[i] * 1e3).abs() < 1e-6, "{i}: {}", s[i]);
            assert!(
                (s[3 + i] - expected_v[i] * 1e3).abs() < 1e-12,
                "{i}: {}",
                s[3 + i]
            );
        }
        let m = eph.state_icrf(Body::Mars, t).unwrap();
        assert!(
            (m[0] - (-0.5 * 1036.8 - 1.0) * 1e3).abs() < 1e-6,
            "{}",
            m[0]
        );
        assert!((m[3] - (-1036.8 / (INTLEN / 2.0)) * 1e3).abs() < 1e-12);
        assert_eq!(eph.state_icrf(Body::Sun, t).unwrap(), Vector6::zeros());
        assert_eq!(eph.position_icrf(Body::Earth, t).unwrap()[0], s[0]);

        assert!(matches!(
            eph.state_icrf(Body::Jupiter, t),
            Err(EphemerisError::BodyNotAvailable {
                body: Body::Jupiter
            })
        ));
        assert!(matches!(
            eph.state_icrf(Body::Earth, T0 - 1.0),
            Err(EphemerisError::OutOfRange { body: Body::Earth, min_s, max_s, .. })
                if min_s == T0 && max_s == T0 + 2.0 * INTLEN
        ));
        assert!(matches!(
            eph.state_icrf(Body::Mars, T0 + 2.0 * INTLEN + 1e-3),
            Err(EphemerisError::OutOfRange { .. })
        ));
        assert!(matches!(
            eph.state_icrf(Body::Earth, f64::NAN),
            Err(EphemerisError::NonFiniteEpoch { .. })
        ));
        // Both ends are inside.
        eph.state_icrf(Body::Earth, T0).unwrap();
        eph.state_icrf(Body::Earth, T0 + 2.0 * INTLEN).unwrap();

        // Usable as a trait object shared across threads.
        let shared: std::sync::Arc<dyn Ephemeris> = std::sync::Arc::new(eph);
        let handle = {
            let shared = std::sync::Arc::clone(&shared);
            std::thread::spawn(move || shared.state_icrf(Body::Earth, t).unwrap())
        };
        assert_eq!(handle.join().unwrap(), s);
    }

    #[test]
    fn non_j2000_segment_is_refused_with_the_path() {
        let file = TempFile::new("ecliptic.bsp", &small_kernel(17));
        let err = SpkEphemeris::open(&file.0).unwrap_err().to_string();
        assert!(err.contains(&file.0.display().to_string()), "{err}");
        assert!(err.contains("frame 17"), "{err}");
    }

    #[test]
    fn kernel_without_the_sun_tree_is_refused() {
        let r = INTLEN / 2.0;
        let bytes = write_spk(&[(
            301,
            3,
            1,
            T0,
            INTLEN,
            vec![linear_record(T0, r, [1.0; 3], [0.0; 3])],
        )]);
        let file = TempFile::new("moon.bsp", &bytes);
        let err = SpkEphemeris::open(&file.0).unwrap_err().to_string();
        assert!(err.contains("no Earth"), "{err}");
    }

    #[test]
    fn bad_files_are_errors_naming_the_path() {
        let missing = std::env::temp_dir().join("marsnet-spk-does-not-exist.bsp");
        let err = SpkEphemeris::open(&missing).unwrap_err();
        assert!(matches!(err, EphemerisError::Spk { .. }));
        assert!(
            err.to_string().contains("marsnet-spk-does-not-exist.bsp"),
            "{err}"
        );

        let short = TempFile::new("short.txt", b"not a kernel\n");
        let err = SpkEphemeris::open(&short.0).unwrap_err().to_string();
        assert!(err.contains(&short.0.display().to_string()), "{err}");

        let text = "DE421 is not here, just text.\n".repeat(200);
        let long = TempFile::new("long.txt", text.as_bytes());
        let err = SpkEphemeris::open(&long.0).unwrap_err().to_string();
        assert!(err.contains(&long.0.display().to_string()), "{err}");

        let mut pck = small_kernel(1);
        pck[0..8].copy_from_slice(b"DAF/PCK ");
        let pck = TempFile::new("fake.bpc", &pck);
        let err = SpkEphemeris::open(&pck.0).unwrap_err().to_string();
        assert!(err.contains("not an SPK"), "{err}");
    }

    #[test]
    fn spk_epoch_is_exact_to_the_nanosecond() {
        let mut worst_naive: f64 = 0.0;
        for k in -400..=400 {
            // Irregular epochs over ±31 years, with sub-microsecond fractions.
            let t = f64::from(k) * 2_459_371.123_456_789;
            let got = spk_epoch(t).to_et_seconds();
            assert!(
                (got - t).abs() <= 1e-9 + t.abs() * f64::EPSILON,
                "{t}: {got}"
            );
            worst_naive = worst_naive.max((Epoch::from_et_seconds(t).to_et_seconds() - t).abs());
        }
        println!("Epoch::from_et_seconds round trip, worst: {worst_naive:e} s");
        assert_eq!(spk_epoch(-0.25).to_et_seconds(), -0.25);
        assert_eq!(spk_epoch(0.0).to_et_seconds(), 0.0);
    }

    #[test]
    fn hifitime_et_and_tdb_differ() {
        // Why the argument is not built with Epoch::from_tdb_seconds.
        let mut worst: f64 = 0.0;
        for k in 0..=2200 {
            let t = f64::from(k) * 5.0 * 86_400.0;
            worst = worst.max((Epoch::from_tdb_seconds(t).to_et_seconds() - t).abs());
        }
        println!("hifitime TDB → ET over 2000–2030, worst |ET − TDB|: {worst:e} s");
        assert!(worst > 1e-6, "{worst}");
    }
}
