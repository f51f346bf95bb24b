# bench/: Google Benchmark binary build/bin/rall_bench. Measures; never asserts.
add_executable(rall_bench
  bench_main.cpp
  bench_metrics.cpp
  bench_cost_volume.cpp
  bench_model.cpp
  bench_conv_layers.cpp
  onednn_conv_layer.cpp
  bench_roofline.cpp
  bench_datasets.cpp
  bench_simulator.cpp
  bench_map_crop.cpp
  bench_odometry.cpp
)
target_link_libraries(rall_bench PRIVATE rall_tools_lib rall_metrics rall_core_nn benchmark::benchmark DNNL::dnnl rall_warnings)
target_compile_definitions(rall_bench PRIVATE RALL_SHARED_DATA_DIR="${RALL_SHARED_DATA_DIR}")
target_precompile_headers(rall_bench PRIVATE <torch/torch.h>)
