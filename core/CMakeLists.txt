# rall_core: the geometry and map conventions every other part shares.
add_library(rall_core STATIC
  src/pose2.cpp
  src/map_info.cpp
  src/map_json.cpp
  src/map_image.cpp
  src/map_crop.cpp
)
target_include_directories(rall_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rall_core PUBLIC cxx_std_17)
target_link_libraries(rall_core
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE rall_warnings)
