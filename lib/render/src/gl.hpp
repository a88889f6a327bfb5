// The GL 3.3 core functions the renderer uses, loaded through the context's proc loader: no GL
// library is linked, so the same code runs on OSMesa, EGL or a window's context.
#pragma once

#include <GL/glcorearb.h>

#include <functional>

#define FINDPATH_GL_FUNCTIONS(X)                                                                   \
  X(GetString, GETSTRING)                                                                          \
  X(GetError, GETERROR)                                                                            \
  X(GetIntegerv, GETINTEGERV)                                                                      \
  X(Viewport, VIEWPORT)                                                                            \
  X(ClearColor, CLEARCOLOR)                                                                        \
  X(Clear, CLEAR)                                                                                  \
  X(Enable, ENABLE)                                                                                \
  X(Disable, DISABLE)                                                                              \
  X(BlendFunc, BLENDFUNC)                                                                          \
  X(DepthMask, DEPTHMASK) X(CullFace, CULLFACE) X(DepthFunc, DEPTHFUNC) X(Finish, FINISH) X(       \
      GenFramebuffers,                                                                             \
      GENFRAMEBUFFERS) X(BindFramebuffer,                                                          \
                         BINDFRAMEBUFFER) X(FramebufferRenderbuffer,                               \
                                            FRAMEBUFFERRENDERBUFFER) X(CheckFramebufferStatus,     \
                                                                       CHECKFRAMEBUFFERSTATUS)     \
      X(DeleteFramebuffers, DELETEFRAMEBUFFERS) X(GenRenderbuffers, GENRENDERBUFFERS) X(           \
          BindRenderbuffer,                                                                        \
          BINDRENDERBUFFER) X(RenderbufferStorageMultisample,                                      \
                              RENDERBUFFERSTORAGEMULTISAMPLE) X(RenderbufferStorage,               \
                                                                RENDERBUFFERSTORAGE)               \
          X(DeleteRenderbuffers, DELETERENDERBUFFERS) X(BlitFramebuffer, BLITFRAMEBUFFER) X(       \
              ReadPixels, READPIXELS) X(PixelStorei, PIXELSTOREI) X(CreateShader, CREATESHADER)    \
              X(ShaderSource, SHADERSOURCE) X(CompileShader, COMPILESHADER) X(                     \
                  GetShaderiv, GETSHADERIV) X(GetShaderInfoLog, GETSHADERINFOLOG)                  \
                  X(CreateProgram, CREATEPROGRAM) X(AttachShader, ATTACHSHADER) X(                 \
                      LinkProgram, LINKPROGRAM) X(GetProgramiv, GETPROGRAMIV) X(GetProgramInfoLog, \
                                                                                GETPROGRAMINFOLOG) \
                      X(DeleteShader, DELETESHADER) X(DeleteProgram, DELETEPROGRAM) X(             \
                          UseProgram, USEPROGRAM) X(GetUniformLocation, GETUNIFORMLOCATION)        \
                          X(UniformMatrix4fv, UNIFORMMATRIX4FV) X(                                 \
                              UniformMatrix3fv, UNIFORMMATRIX3FV) X(Uniform3fv, UNIFORM3FV)        \
                              X(Uniform4fv, UNIFORM4FV) X(Uniform2f, UNIFORM2F) X(                 \
                                  Uniform1f, UNIFORM1F) X(Uniform1i, UNIFORM1I)                    \
                                  X(GenVertexArrays, GENVERTEXARRAYS) X(                           \
                                      BindVertexArray, BINDVERTEXARRAY) X(DeleteVertexArrays,      \
                                                                          DELETEVERTEXARRAYS)      \
                                      X(GenBuffers, GENBUFFERS) X(BindBuffer, BINDBUFFER) X(       \
                                          BufferData, BUFFERDATA) X(DeleteBuffers, DELETEBUFFERS)  \
                                          X(EnableVertexAttribArray, ENABLEVERTEXATTRIBARRAY) X(   \
                                              VertexAttribPointer, VERTEXATTRIBPOINTER)            \
                                              X(VertexAttribDivisor, VERTEXATTRIBDIVISOR) X(       \
                                                  DrawArrays, DRAWARRAYS)                          \
                                                  X(DrawElementsInstanced, DRAWELEMENTSINSTANCED)  \
                                                      X(GenTextures, GENTEXTURES)                  \
                                                          X(BindTexture, BINDTEXTURE) X(           \
                                                              TexImage2D, TEXIMAGE2D)              \
                                                              X(TexParameteri, TEXPARAMETERI) X(   \
                                                                  DeleteTextures, DELETETEXTURES)  \
                                                                  X(ActiveTexture, ACTIVETEXTURE)

namespace findpath {

struct Gl {
#define FINDPATH_GL_MEMBER(name, NAME) PFNGL##NAME##PROC name = nullptr;
  FINDPATH_GL_FUNCTIONS(FINDPATH_GL_MEMBER)
#undef FINDPATH_GL_MEMBER
};

}  // namespace findpath
