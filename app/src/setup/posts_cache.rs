//! The posts of a layout and their outlines, generated once: a random field's generation
//! (random sequential adsorption) is not free, and the lab asks for the posts of its set-ups
//! on every frame (the scene, the status hook).

use sim::glam::DVec2;
use sim::{Post, PostLayout};
use std::cell::RefCell;
use std::sync::Arc;

/// How many layouts' posts are kept: the set-up's and the ensemble's, with room to spare.
const KEPT: usize = 4;

/// A post's outline about its centre, where it is not a disc.
pub type Outline = Option<Vec<DVec2>>;

/// A layout's posts and their outlines.
type Made = (Arc<[Post]>, Arc<[Outline]>);

thread_local! {
    /// The layouts asked for lately, the newest first, with their posts and outlines.
    static KEPT_POSTS: RefCell<Vec<(PostLayout, Made)>> = const { RefCell::new(Vec::new()) };
}

/// `layout`'s posts (`PostLayout::posts`), generated only the first time they are asked for.
pub fn posts(layout: &PostLayout) -> Arc<[Post]> {
    made(layout).0
}

/// `layout`'s outlines about each post's centre (`PostLayout::local_outlines`), made only the
/// first time they are asked for.
pub fn outlines(layout: &PostLayout) -> Arc<[Outline]> {
    made(layout).1
}

/// `layout`'s posts and outlines, from the kept ones or made and kept.
fn made(layout: &PostLayout) -> Made {
    KEPT_POSTS.with(|kept| {
        let mut kept = kept.borrow_mut();
        if let Some(k) = kept.iter().position(|(l, _)| l == layout) {
            let entry = kept.remove(k);
            let made = (Arc::clone(&entry.1.0), Arc::clone(&entry.1.1));
            kept.insert(0, entry);
            return made;
        }
        let made: Made = (layout.posts().into(), layout.local_outlines().into());
        kept.insert(
            0,
            (layout.clone(), (Arc::clone(&made.0), Arc::clone(&made.1))),
        );
        kept.truncate(KEPT);
        made
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_layout_is_generated_once_and_its_posts_are_the_layouts() {
        let row = PostLayout::row_of_five(0.069);
        let single = PostLayout::Single { radius: 0.0225 };
        let first = posts(&row);
        assert_eq!(&first[..], &row.posts()[..]);
        assert!(Arc::ptr_eq(&first, &posts(&row)), "kept, not made again");
        let other = posts(&single);
        assert_eq!(&other[..], &single.posts()[..]);
        assert!(
            Arc::ptr_eq(&first, &posts(&row)),
            "still kept beside another"
        );
        // Older layouts give way to newer ones, and are made again when asked for.
        for gap in [0.04, 0.05, 0.06, 0.07] {
            posts(&PostLayout::row_of_five(gap));
        }
        let again = posts(&row);
        assert!(!Arc::ptr_eq(&first, &again));
        assert_eq!(first, again);
    }
}
