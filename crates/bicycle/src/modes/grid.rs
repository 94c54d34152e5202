//! The values of a sweep: evenly spaced, and as the command line writes them (`START:STOP:COUNT`).

use crate::error::BicycleError;

/// `count` evenly spaced values from `start` to `stop` inclusive (`START:STOP:COUNT`).
pub fn parse_range(input: &str) -> Result<Vec<f64>, BicycleError> {
    let bad = |reason: &str| BicycleError::BadRange {
        input: crate::limits::clip(input),
        reason: reason.to_string(),
    };
    let parts: Vec<&str> = input.split(':').collect();
    let [start, stop, count] = parts[..] else { return Err(bad("it needs three parts separated by `:`")) };
    let number = |s: &str| -> Result<f64, BicycleError> {
        let x: f64 =
            s.trim().parse().map_err(|_| bad(&format!("`{}` is not a number", crate::limits::clip(s))))?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(bad(&format!("`{}` is not finite", crate::limits::clip(s))))
        }
    };
    let (start, stop) = (number(start)?, number(stop)?);
    let count: usize = count
        .trim()
        .parse()
        .map_err(|_| bad(&format!("`{}` is not a whole number", crate::limits::clip(count))))?;
    if count == 0 {
        return Err(bad("COUNT must be at least 1"));
    }
    if count > crate::limits::MAX_POINTS {
        return Err(bad(&format!("COUNT must be at most {}", crate::limits::MAX_POINTS)));
    }
    Ok(linspace(start, stop, count))
}

/// `count` evenly spaced values from `start` to `stop` inclusive.
pub fn linspace(start: f64, stop: f64, count: usize) -> Vec<f64> {
    match count {
        0 => Vec::new(),
        1 => vec![start],
        n => (0..n).map(|i| start + (stop - start) * i as f64 / (n - 1) as f64).collect(),
    }
}

/// What `--vary` names: `NAME=START:STOP:COUNT` (a parameter or a nominal speed, and its values as
/// [`parse_range`] gives them).
pub fn parse_vary(input: &str) -> Result<(String, Vec<f64>), BicycleError> {
    let (name, range) = input.split_once('=').ok_or_else(|| BicycleError::BadRange {
        input: crate::limits::clip(input),
        reason: "--vary takes NAME=START:STOP:COUNT, for example k9=0:200:21".into(),
    })?;
    Ok((name.to_string(), parse_range(range)?))
}
