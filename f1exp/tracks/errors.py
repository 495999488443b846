"""The one error type of the tracks package."""

from __future__ import annotations


class TrackError(ValueError):
    """A track cannot be built from its input; the message names the source and the line.

    `reason` is the bare explanation, `source` the file (or generator) it came from, `line` the
    1-based line of that file where it applies, and `index` the centerline vertex it concerns
    (set by the wall builder so that a loader can map it back to a line of its file).
    """

    def __init__(
        self,
        reason: str,
        source: str | None = None,
        line: int | None = None,
        index: int | None = None,
    ) -> None:
        self.reason = reason
        self.source = source
        self.line = line
        self.index = index
        where = "" if source is None else f"{source}: "
        if line is not None:
            where += f"line {line}: "
        super().__init__(where + reason)
