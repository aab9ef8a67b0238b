"""The shipped model and the captured gait reference: where they are, and loading them.

The one place that knows where the add-on's model file is (default_model_path:
inside the package of a zip or extension install, else in the checkout's
models/); a loaded model is kept while its file is unchanged, until
forget_models() (on unregister). _native() gives every module that
generates or measures the native module, or raises the PoiseError that says
how to build it.

May use: native, rig_armature (PoiseError) and bpy.path; no other Poise module.
"""

import os

import bpy

from . import native
from .rig_armature import PoiseError

MODEL_NAME = "poise_default.pmdl"
REFERENCE_NAME = "gait_reference.json"


def default_model_path():
    """The shipped model: inside the package (zip install) or in the checkout."""
    packaged = os.path.join(native.PACKAGE_DIR, "models", MODEL_NAME)
    if os.path.exists(packaged):
        return packaged
    return os.path.join(native.REPO_DIR, "models", MODEL_NAME)


def gait_reference():
    """The captured gait reference (native/paths/gait_reference.json, also in
    the zip) as a _poise.GaitReference, the code `poise eval`'s gait bars
    use; None when it is missing."""
    for path in (os.path.join(native.PACKAGE_DIR, REFERENCE_NAME),
                 os.path.join(native.REPO_DIR, "native", "paths", REFERENCE_NAME)):
        if os.path.exists(path):
            return _native().GaitReference.load(path)
    return None


def _native():
    try:
        return native.load()
    except native.NativeModuleError as e:
        raise PoiseError(str(e)) from e


_model_cache = {}


def forget_models():
    """Drops the cached models (on unregister)."""
    _model_cache.clear()


def load_model(path=""):
    """The model at `path` (default: the shipped one), cached while the file
    is unchanged."""
    module = _native()
    path = bpy.path.abspath(path) if path else default_model_path()
    if not os.path.exists(path):
        raise PoiseError("Model file %s is missing: set the model path in the Poise panel "
                         "(or train/copy the default model there)" % path)
    key = (os.path.abspath(path), os.path.getmtime(path))
    model = _model_cache.get(key)
    if model is None:
        try:
            model = module.Model(path)
        except ValueError as e:
            raise PoiseError("Cannot use the model: %s" % e) from e
        _model_cache.clear()
        _model_cache[key] = model
    return model
