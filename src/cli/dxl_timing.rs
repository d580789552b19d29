//! `hexapod dxl timing [--baud B] [--return-delay US] [--control-rate HZ]`: the bytes and
//! modelled bus time of one control tick of the 18-servo PhantomX
//! ([`hexapod_dxl::timing::TickTiming`]), the fastest control rate it allows and the share of
//! a control period it fills. Without `--return-delay`, both Return Delay Times that matter:
//! 0 (as `hexapod calibrate` sets it) and the factory 500 µs. One JSON line.

use super::CliError;
use clap::Args;
use hexapod_dxl::timing::{FACTORY_RETURN_DELAY, TickTiming};
use serde_json::json;
use std::io::Write;

/// `dxl timing` arguments.
#[derive(Debug, Args)]
pub struct TimingArgs {
    /// Line rate (bps).
    #[arg(long, default_value_t = 1_000_000)]
    pub baud: u32,
    /// Every servo's Return Delay Time (µs, even, 0 to 508); default both 0 and the factory
    /// 500.
    #[arg(long, value_name = "US")]
    pub return_delay: Option<u32>,
    /// The control rate to compare with (Hz); the scenarios' and the closed loop's 50 Hz.
    #[arg(long, default_value_t = 50.0)]
    pub control_rate: f64,
}

/// The Return Delay Time register value of `us` microseconds (2 µs per unit).
fn return_delay_raw(us: u32) -> Result<u8, CliError> {
    u8::try_from(us / 2)
        .ok()
        .filter(|&raw| us.is_multiple_of(2) && raw <= 254)
        .ok_or_else(|| {
            CliError::invalid(format!(
                "--return-delay {us} is invalid: expected an even number of µs from 0 to 508"
            ))
        })
}

/// Runs `hexapod dxl timing`, printing to `out`.
///
/// # Errors
/// A zero baud, a Return Delay Time the register cannot hold, a non-positive rate.
pub fn run(a: &TimingArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if a.baud == 0 {
        return Err(CliError::invalid(
            "--baud 0 is invalid: expected a rate > 0 bps",
        ));
    }
    if !(a.control_rate.is_finite() && a.control_rate > 0.0) {
        return Err(CliError::invalid(format!(
            "--control-rate {} is invalid: expected a finite rate > 0 Hz",
            a.control_rate
        )));
    }
    let delays = match a.return_delay {
        Some(us) => vec![return_delay_raw(us)?],
        None => vec![0, FACTORY_RETURN_DELAY],
    };
    let ticks: Vec<_> = delays
        .into_iter()
        .map(|raw| {
            let t = TickTiming::phantomx(a.baud, raw);
            let load = t.load_at(a.control_rate);
            json!({ "tick": t, "bus_load": load, "fits": load < 1.0 })
        })
        .collect();
    writeln!(
        out,
        "{}",
        json!({ "control_rate": a.control_rate, "timings": ticks })
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_table_has_both_return_delays_and_bad_delays_are_named() {
        let mut out = Vec::new();
        let args = TimingArgs {
            baud: 1_000_000,
            return_delay: None,
            control_rate: 50.0,
        };
        run(&args, &mut out).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
        let t = &v["timings"];
        assert_eq!(t[0]["tick"]["bytes"], 458);
        assert_eq!(t[1]["tick"]["return_delay"], 500e-6);
        let load = t[1]["bus_load"].as_f64().unwrap();
        assert!((load - 13.976e-3 * 50.0).abs() < 1e-9, "{load}");
        assert_eq!(t[1]["fits"], true);
        for bad in [1, 510] {
            let e = return_delay_raw(bad).unwrap_err();
            assert!(
                e.to_string().contains(&format!("--return-delay {bad}")),
                "{e}"
            );
        }
        assert_eq!(return_delay_raw(500).unwrap(), 250);
    }
}
