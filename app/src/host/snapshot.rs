//! A window saved as PNG, as drawn: the lab asks the host for a screenshot of the viewport and
//! cuts the window out of it when it arrives (a frame or two later). Hosts that cannot take
//! screenshots (tests without a renderer) simply never deliver one.

use egui::{ColorImage, Rect};
use std::sync::{Arc, Mutex};

type Slot = Arc<Mutex<Option<Arc<ColorImage>>>>;

/// A screenshot asked for: the file's name, the part of the viewport it keeps (points), and
/// where the host puts the pixels.
struct Pending {
    name: String,
    rect: Rect,
    slot: Slot,
}

/// At most one window snapshot in flight.
#[derive(Default)]
pub struct Snapshot {
    pending: Option<Pending>,
}

impl Snapshot {
    /// Asks for `rect` (points) of the viewport as the PNG file `name`.
    pub fn request(&mut self, ctx: &egui::Context, name: &str, rect: Rect) {
        let slot: Slot = Arc::default();
        let delivered = Arc::clone(&slot);
        ctx.request_screenshot(move |image| {
            if let Ok(mut slot) = delivered.lock() {
                *slot = Some(image);
            }
        });
        self.pending = Some(Pending {
            name: name.to_owned(),
            rect,
            slot,
        });
        ctx.request_repaint();
    }

    /// Whether a snapshot is awaited.
    pub fn waiting(&self) -> bool {
        self.pending.is_some()
    }

    /// Once the screenshot has arrived: the file's name and its PNG bytes (or why not).
    pub fn take(&mut self, pixels_per_point: f32) -> Option<(String, Result<Vec<u8>, String>)> {
        let image = self.pending.as_ref()?.slot.lock().ok()?.take()?;
        let pending = self.pending.take()?;
        Some((pending.name, cut(&image, pending.rect, pixels_per_point)))
    }
}

/// The part `rect` (points) of `image`, as PNG bytes.
fn cut(image: &ColorImage, rect: Rect, pixels_per_point: f32) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let whole = Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(w as f32, h as f32) / pixels_per_point,
    );
    let rect = rect.intersect(whole);
    if !rect.is_positive() {
        return Err("the window is outside the screenshot".into());
    }
    let part = image.region(&rect, Some(pixels_per_point));
    let [w, h] = part.size;
    crate::host::share::png_bytes(w, h, png::ColorType::Rgba, part.as_raw())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_window_is_cut_out_and_encoded() {
        // 40 x 20 pixels at 2 pixels per point: 20 x 10 points; the right half is red.
        let mut image = ColorImage::filled([40, 20], egui::Color32::WHITE);
        for y in 0..20 {
            for x in 20..40 {
                image[(x, y)] = egui::Color32::RED;
            }
        }
        let rect = Rect::from_min_max(egui::pos2(10.0, 0.0), egui::pos2(30.0, 5.0));
        let bytes = cut(&image, rect, 2.0).expect("encoded");
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut pixels = vec![0; reader.output_buffer_size().expect("sized")];
        let info = reader.next_frame(&mut pixels).expect("a frame");
        // Clipped to the image: 10 points wide (20 pixels), 5 points high (10 pixels).
        assert_eq!((info.width, info.height), (20, 10));
        assert!(pixels.chunks(4).all(|p| p == [255, 0, 0, 255]));
        let outside = Rect::from_min_max(egui::pos2(50.0, 50.0), egui::pos2(60.0, 60.0));
        assert!(cut(&image, outside, 2.0).is_err());
    }
}
