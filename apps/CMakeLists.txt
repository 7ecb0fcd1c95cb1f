# The `linework` command: one file per subcommand, plus the pipeline function. The OpenGL
# commands (gl/: preview, compare, --backend gl) go into linework-gl, a program of its own, so
# that `linework` links no GL, EGL, GLFW or X11 library and runs on a headless node without them.
file(GLOB lw_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER lw_app_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(lw_app STATIC ${lw_app_sources})
target_link_libraries(lw_app PUBLIC lw_lines lw_shading CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE lw_warnings)
add_executable(linework main.cpp)
target_link_libraries(linework PRIVATE lw_app lw_warnings)
install(TARGETS linework RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
if(LINEWORK_GL)
  add_executable(linework-gl gl/gl_main.cpp gl/preview.cpp gl/compare.cpp)
  target_compile_definitions(linework-gl PRIVATE LINEWORK_HAVE_GL=1)
  target_link_libraries(linework-gl PRIVATE lw_app lw_gl lw_warnings)
  # `linework` runs it from its own folder.
  install(TARGETS linework-gl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT gl)
endif()
# Bash completion: commands and option values listed, options read from --help when completing.
install(FILES completion/linework.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  RENAME linework COMPONENT runtime)
# Man pages from --help (help2man, a Debian package), when it is there: linework(1) for the
# commands, linework-render(1) for every render option.
find_program(HELP2MAN_PROGRAM help2man)
if(HELP2MAN_PROGRAM)
  set(_lw_man_pages ${CMAKE_CURRENT_BINARY_DIR}/linework.1 ${CMAKE_CURRENT_BINARY_DIR}/linework-render.1)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/linework.1
    COMMAND ${HELP2MAN_PROGRAM} --no-info --name "exact line drawings and NPR shading from triangle meshes"
      --output ${CMAKE_CURRENT_BINARY_DIR}/linework.1 $<TARGET_FILE:linework>
    DEPENDS linework VERBATIM)
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/linework-render.1
    COMMAND ${HELP2MAN_PROGRAM} --no-info --name "draw a mesh: exact lines over shading, to PNG, TIFF, EXR, JPEG, SVG or PDF"
      "--help-option=render --help" --output ${CMAKE_CURRENT_BINARY_DIR}/linework-render.1 $<TARGET_FILE:linework>
    # help2man names the page after the program (--version): this one is the render command's.
    COMMAND sed -i -e "s/^\\.TH LINEWORK /.TH LINEWORK-RENDER /" -e "s/^linework \\\\- /linework-render \\\\- /"
      ${CMAKE_CURRENT_BINARY_DIR}/linework-render.1
    DEPENDS linework VERBATIM)
  add_custom_target(linework_man ALL DEPENDS ${_lw_man_pages})
  install(FILES ${_lw_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
endif()
