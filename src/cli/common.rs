//! Helpers shared by the subcommands.

use super::{CliError, output};
use crate::scenario::ScenarioError;
use hexapod_core::command::{CommandLimits, CommandState};
use hexapod_core::{Command, HexapodModel};
use serde::Deserialize;
use serde_json::Value;
use std::io::{BufRead, Read, Write};
use std::path::Path;

/// The robot model: from `urdf` if given, else the built-in PhantomX Mark II.
///
/// # Errors
/// An unreadable or invalid URDF, naming the file and the offending element.
pub fn load_model(urdf: Option<&Path>) -> Result<HexapodModel, CliError> {
    match urdf {
        Some(path) => Ok(HexapodModel::from_urdf_file(path)?),
        None => Ok(HexapodModel::phantomx()),
    }
}

/// Parses "a,b,c" into three finite numbers; `what` names the flag in errors.
///
/// # Errors
/// Not three comma-separated finite numbers.
pub fn parse_vec3(what: &str, s: &str) -> Result<[f64; 3], CliError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(CliError::invalid(format!(
            "{what} `{s}`: expected three comma-separated numbers, got {}",
            parts.len()
        )));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| {
                CliError::invalid(format!("{what} `{s}`: `{p}` is not a finite number"))
            })?;
    }
    Ok(out)
}

/// Longest batch input line (bytes, newline excluded); a longer line is answered with an
/// error and skipped without being held in memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Batch mode: runs `f` on every JSON line of stdin (blank lines skipped) and prints one JSON
/// line per input line, the result or the error object.
///
/// # Errors
/// As [`json_lines_from`].
pub fn json_lines<L: for<'de> Deserialize<'de>>(
    f: impl FnMut(L) -> Result<Value, CliError>,
) -> Result<(), CliError> {
    json_lines_from(std::io::stdin().lock(), std::io::stdout().lock(), f)
}

/// Batch mode over any input and output: one output line per non-blank input line, the
/// result of `f` or an error object `{"error": {"kind", "message", "line", ...}}` naming the
/// 1-based input line. A line that is not UTF-8, not valid JSON for `L`, or longer than
/// [`MAX_LINE_BYTES`] gets its error line and the batch goes on. A final `\r` is dropped.
///
/// # Errors
/// A `batch` error counting the failed lines, after all lines were answered; I/O errors of
/// `input` or `output`.
pub fn json_lines_from<L: for<'de> Deserialize<'de>>(
    mut input: impl BufRead,
    mut out: impl Write,
    mut f: impl FnMut(L) -> Result<Value, CliError>,
) -> Result<(), CliError> {
    let mut failed = 0usize;
    let mut buf = Vec::new();
    for n in 1.. {
        buf.clear();
        let Some(complete) = read_line(&mut input, &mut buf)? else {
            break;
        };
        let answer = if !complete {
            Err(CliError::invalid(format!(
                "line {n}: longer than the limit of {MAX_LINE_BYTES} bytes"
            )))
        } else {
            match std::str::from_utf8(&buf) {
                Err(e) => Err(CliError::invalid(format!(
                    "line {n}: not valid UTF-8 (byte {})",
                    e.valid_up_to() + 1
                ))),
                Ok(line) if line.trim().is_empty() => continue,
                Ok(line) => serde_json::from_str::<L>(line)
                    .map_err(|e| CliError::invalid(format!("line {n}: {e}")))
                    .and_then(&mut f),
            }
        };
        match answer {
            Ok(v) => writeln!(out, "{v}").map_err(output::stdout_error)?,
            Err(e) => {
                failed += 1;
                let mut j = e.to_json();
                j["error"]["line"] = n.into();
                writeln!(out, "{j}").map_err(output::stdout_error)?;
            }
        }
    }
    out.flush().map_err(output::stdout_error)?;
    if failed > 0 {
        Err(CliError::new("batch", format!("{failed} line(s) failed")))
    } else {
        Ok(())
    }
}

/// Reads the next line into `buf` without its `\n` (or `\r\n`): `None` at the end of the
/// input, `Some(false)` for a line longer than [`MAX_LINE_BYTES`] (its rest is skipped).
fn read_line(input: &mut impl BufRead, buf: &mut Vec<u8>) -> std::io::Result<Option<bool>> {
    let read = input
        .by_ref()
        .take(MAX_LINE_BYTES as u64 + 1)
        .read_until(b'\n', buf)?;
    if read == 0 {
        return Ok(None);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
    } else if buf.len() > MAX_LINE_BYTES {
        skip_line(input)?;
        return Ok(Some(false));
    }
    Ok(Some(true))
}

