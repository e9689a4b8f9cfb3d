//! Colours for egui from the palettes `sim::io::palette` shares with the CLI.

/// An egui colour from RGB bytes.
pub const fn rgb([r, g, b]: [u8; 3]) -> egui::Color32 {
    egui::Color32::from_rgb(r, g, b)
}

/// Shows a colour bar: `label`, then the map's ramp from 0 to `top` with its two ends and
/// middle marked, its `unit`, and a swatch for each other colour the map uses, with what it
/// means.
pub fn colour_bar(
    ui: &mut egui::Ui,
    label: &str,
    (top, unit): (f64, &str),
    others: &[(&str, egui::Color32)],
) {
    ui.horizontal_wrapped(|ui| {
        ui.label(egui::RichText::new(label).small());
        let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 26.0), egui::Sense::hover());
        let bar = egui::Rect::from_min_size(rect.min, egui::vec2(rect.width(), 12.0));
        const STEPS: usize = 32;
        let step = bar.width() / STEPS as f32;
        let painter = ui.painter();
        for k in 0..STEPS {
            let colour = rgb(sim::io::palette::ramp(k as f64 / (STEPS - 1) as f64));
            let left = bar.left() + step * k as f32;
            let cell = egui::Rect::from_x_y_ranges(left..=left + step + 0.5, bar.y_range());
            painter.rect_filled(cell, 0.0, colour);
        }
        let ink = ui.visuals().text_color();
        let font = egui::FontId::proportional(10.0);
        for (at, align) in [
            (0.0, egui::Align2::LEFT_TOP),
            (0.5, egui::Align2::CENTER_TOP),
            (1.0, egui::Align2::RIGHT_TOP),
        ] {
            let x = bar.left() + bar.width() * at as f32;
            let text = format!("{:.1}", top * at);
            painter.text(
                egui::pos2(x, bar.bottom() + 1.0),
                align,
                text,
                font.clone(),
                ink,
            );
        }
        ui.label(egui::RichText::new(unit).small());
        for (what, colour) in others {
            let (swatch, _) = ui.allocate_exact_size(egui::vec2(14.0, 12.0), egui::Sense::hover());
            ui.painter().rect_filled(swatch, 0.0, *colour);
            ui.painter()
                .rect_stroke(swatch, 0.0, (1.0, ink), egui::StrokeKind::Inside);
            ui.label(egui::RichText::new(*what).small());
        }
    });
}
