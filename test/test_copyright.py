# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every Python source file carries the copyright and license header.

``ament_copyright`` is not distributed as a wheel, so the same rule is checked here: the
first two lines of each file are the copyright line and an SPDX identifier matching the
license in package.xml.
"""

from pathlib import Path
import re
import xml.etree.ElementTree as ET

import pytest

ROOT = Path(__file__).resolve().parents[1]


def python_sources():
    for folder in ('stewart_ros', 'test', 'launch', 'examples'):
        yield from sorted((ROOT / folder).rglob('*.py'))
    yield ROOT / 'setup.py'


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    license_name = ET.parse(ROOT / 'package.xml').getroot().findtext('license')
    missing = []
    for path in python_sources():
        head = path.read_text(encoding='utf-8').splitlines()[:2]
        if (len(head) < 2 or not re.match(r'# Copyright \d{4} \S', head[0])
                or head[1] != f'# SPDX-License-Identifier: {license_name}'):
            missing.append(str(path.relative_to(ROOT)))
    assert not missing, 'files without the copyright/license header: ' + ', '.join(missing)
