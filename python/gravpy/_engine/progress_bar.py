"""The progress bar of a sweep over distances: a tqdm bar fed by the extension's progress
callback (tqdm is imported only when a bar is shown)."""

from __future__ import annotations

import contextlib
from typing import Callable, Iterator, Optional

__all__ = ["distance_progress"]


@contextlib.contextmanager
def distance_progress(show: bool, total: int) -> Iterator[Optional[Callable[[int, int], None]]]:
    """The callback ``(done, total)`` to hand the extension, or None when ``show`` is false;
    the bar closes when the block ends, also on an error."""
    if not show:
        yield None
        return
    from tqdm.auto import tqdm

    bar = tqdm(total=total, desc="gravpy sweep", unit="d0", leave=False)

    def callback(done: int, total: int) -> None:
        bar.update(done - bar.n)

    try:
        yield callback
    finally:
        bar.close()
