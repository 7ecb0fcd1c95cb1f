# libFuzzer targets for the parsers Linework owns (OBJ, PLY, STL, OFF, glTF's node graph, scene
# files) and for the import-to-topology path. clang only; scripts/fuzz.sh configures a separate build folder:
#   CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DLINEWORK_FUZZ=ON -DLINEWORK_SANITIZE=ON \
#     -DLINEWORK_GL=OFF -DLINEWORK_TESTS=OFF
# Seed inputs live in fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LINEWORK_FUZZ needs clang for libFuzzer: configure with CXX=clang++ (scripts/fuzz.sh does)")
endif()

# Coverage feedback from the code under test, not only from the harness.
foreach(library lw_geometry lw_lines)
  target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

function(linework_fuzz_target name source)
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN} lw_warnings)
endfunction()

# glTF goes through assimp after Linework's own node-graph check (geometry/gltf_check.cpp).
foreach(format obj ply stl off gltf)
  linework_fuzz_target(fuzz_${format} fuzz_load_mesh.cpp lw_geometry)
  target_compile_definitions(fuzz_${format} PRIVATE LW_FUZZ_EXTENSION=".${format}")
endforeach()
linework_fuzz_target(fuzz_topology fuzz_topology.cpp lw_lines)
linework_fuzz_target(fuzz_scene fuzz_scene.cpp lw_app)

add_custom_target(fuzz_targets DEPENDS fuzz_obj fuzz_ply fuzz_stl fuzz_off fuzz_gltf fuzz_topology fuzz_scene)
