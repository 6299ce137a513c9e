//! The link equation, term by term.
//!
//! # Model
//!
//! Received carrier power (all terms in dB; powers in dBm, gains in dBic):
//!
//! ```text
//! P_rx = P_tx + G_tx − L_tx + G_rx − L_rx − L_fs − L_pol − L_other − L_plasma
//! EIRP = P_tx + G_tx − L_tx
//! L_fs = 20 log10(4π d f / c)            (free-space loss, c = 299 792 458 m/s)
//! margin = P_rx − threshold
//! ```
//!
//! with `P_tx` the transmitter output power, `G_tx`, `G_rx` the antenna gains toward each other
//! (from [`GainPattern`](crate::pattern::GainPattern)s), `L_tx`, `L_rx` the circuit (cable,
//! diplexer, switch) losses between radio and antenna, `d` the range, `f` the carrier frequency,
//! `L_pol` the polarization mismatch loss, `L_other` a lumped allowance (pointing, multipath,
//! implementation) and `L_plasma` the entry-plasma attenuation, applied only inside a
//! [`PlasmaWindow`] of time since entry. `threshold` is the received power at which the
//! receiver just holds the link (carrier lock or the required `E_b/N_0` at the data rate).
//!
//! This is the standard telecom link budget as used for the InSight EDL relay analysis of
//! Wallace et al., "Orbiters, CubeSats, and Radio Telescopes, Oh My; EDL Communications for the
//! 2018 InSight Mars Lander" (UHF 401.6 MHz from the lander to MRO, MarCO-A/B and the 100 m
//! Green Bank Telescope); the free-space loss is Friis' transmission equation in dB. The
//! InSight entry-plasma brownout/blackout at UHF spanned about E+48 s to E+100 s on the
//! proximity links (Morabito et al., "InSight Communications Degradation During Peak Heating
//! Phase of Atmospheric Entry").
//!
//! [`LinkParams::evaluate`] returns every term as a [`LinkTerms`], so one number can be audited.
//! SI units inside (m, Hz, s); dB quantities carry `_db`, `_dbm` or `_dbic` in their names.

use marsnet_scenario::{Checks, Invalid, Rule, check_field};
use serde::{Deserialize, Serialize};

/// Speed of light in vacuum, m/s (exact, SI).
pub const SPEED_OF_LIGHT_M_S: f64 = 299_792_458.0;

/// InSight's UHF EDL carrier frequency, Hz (401.6 MHz, the Mars proximity-link return channel).
pub const INSIGHT_UHF_HZ: f64 = 401.6e6;

/// Free-space loss `L_fs = 20 log10(4π d f / c)`, dB, for range `range_m` (m) and carrier
/// frequency `frequency_hz` (Hz).
///
/// Far-field formula: meaningful for `d ≫ λ`. Never panics; a zero range gives `−∞`, negative
/// or NaN inputs give NaN.
pub fn free_space_loss_db(range_m: f64, frequency_hz: f64) -> f64 {
    20.0 * (4.0 * std::f64::consts::PI * range_m * frequency_hz / SPEED_OF_LIGHT_M_S).log10()
}

/// A time interval (seconds since entry interface) during which entry plasma attenuates the
/// signal by `attenuation_db`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlasmaWindow {
    /// Window start, s since entry (inclusive).
    pub start_s: f64,
    /// Window end, s since entry (inclusive).
    pub end_s: f64,
    /// Attenuation inside the window, dB (≥ 0; 0 disables the window).
    pub attenuation_db: f64,
}

impl Default for PlasmaWindow {
    /// InSight's observed UHF degradation interval, E+48 s to E+100 s (Morabito et al.), with a
    /// **stand-in** attenuation of 30 dB: the real attenuation varied (brownout fades and full
    /// blackout) and is a scenario input; 30 dB removes the link for every relay geometry of the
    /// InSight EDL at the default parameters.
    fn default() -> Self {
        Self {
            start_s: 48.0,
            end_s: 100.0,
            attenuation_db: 30.0,
        }
    }
}

impl PlasmaWindow {
    /// Attenuation at `t_since_entry_s`, dB: `attenuation_db` for `start_s ≤ t ≤ end_s`, else 0
    /// (also 0 for NaN `t`).
    pub fn attenuation_at_db(&self, t_since_entry_s: f64) -> f64 {
        if (self.start_s..=self.end_s).contains(&t_since_entry_s) {
            self.attenuation_db
        } else {
            0.0
        }
    }
}

