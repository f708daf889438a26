// GLFW and OpenGL, opened when the window is (buffy/lazy_library.h): buffy_gui does not link
// libglfw and libOpenGL, so `buffy` processes that open no window (every command but `view`) do
// not load them and the X11/xcb libraries under them. These are the GLFW and GL functions the
// viewer and Dear ImGui's GLFW backend call, each forwarding to the real one (the signatures
// are checked against <GLFW/glfw3.h> and <GL/gl.h> by the compiler). ImGui's OpenGL 3 backend
// loads its GL functions itself.
//
// When GLFW cannot be loaded, glfwInit reports why on stderr and fails (the viewer then says it
// cannot open a window); the other functions do nothing and return 0. GL functions are called
// only with a window, so after both libraries were opened.
#include <GLFW/glfw3.h>
#include <GL/gl.h>

#include <cstdio>
#include <string>

#include "buffy/lazy_library.h"

#define BUFFY_STR2(x) #x
#define BUFFY_STR(x) BUFFY_STR2(x)

namespace {

buffy::LazyLibrary& glfw() {
  static buffy::LazyLibrary lib("GLFW", {"libglfw.so." BUFFY_STR(GLFW_VERSION_MAJOR)});
  return lib;
}

// GLVND's OpenGL library, or the legacy libGL that also exports the GL 1.x entry points.
buffy::LazyLibrary& gl() {
  static buffy::LazyLibrary lib("OpenGL", {"libOpenGL.so.0", "libGL.so.1"});
  return lib;
}

}  // namespace

namespace buffy::viewer {
buffy::LazyLibrary& stb_library();  // stb_lazy.cpp: ImGui's font atlas
}  // namespace buffy::viewer

int glfwInit(void) {
  static const auto fn = [] {
    std::string error;
    auto f = reinterpret_cast<decltype(&::glfwInit)>(glfw().symbol("glfwInit", &error));
    if (f && (!gl().load(&error) || !buffy::viewer::stb_library().load(&error))) f = nullptr;
    if (!f) std::fprintf(stderr, "buffy: %s\n", error.c_str());
    return f;
  }();
  return fn ? fn() : GLFW_FALSE;
}

#define BUFFY_GLFW(ret, name, params, args) BUFFY_LAZY_FORWARD(glfw(), ret, name, params, args)
#define BUFFY_GL(ret, name, params, args) BUFFY_LAZY_FORWARD(gl(), ret, name, params, args)

BUFFY_GLFW(void, glfwTerminate, (void), ())
BUFFY_GLFW(GLFWerrorfun, glfwSetErrorCallback, (GLFWerrorfun callback), (callback))
BUFFY_GLFW(void, glfwWindowHint, (int hint, int value), (hint, value))
BUFFY_GLFW(GLFWwindow*, glfwCreateWindow,
           (int width, int height, const char* title, GLFWmonitor* monitor, GLFWwindow* share),
           (width, height, title, monitor, share))
BUFFY_GLFW(void, glfwDestroyWindow, (GLFWwindow * window), (window))
BUFFY_GLFW(int, glfwWindowShouldClose, (GLFWwindow * window), (window))
BUFFY_GLFW(void, glfwMakeContextCurrent, (GLFWwindow * window), (window))
BUFFY_GLFW(void, glfwSwapInterval, (int interval), (interval))
BUFFY_GLFW(void, glfwSwapBuffers, (GLFWwindow * window), (window))
BUFFY_GLFW(void, glfwWaitEventsTimeout, (double timeout), (timeout))
BUFFY_GLFW(double, glfwGetTime, (void), ())
BUFFY_GLFW(void, glfwGetFramebufferSize, (GLFWwindow * window, int* width, int* height), (window, width, height))
BUFFY_GLFW(void, glfwGetWindowSize, (GLFWwindow * window, int* width, int* height), (window, width, height))
BUFFY_GLFW(void, glfwGetWindowContentScale, (GLFWwindow * window, float* xscale, float* yscale),
           (window, xscale, yscale))
