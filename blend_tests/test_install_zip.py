"""Installing build/poise_addon.zip through Blender's preferences works:
the add-on enables from the user scripts folder and finds its packaged model.
Run with BLENDER_USER_SCRIPTS pointing at an empty folder (CTest does)."""

import os
import sys

import addon_utils
import bpy

sys.path.insert(0, os.path.dirname(__file__))
import poise_test_support as support  # noqa: E402


def main():
    args = support.parse_args(lambda p: p.add_argument("--zip", required=True))
    if not os.path.exists(args.zip):
        support.skip("%s is not built (cmake --build build --target addon_zip)" % args.zip)
    user_scripts = os.environ.get("BLENDER_USER_SCRIPTS")
    installed = os.path.join(user_scripts or "", "addons", "poise")
    support.check(bool(user_scripts) and not os.path.exists(installed),
                  "set BLENDER_USER_SCRIPTS to an empty scratch folder: this test installs "
                  "into it")
    os.makedirs(os.path.join(user_scripts, "addons"), exist_ok=True)
    support.check(bpy.ops.preferences.addon_install(filepath=args.zip) == {'FINISHED'},
                  "addon_install failed")
    addon_utils.modules_refresh()
    bpy.ops.preferences.addon_enable(module="poise")
    import poise
    from poise import core, native
    support.check(poise.__file__.startswith(user_scripts),
                  "enabled %s instead of the installed copy" % poise.__file__)
    support.check(native.load() is not None, "native module")
    model = core.default_model_path()
    support.check(model.startswith(os.path.dirname(poise.__file__)) and os.path.exists(model),
                  "the packaged model is not used: %s" % model)
    support.check(bpy.ops.poise.add_com_rig() == {'FINISHED'}, "add_com_rig failed")
    bpy.ops.preferences.addon_disable(module="poise")
    print("OK: zip install (%s)" % os.path.dirname(poise.__file__))


main()
