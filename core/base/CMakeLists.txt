# rall_base: the foundation every library links (core, metrics, datasets): the input-error type,
# atomic writes, the strict JSON reader and the random generator. No geometry; nothing but the
# standard library and nlohmann-json.
add_library(rall_base STATIC
  src/input_error.cpp
  src/atomic_write.cpp
  src/json_reader.cpp
)
target_include_directories(rall_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rall_base PUBLIC cxx_std_17)
# Linked into the Python module (a shared object) as well as the executables.
set_target_properties(rall_base PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(rall_base PUBLIC nlohmann_json::nlohmann_json PRIVATE rall_warnings)
