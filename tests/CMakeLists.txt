# One GoogleTest binary per source folder, run by CTest as a few shards of its TESTs (see
# linework_test_folder below; `ctest -R test_lines` runs one folder).
find_package(GTest REQUIRED)
add_library(lw_testing STATIC support/test_support.cpp support/stroke_fixtures.cpp support/analytic_torus.cpp
  support/test_meshes.cpp)
target_include_directories(lw_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lw_testing PUBLIC lw_geometry lw_shading GTest::gtest PRIVATE lw_warnings)
# Absolute paths only in test_support.cpp (see test_support.h), so ccache serves every other test
# file to a clone at another path.
target_compile_definitions(lw_testing PRIVATE LINEWORK_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
  LINEWORK_BINARY="$<TARGET_FILE:linework>" LINEWORK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(linework_test_folder folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} lw_testing GTest::gtest_main lw_warnings)
  # Tests that run the command need it built; the library tests do not wait for it.
  if(folder STREQUAL "apps")
    add_dependencies(${target} linework)
    if(TARGET linework-gl)
      add_dependencies(${target} linework-gl)  # `linework preview` and `compare` run it
    endif()
  endif()
  # CTest runs each binary in a few gtest shards, both cores busy, rather than one process per
  # TEST (whose fixtures, such as the generated corpus, would be rebuilt each time). A failing
  # shard's output names the failing tests.
  set(shards 3)
  math(EXPR last "${shards} - 1")
  foreach(shard RANGE ${last})
    add_test(NAME ${target}.shard${shard} COMMAND ${target} --gtest_brief=1)
    set_tests_properties(${target}.shard${shard} PROPERTIES TIMEOUT 600
      ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${shard}")
  endforeach()
endfunction()

linework_test_folder(geometry lw_geometry)
linework_test_folder(lines lw_lines)
linework_test_folder(shading lw_shading)
linework_test_folder(apps lw_app)
if(LINEWORK_GL)
  linework_test_folder(gl lw_gl)
endif()

# The sanitizer run (scripts/sanitize.sh) needs only the bad-input corpus of the command's
# tests: a binary of just those files builds in a third of the time of test_apps.
if(LINEWORK_SANITIZE)
  file(GLOB bad_input_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/test_bad_input*.cpp)
  add_executable(test_bad_input ${bad_input_sources})
  target_link_libraries(test_bad_input PRIVATE lw_app lw_testing GTest::gtest_main lw_warnings)
  add_dependencies(test_bad_input linework)
  if(TARGET linework-gl)
    add_dependencies(test_bad_input linework-gl)
  endif()
endif()

# The installed C++ package: install into a temporary prefix, build examples/consumer against
# it, check its SVG of a cube (tests/package/test_consumer.py).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME package.consumer
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/test_consumer.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(package.consumer PROPERTIES TIMEOUT 600)
endif()
# The man pages, the bash completion and the scene schema agree with the command
# (tests/package/test_cli_files.py).
if(Python3_Interpreter_FOUND)
  if(HELP2MAN_PROGRAM)
    set(_lw_man 1)
  else()
    set(_lw_man 0)
  endif()
  add_test(NAME package.cli_files
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/test_cli_files.py ${CMAKE_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} $<TARGET_FILE:linework> ${_lw_man})
  set_tests_properties(package.cli_files PROPERTIES TIMEOUT 120)
  # The .deb packages: runtime dependencies only, none of the GL path's in linework's
  # (tests/package/test_deb.py); needs dpkg-shlibdeps (dpkg-dev, in build-essential).
  find_program(DPKG_SHLIBDEPS_PROGRAM dpkg-shlibdeps)
  if(DPKG_SHLIBDEPS_PROGRAM AND LINEWORK_GL)
    add_test(NAME package.deb
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/test_deb.py ${CMAKE_BINARY_DIR} $<TARGET_FILE:linework>)
    set_tests_properties(package.deb PROPERTIES TIMEOUT 300)
  endif()
endif()
# The Blender add-on: its camera conversion in plain Python, and the add-on itself in headless
# Blender when Debian's blender is installed (tests/blender/test_addon.py).
if(Python3_Interpreter_FOUND)
  add_test(NAME blender.camera
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_addon.py ${PROJECT_SOURCE_DIR} $<TARGET_FILE:linework>)
  find_program(BLENDER_PROGRAM blender)
  if(BLENDER_PROGRAM)
    add_test(NAME blender.addon
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/blender/test_addon.py ${PROJECT_SOURCE_DIR}
        $<TARGET_FILE:linework> ${BLENDER_PROGRAM})
    set_tests_properties(blender.addon PROPERTIES TIMEOUT 300)
  endif()
endif()
if(LINEWORK_PYTHON)
  add_test(NAME python.linework COMMAND ${Python3_EXECUTABLE} -m unittest -v test_linework
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.linework PROPERTIES TIMEOUT 600 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
