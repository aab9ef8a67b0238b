# --- poise_learn: data set, LibTorch networks, training, evaluation. ---
add_library(poise_learn STATIC
  src/pose_network.cpp
  src/torch_model.cpp
  src/torch_reference.cpp
  src/dataset.cpp
  src/training.cpp
  src/evaluation.cpp
  src/torch_kinematics.cpp
  src/rollout_tracks.cpp
  src/gait_evaluation.cpp
)
target_include_directories(poise_learn PUBLIC include PRIVATE src)
target_link_libraries(poise_learn PUBLIC poise_core ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(poise_learn PRIVATE -Wall -Wextra -Wno-unused-parameter)

if(POISE_WITH_TESTS)
  include(GoogleTest)
  add_executable(learn_test tests/learn_test.cpp)
  target_link_libraries(learn_test PRIVATE poise_learn GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(learn_test PRIVATE src)
  target_compile_definitions(learn_test PRIVATE
    POISE_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/native/tests/fixtures")
  gtest_discover_tests(learn_test DISCOVERY_TIMEOUT 120)

  add_executable(runtime_test tests/runtime_test.cpp)
  target_link_libraries(runtime_test PRIVATE poise_learn GTest::gtest GTest::gtest_main)
  target_include_directories(runtime_test PRIVATE src)
  target_compile_definitions(runtime_test PRIVATE
    POISE_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl"
    POISE_PAPER_MODEL="${PROJECT_SOURCE_DIR}/models/paper_baseline.pmdl")
  gtest_discover_tests(runtime_test DISCOVERY_TIMEOUT 120)

  add_executable(evaluation_test tests/evaluation_test.cpp)
  target_link_libraries(evaluation_test PRIVATE poise_learn GTest::gtest GTest::gtest_main)
  target_include_directories(evaluation_test PRIVATE src)
  target_compile_definitions(evaluation_test PRIVATE
    POISE_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/native/tests/fixtures")
  gtest_discover_tests(evaluation_test DISCOVERY_TIMEOUT 120)

  add_executable(gait_test tests/gait_test.cpp)
  target_link_libraries(gait_test PRIVATE poise_learn GTest::gtest GTest::gtest_main)
  target_include_directories(gait_test PRIVATE src)
  target_compile_definitions(gait_test PRIVATE
    POISE_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl"
    POISE_PAPER_MODEL="${PROJECT_SOURCE_DIR}/models/paper_baseline.pmdl"
    POISE_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/native/tests/fixtures"
    POISE_GAIT_REFERENCE="${PROJECT_SOURCE_DIR}/native/paths/gait_reference.json")
  gtest_discover_tests(gait_test DISCOVERY_TIMEOUT 120)
endif()
