# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``python -m stewart_ros.cli``: the same as the ``stewart`` command."""

import sys

from stewart_ros.cli import main

sys.exit(main())
