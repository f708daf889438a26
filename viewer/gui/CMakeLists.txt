# buffy_gui: the GLFW + Dear ImGui application on top of the session (`buffy view`).
add_library(buffy_gui STATIC
  app.cpp
  app_state.cpp
  theme.cpp
  texture.cpp
  image_panel.cpp
  source_panel.cpp
  inspector_panel.cpp
  object_panel.cpp
  alias_panel.cpp
  script_runner.cpp
  glfw_lazy.cpp
  stb_lazy.cpp)
target_include_directories(buffy_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The GLFW and OpenGL3 backends ship inside libimgui.a; their headers live apart.
target_include_directories(buffy_gui SYSTEM PRIVATE /usr/include/imgui/backends)
# GLFW, OpenGL and libstb (ImGui's fonts) are opened when the window is (glfw_lazy.cpp,
# stb_lazy.cpp), not linked: only their headers. libimgui.a itself is linked, without -lstb.
target_link_libraries(buffy_gui PUBLIC buffy_session
  PRIVATE buffy_warnings fmt::fmt buffy_common)
set(_imgui_libs ${IMGUI_LINK_LIBRARIES})
list(FILTER _imgui_libs EXCLUDE REGEX "libstb")
target_link_libraries(buffy_gui PRIVATE ${_imgui_libs})
target_include_directories(buffy_gui SYSTEM PRIVATE ${IMGUI_INCLUDE_DIRS})
target_compile_options(buffy_gui PRIVATE ${IMGUI_CFLAGS_OTHER})
target_include_directories(buffy_gui SYSTEM PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:OpenGL::GL,INTERFACE_INCLUDE_DIRECTORIES>)
