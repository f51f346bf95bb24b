# rall_sim: renders radar sweeps of a map (radar/) and generates procedural worlds (world/).
add_library(rall_sim STATIC
  radar/sim_params.cpp
  radar/sim_world.cpp
  radar/route_corridor.cpp
  radar/radar_simulator.cpp
  radar/speckle_field.cpp
  world/world_generator.cpp
  world/world_params.cpp
  world/world_layout.cpp
  world/world_clutter.cpp
  world/world_route.cpp
  world/world_drive.cpp
  world/world_render.cpp
)
target_include_directories(rall_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rall_sim PUBLIC rall_core PRIVATE rall_warnings)
