# --- poise_core: BVH, rig, kinematics, retargeting, the model and generation
# (the torch-free network runtime). Never links LibTorch. ---
add_library(poise_core STATIC
  src/bvh_reader.cpp
  src/bvh_writer.cpp
  src/rig.cpp
  src/rotation.cpp
  src/kinematics.cpp
  src/center_of_mass.cpp
  src/joint_map.cpp
  src/joint_name.cpp
  src/source_skeleton.cpp
  src/units.cpp
  src/bvh_files.cpp
  src/retarget.cpp
  src/bind_pose.cpp
  src/resample.cpp
  src/rig_bvh.cpp
  src/clip_ops.cpp
  src/motion_metrics.cpp
  src/gait_metrics.cpp
  src/path_filter.cpp
  src/keyed_path.cpp
  src/leg_ik.cpp
  src/com_constraint.cpp
  src/contacts.cpp
  src/seam_blend.cpp
  src/foot_planting.cpp
  src/footstep_plan.cpp
  src/foot_lock.cpp
  src/crouch_variant.cpp
  src/pose_features.cpp
  src/gait_phase.cpp
  src/history_window.cpp
  src/model.cpp
  src/network_kernels.cpp
  src/network_runtime.cpp
  src/motion_generator.cpp
  src/target_skeleton.cpp
  src/target_map.cpp
  src/target_binding.cpp
  src/target_retarget.cpp
  src/target_feet.cpp
  src/target_bvh.cpp
  src/gait_reference.cpp
)
target_include_directories(poise_core PUBLIC include PRIVATE src)
target_link_libraries(poise_core PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(poise_core PRIVATE -Wall -Wextra)

# --- the `poise` command line ---
add_executable(poise
  cli/main.cpp
  cli/command_inspect.cpp
  cli/command_retarget.cpp
  cli/command_com.cpp
  cli/command_fidelity.cpp
)
target_include_directories(poise PRIVATE cli)
target_link_libraries(poise PRIVATE poise_core CLI11::CLI11 nlohmann_json::nlohmann_json)
if(POISE_WITH_TORCH)
  add_subdirectory(learn)
  target_sources(poise PRIVATE
    cli/command_train.cpp
    cli/command_generate.cpp
    cli/command_eval.cpp
    cli/command_reference.cpp
    cli/command_bench.cpp
    cli/gait_track.cpp
    cli/default_model.cpp
    cli/com_csv.cpp
  )
  target_compile_definitions(poise PRIVATE POISE_WITH_TORCH
    POISE_SOURCE_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl"
    POISE_SOURCE_PATHS="${PROJECT_SOURCE_DIR}/native/paths")
  target_link_libraries(poise PRIVATE poise_learn)
  # `cmake --install build` puts the CLI on the PATH with the model beside it.
  install(FILES ${PROJECT_SOURCE_DIR}/models/poise_default.pmdl
                ${PROJECT_SOURCE_DIR}/native/paths/suite.json
                ${PROJECT_SOURCE_DIR}/native/paths/gait_reference.json
          DESTINATION share/poise)
endif()
install(TARGETS poise RUNTIME DESTINATION bin)

add_executable(poise_bench_bvh bench/bench_bvh_parse.cpp)
target_link_libraries(poise_bench_bvh PRIVATE poise_core)
add_executable(poise_bench_kernels bench/bench_kernels.cpp)
target_link_libraries(poise_bench_kernels PRIVATE poise_core)
target_include_directories(poise_bench_kernels PRIVATE src)
target_compile_definitions(poise_bench_kernels PRIVATE
  POISE_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl")

if(POISE_WITH_TESTS)
  add_subdirectory(tests)
endif()
if(POISE_WITH_FUZZ)
  add_subdirectory(fuzz)
endif()
