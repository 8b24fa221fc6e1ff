# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Report (or choose) what the numerical kernels of this Python run on.

``python .ci/numerics_env.py report`` prints the OpenBLAS core of numpy's and scipy's
libraries (as ``OPENBLAS_CORETYPE`` selected it) and numpy's enabled SIMD dispatch targets.
``python .ci/numerics_env.py dispatched`` prints the names to put in
``NPY_DISABLE_CPU_FEATURES`` to turn every enabled dispatch target off: only those, because
numpy refuses (at import) to disable a baseline feature and ignores, with a warning, names
that are not dispatch targets. Their spelling changed in numpy 2.4 (``X86_V3``,
``AVX512_ICL``, ... where 2.0-2.3 had ``AVX2``, ``AVX512F``, ...), hence asking numpy.
"""

import ctypes
import sys

import numpy
import scipy.linalg  # noqa: F401  (loads scipy's OpenBLAS)

try:
    from numpy._core import _multiarray_umath as umath
except ImportError:                         # numpy 1.x
    from numpy.core import _multiarray_umath as umath

CORENAME_SYMBOLS = ('scipy_openblas_get_corename64_', 'scipy_openblas_get_corename',
                    'openblas_get_corename64_', 'openblas_get_corename')


def openblas_cores() -> list:
    """Return ``(library, core)`` of every OpenBLAS loaded in this process (Linux)."""
    try:
        with open('/proc/self/maps') as maps:
            libraries = sorted({line.split()[-1] for line in maps if 'openblas' in line.lower()
                                and line.split()[-1].startswith('/')})
    except OSError:
        return []
    out = []
    for path in libraries:
        library = ctypes.CDLL(path)
        for symbol in CORENAME_SYMBOLS:
            function = getattr(library, symbol, None)
            if function is not None:
                function.restype = ctypes.c_char_p
                out.append((path.rsplit('/', 1)[-1], function().decode()))
                break
    return out


def enabled_dispatch() -> list:
    """Return numpy's dispatch targets that this CPU runs (and that are not disabled)."""
    return [name for name in umath.__cpu_dispatch__ if umath.__cpu_features__.get(name)]


def main(argv) -> int:
    """Print the report or the dispatched feature names; see the module docstring."""
    if argv[1:] == ['dispatched']:
        print(' '.join(enabled_dispatch()))
        return 0
    cores = ', '.join(f'{lib}: {core}' for lib, core in openblas_cores()) or 'unknown'
    print(f'numpy {numpy.__version__}; OpenBLAS cores: {cores}; numpy SIMD dispatch '
          f'enabled: {" ".join(enabled_dispatch()) or "none"} '
          f'(baseline {" ".join(umath.__cpu_baseline__) or "none"})')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