/// Link parameters other than geometry and antenna gains (the scenario's `link` table).
///
/// The defaults are **stand-ins** for the InSight UHF EDL link: the exact values used by
/// Wallace et al. are not public. Each field documents its default and rationale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinkParams {
    /// Carrier frequency, Hz. Default 401.6e6 (InSight's UHF EDL channel).
    pub frequency_hz: f64,
    /// Transmitter RF output power, dBm. Default 40 dBm (10 W): stand-in for the
    /// Phoenix-heritage UHF transceiver's output.
    pub tx_power_dbm: f64,
    /// Transmit circuit loss (cables, diplexer, switch), dB ≥ 0. Default 1.5 dB (stand-in).
    pub tx_circuit_loss_db: f64,
    /// Receive circuit loss, dB ≥ 0. Default 1.0 dB (stand-in).
    pub rx_circuit_loss_db: f64,
    /// Polarization mismatch loss, dB ≥ 0. Default 0.5 dB (stand-in: two nominally
    /// right-circular antennas with a few dB of axial ratio each).
    pub polarization_loss_db: f64,
    /// Other losses (pointing, multipath, implementation), dB ≥ 0. Default 1.0 dB (stand-in).
    pub other_loss_db: f64,
    /// Receiver threshold, dBm. Default −125 dBm (stand-in): `k·T` at `T = 500 K`
    /// (−171.6 dBm/Hz), plus 10 log10(8000 b/s) = 39.0 dB for InSight's 8 kb/s EDL rate, plus a
    /// required `E_b/N_0` of 5 dB and 2 dB of implementation loss: −125.6 dBm, rounded.
    pub threshold_dbm: f64,
    /// Entry-plasma attenuation window; `None` for no plasma term. Default
    /// [`PlasmaWindow::default`] (E+48 s to E+100 s, 30 dB stand-in). A scenario file cannot
    /// write `None` (TOML has no null): set `plasma.attenuation_db = 0` instead.
    pub plasma: Option<PlasmaWindow>,
}

impl Default for LinkParams {
    fn default() -> Self {
        Self {
            frequency_hz: INSIGHT_UHF_HZ,
            tx_power_dbm: 40.0,
            tx_circuit_loss_db: 1.5,
            rx_circuit_loss_db: 1.0,
            polarization_loss_db: 0.5,
            other_loss_db: 1.0,
            threshold_dbm: -125.0,
            plasma: Some(PlasmaWindow::default()),
        }
    }
}

/// Every term of one link-budget evaluation (see the [module docs](self)), so a user can audit
/// a number: `rx_dbm = eirp_dbm + g_rx_dbic − l_rx_db − free_space_loss_db −
/// polarization_loss_db − other_loss_db − plasma_loss_db` and `margin_db = rx_dbm −
/// threshold_dbm`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkTerms {
    /// Range, m.
    pub range_m: f64,
    /// Carrier frequency, Hz.
    pub frequency_hz: f64,
    /// Transmitter output power `P_tx`, dBm.
    pub tx_power_dbm: f64,
    /// Transmit antenna gain toward the receiver `G_tx`, dBic.
    pub g_tx_dbic: f64,
    /// Transmit circuit loss `L_tx`, dB.
    pub l_tx_db: f64,
    /// `EIRP = P_tx + G_tx − L_tx`, dBm.
    pub eirp_dbm: f64,
    /// Receive antenna gain toward the transmitter `G_rx`, dBic.
    pub g_rx_dbic: f64,
    /// Receive circuit loss `L_rx`, dB.
    pub l_rx_db: f64,
    /// Free-space loss `L_fs`, dB.
    pub free_space_loss_db: f64,
    /// Polarization loss `L_pol`, dB.
    pub polarization_loss_db: f64,
    /// Other losses `L_other`, dB.
    pub other_loss_db: f64,
    /// Plasma attenuation `L_plasma` at this time, dB (0 outside the window).
    pub plasma_loss_db: f64,
    /// Received power `P_rx`, dBm.
    pub rx_dbm: f64,
    /// Receiver threshold, dBm.
    pub threshold_dbm: f64,
    /// Margin `P_rx − threshold`, dB.
    pub margin_db: f64,
}

impl LinkParams {
    /// Evaluates the link at range `range_m` (m) with antenna gains `g_tx_dbic`, `g_rx_dbic`
    /// toward each other and time `t_since_entry_s` (s since entry interface, selects the
    /// plasma term). Never panics; non-finite inputs propagate to the affected terms.
    pub fn evaluate(
        &self,
        range_m: f64,
        g_tx_dbic: f64,
        g_rx_dbic: f64,
        t_since_entry_s: f64,
    ) -> LinkTerms {
        let eirp_dbm = self.tx_power_dbm + g_tx_dbic - self.tx_circuit_loss_db;
        let free_space = free_space_loss_db(range_m, self.frequency_hz);
        let plasma = self
            .plasma
            .map_or(0.0, |w| w.attenuation_at_db(t_since_entry_s));
        let rx_dbm = eirp_dbm + g_rx_dbic
            - self.rx_circuit_loss_db
            - free_space
            - self.polarization_loss_db
            - self.other_loss_db
            - plasma;
        LinkTerms {
            range_m,
            frequency_hz: self.frequency_hz,
            tx_power_dbm: self.tx_power_dbm,
            g_tx_dbic,
            l_tx_db: self.tx_circuit_loss_db,
            eirp_dbm,
            g_rx_dbic,
            l_rx_db: self.rx_circuit_loss_db,
            free_space_loss_db: free_space,
            polarization_loss_db: self.polarization_loss_db,
            other_loss_db: self.other_loss_db,
            plasma_loss_db: plasma,
            rx_dbm,
            threshold_dbm: self.threshold_dbm,
            margin_db: rx_dbm - self.threshold_dbm,
        }
    }

