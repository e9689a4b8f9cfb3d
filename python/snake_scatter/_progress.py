"""Progress of long runs: a tqdm bar when tqdm is installed, or a callable of one's own."""

import contextlib


@contextlib.contextmanager
def bar(progress, total, what):
    """A callback ``report(done)`` for the native runner, for ``total`` items, shown as
    ``progress`` asks: None shows a tqdm bar if tqdm can be imported (``tqdm.auto``: a
    widget in a notebook, text in a terminal), False shows nothing, and a callable is called
    as ``progress(done, total)``."""
    if progress is False:
        yield None
        return
    if callable(progress):
        yield lambda done: progress(done, total)
        return
    try:
        from tqdm.auto import tqdm
    except ImportError:
        yield None
        return
    shown = tqdm(total=total, unit=what, desc=what + "s")
    try:
        yield lambda done: shown.update(done - shown.n)
    finally:
        shown.close()
