# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Console scripts of the suite in processes of their own: start, watch the output, signal."""

import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

from support.mechanisms import ROOT

LOG_DIR = ROOT / 'build' / 'ros_log' / 'processes'
#: What a clean process never prints.
UNCLEAN = re.compile(r'Traceback|\[FATAL\]|Exception in .* callback')


def console_script(name: str) -> list:
    """Return the command of a console script: the installed one, else its entry point."""
    path = Path(sys.executable).parent / name
    if path.exists():
        return [str(path)]
    text = (ROOT / 'setup.py').read_text()
    module = re.search(rf"'{name} = ([\w.]+):main'", text).group(1)
    return [sys.executable, '-c', f'import sys; from {module} import main; sys.exit(main())']


def environment() -> dict:
    """Return the environment of a child: this run's domain, loopback, logs under build/."""
    LOG_DIR.mkdir(parents=True, exist_ok=True)
    return dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                ROS_DOMAIN_ID=os.environ['ROS_DOMAIN_ID'], ROS_LOG_DIR=str(LOG_DIR),
                PYTHONUNBUFFERED='1', PYTHONFAULTHANDLER='1')


class NodeProcess:
    """
    One console script running in its own process, its output in a file.

    :param name: console script (``ik_node``, ``stewart_bringup``, ...).
    :param args: its arguments.
    :param tag: name of the output file under ``build/ros_log/processes``.
    """

    def __init__(self, name: str, args, tag: str = None):
        self.name = name
        self.path = LOG_DIR / f'{tag or name}.out'
        LOG_DIR.mkdir(parents=True, exist_ok=True)
        with open(self.path, 'wb') as out:
            self.process = subprocess.Popen(console_script(name) + list(args), cwd=ROOT,
                                            env=environment(), stdout=out,
                                            stderr=subprocess.STDOUT)

    def output(self) -> str:
        """Return everything the process printed so far."""
        return self.path.read_text(errors='replace')

    def alive(self) -> bool:
        """Tell whether the process still runs."""
        return self.process.poll() is None

    def wait_for_output(self, pattern: str, timeout: float = 30.0) -> bool:
        """Wait until the output matches ``pattern`` (regex) or the process ends."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if re.search(pattern, self.output()):
                return True
            if not self.alive():
                break
            time.sleep(0.02)
        return bool(re.search(pattern, self.output()))

    def stop(self, signum=signal.SIGINT, timeout: float = 10.0):
        """
        Send ``signum`` (None: none, already sent) and wait; kill after ``timeout`` s.

        A process that does not end in time gets SIGABRT first, so that its output shows
        where every thread was (the Python fault handler is on in the children).

        :returns: the exit code, or None when the process had to be killed.
        """
        if self.alive():
            if signum is not None:
                self.process.send_signal(signum)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.process.send_signal(signal.SIGABRT)
                try:
                    self.process.wait(timeout=3.0)
                except subprocess.TimeoutExpired:
                    self.process.kill()
                    self.process.wait(timeout=timeout)
                return None
        return self.process.returncode


def unclean_end(process: NodeProcess, code) -> str:
    """Return '' for a clean end (exit code 0, nothing unclean printed), else what was wrong."""
    text = process.output()
    if code == 0 and not UNCLEAN.search(text):
        return ''
    return f'{process.name}: exit code {code} (None: killed after the timeout):\n{text[-4000:]}'
