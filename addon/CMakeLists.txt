# The Blender add-on: the _poise module (pybind11) and the two installable packages.
#
#   cmake --build build --target _poise            # module + build record into addon/poise/
#   cmake --build build --target addon_zip         # build/poise_addon.zip: Blender 3.x add-on
#   cmake --build build --target addon_extension   # build/poise_extension.zip: Blender 4.2+
#
# The module must be built for the Python Blender runs, not for the first
# python3 on PATH: Python is found from POISE_PYTHON *before* pybind11, so
# pybind11 takes the interpreter found here.
get_filename_component(POISE_REPO_DIR ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(POISE_ADDON_PACKAGE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/poise)

set(Python_EXECUTABLE ${POISE_PYTHON})
find_package(Python 3 COMPONENTS Interpreter Development REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# What the module is built for; the add-on compares this with the running
# Python at import (poise/native.py) and explains a mismatch.
execute_process(
  COMMAND ${Python_EXECUTABLE} -c
    "import sys, sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX') or ''); print(sys.platform)"
  OUTPUT_VARIABLE _poise_python_facts
  OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _poise_python_rc)
if(NOT _poise_python_rc EQUAL 0)
  message(FATAL_ERROR "Could not run ${Python_EXECUTABLE} to learn its extension suffix")
endif()
string(REPLACE "\n" ";" _poise_python_facts "${_poise_python_facts}")
list(GET _poise_python_facts 0 POISE_EXT_SUFFIX)
list(GET _poise_python_facts 1 POISE_PY_PLATFORM)
set(POISE_PY_VERSION "${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}")
message(STATUS "Poise: _poise for Python ${POISE_PY_VERSION} (${Python_EXECUTABLE}), "
               "suffix ${POISE_EXT_SUFFIX}")

pybind11_add_module(_poise ${POISE_REPO_DIR}/native/python/module.cpp
  ${POISE_REPO_DIR}/native/python/target_module.cpp)
# The core only: the module runs the torch-free network runtime and never
# links LibTorch (blend_tests/test_install_zip.py reads its dependencies).
target_link_libraries(_poise PRIVATE poise_core)
target_compile_definitions(_poise PRIVATE
  POISE_VERSION="${PROJECT_VERSION}"
  POISE_EXT_SUFFIX="${POISE_EXT_SUFFIX}")
target_compile_options(_poise PRIVATE -Wall -Wextra)
# The record is generated at configure time and copied next to the module.
set(POISE_BUILD_RECORD ${CMAKE_CURRENT_BINARY_DIR}/_poise_build.json)
file(WRITE ${POISE_BUILD_RECORD} "{
  \"python\": \"${POISE_PY_VERSION}\",
  \"python_executable\": \"${Python_EXECUTABLE}\",
  \"ext_suffix\": \"${POISE_EXT_SUFFIX}\",
  \"platform\": \"${POISE_PY_PLATFORM}\",
  \"poise_version\": \"${PROJECT_VERSION}\",
  \"build_dir\": \"${CMAKE_BINARY_DIR}\"
}
")
add_custom_command(TARGET _poise POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:_poise> ${POISE_ADDON_PACKAGE_DIR}/
  COMMAND ${CMAKE_COMMAND} -E copy ${POISE_BUILD_RECORD} ${POISE_ADDON_PACKAGE_DIR}/
  # The rig's tables as plain Python, from the module (addon/write_rig_tables.py).
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/write_rig_tables.py
          --package-dir ${POISE_ADDON_PACKAGE_DIR}
  COMMENT "Installing the _poise module, _poise_build.json and rig_tables.py into addon/poise/")

# build/poise_addon.zip: poise/ with the module, its record and the default
# model, installable from Blender's preferences (Add-ons > Install...).
set(POISE_ADDON_ZIP ${CMAKE_BINARY_DIR}/poise_addon.zip)
add_custom_target(addon_zip
  COMMAND ${CMAKE_COMMAND}
    -DPACKAGE_DIR=${POISE_ADDON_PACKAGE_DIR}
    -DMODULE_FILE=$<TARGET_FILE:_poise>
    -DBUILD_RECORD=${POISE_BUILD_RECORD}
    -DMODEL_FILE=${POISE_REPO_DIR}/models/poise_default.pmdl
    -DREFERENCE_FILE=${POISE_REPO_DIR}/native/paths/gait_reference.json
    -DSTAGE_DIR=${CMAKE_CURRENT_BINARY_DIR}/zip_stage
    -DZIP_FILE=${POISE_ADDON_ZIP}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/make_zip.cmake
  DEPENDS _poise
  BYPRODUCTS ${POISE_ADDON_ZIP}
  COMMENT "Packing ${POISE_ADDON_ZIP}")

# build/poise_extension.zip: the Blender 4.2+ extension. The module goes in a
# wheel (package poise_native) for the Python it is built for (Blender 4.2 to
# 5.0 all run Python 3.11), listed in the manifest's `wheels`; the model and
# the gait reference inside (addon/make_extension.py).
set(POISE_EXTENSION_ZIP ${CMAKE_BINARY_DIR}/poise_extension.zip)
add_custom_target(addon_extension
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_extension.py
    --package-dir ${POISE_ADDON_PACKAGE_DIR}
    --model ${POISE_REPO_DIR}/models/poise_default.pmdl
    --reference ${POISE_REPO_DIR}/native/paths/gait_reference.json
    --module $<TARGET_FILE:_poise> --record ${POISE_BUILD_RECORD}
    --version ${PROJECT_VERSION}
    --stage ${CMAKE_CURRENT_BINARY_DIR}/extension_stage
    --output ${POISE_EXTENSION_ZIP}
  DEPENDS _poise
  BYPRODUCTS ${POISE_EXTENSION_ZIP}
  COMMENT "Packing ${POISE_EXTENSION_ZIP}")
