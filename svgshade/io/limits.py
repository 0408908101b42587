"""The limits that keep svgshade's work bounded whatever the input; each can be raised
by an option where a user could need more."""

from __future__ import annotations

#: Files larger than this are refused unless the caller raises the limit (``--max-bytes``).
DEFAULT_MAX_BYTES = 64 * 1024 * 1024
#: Job files larger than this are refused (a job is a few lines of YAML).
MAX_JOB_BYTES = 1024 * 1024
#: Coordinates beyond this are refused (in drawings and jobs alike): no drawing is that large,
#: and arithmetic on them would overflow.
MAX_COORDINATE = 1e12
#: A sweep has at most this many lights (from the command line or a job's variations).
MAX_VARIATIONS = 10_000
