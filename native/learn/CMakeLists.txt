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
  foreach(_test learn_test runtime_test gait_test)
    poise_model_test(${_test} poise_learn)
    target_include_directories(${_test} PRIVATE src)  # the LibTorch networks' own headers
  endforeach()
endif()
