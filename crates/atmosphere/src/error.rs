//! Error type of the crate.
//!
//! Every variant renders as one readable sentence that names where the problem is: the table's
//! origin (file path, `embedded:<name>` or `in-memory table`), the line or row, and the offending
//! value or token. Failures of the table text itself (I/O, header, field count, numbers) are
//! [`AtmosphereError::Table`], whose [`source`](std::error::Error::source) is the located
//! [`TableError`] of the shared reader ([`marsnet_scenario::table`]).

use marsnet_scenario::table::TableError;

/// Everything that can go wrong while building or querying an atmosphere model.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AtmosphereError {
    /// The table has fewer than the two rows log-linear interpolation needs.
    #[error("{origin}: a density table needs at least 2 data rows, found {rows}")]
    TooFewRows {
        /// Where the table came from.
        origin: String,
        /// Number of data rows found.
        rows: usize,
    },

    /// The altitude column and another column have different lengths.
    #[error(
        "{origin}: column lengths differ: {altitudes} altitudes but {other_len} values in `{other}`"
    )]
    LengthMismatch {
        /// Where the table came from.
        origin: String,
        /// Number of altitudes.
        altitudes: usize,
        /// Name of the other column.
        other: &'static str,
        /// Length of the other column.
        other_len: usize,
    },

    /// Altitudes are not strictly increasing (unsorted or duplicate).
    #[error(
        "{origin}, {location}: altitude {altitude_m} m is not greater than the previous row's \
         altitude {previous_m} m (altitudes must be strictly increasing, without duplicates)"
    )]
    NotIncreasing {
        /// Where the table came from.
        origin: String,
        /// `line N` (files) or `row index N` (in-memory tables).
        location: String,
        /// Altitude of the previous row, m.
        previous_m: f64,
        /// Altitude of this row, m.
        altitude_m: f64,
    },

    /// A density is zero or negative.
    #[error(
        "{origin}, {location}: density {density_kg_m3} kg/m^3 at altitude {altitude_m} m must be \
         > 0 (log-linear interpolation works on ln rho)"
    )]
    NonPositiveDensity {
        /// Where the table came from.
        origin: String,
        /// `line N` (files) or `row index N` (in-memory tables).
        location: String,
        /// Altitude of the row, m.
        altitude_m: f64,
        /// The offending density, kg/m^3.
        density_kg_m3: f64,
    },

    /// A temperature is zero or negative.
    #[error("{origin}, {location}: temperature {temperature_k} K must be > 0")]
    NonPositiveTemperature {
        /// Where the table came from.
        origin: String,
        /// `line N` (files) or `row index N` (in-memory tables).
        location: String,
        /// The offending temperature, K.
        temperature_k: f64,
    },

    /// A table value is NaN or infinite.
    #[error("{origin}, {location}: `{column}` is {value}; table values must be finite")]
    NonFinite {
        /// Where the table came from.
        origin: String,
        /// `line N` (files) or `row index N` (in-memory tables).
        location: String,
        /// Column name (`altitude_m`, `density_kg_m3` or `temperature_k`).
        column: &'static str,
        /// The offending value.
        value: f64,
    },

    /// A query altitude is NaN or infinite.
    #[error("altitude query {altitude_m} m is not a finite number")]
    NonFiniteAltitude {
        /// The offending altitude.
        altitude_m: f64,
    },

    /// A query altitude lies outside the table under an `error` range policy.
    #[error(
        "altitude {altitude_m} m is {side} the range [{bottom_m}, {top_m}] m of density table \
         {origin} (the `{side}` range policy is `error`)"
    )]
    OutOfRange {
        /// Where the table came from.
        origin: String,
        /// The query altitude, m.
        altitude_m: f64,
        /// `"above"` or `"below"`.
        side: &'static str,
        /// Lowest table altitude, m.
        bottom_m: f64,
        /// Highest table altitude, m.
        top_m: f64,
    },

    /// Log-linear extrapolation below the table produced a non-finite density.
    #[error(
        "altitude {altitude_m} m: extrapolating density table {origin} below its bottom \
         {bottom_m} m gives a non-finite density"
    )]
    ExtrapolationOverflow {
        /// Where the table came from.
        origin: String,
        /// The query altitude, m.
        altitude_m: f64,
        /// Lowest table altitude, m.
        bottom_m: f64,
    },

    /// A table file could not be read, or its text does not have the format's layout (header,
    /// columns, field counts, numbers). The cause is the located reader error, which names the
    /// file, the line, the column and what is allowed.
    /// (Boxed: the density look-up in the integrator's hot loop returns this error type, and a
    /// larger error makes every `Result<f64, AtmosphereError>` larger.)
    #[error("cannot load atmosphere table `{}`", .0.origin())]
    Table(#[source] Box<TableError>),

    /// No embedded table has this name.
    #[error("unknown embedded atmosphere table `{name}`; available: {allowed}")]
    UnknownEmbedded {
        /// The requested name.
        name: String,
        /// The available names, comma-separated.
        allowed: String,
    },

    /// A density scale factor is not finite and positive.
    #[error(
        "scaling density table {origin}: factor {factor} at altitude {altitude_m} m must be \
         finite and > 0"
    )]
    InvalidScaleFactor {
        /// Where the table came from.
        origin: String,
        /// Altitude of the node, m.
        altitude_m: f64,
        /// The offending factor.
        factor: f64,
    },

    /// A perturbation profile's altitude grid differs in length from the first profile's.
    #[error(
        "{origin}, {location}: profile {profile} has {rows} altitudes but profile 0 has \
         {expected}; every profile must use the same altitude grid"
    )]
    ProfileLength {
        /// Where the ensemble came from.
        origin: String,
        /// `line N` (files), `ensemble N` (concatenation) or `profile index N` (in memory).
        location: String,
        /// 0-based profile index.
        profile: usize,
        /// Number of altitudes of this profile.
        rows: usize,
        /// Number of altitudes of profile 0.
        expected: usize,
    },

    /// A perturbation profile's altitude differs from the first profile's at the same row.
    #[error(
        "{origin}, {location}: profile {profile} has altitude {altitude_m} m at row {row} where \
         profile 0 has {expected_m} m; every profile must use the same altitude grid"
    )]
    ProfileGrid {
        /// Where the ensemble came from.
        origin: String,
        /// `line N` (files), `ensemble N` (concatenation) or `profile index N` (in memory).
        location: String,
        /// 0-based profile index.
        profile: usize,
        /// 0-based row within the profile.
        row: usize,
        /// This profile's altitude, m.
        altitude_m: f64,
        /// Profile 0's altitude at that row, m.
        expected_m: f64,
    },

    /// An ensemble or model has fewer profiles than the operation needs.
    #[error("{origin}: {operation} needs at least {needed} profiles, found {found}")]
    TooFewProfiles {
        /// Where the ensemble came from.
        origin: String,
        /// What was attempted.
        operation: &'static str,
        /// Minimum number of profiles.
        needed: usize,
        /// Number of profiles found.
        found: usize,
    },

    /// A profile index is out of range.
    #[error(
        "{origin}: profile index {profile} is out of range; the ensemble has {profiles} profiles"
    )]
    ProfileIndex {
        /// Where the ensemble came from.
        origin: String,
        /// The requested 0-based index.
        profile: usize,
        /// Number of profiles.
        profiles: usize,
    },

    /// A Karhunen–Loève variance fraction is outside `(0, 1]`.
    #[error("Karhunen-Loeve variance fraction {value} must be finite and in (0, 1]")]
    InvalidVarianceFraction {
        /// The offending value.
        value: f64,
    },

    /// A slice passed to a Karhunen–Loève model has the wrong length.
    #[error("{origin}: `{argument}` has length {found}, expected {expected}")]
    KlLength {
        /// Where the model came from.
        origin: String,
        /// Argument name (`xi`, `out` or `log_ratio`).
        argument: &'static str,
        /// Required length.
        expected: usize,
        /// Length passed.
        found: usize,
    },

    /// A Karhunen–Loève model value is invalid (non-finite, or a negative std or eigenvalue).
    #[error(
        "{origin}: Karhunen-Loeve {what} {index} is {value}; it must be finite (and >= 0 for a \
         std or eigenvalue)"
    )]
    KlValue {
        /// Where the model came from.
        origin: String,
        /// Which kind of value.
        what: &'static str,
        /// 0-based index (altitude, mode, or flat mode-major component).
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// A Karhunen–Loève CSV metadata comment is missing or invalid.
    #[error("{origin}: Karhunen-Loeve metadata `# kl.{key} = ...`: {problem}")]
    KlMetadata {
        /// Where the model came from.
        origin: String,
        /// The metadata key.
        key: &'static str,
        /// What is wrong (names the line when there is one).
        problem: String,
    },

    /// An exponential-atmosphere parameter is invalid.
    #[error("invalid exponential atmosphere: {parameter} = {value}; it must be {requirement}")]
    InvalidExponential {
        /// Parameter name.
        parameter: &'static str,
        /// The offending value.
        value: f64,
        /// What the parameter must satisfy.
        requirement: &'static str,
    },
}

impl From<TableError> for AtmosphereError {
    fn from(e: TableError) -> Self {
        Self::Table(Box::new(e))
    }
}