    /// Pushes every value-range problem onto `out`, with keys `"{prefix}.frequency_hz"`,
    /// `"{prefix}.plasma.end_s"`, … (no leading dot when `prefix` is empty): frequency finite
    /// and > 0; powers and threshold finite; losses finite and ≥ 0; plasma times finite with
    /// `end_s ≥ start_s`, attenuation finite and ≥ 0.
    pub fn validate(&self, prefix: &str, out: &mut Vec<Invalid>) {
        let mut c = Checks::at(out, prefix);
        let finite = Rule::FINITE;
        check_field!(c, self.frequency_hz, Rule::positive("finite and > 0"));
        check_field!(c, self.tx_power_dbm, finite);
        check_field!(c, self.threshold_dbm, finite);
        let loss = Rule::non_negative("finite and >= 0 (a loss)");
        check_field!(c, self.tx_circuit_loss_db, loss);
        check_field!(c, self.rx_circuit_loss_db, loss);
        check_field!(c, self.polarization_loss_db, loss);
        check_field!(c, self.other_loss_db, loss);
        if let Some(w) = &self.plasma {
            let mut c = c.section("plasma");
            check_field!(c, w.start_s, finite);
            let after_start = Rule::at_least(w.start_s, "finite and >= plasma.start_s");
            check_field!(c, w.end_s, after_start);
            check_field!(c, w.attenuation_db, Rule::non_negative("finite and >= 0"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(what: &str, expected: f64, got: f64, tol: f64) {
        println!("{what}: expected {expected:.6}, got {got:.6}");
        assert!(
            (got - expected).abs() <= tol,
            "{what}: expected {expected}, got {got} (tolerance {tol})"
        );
    }

    #[test]
    fn free_space_loss_matches_the_formula_with_literal_constants() {
        // Independent of the implementation: the formula written out, c as a literal.
        let fsl =
            |d: f64, f: f64| 20.0 * (4.0 * std::f64::consts::PI * d * f / 299_792_458.0).log10();
        // 401.6 MHz at 1000 km. By hand: lambda = c/f = 0.746495 m;
        // 4 pi d / lambda = 4 * 3.14159 * 1e6 / 0.746495 = 1.68339e7;
        // 20 log10(1.68339e7) = 20 * 7.22619 = 144.524 dB.
        let got = free_space_loss_db(1.0e6, 401.6e6);
        assert_close("L_fs(1000 km, 401.6 MHz)", fsl(1.0e6, 401.6e6), got, 1e-9);
        assert_close("L_fs(1000 km, 401.6 MHz) by hand", 144.524, got, 0.001);
        // 401.6 MHz at 1 AU = 149 597 870 700 m.
        let au = 149_597_870_700.0;
        assert_close(
            "L_fs(1 AU, 401.6 MHz)",
            fsl(au, 401.6e6),
            free_space_loss_db(au, 401.6e6),
            1e-9,
        );
        // 8.4 GHz (X band) at 2.5e11 m.
        assert_close(
            "L_fs(2.5e11 m, 8.4 GHz)",
            fsl(2.5e11, 8.4e9),
            free_space_loss_db(2.5e11, 8.4e9),
            1e-9,
        );
        // Cross-check of the AU case in the textbook form 32.45 + 20 log10(d_km) + 20 log10(f_MHz)
        // (32.45 = 20 log10(4 pi 1e9 / c) rounded): 32.45 + 163.499 + 52.076 = 248.02 dB.
        assert_close(
            "L_fs(1 AU, 401.6 MHz) textbook form",
            32.45 + 20.0 * (au / 1000.0_f64).log10() + 20.0 * 401.6_f64.log10(),
            free_space_loss_db(au, 401.6e6),
            0.01,
        );
    }

    #[test]
    fn doubling_the_range_costs_6_0206_db() {
        for d in [1.0e3, 2.0e6, 3.0e8, 2.5e11] {
            let delta = free_space_loss_db(2.0 * d, 401.6e6) - free_space_loss_db(d, 401.6e6);
            // 20 log10(2) = 6.020600 dB.
            assert_close(&format!("2x range from {d} m"), 6.020_6, delta, 1e-4);
            let p = LinkParams::default();
            let a = p.evaluate(d, 3.0, 5.0, 0.0);
            let b = p.evaluate(2.0 * d, 3.0, 5.0, 0.0);
            assert_close("margin change", -6.020_6, b.margin_db - a.margin_db, 1e-4);
        }
    }

    #[test]
    fn received_power_is_the_sum_of_the_reported_terms() {
        let p = LinkParams::default();
        let t = p.evaluate(2.0e6, 2.5, 4.0, 60.0);
        println!("{t:#?}");
        let sum = t.tx_power_dbm + t.g_tx_dbic - t.l_tx_db + t.g_rx_dbic
            - t.l_rx_db
            - t.free_space_loss_db
            - t.polarization_loss_db
            - t.other_loss_db
            - t.plasma_loss_db;
        assert_close("rx = sum of terms", sum, t.rx_dbm, 1e-12);
        assert_close("eirp", 40.0 + 2.5 - 1.5, t.eirp_dbm, 1e-12);
        assert_close(
            "margin = rx - threshold",
            t.rx_dbm + 125.0,
            t.margin_db,
            1e-12,
        );
        assert_close("plasma in window", 30.0, t.plasma_loss_db, 0.0);
        // By hand, 2000 km: L_fs = 144.524 + 6.021 = 150.545 dB; rx = 41 + 4 - 1 - 150.545 -
        // 0.5 - 1 - 30 = -138.045 dBm.
        assert_close("rx by hand", -138.045, t.rx_dbm, 0.001);
    }

    #[test]
    fn plasma_applies_exactly_on_the_closed_window() {
        let p = LinkParams::default();
        let w = PlasmaWindow::default();
        for (t, want) in [
            (47.999, 0.0),
            (48.0, 30.0),
            (75.0, 30.0),
            (100.0, 30.0),
            (100.001, 0.0),
            (-5.0, 0.0),
            (f64::NAN, 0.0),
        ] {
            let got = p.evaluate(1.0e6, 0.0, 0.0, t).plasma_loss_db;
            println!("plasma at t = {t} s: expected {want}, got {got}");
            assert_eq!(got, want, "t = {t}");
            assert_eq!(w.attenuation_at_db(t), want);
        }
        let none = LinkParams {
            plasma: None,
            ..LinkParams::default()
        };
        assert_eq!(none.evaluate(1.0e6, 0.0, 0.0, 60.0).plasma_loss_db, 0.0);
    }

    #[test]
    fn validate_names_each_bad_key_and_accepts_the_defaults() {
        let mut out = Vec::new();
        LinkParams::default().validate("link", &mut out);
        assert!(out.is_empty(), "{out:?}");
        let bad = LinkParams {
            frequency_hz: 0.0,
            tx_power_dbm: f64::NAN,
            rx_circuit_loss_db: -1.0,
            plasma: Some(PlasmaWindow {
                start_s: 100.0,
                end_s: 48.0,
                attenuation_db: -3.0,
            }),
            ..LinkParams::default()
        };
        bad.validate("link", &mut out);
        for i in &out {
            println!("{}: {}", i.key, i.message);
        }
        let keys: Vec<&str> = out.iter().map(|i| i.key.as_str()).collect();
        assert_eq!(
            keys,
            [
                "link.frequency_hz",
                "link.tx_power_dbm",
                "link.rx_circuit_loss_db",
                "link.plasma.end_s",
                "link.plasma.attenuation_db",
            ]
        );
        assert!(out[0].message.contains("> 0") && out[0].message.contains("got 0"));
        let mut out = Vec::new();
        bad.validate("", &mut out);
        assert_eq!(out[0].key, "frequency_hz");
    }

    #[test]
    fn link_params_deserialize_with_defaults_and_reject_unknown_fields() {
        let p: LinkParams = toml::from_str("tx_power_dbm = 37.0\n[plasma]\nattenuation_db = 0.0\n")
            .expect("valid link table");
        let want = LinkParams {
            tx_power_dbm: 37.0,
            plasma: Some(PlasmaWindow {
                attenuation_db: 0.0,
                ..PlasmaWindow::default()
            }),
            ..LinkParams::default()
        };
        assert_eq!(p, want);
        assert_eq!(p.evaluate(1.0e6, 0.0, 0.0, 60.0).plasma_loss_db, 0.0);
        let err = toml::from_str::<LinkParams>("tx_power_dbw = 10.0\n")
            .expect_err("unknown field rejected")
            .to_string();
        println!("unknown field: {err}");
        assert!(err.contains("unknown field `tx_power_dbw`"), "{err}");
        let err = toml::from_str::<LinkParams>("[plasma]\nstart = 1.0\n")
            .expect_err("unknown plasma field rejected")
            .to_string();
        println!("unknown plasma field: {err}");
        assert!(err.contains("unknown field `start`"), "{err}");
    }
}
