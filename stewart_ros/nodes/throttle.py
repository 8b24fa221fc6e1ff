# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Throttled warnings that cost nothing while throttled.

rclpy's logger finds its call site on every call, throttled or not
(``inspect.getframeinfo`` reads the source file): about 1 ms a call on the project's
machines. A node refusing a flood of bad messages through
``logger.warning(..., throttle_duration_sec=...)`` spends that millisecond on each one and
falls behind the good messages queued after them. :class:`ThrottledWarnings` decides on
the steady clock before calling the logger at all.
"""

import time


class ThrottledWarnings:
    """
    At most one warning per ``period`` seconds for each key (steady clock).

    :param logger: the node's logger.
    """

    def __init__(self, logger):
        self._logger = logger
        self._last = {}         # key -> time of the last warning logged

    def warning(self, text, period: float, key: str = '') -> bool:
        """
        Log ``text`` (a str, or a callable making it) unless ``key`` was logged recently.

        :param period: smallest interval between two warnings of this key, s (0: every).
        :returns: whether the warning was logged.
        """
        now = time.monotonic()
        last = self._last.get(key)
        if last is not None and now - last < period:
            return False
        self._last[key] = now
        self._logger.warning(text() if callable(text) else text)
        return True
