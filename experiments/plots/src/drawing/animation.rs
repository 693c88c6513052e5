//! A mission as a GIF: frames at evenly spaced instants from 0 to the mission's end, each the
//! mission as it stands then (UAVs moving along their recorded pieces, coalitions appearing as
//! they form, the clock in the title), each drawn with plotters and encoded with the `gif`
//! crate on a NeuQuant palette.

use super::MissionPicture;
use crate::figure::{register_fonts, Canvas};
use anyhow::Context;
use plotters::prelude::*;
use std::path::Path;
use uav_coalitions::{MissionReport, Scenario};

/// How an animation is timed and sized.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationOptions {
    pub fps: u32,
    /// Length of the animation, seconds of playback.
    pub seconds: f64,
    pub canvas: Canvas,
    pub sensor_circles: bool,
}

/// Frames a second an animation may have.
pub const FPS_RANGE: (u32, u32) = (1, 50);
/// Most frames an animation may have (the size of the file grows with them).
pub const MAX_FRAMES: usize = 1500;

/// The canvas of an animation: 800 × 600 pixels, enough for a 20 × 20 mission to read while
/// the file stays a few MB.
pub const ANIMATION_CANVAS: Canvas = Canvas {
    width_cm: 800.0 / 100.0 * crate::figure::CM_PER_INCH,
    height_cm: 600.0 / 100.0 * crate::figure::CM_PER_INCH,
    dpi: 100.0,
};

impl AnimationOptions {
    /// Check the timing; the message names the flag.
    pub fn frames(&self) -> Result<usize, String> {
        let (low, high) = FPS_RANGE;
        if !(low..=high).contains(&self.fps) {
            return Err(format!(
                "--fps must be within {low}–{high}, got {}",
                self.fps
            ));
        }
        if !(self.seconds.is_finite() && self.seconds > 0.0) {
            return Err(format!(
                "--seconds must be a positive number, got {}",
                self.seconds
            ));
        }
        let frames = (self.fps as f64 * self.seconds).round().max(2.0);
        if frames > MAX_FRAMES as f64 {
            return Err(format!(
                "--fps × --seconds gives {frames} frames; at most {MAX_FRAMES}"
            ));
        }
        Ok(frames as usize)
    }
}

/// About how many pixels, over all frames, the palette is learnt from (4 MB of samples).
const PALETTE_SAMPLE: usize = 1_000_000;

/// Write the animation of `report` to `path` (whole or not at all), with one global palette;
/// returns the frame count.
pub fn write_gif(
    scenario: &Scenario,
    report: &MissionReport,
    path: &Path,
    options: &AnimationOptions,
) -> anyhow::Result<usize> {
    register_fonts()?;
    let frames = options.frames().map_err(crate::error::BadInput)?;
    let whole = MissionPicture::new(scenario, report, None)?;
    let end = whole.scene.end_time;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let tmp = tempfile::Builder::new()
        .suffix(".gif")
        .tempfile_in(dir)
        .with_context(|| format!("writing {}", path.display()))?;
    let (width, height) = options.canvas.pixels();
    let render = |k: usize| -> anyhow::Result<Vec<u8>> {
        let t = end * k as f64 / (frames - 1) as f64;
        let mut picture = MissionPicture::new(scenario, report, Some(t))?;
        picture.sensor_circles = options.sensor_circles;
        picture.show_poses = true;
        picture.font_pt = 9.0;
        let mut rgb = vec![0u8; width as usize * height as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
            picture.draw_into(&root, &options.canvas)?;
            root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
        }
        Ok(rgb)
    };
    // One palette for the whole animation, learnt from a sample of every frame, so that a
    // colour (a location's, a coalition's) is the same index, and looks the same, in every
    // frame. (plotters' GIF backend quantises each frame on its own.)
    // At most about `PALETTE_SAMPLE` pixels in all, however many frames.
    let step = (frames * width as usize * height as usize / PALETTE_SAMPLE).max(1);
    let mut sample: Vec<u8> = Vec::new();
    for k in 0..frames {
        for pixel in render(k)?.chunks_exact(3).step_by(step) {
            sample.extend_from_slice(&[pixel[0], pixel[1], pixel[2], 255]);
        }
    }
    let quantizer = color_quant::NeuQuant::new(10, 256, &sample);
    let palette = quantizer.color_map_rgb();
    {
        let file = std::fs::File::create(tmp.path())
            .with_context(|| format!("writing {}", path.display()))?;
        let mut encoder = gif::Encoder::new(
            std::io::BufWriter::new(file),
            width as u16,
            height as u16,
            &palette,
        )
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        // GIF delays are in hundredths of a second.
        let delay = ((100 / options.fps).max(1)) as u16;
        for k in 0..frames {
            let indices: Vec<u8> = render(k)?
                .chunks_exact(3)
                .map(|p| quantizer.index_of(&[p[0], p[1], p[2], 255]) as u8)
                .collect();
            let frame = gif::Frame {
                width: width as u16,
                height: height as u16,
                buffer: std::borrow::Cow::Owned(indices),
                delay,
                ..gif::Frame::default()
            };
            encoder
                .write_frame(&frame)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        }
    }
    crate::output::publish(tmp, path).with_context(|| format!("writing {}", path.display()))?;
    Ok(frames)
}
