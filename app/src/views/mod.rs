//! The lab's windows that a link opens with `view=<key>`, and the set of those open.
//!
//! Each window that shows results has its module here.

pub mod design;
mod design_plots;
pub mod design_settings;
pub mod field;
pub mod inspector;
pub mod pairs;
pub mod predict;
pub mod remap;
pub mod results;
pub mod robots;
mod robots_settings;
pub mod servo_charts;
pub mod states;
pub mod sweep;
pub mod track;

/// A window of the lab that a link opens with `view=<key>`; each variant is named for its key.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum View {
    /// The collision states beside the particle model (`view=states`).
    States,
    /// Remapping: a row against one post (`view=remap`).
    Remap,
    /// Results: distributions and fits (`view=results`).
    Results,
    /// The sweep of theta_70 against the gap (`view=sweep`).
    Sweep,
    /// A tracked run beside its start-matched simulation (`view=track`).
    Track,
    /// Robots meeting robots, live (`view=robots`).
    Robots,
    /// Designed terrain: search for a layout of posts (`view=design`).
    Design,
}

impl View {
    /// Every view, in the order a link names them.
    pub const ALL: [Self; 7] = [
        Self::States,
        Self::Remap,
        Self::Results,
        Self::Sweep,
        Self::Track,
        Self::Robots,
        Self::Design,
    ];

    /// The view's key in a link.
    pub fn key(self) -> &'static str {
        match self {
            Self::States => "states",
            Self::Remap => "remap",
            Self::Results => "results",
            Self::Sweep => "sweep",
            Self::Track => "track",
            Self::Robots => "robots",
            Self::Design => "design",
        }
    }

    /// The view a link's key names, if it names one.
    pub fn from_key(key: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|view| view.key() == key)
    }

    /// The known keys, quoted and separated by commas, for messages.
    pub fn known_keys() -> String {
        Self::ALL.map(|view| format!("{:?}", view.key())).join(", ")
    }

    fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// A set of views, such as those open.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Views(u8);

impl Views {
    /// Whether `view` is in the set.
    pub fn contains(self, view: View) -> bool {
        self.0 & view.bit() != 0
    }

    /// Adds `view`.
    pub fn insert(&mut self, view: View) {
        self.0 |= view.bit();
    }

    /// Removes `view`.
    pub fn remove(&mut self, view: View) {
        self.0 &= !view.bit();
    }

    /// Whether the set has no view.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The views in the set, in the order a link names them.
    pub fn iter(self) -> impl Iterator<Item = View> {
        View::ALL
            .into_iter()
            .filter(move |view| self.contains(*view))
    }
}

impl FromIterator<View> for Views {
    fn from_iter<I: IntoIterator<Item = View>>(views: I) -> Self {
        let mut set = Self::default();
        for view in views {
            set.insert(view);
        }
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_trip_and_sets_keep_the_link_order() {
        for view in View::ALL {
            assert_eq!(View::from_key(view.key()), Some(view));
        }
        assert_eq!(View::from_key("plots"), None);
        assert_eq!(
            View::known_keys(),
            r#""states", "remap", "results", "sweep", "track", "robots", "design""#
        );
        let mut views: Views = [View::Sweep, View::States].into_iter().collect();
        assert_eq!(
            views.iter().collect::<Vec<_>>(),
            [View::States, View::Sweep]
        );
        views.remove(View::States);
        assert!(!views.contains(View::States) && views.contains(View::Sweep));
        views.remove(View::Sweep);
        assert!(views.is_empty());
    }
}
