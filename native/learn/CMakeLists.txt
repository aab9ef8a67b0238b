# --- poise_learn: data set, networks, training, generation (LibTorch). ---
add_library(poise_learn STATIC
  src/pose_features.cpp
  src/pose_network.cpp
  src/model.cpp
  src/dataset.cpp
  src/training.cpp
  src/motion_generator.cpp
  src/evaluation.cpp
)
target_include_directories(poise_learn PUBLIC include PRIVATE src)
target_link_libraries(poise_learn PUBLIC poise_core ${TORCH_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(poise_learn PRIVATE -Wall -Wextra -Wno-unused-parameter)
