"""Checks of a recording's streams before they become a demonstration.

Problems that make a demonstration meaningless are ``ValueError``: streams that do not
overlap in time (nothing was sensed while anything was commanded) and a duration beyond
``MAX_DURATION`` (typically a header clock of ~1.7e9 s mixed with another clock).  Problems
that make it weaker are warnings, returned as messages for the caller to emit and record:
a scan stream without a single return, scans that are more than half no-return on average,
commands sparser than ``SPARSE_HZ``, streams overlapping for less than half the recording,
and header stamps more than ``MAX_STAMP_SKEW`` from the receive times.
"""

from __future__ import annotations

import numpy as np

MAX_DURATION = 24 * 3600.0
SPARSE_HZ = 5.0
MAX_STAMP_SKEW = 1.0
NO_RETURN_LIMIT = 0.5
MIN_OVERLAP = 0.5


def check_streams(spans, command_times, ranges, stamp_skew):
    """(warnings, summary) for the streams' ``spans`` {name: (first, last)} (a held command
    stream lasts as long as it is held), the raw ``command_times``, the scans' ``ranges``
    and the largest |header.stamp - receive time| per topic; raises ``ValueError`` for the
    fatal problems named in the module docstring."""
    found = []
    begin = min(a for a, _ in spans.values())
    end = max(b for _, b in spans.values() if np.isfinite(b))
    listing = ", ".join(f"{name} [{a:.3f}, {b:.3f}] s" for name, (a, b) in spans.items())
    if end - begin > MAX_DURATION:
        raise ValueError(
            f"the streams span {(end - begin) / 3600:.1f} h ({listing}), more than "
            f"{MAX_DURATION / 3600:.0f} h: they are on different clocks (header stamps from one "
            f"clock mixed with receive times from another?)"
        )
    overlap = min(b for _, b in spans.values()) - max(a for a, _ in spans.values())
    if overlap < 0:
        raise ValueError(f"the streams do not overlap in time: {listing}")
    if end > begin and overlap < MIN_OVERLAP * (end - begin):
        found.append(
            f"the streams overlap for only {overlap:.2f} s of the recording's {end - begin:.2f} s: {listing}"
        )

    no_return = float(np.mean(~np.isfinite(ranges)))
    if no_return == 1.0:
        found.append("the scans have no returns at all (a blind, covered or disconnected LiDAR?)")
    elif no_return > NO_RETURN_LIMIT:
        found.append(
            f"{100 * no_return:.0f} % of the scans' beams are no return on average "
            f"(more than {100 * NO_RETURN_LIMIT:.0f} %: an obstructed or misconfigured LiDAR?)"
        )

    commands = command_times
    span = commands[-1] - commands[0]
    rate = (len(commands) - 1) / span if span > 0 else 0.0
    if rate < SPARSE_HZ:
        found.append(
            f"commands are sparse: {len(commands)} messages at {rate:.1f} Hz (below {SPARSE_HZ:g} Hz, "
            f"keyboard teleop?)"
        )

    for topic, skew in stamp_skew.items():
        if skew > MAX_STAMP_SKEW:
            found.append(
                f"topic {topic!r}: header stamps and receive times differ by up to {skew:.3f} s "
                f"(more than {MAX_STAMP_SKEW:g} s: a sensor on another clock, or sim time?)"
            )
    summary = dict(
        no_return_fraction=no_return,
        command_rate_hz=rate,
        overlap_s=overlap,
        stamp_skew_s=dict(stamp_skew),
    )
    return found, summary
