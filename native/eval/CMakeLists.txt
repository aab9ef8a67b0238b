# --- poise_eval: the data set, evaluation, gait evaluation, rollout tracks
# and the gait envelope. Uses poise_core only: never links LibTorch, so
# `poise generate`, `eval`, `reference` and `com` build without it. ---
add_library(poise_eval STATIC
  src/dataset.cpp
  src/evaluation.cpp
  src/rollout_tracks.cpp
  src/gait_evaluation.cpp
  src/envelope.cpp
)
target_include_directories(poise_eval PUBLIC include PRIVATE src)
target_link_libraries(poise_eval PUBLIC poise_core PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(poise_eval PRIVATE -Wall -Wextra)

if(POISE_WITH_TESTS)
  include(GoogleTest)
  # Every evaluation test sees the committed fixtures, models and gait reference.
  function(poise_eval_test name)
    add_executable(${name} tests/${name}.cpp)
    target_link_libraries(${name} PRIVATE poise_eval GTest::gtest GTest::gtest_main
                          nlohmann_json::nlohmann_json)
    target_compile_definitions(${name} PRIVATE
      POISE_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/models/poise_default.pmdl"
      POISE_PAPER_MODEL="${PROJECT_SOURCE_DIR}/models/paper_baseline.pmdl"
      POISE_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/native/tests/fixtures"
      POISE_GAIT_REFERENCE="${PROJECT_SOURCE_DIR}/native/paths/gait_reference.json")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
  endfunction()
  poise_eval_test(evaluation_test)
  poise_eval_test(envelope_test)
endif()
