# rall_core: the geometry and map conventions every other part shares.
add_library(rall_core STATIC
  src/allocator_tuning.cpp
  src/progress.cpp
  src/png_write.cpp
  src/radar/polar_scan.cpp
  src/pose2.cpp
  src/state_json.cpp
  src/map_info.cpp
  src/map_json.cpp
  src/map_image.cpp
  src/map_crop.cpp
  src/map_crop_reference.cpp
  src/safetensors.cpp
  src/npy.cpp
  src/model_config.cpp
  src/model_inputs.cpp
  src/model_file_config.cpp
  src/inference_options.cpp
  src/odometry/radar_features.cpp
  src/odometry/icp.cpp
  src/odometry/odometry_guards.cpp
  src/odometry/radar_odometry.cpp
  src/odometry/radar_odometry_params.cpp
  src/tracking/offset_volume.cpp
  src/tracking/track_checkpoint.cpp
  src/tracking/scan_fault.cpp
  src/filter/particle_filter.cpp
)
target_include_directories(rall_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rall_core PUBLIC cxx_std_17)
target_link_libraries(rall_core
  PUBLIC rall_base Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  PRIVATE rall_warnings)

if(RALL_FUZZ)
  return()  # the fuzz build (tests/fuzz) takes the torch-free libraries only
endif()

# rall_core_nn: the LibTorch part of the engine (networks, weights). Its headers include
# <torch/torch.h>; a precompiled header keeps the 2-core build bearable.
add_library(rall_core_nn STATIC
  src/nn/unet.cpp
  src/nn/onednn_unet.cpp
  src/nn/onednn_int8_patch.cpp
  src/nn/patch_gather_s8.cpp
  src/nn/embedding.cpp
  src/nn/weights.cpp
  src/nn/embed.cpp
  src/nn/cost_volume_grid.cpp
  src/nn/cost_volume_reference.cpp
  src/nn/cost_volume_fast.cpp
  src/nn/patch_net.cpp
  src/nn/patch_gather.cpp
  src/nn/offset_distribution.cpp
  src/nn/rall_net.cpp
  src/nn/inference_net.cpp
  src/filter/kalman_filter.cpp
  src/training/training_options.cpp
  src/training/training_samples.cpp
  src/training/checkpoint.cpp
  src/training/trainer.cpp
  src/training/optimizer.cpp
  src/training/training_steps.cpp
  src/training/validation.cpp
  src/filter/kalman_tracker.cpp
  src/tracking/measurement_model.cpp
  src/tracking/offset_search.cpp
  src/tracking/pose_tracker.cpp
  src/tracking/track_sequence.cpp
)
target_include_directories(rall_core_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rall_core_nn PUBLIC rall_core ${TORCH_LIBRARIES} PRIVATE rall_warnings)
target_precompile_headers(rall_core_nn PRIVATE <torch/torch.h>)
# at::parallel_for is an inline OpenMP region: code calling it must be compiled with OpenMP,
# or it silently runs on one thread. Only the cost volume's kernels need it (and skip the
# precompiled header, which is built without it). With GCC they also let the vectoriser use
# AVX2 gathers in their multiversioned loops (generic tuning never emits them).
find_package(OpenMP REQUIRED COMPONENTS CXX)
set(RALL_COST_VOLUME_FLAGS ${OpenMP_CXX_FLAGS})
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND RALL_COST_VOLUME_FLAGS -mtune-ctrl=use_gather)
endif()
set_source_files_properties(src/nn/cost_volume_fast.cpp src/nn/patch_gather.cpp PROPERTIES
  COMPILE_OPTIONS "${RALL_COST_VOLUME_FLAGS}" SKIP_PRECOMPILE_HEADERS ON)
target_link_libraries(rall_core_nn PRIVATE ${OpenMP_CXX_LIBRARIES} DNNL::dnnl)
