//! The render flags' values: pixels, parts, shutter intervals and the numbers with a range,
//! each parsed into a one-line error naming what is wrong.

/// A pixel given as `X,Y`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Pixel {
    pub(crate) x: u32,
    pub(crate) y: u32,
}

pub(crate) fn pixel(s: &str) -> Result<Pixel, String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("`{s}` is not a pixel X,Y"))?;
    let n = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|e| format!("`{s}` is not a pixel X,Y: {e}"))
    };
    Ok(Pixel { x: n(x)?, y: n(y)? })
}

/// `K/N` with 0 ≤ K < N ≤ 2²⁰.
pub(crate) fn part(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}`: expected K/N with 0 ≤ K < N ≤ 1048576, e.g. 0/4");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (u32, u32) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k < n && n <= 1 << 20 {
        Ok((k, n))
    } else {
        Err(bad())
    }
}

pub(crate) fn finite(s: &str) -> Result<f32, String> {
    let v: f32 = s.parse().map_err(|e| format!("`{s}`: {e}"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

pub(crate) fn non_negative(s: &str) -> Result<f32, String> {
    let v = finite(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` is negative"))
    }
}

pub(crate) fn open_unit(s: &str) -> Result<f32, String> {
    let v = finite(s)?;
    if v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` is not in (0, 1)"))
    }
}

pub(crate) fn positive(s: &str) -> Result<f32, String> {
    let v = finite(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(format!("`{s}` is not positive"))
    }
}

/// A shutter interval given as `OPEN,CLOSE`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Shutter {
    pub(crate) open: f32,
    pub(crate) close: f32,
}

pub(crate) fn shutter(s: &str) -> Result<Shutter, String> {
    let (open, close) = s
        .split_once(',')
        .ok_or_else(|| format!("`{s}` is not a shutter interval OPEN,CLOSE"))?;
    let n = |v: &str| finite(v.trim()).map_err(|e| format!("`{s}` is not OPEN,CLOSE: {e}"));
    let (open, close) = (n(open)?, n(close)?);
    if open <= close {
        Ok(Shutter { open, close })
    } else {
        Err(format!("`{s}`: the shutter opens after it closes"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_parse() {
        assert_eq!(pixel("8,9"), Ok(Pixel { x: 8, y: 9 }));
        assert_eq!(pixel(" 8 , 9"), Ok(Pixel { x: 8, y: 9 }));
        assert!(pixel("8").is_err());
        assert!(pixel("8,-1").is_err());
        assert!(pixel("a,b").is_err());
    }

    #[test]
    fn numbers_must_be_finite() {
        assert!(finite("nan").is_err());
        assert!(finite("inf").is_err());
        assert!(non_negative("-0.1").is_err());
        assert_eq!(non_negative("0.5"), Ok(0.5));
        assert!(positive("0").is_err());
        assert_eq!(positive("2"), Ok(2.0));
    }

    #[test]
    fn shutters_parse() {
        let sh = |open, close| Ok(Shutter { open, close });
        assert_eq!(shutter("0,1"), sh(0.0, 1.0));
        assert_eq!(shutter(" -1 , 0.5"), sh(-1.0, 0.5));
        assert_eq!(shutter("0.5,0.5"), sh(0.5, 0.5));
        assert!(shutter("1,0").is_err());
        assert!(shutter("x").is_err());
        assert!(shutter("0,inf").is_err());
        assert!(shutter("0,1,2").is_err());
    }
}