/// Consumes the input up to and including the next `\n`.
fn skip_line(input: &mut impl BufRead) -> std::io::Result<()> {
    loop {
        let chunk = input.fill_buf()?;
        if chunk.is_empty() {
            return Ok(());
        }
        match chunk.iter().position(|&c| c == b'\n') {
            Some(k) => {
                input.consume(k + 1);
                return Ok(());
            }
            None => {
                let len = chunk.len();
                input.consume(len);
            }
        }
    }
}

/// The unit enum variant named `value` in its serde spelling (the one scenario files and
/// Python use), e.g. `height_only`, for the command-line flag `flag`.
///
/// # Errors
/// `invalid_input` naming the flag and the accepted spellings.
pub fn by_serde_name<T: serde::de::DeserializeOwned>(
    flag: &str,
    value: &str,
) -> Result<T, CliError> {
    use serde::de::IntoDeserializer;
    let de: serde::de::value::StrDeserializer<'_, serde::de::value::Error> =
        value.into_deserializer();
    T::deserialize(de).map_err(|e| CliError::invalid(format!("{flag} `{value}`: {e}")))
}

/// Checks a command given on the command line against the controller's `limits`: every part
/// finite, no speed, yaw rate or lift height the controller would saturate (the user asked
/// for that value, so a clamp would be silent). The stride scaling of fast twists for slow
/// gaits is the controller's documented behaviour and stays. Flags are named as `hexapod gait` and `hexapod run` spell them.
///
/// # Errors
/// `invalid_input` naming the flag and the limit.
pub fn check_command(cmd: &Command, limits: &CommandLimits) -> Result<(), CliError> {
    let mut probe = CommandState::default();
    probe
        .update(cmd, limits, cmd.gait.longest_push_time(), 1.0)
        .map_err(|e| CliError::invalid(e.to_string()))?;
    let s = probe.saturation;
    let t = &cmd.twist;
    let problem = if s.speed {
        format!(
            "--vx {}, --vy {}: speed {} m/s is above the limit {} m/s",
            t.vx,
            t.vy,
            t.vx.hypot(t.vy),
            limits.max_speed
        )
    } else if s.yaw_rate {
        format!(
            "--yaw-rate {} rad/s: |yaw rate| is above the limit {} rad/s",
            t.yaw_rate, limits.max_yaw_rate
        )
    } else if s.lift_height {
        format!(
            "--lift-height {} m: above the limit {} m",
            cmd.lift_height, limits.max_lift_height
        )
    } else {
        return Ok(());
    };
    Err(CliError::invalid(problem))
}

/// A scenario error as a CLI error of kind `scenario`, with its kind of problem
/// ([`ScenarioError::kind`]) in `details.problem`.
pub fn scenario_error(e: ScenarioError) -> CliError {
    CliError::new("scenario", e.to_string())
        .with_details(serde_json::json!({ "problem": e.kind() }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The output lines of a batch that doubles numbers (odd numbers fail).
    fn run(input: &[u8]) -> (Vec<Value>, Result<(), CliError>) {
        let mut out = Vec::new();
        let r = json_lines_from(input, &mut out, |x: f64| {
            if x % 2.0 == 1.0 {
                Err(CliError::invalid("odd"))
            } else {
                Ok(Value::from(2.0 * x))
            }
        });
        let lines = String::from_utf8(out)
            .expect("output is UTF-8")
            .lines()
            .map(|l| serde_json::from_str(l).expect("JSON"))
            .collect();
        (lines, r)
    }

    #[test]
    fn every_bad_line_gets_its_own_error_and_the_batch_goes_on() {
        let mut input = b"2\n\xff\xfe\n\n3\r\n{\n".to_vec();
        input.extend(vec![b'1'; MAX_LINE_BYTES + 10]);
        input.extend(b"\n4");
        let (lines, r) = run(&input);
        assert_eq!(lines.len(), 6, "{lines:?}");
        assert_eq!(lines[0], Value::from(4.0));
        assert_eq!(lines[1]["error"]["line"], 2);
        assert_eq!(
            lines[1]["error"]["message"],
            "line 2: not valid UTF-8 (byte 1)"
        );
        assert_eq!(lines[2]["error"]["line"], 4);
        assert_eq!(lines[2]["error"]["message"], "odd");
        assert_eq!(lines[3]["error"]["line"], 5);
        assert_eq!(lines[4]["error"]["line"], 6);
        assert!(
            lines[4]["error"]["message"]
                .as_str()
                .is_some_and(|m| m.contains("longer than the limit of 1048576 bytes")),
            "{}",
            lines[4]
        );
        assert_eq!(lines[5], Value::from(8.0));
        let e = r.expect_err("failed lines");
        assert_eq!((e.kind, e.message.as_str()), ("batch", "4 line(s) failed"));
    }
}
