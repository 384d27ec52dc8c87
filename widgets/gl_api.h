#pragma once
// The OpenGL functions the GUI uses, called through one table of pointers
// loaded from whichever context is current: GLFW's GLX window or an OSMesa
// offscreen buffer. Linking libGL and libOSMesa both would bind every gl*
// call at link time to one of them, and the other context would get calls it
// cannot serve; a table lets one binary draw into either.
//
// This header is force-included into Dear ImGui's OpenGL 3 backend (built
// with IMGUI_IMPL_OPENGL_LOADER_CUSTOM), so the backend calls the table too.

#include <GL/glcorearb.h>

#include <string>

// X(return-type-free PFN name, gl name)
#define MT_GL_FUNCTIONS(X)                                                                                           \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                                                                          \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                                                                            \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                                                                \
  X(PFNGLBINDSAMPLERPROC, glBindSampler)                                                                              \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                                                                              \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                                                                      \
  X(PFNGLBLENDEQUATIONPROC, glBlendEquation)                                                                          \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, glBlendEquationSeparate)                                                          \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)                                                                  \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                                                                \
  X(PFNGLBUFFERSUBDATAPROC, glBufferSubData)                                                                          \
  X(PFNGLCLEARPROC, glClear)                                                                                          \
  X(PFNGLCLEARCOLORPROC, glClearColor)                                                                                \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                                                                          \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                                                                          \
  X(PFNGLCREATESHADERPROC, glCreateShader)                                                                            \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                                                                          \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                                                                          \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                                                                            \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                                                                        \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                                                                \
  X(PFNGLDETACHSHADERPROC, glDetachShader)                                                                            \
  X(PFNGLDISABLEPROC, glDisable)                                                                                      \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)                                                                            \
  X(PFNGLDRAWELEMENTSBASEVERTEXPROC, glDrawElementsBaseVertex)                                                        \
  X(PFNGLENABLEPROC, glEnable)                                                                                        \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)                                                      \
  X(PFNGLFINISHPROC, glFinish)                                                                                        \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                                                                \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                                                                              \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                                                                      \
  X(PFNGLGETATTRIBLOCATIONPROC, glGetAttribLocation)                                                                  \
  X(PFNGLGETERRORPROC, glGetError)                                                                                    \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                                                                              \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                                                                  \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                                                            \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                                                                    \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                                                              \
  X(PFNGLGETSTRINGPROC, glGetString)                                                                                  \
  X(PFNGLGETSTRINGIPROC, glGetStringi)                                                                                \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                                                                \
  X(PFNGLISENABLEDPROC, glIsEnabled)                                                                                  \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                                                              \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                                                                              \
  X(PFNGLPOLYGONMODEPROC, glPolygonMode)                                                                              \
  X(PFNGLREADPIXELSPROC, glReadPixels)                                                                                \
  X(PFNGLSCISSORPROC, glScissor)                                                                                      \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                                                                            \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                                                                                \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                                                                          \
  X(PFNGLTEXSUBIMAGE2DPROC, glTexSubImage2D)                                                                          \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                                                                  \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                                                                    \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                                                                \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                                                              \
  X(PFNGLVIEWPORTPROC, glViewport)

#define MT_GL_DECLARE(type, name) extern type mtgl_##name;
MT_GL_FUNCTIONS(MT_GL_DECLARE)
#undef MT_GL_DECLARE

#ifndef MT_GL_NO_RENAME
#define glActiveTexture mtgl_glActiveTexture
#define glAttachShader mtgl_glAttachShader
#define glBindBuffer mtgl_glBindBuffer
#define glBindSampler mtgl_glBindSampler
#define glBindTexture mtgl_glBindTexture
#define glBindVertexArray mtgl_glBindVertexArray
#define glBlendEquation mtgl_glBlendEquation
#define glBlendEquationSeparate mtgl_glBlendEquationSeparate
#define glBlendFuncSeparate mtgl_glBlendFuncSeparate
#define glBufferData mtgl_glBufferData
#define glBufferSubData mtgl_glBufferSubData
#define glClear mtgl_glClear
#define glClearColor mtgl_glClearColor
#define glCompileShader mtgl_glCompileShader
#define glCreateProgram mtgl_glCreateProgram
#define glCreateShader mtgl_glCreateShader
#define glDeleteBuffers mtgl_glDeleteBuffers
#define glDeleteProgram mtgl_glDeleteProgram
#define glDeleteShader mtgl_glDeleteShader
#define glDeleteTextures mtgl_glDeleteTextures
#define glDeleteVertexArrays mtgl_glDeleteVertexArrays
#define glDetachShader mtgl_glDetachShader
#define glDisable mtgl_glDisable
#define glDrawElements mtgl_glDrawElements
#define glDrawElementsBaseVertex mtgl_glDrawElementsBaseVertex
#define glEnable mtgl_glEnable
#define glEnableVertexAttribArray mtgl_glEnableVertexAttribArray
#define glFinish mtgl_glFinish
#define glGenBuffers mtgl_glGenBuffers
#define glGenTextures mtgl_glGenTextures
#define glGenVertexArrays mtgl_glGenVertexArrays
#define glGetAttribLocation mtgl_glGetAttribLocation
#define glGetError mtgl_glGetError
#define glGetIntegerv mtgl_glGetIntegerv
#define glGetProgramInfoLog mtgl_glGetProgramInfoLog
#define glGetProgramiv mtgl_glGetProgramiv
#define glGetShaderInfoLog mtgl_glGetShaderInfoLog
#define glGetShaderiv mtgl_glGetShaderiv
#define glGetString mtgl_glGetString
#define glGetStringi mtgl_glGetStringi
#define glGetUniformLocation mtgl_glGetUniformLocation
#define glIsEnabled mtgl_glIsEnabled
#define glLinkProgram mtgl_glLinkProgram
#define glPixelStorei mtgl_glPixelStorei
#define glPolygonMode mtgl_glPolygonMode
#define glReadPixels mtgl_glReadPixels
#define glScissor mtgl_glScissor
#define glShaderSource mtgl_glShaderSource
#define glTexImage2D mtgl_glTexImage2D
#define glTexParameteri mtgl_glTexParameteri
#define glTexSubImage2D mtgl_glTexSubImage2D
#define glUniform1i mtgl_glUniform1i
#define glUniformMatrix4fv mtgl_glUniformMatrix4fv
#define glUseProgram mtgl_glUseProgram
#define glVertexAttribPointer mtgl_glVertexAttribPointer
#define glViewport mtgl_glViewport
#endif

namespace mt::gl {

using GetProc = void* (*)(const char* name);

// Fills the table from the current context's loader. Returns false and names
// the first missing function in *missing when one cannot be found.
bool LoadFunctions(GetProc get_proc, std::string* missing);

}  // namespace mt::gl
