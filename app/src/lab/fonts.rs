//! The lab's fonts: its own cut of Ubuntu Light, and egui's icons.

/// The lab's font, egui's Ubuntu Light cut to the scripts the lab shows (`scripts/subset-font`
/// makes it; the Ubuntu Font Licence, `app/assets/UFL.txt`, covers it). Glyphs outside it
/// are drawn by the browser on the web, and as egui's replacement glyph on the desktop.
const FONT: &[u8] = include_bytes!("../../assets/Ubuntu-Light-derivative-Lab.ttf");

/// The lab's font and egui's icons, for every family: the lab shows no code, so it leaves out
/// egui's monospace font, and cuts its proportional one to what it uses; the page is smaller
/// by 300 kB and 145 kB gzipped for these.
pub fn fonts() -> egui::FontDefinitions {
    use std::sync::Arc;
    let mut fonts = egui::FontDefinitions::empty();
    fonts.font_data.insert(
        "Ubuntu-Light-derivative-Lab".into(),
        Arc::new(egui::FontData::from_static(FONT)),
    );
    fonts.font_data.insert(
        "egui-icons".into(),
        Arc::new(
            egui::FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(egui::FontTweak {
                scale: 0.9,
                ..Default::default()
            }),
        ),
    );
    let family = vec![
        "Ubuntu-Light-derivative-Lab".to_owned(),
        "egui-icons".to_owned(),
    ];
    for name in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        fonts.families.insert(name, family.clone());
    }
    fonts
}