BUFFY_GLFW(int, glfwGetWindowAttrib, (GLFWwindow * window, int attrib), (window, attrib))
BUFFY_GLFW(int, glfwGetInputMode, (GLFWwindow * window, int mode), (window, mode))
BUFFY_GLFW(void, glfwSetInputMode, (GLFWwindow * window, int mode, int value), (window, mode, value))
BUFFY_GLFW(int, glfwGetMouseButton, (GLFWwindow * window, int button), (window, button))
BUFFY_GLFW(void, glfwGetCursorPos, (GLFWwindow * window, double* xpos, double* ypos), (window, xpos, ypos))
BUFFY_GLFW(void, glfwSetCursorPos, (GLFWwindow * window, double xpos, double ypos), (window, xpos, ypos))
BUFFY_GLFW(GLFWcursor*, glfwCreateStandardCursor, (int shape), (shape))
BUFFY_GLFW(void, glfwDestroyCursor, (GLFWcursor * cursor), (cursor))
BUFFY_GLFW(void, glfwSetCursor, (GLFWwindow * window, GLFWcursor* cursor), (window, cursor))
BUFFY_GLFW(const char*, glfwGetClipboardString, (GLFWwindow * window), (window))
BUFFY_GLFW(void, glfwSetClipboardString, (GLFWwindow * window, const char* string), (window, string))
BUFFY_GLFW(const float*, glfwGetJoystickAxes, (int jid, int* count), (jid, count))
BUFFY_GLFW(const unsigned char*, glfwGetJoystickButtons, (int jid, int* count), (jid, count))
BUFFY_GLFW(GLFWcharfun, glfwSetCharCallback, (GLFWwindow * window, GLFWcharfun callback), (window, callback))
BUFFY_GLFW(GLFWcursorenterfun, glfwSetCursorEnterCallback, (GLFWwindow * window, GLFWcursorenterfun callback),
           (window, callback))
BUFFY_GLFW(GLFWkeyfun, glfwSetKeyCallback, (GLFWwindow * window, GLFWkeyfun callback), (window, callback))
BUFFY_GLFW(GLFWmonitorfun, glfwSetMonitorCallback, (GLFWmonitorfun callback), (callback))
BUFFY_GLFW(GLFWmousebuttonfun, glfwSetMouseButtonCallback, (GLFWwindow * window, GLFWmousebuttonfun callback),
           (window, callback))
BUFFY_GLFW(GLFWscrollfun, glfwSetScrollCallback, (GLFWwindow * window, GLFWscrollfun callback), (window, callback))
BUFFY_GLFW(GLFWwindowfocusfun, glfwSetWindowFocusCallback, (GLFWwindow * window, GLFWwindowfocusfun callback),
           (window, callback))

BUFFY_GL(void, glViewport, (GLint x, GLint y, GLsizei width, GLsizei height), (x, y, width, height))
BUFFY_GL(void, glClearColor, (GLclampf red, GLclampf green, GLclampf blue, GLclampf alpha), (red, green, blue, alpha))
BUFFY_GL(void, glClear, (GLbitfield mask), (mask))
BUFFY_GL(void, glPixelStorei, (GLenum pname, GLint param), (pname, param))
BUFFY_GL(void, glReadBuffer, (GLenum mode), (mode))
BUFFY_GL(void, glReadPixels, (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type, GLvoid* pixels),
         (x, y, width, height, format, type, pixels))
BUFFY_GL(void, glGenTextures, (GLsizei n, GLuint* textures), (n, textures))
BUFFY_GL(void, glDeleteTextures, (GLsizei n, const GLuint* textures), (n, textures))
BUFFY_GL(void, glBindTexture, (GLenum target, GLuint texture), (target, texture))
BUFFY_GL(void, glTexParameteri, (GLenum target, GLenum pname, GLint param), (target, pname, param))
BUFFY_GL(void, glTexImage2D,
         (GLenum target, GLint level, GLint internalFormat, GLsizei width, GLsizei height, GLint border,
          GLenum format, GLenum type, const GLvoid* pixels),
         (target, level, internalFormat, width, height, border, format, type, pixels))
