//! What the flow examples share: reading their `--name value` options.

use anyhow::{Context, Result, bail};

/// The value of option `name` in `args` (`--name value`), or `default` when it is not
/// given. The value must be a finite number, and positive unless `zero_allowed`; the error
/// names the option and the text.
pub fn option(args: &[String], name: &str, default: f64, zero_allowed: bool) -> Result<f64> {
    let Some(i) = args.iter().position(|a| a == name) else {
        return Ok(default);
    };
    let text = args
        .get(i + 1)
        .with_context(|| format!("{name} needs a value"))?;
    let value: f64 = text
        .parse()
        .with_context(|| format!("{name} {text}: not a number"))?;
    let allowed = value.is_finite() && (value > 0.0 || (zero_allowed && value == 0.0));
    if !allowed {
        let rule = if zero_allowed {
            "non-negative"
        } else {
            "positive"
        };
        bail!("{name} {text}: must be {rule}");
    }
    Ok(value)
}

/// The text of option `name` in `args` (`--name value`), or `None` when it is not given; the
/// error names an option given without a value.
pub fn text<'a>(args: &'a [String], name: &str) -> Result<Option<&'a str>> {
    let Some(i) = args.iter().position(|a| a == name) else {
        return Ok(None);
    };
    match args.get(i + 1) {
        Some(value) => Ok(Some(value)),
        None => bail!("{name} needs a value"),
    }
}
