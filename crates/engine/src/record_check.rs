//! Range checks for [`crate::Study::check_record`]: one message shape for every analysis,
//! `field = value: must be finite and in [lo, hi]`.

/// `value` of `field` must be finite and within `[lo, hi]`.
///
/// # Errors
/// The message naming the field, the value and the range.
pub fn within(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), String> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(())
    } else {
        let shown = if value.abs() >= 1e6 {
            format!("{value:e}")
        } else {
            format!("{value}")
        };
        Err(format!(
            "{field} = {shown}: must be finite and in [{lo}, {hi}]"
        ))
    }
}

/// `value` of `field` must be finite (a linearised deviation, which has no physical bound).
///
/// # Errors
/// The message naming the field and the value.
pub fn finite(field: &str, value: f64) -> Result<(), String> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(format!("{field} = {value}: must be finite"))
    }
}

/// Every value of `values` (named `field[i]`) must pass [`within`].
///
/// # Errors
/// The first value outside the range.
pub fn all_within<'a>(
    field: &str,
    values: impl IntoIterator<Item = &'a f64>,
    lo: f64,
    hi: f64,
) -> Result<(), String> {
    values
        .into_iter()
        .enumerate()
        .try_for_each(|(i, &v)| within(&format!("{field}[{i}]"), v, lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_the_field_value_and_range() {
        assert_eq!(within("x_km", 1.0, 0.0, 2.0), Ok(()));
        assert_eq!(
            within("x_km", -3.0, 0.0, 2.0),
            Err("x_km = -3: must be finite and in [0, 2]".into())
        );
        assert!(within("x_km", f64::NAN, 0.0, 2.0).is_err());
        assert_eq!(finite("d", 1e30), Ok(()));
        assert_eq!(finite("d", f64::NAN), Err("d = NaN: must be finite".into()));
        assert_eq!(
            all_within("f", &[1.0, 1e30], 0.0, 10.0),
            Err("f[1] = 1e30: must be finite and in [0, 10]".into())
        );
    }
}
