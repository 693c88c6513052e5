//! How a chart looks, as a manifest writes it: lengths with their units ([`Length`]) and
//! the legend's place ([`LegendPosition`]). The plotting crate draws with them.

use serde::Deserialize;

/// Centimetres per inch.
pub const CM_PER_INCH: f64 = 2.54;

/// A length written with its unit: `"8.5cm"`, `"85mm"`, `"3.3in"`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(try_from = "String")]
pub struct Length {
    pub cm: f64,
}

/// Lengths a chart may have: a postage stamp to a poster.
pub const LENGTH_RANGE_CM: (f64, f64) = (1.0, 100.0);

impl std::str::FromStr for Length {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        let t = text.trim();
        let (number, per_cm) = if let Some(n) = t.strip_suffix("cm") {
            (n, 1.0)
        } else if let Some(n) = t.strip_suffix("mm") {
            (n, 0.1)
        } else if let Some(n) = t.strip_suffix("in") {
            (n, CM_PER_INCH)
        } else {
            return Err(format!(
                "'{text}' has no unit (write e.g. \"8.5cm\", \"85mm\" or \"3.3in\")"
            ));
        };
        let value: f64 = number
            .trim()
            .parse()
            .map_err(|_| format!("'{text}' is not a number with a unit"))?;
        let cm = value * per_cm;
        let (low, high) = LENGTH_RANGE_CM;
        if !(low..=high).contains(&cm) {
            return Err(format!("'{text}' is outside {low}–{high} cm"));
        }
        Ok(Length { cm })
    }
}

impl TryFrom<String> for Length {
    type Error = String;
    fn try_from(text: String) -> Result<Self, String> {
        text.parse()
    }
}

/// Where a chart's legend stands (`none`: no legend).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LegendPosition {
    UpperLeft,
    UpperMiddle,
    UpperRight,
    MiddleLeft,
    MiddleRight,
    LowerLeft,
    LowerMiddle,
    LowerRight,
    None,
}
