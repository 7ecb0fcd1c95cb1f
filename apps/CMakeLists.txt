# The `linework` command: one file per subcommand, plus the pipeline function.
file(GLOB lw_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER lw_app_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(lw_app STATIC ${lw_app_sources})
target_link_libraries(lw_app PUBLIC lw_lines lw_shading CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE lw_warnings)
if(LINEWORK_GL)
  target_link_libraries(lw_app PUBLIC lw_gl)
  target_compile_definitions(lw_app PUBLIC LINEWORK_HAVE_GL=1)
endif()
add_executable(linework main.cpp)
target_link_libraries(linework PRIVATE lw_app lw_warnings)
install(TARGETS linework RUNTIME DESTINATION bin)
