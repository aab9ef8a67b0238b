"""Register, unregister and register again: nothing leaks, nothing is left behind."""

import sys

import bpy

sys.path.insert(0, __import__("os").path.dirname(__file__))
import poise_test_support as support  # noqa: E402

OPERATORS = ("add_com_rig", "bake", "extract_com", "import_bvh")


def registered():
    return {
        "operators": [hasattr(bpy.types, "POISE_OT_" + name) for name in OPERATORS],
        "panel": hasattr(bpy.types, "POISE_PT_main"),
        "object_props": hasattr(bpy.types.Object, "poise"),
        "scene_props": hasattr(bpy.types.Scene, "poise"),
    }


def main():
    args = support.parse_args()
    poise = support.enable_addon(args)
    state = registered()
    support.check(all(state["operators"]) and state["panel"] and state["object_props"]
                  and state["scene_props"], "after register: %r" % state)
    for name in OPERATORS:
        support.check(hasattr(bpy.ops.poise, name), "bpy.ops.poise.%s missing" % name)
    menu_draw_funcs = len(bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize())

    poise.unregister()
    state = registered()
    support.check(not any(state["operators"]) and not state["panel"]
                  and not state["object_props"] and not state["scene_props"],
                  "after unregister something is left: %r" % state)
    support.check(len(bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize())
                  == menu_draw_funcs - 1, "the import menu entry was not removed")

    poise.register()
    state = registered()
    support.check(all(state["operators"]) and state["panel"], "after re-register: %r" % state)
    support.check(len(bpy.types.TOPBAR_MT_file_import._dyn_ui_initialize())
                  == menu_draw_funcs, "the import menu entry is registered twice")
    # The panel draws (without the native module it shows how to build it).
    bpy.ops.poise.add_com_rig.poll()

    # The rig tables of the Python side match the core's.
    from poise import rig_math
    module = support.require_native(args)
    support.check(tuple(module.rig_joint_names()) == rig_math.JOINTS, "joint names differ")
    support.check(tuple(module.rig_parents()) == rig_math.PARENTS, "parents differ")
    support.check(tuple(module.rig_tail_children()) == rig_math.TAIL_CHILDREN,
                  "tail children differ")
    support.check(tuple(module.rig_masses()) == rig_math.MASSES, "masses differ")
    info = module.BUILD_INFO
    support.check(info["python"] == "%d.%d" % sys.version_info[:2],
                  "module built for Python %s" % info["python"])
    poise.unregister()
    print("OK: register/unregister/register")


main()
