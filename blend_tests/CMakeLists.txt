# Blend tests: each script runs in a headless Blender from factory settings.
#
#   blender -b --factory-startup --python-exit-code 1 --python TEST -- ARGS
#
# Tests that need the model print "SKIP: ..." and pass when it is missing.
find_program(POISE_BLENDER blender)
if(NOT POISE_BLENDER)
  message(STATUS "blender not found: the blend tests are not registered")
  return()
endif()

get_filename_component(_repo ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(POISE_BLEND_MODEL ${_repo}/models/poise_default.pmdl CACHE FILEPATH
    "Model the blend tests bake with")
set(_args --model ${POISE_BLEND_MODEL} --addon-dir ${_repo}/addon)
if(TARGET _poise)
  # The module is part of this build: its absence is a failure, not a skip.
  list(APPEND _args --native-required)
endif()

function(poise_blend_test name script)
  add_test(NAME ${name}
    COMMAND ${POISE_BLENDER} -b --factory-startup --python-exit-code 1
            --python ${CMAKE_CURRENT_SOURCE_DIR}/${script} -- ${_args} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS blend TIMEOUT 600
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
endfunction()

poise_blend_test(blend_register test_register.py)
poise_blend_test(blend_operator_errors test_operator_errors.py)
poise_blend_test(blend_bake_scene test_bake_scene.py)
poise_blend_test(blend_import_extract test_import_extract.py)
poise_blend_test(blend_facing test_facing.py)
poise_blend_test(blend_bake_cancel test_bake_cancel.py)
if(TARGET addon_zip)
  # Installs into a scratch user scripts folder, never the user's own.
  set(_scripts ${CMAKE_CURRENT_BINARY_DIR}/user_scripts)
  poise_blend_test(blend_install_zip test_install_zip.py --zip ${CMAKE_BINARY_DIR}/poise_addon.zip)
  set_tests_properties(blend_install_zip PROPERTIES
    ENVIRONMENT "BLENDER_USER_SCRIPTS=${_scripts}"
    FIXTURES_REQUIRED "poise_user_scripts;poise_fresh_zip")
  add_test(NAME blend_install_zip_setup
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_scripts})
  set_tests_properties(blend_install_zip_setup PROPERTIES FIXTURES_SETUP poise_user_scripts)
  # The zip under test is packed from this build, never one an earlier
  # install left behind.
  add_test(NAME addon_zip_pack
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target addon_zip)
  set_tests_properties(addon_zip_pack PROPERTIES FIXTURES_SETUP poise_fresh_zip)
endif()

# Esc in a real window: Blender under a virtual X server with simulated
# events. Needs xvfb-run (Debian package xvfb); skipped without it.
find_program(POISE_XVFB_RUN xvfb-run)
if(POISE_XVFB_RUN)
  add_test(NAME blend_window_bake_esc
    COMMAND ${POISE_XVFB_RUN} -a -s "-screen 0 1024x700x24"
            ${POISE_BLENDER} --factory-startup --enable-event-simulate
            --python ${CMAKE_CURRENT_SOURCE_DIR}/window_bake_esc.py -- ${_args})
  set_tests_properties(blend_window_bake_esc PROPERTIES LABELS blend TIMEOUT 300
                       SKIP_REGULAR_EXPRESSION "SKIP: ")
else()
  message(STATUS "xvfb-run not found: the windowed Esc test is not registered (apt install xvfb)")
endif()
