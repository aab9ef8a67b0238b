"""The compiled `_poise` module, imported only after checking what it was built for.

The build (target `_poise`) copies the module next to this file with
`_poise_build.json`, which records the Python version, extension suffix and
platform it was built for. A module built for another Python cannot be
imported (or crashes Blender), so the record is compared with the running
interpreter first and a mismatch is explained with the command that fixes it.
"""

import importlib
import importlib.machinery
import json
import os
import sys

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
BUILD_RECORD = os.path.join(PACKAGE_DIR, "_poise_build.json")
# A checkout: addon/poise/ inside the repository.
REPO_DIR = os.path.dirname(os.path.dirname(PACKAGE_DIR))

_module = None


class NativeModuleError(RuntimeError):
    """The native module is missing or was built for another Python."""


def running_python():
    return "%d.%d" % sys.version_info[:2]


def rebuild_command():
    """The commands that build the module for the running Python."""
    python = "/usr/bin/python%s" % running_python()
    if not os.path.exists(python):
        python = sys.executable or "python3"
    repo = REPO_DIR if os.path.exists(os.path.join(REPO_DIR, "CMakeLists.txt")) \
        else "<your Poise checkout>"
    return ("cmake -S {repo} -B {repo}/build -DPOISE_PYTHON={python} && "
            "cmake --build {repo}/build -j2 --target _poise").format(repo=repo,
                                                                     python=python)


def check_build_record(record, python=None, suffixes=None, platform=None):
    """Problems (a list of sentences) between a build record and this Python."""
    python = python or running_python()
    suffixes = suffixes if suffixes is not None else importlib.machinery.EXTENSION_SUFFIXES
    platform = platform or sys.platform
    problems = []
    if record.get("python") != python:
        problems.append("it was built for Python %s but Blender runs Python %s"
                        % (record.get("python"), python))
    if record.get("ext_suffix") not in suffixes:
        problems.append("its extension suffix %r is not one this Python loads (%s)"
                        % (record.get("ext_suffix"), ", ".join(suffixes)))
    if record.get("platform") != platform:
        problems.append("it was built for platform %r but this is %r"
                        % (record.get("platform"), platform))
    return problems


# The last load's failure: remembered so that drawing the panel does not
# retry the import on every redraw; retry() forgets it.
_failure = None


def retry():
    """Forgets a remembered failure, so that the next load() tries again."""
    global _failure
    _failure = None


def load():
    """Returns the `_poise` module or raises NativeModuleError saying what to do.
    A failure is remembered (and raised again) until retry()."""
    global _module, _failure
    if _module is not None:
        return _module
    if _failure is not None:
        raise NativeModuleError(_failure)
    try:
        _module = _load()
    except NativeModuleError as e:
        _failure = str(e)
        raise
    return _module


def _load():
    if not os.path.exists(BUILD_RECORD):
        raise NativeModuleError(
            "The Poise native module is not built (no %s). Build it with: %s"
            % (BUILD_RECORD, rebuild_command()))
    try:
        with open(BUILD_RECORD, encoding="utf-8") as f:
            record = json.load(f)
    except (OSError, ValueError) as e:
        raise NativeModuleError("Cannot read %s (%s). Rebuild with: %s"
                                % (BUILD_RECORD, e, rebuild_command())) from e
    problems = check_build_record(record)
    if problems:
        raise NativeModuleError(
            "The Poise native module in %s does not fit this Blender: %s. Rebuild with: %s"
            % (PACKAGE_DIR, "; ".join(problems), rebuild_command()))
    module_file = os.path.join(PACKAGE_DIR, "_poise" + record["ext_suffix"])
    if not os.path.exists(module_file):
        raise NativeModuleError("The Poise native module %s is missing. Build it with: %s"
                                % (module_file, rebuild_command()))
    try:
        module = importlib.import_module(__package__ + "._poise")
    except ImportError as e:
        raise NativeModuleError("Cannot import %s: %s. Rebuild with: %s"
                                % (module_file, e, rebuild_command())) from e
    return module


def status():
    """(ok, message) for the panel, without raising."""
    try:
        module = load()
    except NativeModuleError as e:
        return False, str(e)
    info = module.BUILD_INFO
    return True, "native module %s (Python %s)" % (info["poise_version"], info["python"])
