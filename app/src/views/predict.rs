//! Predict, then run: before an ensemble the student says where the heads will go, and once
//! the trials are in, the lab shows what they say beside the guess. It can be switched off.

/// Where the heads go, as a student might guess it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Guess {
    /// Most heads leave within 15° of their heading: straight on, behind the post.
    StraightOn,
    /// Most heads are turned away, between 15° and 60°.
    ToTheSides,
    /// Neither: the turns spread over every direction.
    Everywhere,
}

impl Guess {
    /// The choices, in the order the prompt offers them.
    pub const ALL: [Self; 3] = [Self::StraightOn, Self::ToTheSides, Self::Everywhere];

    /// What the prompt says for it.
    pub fn label(self) -> &'static str {
        match self {
            Self::StraightOn => "Mostly straight on, behind the post",
            Self::ToTheSides => "Mostly turned away, to the sides",
            Self::Everywhere => "Spread over every direction",
        }
    }
}

/// A turn within this many degrees of the heading counts as straight on.
pub const STRAIGHT_DEG: f64 = 15.0;
/// A turn between [`STRAIGHT_DEG`] and this many degrees counts as to the side.
pub const SIDE_DEG: f64 = 60.0;

/// What an ensemble's trials say about where the heads went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verdict {
    /// The share of counted trials within [`STRAIGHT_DEG`] of straight on.
    pub straight: f64,
    /// The share between [`STRAIGHT_DEG`] and [`SIDE_DEG`].
    pub sides: f64,
    /// The choice the trials support: straight on if at least half are; else to the sides if
    /// at least half are; else every direction.
    pub answer: Guess,
}

/// The verdict on the scattering angles `theta` (rad) of the counted trials; none without any.
pub fn verdict(theta: impl IntoIterator<Item = f64>) -> Option<Verdict> {
    let (mut n, mut straight, mut sides) = (0usize, 0usize, 0usize);
    for t in theta {
        let deg = t.to_degrees().abs();
        n += 1;
        straight += usize::from(deg < STRAIGHT_DEG);
        sides += usize::from((STRAIGHT_DEG..SIDE_DEG).contains(&deg));
    }
    (n > 0).then(|| {
        let (straight, sides) = (straight as f64 / n as f64, sides as f64 / n as f64);
        let answer = if straight >= 0.5 {
            Guess::StraightOn
        } else if sides >= 0.5 {
            Guess::ToTheSides
        } else {
            Guess::Everywhere
        };
        Verdict {
            straight,
            sides,
            answer,
        }
    })
}

/// The verdict on an ensemble's counted trials (measured and physical), if it has any.
pub fn verdict_of(ensemble: &sim::Ensemble) -> Option<Verdict> {
    verdict(ensemble.used().map(|t| t.theta))
}

/// What the prompt asks for.
pub enum Answer {
    /// Run, with this guess (or none).
    Run(Option<Guess>),
    /// Run, and stop asking before ensembles.
    RunAndStopAsking,
    /// Not now.
    Cancel,
}

/// The prompt before an ensemble, over the lab; `None` while the student thinks. The first
/// choice takes the keyboard's focus when it opens, so that Enter chooses it.
pub fn prompt(ctx: &egui::Context, opening: bool) -> Option<Answer> {
    let mut answer = None;
    let shown = egui::Modal::new(egui::Id::unique("predict then run")).show(ctx, |ui| {
        ui.set_max_width(360.0);
        ui.heading("Before you run: where will the heads go?");
        ui.label(
            "The robot will meet the post from many starts across one undulation. When the \
             trials are in, the lab shows what they say beside your guess.",
        );
        ui.add_space(6.0);
        for (k, guess) in Guess::ALL.into_iter().enumerate() {
            let button = ui.button(guess.label());
            if k == 0 {
                if opening {
                    button.request_focus();
                }
                crate::widgets::noted::note(ui.ctx(), FIRST_CHOICE, button.rect);
            }
            if button.clicked() {
                answer = Some(Answer::Run(Some(guess)));
            }
        }
        ui.add_space(6.0);
        ui.horizontal(|ui| {
            if ui.button("Run without guessing").clicked() {
                answer = Some(Answer::Run(None));
            }
            if ui
                .button("Run, and don't ask again")
                .on_hover_text("The ensemble's controls can turn the question back on.")
                .clicked()
            {
                answer = Some(Answer::RunAndStopAsking);
            }
            if ui.button("Cancel").clicked() {
                answer = Some(Answer::Cancel);
            }
        });
    });
    if shown.should_close() && answer.is_none() {
        answer = Some(Answer::Cancel);
    }
    answer
}

/// The memory key of the prompt's first choice's rectangle.
const FIRST_CHOICE: &str = "predict: first choice";

/// Where the prompt's first choice was drawn this frame, if it was (for the status hook).
pub fn first_choice_at(ctx: &egui::Context) -> Option<egui::Rect> {
    crate::widgets::noted::take(ctx, FIRST_CHOICE)
}

/// The guess beside what the finished trials say, in words.
pub fn compare(guess: Option<Guess>, verdict: Verdict) -> String {
    let said = format!(
        "The trials say: {} ({:.0} % within {STRAIGHT_DEG:.0}° of straight on, {:.0} % between \
         {STRAIGHT_DEG:.0}° and {SIDE_DEG:.0}°).",
        verdict.answer.label().to_lowercase(),
        verdict.straight * 100.0,
        verdict.sides * 100.0
    );
    match guess {
        Some(g) if g == verdict.answer => format!("You guessed: {}. Right! {said}", g.label()),
        Some(g) => format!("You guessed: {}. Not this time. {said}", g.label()),
        None => said,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_verdict_follows_the_shares() {
        let deg = |d: &[f64]| d.iter().map(|x| x.to_radians()).collect::<Vec<_>>();
        let v = verdict(deg(&[0.0, 5.0, -10.0, 30.0])).expect("trials");
        assert_eq!(
            (v.straight, v.sides, v.answer),
            (0.75, 0.25, Guess::StraightOn)
        );
        let v = verdict(deg(&[-20.0, 40.0, 50.0, 5.0])).expect("trials");
        assert_eq!(v.answer, Guess::ToTheSides);
        let v = verdict(deg(&[80.0, -100.0, 170.0, 5.0, 20.0])).expect("trials");
        assert_eq!(v.answer, Guess::Everywhere);
        assert!(verdict([]).is_none());
    }

    #[test]
    fn the_comparison_says_whether_the_guess_was_right() {
        let v = verdict([0.0]).expect("a trial");
        assert!(compare(Some(Guess::StraightOn), v).contains("Right!"));
        assert!(compare(Some(Guess::Everywhere), v).contains("Not this time"));
        assert!(compare(None, v).starts_with("The trials say"));
    }
}
