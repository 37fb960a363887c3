"""Finds a Python that has what rubble's plot scripts import (numpy, h5py, matplotlib; scipy for
some), so that the scripts start with `#!/usr/bin/env python3` and still work where the first
python3 on PATH is another one (a pyenv or conda Python without h5py). Used as

    import rubble_python; rubble_python.require("numpy", "h5py", "matplotlib")

before the imports. If this interpreter lacks a module, the script is re-executed with the first of
$RUBBLE_PYTHON, /usr/bin/python3, /usr/local/bin/python3 and python3 on PATH that has them all, or
it stops with one line that says what to install.
"""
import importlib.util
import os
import shutil
import subprocess
import sys


def _has(python, modules):
    try:
        return subprocess.run([python, "-c", "import " + ", ".join(modules)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, timeout=60).returncode == 0
    except (OSError, subprocess.SubprocessError):
        return False


def require(*modules):
    if all(importlib.util.find_spec(m) is not None for m in modules):
        return
    here = os.path.realpath(sys.executable)
    if not os.environ.get("RUBBLE_PYTHON_REEXEC"):
        for candidate in (os.environ.get("RUBBLE_PYTHON"), "/usr/bin/python3", "/usr/local/bin/python3",
                          shutil.which("python3")):
            if candidate and os.access(candidate, os.X_OK) and os.path.realpath(candidate) != here \
                    and _has(candidate, modules):
                env = dict(os.environ, RUBBLE_PYTHON_REEXEC="1")
                os.execve(candidate, [candidate, os.path.abspath(sys.argv[0])] + sys.argv[1:], env)
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    sys.exit(f"{os.path.basename(sys.argv[0])}: needs the Python modules {', '.join(missing)} "
             f"(Debian: apt install {' '.join('python3-' + m for m in missing)}; or set RUBBLE_PYTHON "
             f"to a python3 that has them)")
