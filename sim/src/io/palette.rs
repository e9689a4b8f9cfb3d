//! The colour ramp that the CLI's PNG maps and the app's heat map share, so they read alike.

/// A perceptual dark-to-bright colour ramp (black, purple, orange, pale yellow).
pub fn ramp(v: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [0.0, 0.0, 0.02],
        [0.34, 0.06, 0.43],
        [0.73, 0.21, 0.33],
        [0.98, 0.55, 0.04],
        [0.99, 1.0, 0.64],
    ];
    let x = v.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let w = x - i as f64;
    let c = |k: usize| ((STOPS[i][k] * (1.0 - w) + STOPS[i + 1][k] * w) * 255.0).round() as u8;
    [c(0), c(1), c(2)]
}

/// The Okabe–Ito colours, told apart with the common colour-vision deficiencies. The app's
/// charts and the CLI's plots draw left, right and body-only hits, and successive series,
/// in them, so that the two read alike.
pub mod okabe_ito {
    /// Blue: the head hit the post's left side; the first series.
    pub const BLUE: [u8; 3] = [0, 114, 178];
    /// Vermillion: the head hit the post's right side; fits; the second series.
    pub const VERMILLION: [u8; 3] = [213, 94, 0];
    /// Bluish green: body-only contacts; the third series.
    pub const GREEN: [u8; 3] = [0, 158, 115];
    /// Reddish purple.
    pub const PURPLE: [u8; 3] = [204, 121, 167];
    /// Orange: the paper's placement noise.
    pub const ORANGE: [u8; 3] = [230, 159, 0];
    /// Sky blue.
    pub const SKY_BLUE: [u8; 3] = [86, 180, 233];
    /// Successive series: amplitudes, frequencies, posts from the one in front.
    pub const SERIES: [[u8; 3]; 6] = [BLUE, VERMILLION, GREEN, PURPLE, ORANGE, SKY_BLUE];

    /// [`SERIES`] as SVG's `#rrggbb`, in the same order: blue, vermillion, bluish green,
    /// reddish purple, orange, sky blue.
    pub const SERIES_HEX: [&str; 6] = [
        "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9",
    ];

    /// `#rrggbb`, for SVG.
    pub fn hex([r, g, b]: [u8; 3]) -> String {
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

#[cfg(test)]
mod tests {
    use super::okabe_ito;

    #[test]
    fn colours_read_as_svg_hex() {
        assert_eq!(okabe_ito::hex(okabe_ito::BLUE), "#0072b2");
        for (rgb, hex) in okabe_ito::SERIES.iter().zip(okabe_ito::SERIES_HEX) {
            assert_eq!(okabe_ito::hex(*rgb), hex);
        }
    }
}
