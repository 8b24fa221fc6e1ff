# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The shipped params files are found from the source tree and from an install prefix."""

import os
from pathlib import Path
import shutil
import subprocess
import sys

from stewart_ros.configs import config_path, default_config
from support.mechanisms import CONFIG_DIR, ROOT


def test_the_source_tree_config_folder_is_found():
    assert default_config() == CONFIG_DIR / 'hexapod.yaml'
    assert config_path('prs3_li_xu2005.yaml').parent == CONFIG_DIR


def test_a_colcon_style_install_prefix_is_searched(tmp_path):
    # <prefix>/lib/pythonX.Y/site-packages/stewart_ros next to <prefix>/share/stewart_ros/config,
    # with the interpreter's own prefix elsewhere: the layout colcon installs.
    site = tmp_path / 'lib' / 'python3' / 'site-packages'
    shutil.copytree(ROOT / 'stewart_ros', site / 'stewart_ros',
                    ignore=shutil.ignore_patterns('__pycache__'))
    share = tmp_path / 'share' / 'stewart_ros' / 'config'
    share.mkdir(parents=True)
    (share / 'hexapod.yaml').write_text((CONFIG_DIR / 'hexapod.yaml').read_text())
    code = 'from stewart_ros.configs import default_config; print(default_config())'
    env = dict(os.environ, PYTHONPATH=str(site))
    out = subprocess.run([sys.executable, '-c', code], env=env, cwd=tmp_path,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert Path(out.stdout.strip()) == share / 'hexapod.yaml'


def test_a_missing_file_names_itself():
    try:
        config_path('no-such-file.yaml')
    except FileNotFoundError as err:
        assert 'no-such-file.yaml' in str(err)
    else:
        raise AssertionError('a missing params file was found')
