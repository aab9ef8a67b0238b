# --- poise_learn: the LibTorch networks and training (the data set and the
# evaluation are poise_eval's). ---
add_library(poise_learn STATIC
  src/pose_network.cpp
  src/torch_model.cpp
  src/torch_reference.cpp
  src/training.cpp
  src/torch_kinematics.cpp
)
target_include_directories(poise_learn PUBLIC include PRIVATE src)
target_link_libraries(poise_learn PUBLIC poise_eval ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(poise_learn PRIVATE -Wall -Wextra -Wno-unused-parameter)

if(POISE_WITH_TESTS)
  include(GoogleTest)
  # Every learning test sees the committed fixtures, models and gait reference.
  function(poise_learn_test name)
    add_executable(${name} tests/${name}.cpp)
    target_link_libraries(${name} PRIVATE poise_learn GTest::gtest GTest::gtest_main
                          nlohmann_json::nlohmann_json)
    target_include_directories(${name} PRIVATE src)
    target_compile_definitions(${name} PRIVATE
      POISE_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl"
      POISE_PAPER_MODEL="${PROJECT_SOURCE_DIR}/models/paper_baseline.pmdl"
      POISE_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/native/tests/fixtures"
      POISE_GAIT_REFERENCE="${PROJECT_SOURCE_DIR}/native/paths/gait_reference.json")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
  endfunction()
  poise_learn_test(learn_test)
  poise_learn_test(runtime_test)
  poise_learn_test(gait_test)
endif()
