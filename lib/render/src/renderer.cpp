#include "findpath/render/renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <map>

#include "findpath/core/format.hpp"
#include "findpath/render/camera.hpp"
#include "gl.hpp"
#include "text.hpp"

namespace findpath {

namespace {

constexpr int kSamples = 4;
// Frames of more spheres than this are drawn without multisampling: in llvmpipe the resolve of
// 4 samples costs 7 to 10 ms a frame at 1280x720, a third of a 30 frames/s budget, while a
// crowd's spheres are a few pixels of radius and their impostors are shaded per pixel anyway.
constexpr size_t kMultisampledSpheres = 2000;

// The unit sphere as an icosahedron subdivided once, twice and three times (80, 320 and 1280
// triangles): each level's vertices are a prefix of the next's, so one vertex buffer serves all
// and the indices of the three levels follow one another. lodStart[k] is where level k+1 starts.
void icosphere(std::vector<float>& vertices, std::vector<unsigned>& indices,
               std::array<GLsizei, 4>& lodStart) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<std::array<unsigned, 3>> f = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < 3; ++level) {
    std::map<std::pair<unsigned, unsigned>, unsigned> mid;
    auto middle = [&](unsigned a, unsigned b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<unsigned>(v.size() - 1);
    };
    std::vector<std::array<unsigned, 3>> next;
    for (const auto& tri : f) {
      const unsigned a = middle(tri[0], tri[1]), b = middle(tri[1], tri[2]),
                     c = middle(tri[2], tri[0]);
      next.push_back({tri[0], a, c});
      next.push_back({tri[1], b, a});
      next.push_back({tri[2], c, b});
      next.push_back({a, b, c});
    }
    f = next;
    lodStart[level] = static_cast<GLsizei>(indices.size());
    for (const auto& tri : f) indices.insert(indices.end(), tri.begin(), tri.end());
  }
  lodStart[3] = static_cast<GLsizei>(indices.size());
  for (const auto& p : v) {
    for (int a = 0; a < 3; ++a) vertices.push_back(static_cast<float>(p(a)));
  }
}

// The inputs of a vertex shader from one buffer: their GLSL declarations, at locations first,
// first + 1, ..., packed one after another in each vertex (or, divisor 1, each instance). The
// shader's "layout(location = ...) in" lines and GL's attribute pointers are both written from
// it (glsl() and Impl::attributes()), so the two cannot disagree.
struct VertexLayout {
  GLuint first = 0;
  std::vector<std::string> inputs;  // "vec3 aPos": float or vecN, then the name
  GLuint divisor = 0;

  // Floats only (attributes() declares GL_FLOAT): 1 for float, N for vecN.
  static int components(const std::string& input) {
    if (input.rfind("float ", 0) == 0) return 1;
    if (input.size() > 4 && input.rfind("vec", 0) == 0 && input[3] >= '2' && input[3] <= '4' &&
        input[4] == ' ') {
      return input[3] - '0';
    }
    throw RenderError("a vertex input of a type the renderer does not lay out: " + input);
  }
  int stride() const {
    int n = 0;
    for (const std::string& in : inputs) n += components(in);
    return n;
  }
  std::string glsl() const {
    std::string out;
    for (size_t k = 0; k < inputs.size(); ++k) {
      out += "layout(location = " + std::to_string(first + k) + ") in " + inputs[k] + ";\n";
    }
    return out;
  }
};

const VertexLayout kSphereVertex{0, {"vec3 aPos"}};
// The instance buffer of spheres and impostors: each sphere's centre and radius, and colour.
const VertexLayout kSphereInstance{1, {"vec4 aCenterRadius", "vec4 aColour"}, 1};
const VertexLayout kMeshVertex{0, {"vec3 aPos", "vec3 aNormal"}};
const VertexLayout kImpostorVertex{0, {"vec2 aCorner"}};
const VertexLayout kLineVertex{
    0, {"vec3 aA", "vec3 aB", "vec2 aSide", "vec4 aColour", "float aWidth"}};
const VertexLayout kTextVertex{0, {"vec2 aPixel", "vec2 aUv", "vec4 aColour"}};

// A vertex shader: its inputs from `layouts`, then `body` (uniforms, outputs and main).
std::string vertexShader(std::initializer_list<const VertexLayout*> layouts, const char* body) {
  std::string src = "#version 330 core\n";
  for (const VertexLayout* l : layouts) src += l->glsl();
  return src + body;
}

// What the sphere and mesh vertex shaders hand to the shaded fragment shader (Q: in or out).
#define FINDPATH_SHADED(Q) Q " vec3 vNormal;\n" Q " vec3 vWorld;\n" Q " vec4 vColour;\n"

const char* kSphereVs = "uniform mat4 uViewProj;\n" FINDPATH_SHADED("out") R"(void main() {
  vec3 w = aCenterRadius.xyz + aCenterRadius.w * aPos;
  vNormal = aPos;
  vWorld = w;
  vColour = aColour;
  gl_Position = uViewProj * vec4(w, 1.0);
})";

const char* kMeshVs = R"(uniform mat4 uViewProj;
uniform mat4 uModel;
uniform mat3 uNormal;
uniform vec4 uColour;
)" FINDPATH_SHADED("out") R"(void main() {
  vec4 w = uModel * vec4(aPos, 1.0);
  vNormal = uNormal * aNormal;
  vWorld = w.xyz;
  vColour = uColour;
  gl_Position = uViewProj * w;
})";

// The lighting of every sphere and mesh: a key light, a fill from the viewer, a highlight; the
// eye and the light are set by draw().
#define FINDPATH_SHADE                                                                \
  "uniform vec3 uEye;\n"                                                              \
  "uniform vec3 uLight;\n"                                                            \
  "vec3 shade(vec3 n, vec3 world, vec4 colour) {\n"                                   \
  "  vec3 v = normalize(uEye - world);\n"                                             \
  "  vec3 h = normalize(uLight + v);\n"                                               \
  "  float diffuse = max(dot(n, uLight), 0.0);\n"                                     \
  "  float fill = 0.3 * max(dot(n, v), 0.0);\n"                                       \
  "  float spec = pow(max(dot(n, h), 0.0), 40.0) * (colour.a < 1.0 ? 0.25 : 0.45);\n" \
  "  return colour.rgb * (0.22 + 0.62 * diffuse + fill) + vec3(spec);\n"              \
  "}\n"

const char* kSphereFs =
    "#version 330 core\n" FINDPATH_SHADED("in") "out vec4 fragColour;\n" FINDPATH_SHADE
                                                R"(void main() {
  vec3 n = normalize(vNormal);
  if (!gl_FrontFacing) n = -n;
  fragColour = vec4(shade(n, vWorld, vColour), vColour.a);
})";

// Impostor spheres: one triangle each, facing the eye and circumscribing the sphere's silhouette
// (seen from distance d, a sphere of radius r fills a disc of radius r t / sqrt(d^2 - r^2) on the
// plane at distance t from the eye); the fragment shader casts the ray to the sphere, discards a
// miss, and shades the hit: a sphere exact at any size for one triangle, where an icosphere
// takes 1280 (two triangles a quad cost llvmpipe more than the triangle's 30% more pixels;
// point sprites, 1 primitive each, drew slower still).
const char* kImpostorVs = R"(uniform mat4 uViewProj;
uniform vec3 uEye;
uniform int uFront;
out vec3 vWorld;
flat out vec4 vSphere;
flat out vec4 vColour;
void main() {
  vec3 c = aCenterRadius.xyz;
  float r = aCenterRadius.w;
  vec3 toEye = uEye - c;
  float d = max(length(toEye), 1.001 * r);
  vec3 f = toEye / max(length(toEye), 1e-30);
  vec3 pole = abs(f.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
  vec3 right = normalize(cross(pole, f));
  vec3 up = cross(f, right);
  // The silhouette's cone, cut through the centre or (uFront) through the nearest point.
  float t = uFront == 1 ? d - r : d;
  float s = 1.02 * r * t / sqrt(d * d - r * r);
  vWorld = c + (d - t) * f + s * (aCorner.x * right + aCorner.y * up);
  vSphere = aCenterRadius;
  vColour = aColour;
  gl_Position = uViewProj * vec4(vWorld, 1.0);
})";

// The ray cast of an impostor's fragment: the hit on its sphere (side -1 the near one, +1 the
// far one) and its normal facing the eye's side, or a discard.
#define FINDPATH_IMPOSTOR_HIT                                       \
  "  vec3 dir = normalize(vWorld - uEye);\n"                        \
  "  vec3 oc = uEye - vSphere.xyz;\n"                               \
  "  float b = dot(oc, dir);\n"                                     \
  "  float disc = b * b - (dot(oc, oc) - vSphere.w * vSphere.w);\n" \
  "  if (disc < 0.0) discard;\n"                                    \
  "  vec3 hit = uEye + (-b + side * sqrt(disc)) * dir;\n"           \
  "  vec3 n = -side * (hit - vSphere.xyz) / vSphere.w;\n"

// What both impostor fragment shaders read, with the lighting.
#define FINDPATH_IMPOSTOR_INPUTS \
  "#version 330 core\n"          \
  "in vec3 vWorld;\n"            \
  "flat in vec4 vSphere;\n"      \
  "flat in vec4 vColour;\n"      \
  "out vec4 fragColour;\n" FINDPATH_SHADE

// Impostors that write the hit's depth, so that spheres meeting intersect as spheres do: opaque
// ones, and the inner (uInner = 1: the far hit) and outer faces of translucent ones.
const char* kImpostorFs = FINDPATH_IMPOSTOR_INPUTS
    "uniform mat4 uViewProj;\n"
    "uniform int uInner;\n"
    "void main() {\n"
    "  float side = uInner == 1 ? 1.0 : -1.0;\n" FINDPATH_IMPOSTOR_HIT
    "  vec4 clip = uViewProj * vec4(hit, 1.0);\n"
    "  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;\n"
    "  fragColour = vec4(shade(n, hit, vColour), vColour.a);\n"
    "}\n";

// Small translucent impostors (drawn with uFront = 1): their outer face only, at the depth of
// the triangle through the sphere's nearest point, so that the depth test runs before the shader
// and the fragments behind opaque spheres cost nothing (a sphere this small shows no inner face).
const char* kImpostorTranslucentFs = FINDPATH_IMPOSTOR_INPUTS
    "void main() {\n"
    "  float side = -1.0;\n" FINDPATH_IMPOSTOR_HIT
    "  fragColour = vec4(shade(n, hit, vColour), vColour.a);\n"
    "}\n";

const char* kLineVs = R"(uniform mat4 uViewProj;
uniform vec2 uViewport;
out vec4 vColour;
void main() {
  vec4 ca = uViewProj * vec4(aA, 1.0);
  vec4 cb = uViewProj * vec4(aB, 1.0);
  vec2 sa = ca.xy / ca.w * uViewport * 0.5;
  vec2 sb = cb.xy / cb.w * uViewport * 0.5;
  vec2 d = sb - sa;
  d = length(d) > 1e-6 ? normalize(d) : vec2(1.0, 0.0);
  vec2 normal = vec2(-d.y, d.x);
  vec4 c = aSide.x < 0.5 ? ca : cb;
  c.xy += normal * aSide.y * aWidth * 0.5 / (uViewport * 0.5) * c.w;
  gl_Position = c;
  vColour = aColour;
})";

const char* kFlatFs = R"(#version 330 core
in vec4 vColour;
out vec4 fragColour;
void main() { fragColour = vColour; })";

const char* kTextVs = R"(uniform vec2 uViewport;
uniform vec2 uAtlasSize;
out vec2 vUv;
out vec4 vColour;
void main() {
  gl_Position = vec4(aPixel.x / uViewport.x * 2.0 - 1.0, 1.0 - aPixel.y / uViewport.y * 2.0, 0.0, 1.0);
  vUv = aUv / uAtlasSize;
  vColour = aColour;
})";

const char* kTextFs = R"(#version 330 core
in vec2 vUv;
in vec4 vColour;
uniform sampler2D uAtlas;
uniform int uSolid;
out vec4 fragColour;
void main() {
  float a = uSolid == 1 ? 1.0 : texture(uAtlas, vUv).r;
  fragColour = vec4(vColour.rgb, vColour.a * a);
})";

// A font on the GPU: its glyph atlas (CPU side, growing) and the texture it is uploaded to.
struct Font {
  std::unique_ptr<FontFace> face;
  GLuint texture = 0;
};

}  // namespace

std::string defaultFontFile() {
  return "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

std::vector<std::string> lettersMissingEach(const std::vector<std::string>& texts,
                                            const std::string& fontFile) {
  FT_Library ft;
  if (FT_Init_FreeType(&ft)) throw RenderError("FreeType cannot start");
  std::vector<std::string> each;
  try {
    FontFace face(ft, fontFile.empty() ? defaultFontFile() : fontFile, 12);
    for (const std::string& text : texts) {
      std::string missing;
      for (char32_t c : decodeUtf8(text)) {
        const std::string letter = encodeUtf8(c);
        if ((!face.has(c) || c == U'\uFFFD') && missing.find(letter) == std::string::npos) {
          missing += letter;
        }
      }
      each.push_back(std::move(missing));
    }
  } catch (...) {
    FT_Done_FreeType(ft);
    throw;
  }
  FT_Done_FreeType(ft);
  return each;
}

std::string lettersMissing(const std::string& text, const std::string& fontFile) {
  return lettersMissingEach({text}, fontFile).front();
}

struct Renderer::Impl {
  Gl gl;
  int width = 0, height = 0;
  GLuint msFbo = 0, msColour = 0, msDepth = 0, fbo = 0, colour = 0, depth = 0;
  GLuint sphereProg = 0, lineProg = 0, textProg = 0, meshProg = 0, impostorProg = 0,
         translucentImpostorProg = 0;
  // GPU copies of meshes, by the handle createMesh gave out.
  struct GpuMesh {
    Eigen::Index triangles;
    GLuint vao, vbo, ibo;
  };
  std::map<std::uint64_t, GpuMesh> meshes;
  std::uint64_t lastHandle = 0;
  GLuint sphereVao = 0, sphereVbo = 0, sphereIbo = 0, instanceVbo = 0;
  GLuint impostorVao = 0, impostorVbo = 0, impostorIbo = 0;
  std::array<GLsizei, 4> lodStart{};
  GLuint lineVao = 0, lineVbo = 0, textVao = 0, textVbo = 0;
  FT_Library freetype = nullptr;
  Font small, large;
  Image image;
  ~Impl() {
    small.face.reset();
    large.face.reset();
    if (freetype) FT_Done_FreeType(freetype);
  }
  std::string rendererName;

  // Throws RenderError, with GL's log, where `status` of a shader or program is false.
  template <class GetStatus, class GetLog>
  void require(GLuint object, GLenum status, GetStatus getStatus, GetLog getLog, const char* what) {
    GLint ok = 0;
    getStatus(object, status, &ok);
    if (ok) return;
    char log[2048];
    getLog(object, sizeof log, nullptr, log);
    throw RenderError(std::string(what) + log);
  }

  GLuint shader(GLenum type, const char* src) {
    const GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &src, nullptr);
    gl.CompileShader(s);
    require(s, GL_COMPILE_STATUS, gl.GetShaderiv, gl.GetShaderInfoLog, "shader does not compile: ");
    return s;
  }

  GLuint program(const std::string& vs, const char* fs) {
    const GLuint p = gl.CreateProgram(), v = shader(GL_VERTEX_SHADER, vs.c_str()),
                 f = shader(GL_FRAGMENT_SHADER, fs);
    gl.AttachShader(p, v);
    gl.AttachShader(p, f);
    gl.LinkProgram(p);
    gl.DeleteShader(v);
    gl.DeleteShader(f);
    require(p, GL_LINK_STATUS, gl.GetProgramiv, gl.GetProgramInfoLog,
            "shader program does not link: ");
    return p;
  }

  // A new vertex array, bound.
  GLuint vertexArray() {
    GLuint a = 0;
    gl.GenVertexArrays(1, &a);
    gl.BindVertexArray(a);
    return a;
  }

  // A new buffer bound at `target`, holding `bytes` of `data` (null: filled per frame).
  GLuint buffer(GLenum target, size_t bytes = 0, const void* data = nullptr) {
    GLuint b = 0;
    gl.GenBuffers(1, &b);
    gl.BindBuffer(target, b);
    if (data) gl.BufferData(target, bytes, data, GL_STATIC_DRAW);
    return b;
  }

  // Points the vertex array's attributes of `layout` at the bound array buffer (floats).
  void attributes(const VertexLayout& layout) {
    const int stride = layout.stride();
    int offset = 0;
    GLuint index = layout.first;
    for (const std::string& input : layout.inputs) {
      const int size = VertexLayout::components(input);
      gl.EnableVertexAttribArray(index);
      gl.VertexAttribPointer(
          index, size, GL_FLOAT, GL_FALSE, stride * sizeof(float),
          reinterpret_cast<const void*>(static_cast<size_t>(offset) * sizeof(float)));
      gl.VertexAttribDivisor(index, layout.divisor);
      offset += size;
      ++index;
    }
  }

  // A renderbuffer of the image's size in `format`, multisampled `samples` times (0: not).
  GLuint renderbuffer(GLenum format, GLsizei samples) {
    GLuint b = 0;
    gl.GenRenderbuffers(1, &b);
    gl.BindRenderbuffer(GL_RENDERBUFFER, b);
    if (samples > 0) {
      gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, format, width, height);
    } else {
      gl.RenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    }
    return b;
  }

  // A framebuffer drawing into a colour and a depth renderbuffer, or RenderError naming `what`.
  GLuint framebuffer(GLuint colourBuffer, GLuint depthBuffer, const char* what) {
    GLuint f = 0;
    gl.GenFramebuffers(1, &f);
    gl.BindFramebuffer(GL_FRAMEBUFFER, f);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colourBuffer);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError(std::string("the ") + what + " framebuffer is incomplete");
    }
    return f;
  }

  // Drawn multisampled, resolved into the plain one to be read.
  void makeFramebuffers() {
    msColour = renderbuffer(GL_RGBA8, kSamples);
    msDepth = renderbuffer(GL_DEPTH_COMPONENT24, kSamples);
    msFbo = framebuffer(msColour, msDepth, "multisampled");
    colour = renderbuffer(GL_RGBA8, 0);
    depth = renderbuffer(GL_DEPTH_COMPONENT24, 0);
    fbo = framebuffer(colour, depth, "resolve");
  }

  // Uploads the glyphs that came since the last frame.
  void upload(Font& font) {
    FontFace& f = *font.face;
    if (!f.takeChanges()) return;
    if (font.texture == 0) gl.GenTextures(1, &font.texture);
    gl.BindTexture(GL_TEXTURE_2D, font.texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, f.atlasWidth(), f.atlasHeight(), 0, GL_RED,
                  GL_UNSIGNED_BYTE, f.atlas().data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // Text quads in pixels; (x, y) is the top-left of the first line. Texture coordinates are
  // in atlas pixels, normalised when drawn (the atlas may grow meanwhile).
  void addText(std::vector<float>& out, Font& font, const std::string& text, float x, float y,
               const Rgba& c) {
    FontFace& f = *font.face;
    const float baseline = y + f.ascent();
    float pen = x;
    for (char32_t ch : decodeUtf8(text)) {
      const FontFace::Glyph& g = f.glyph(ch);
      const float x0 = pen + g.left, y0 = baseline - g.top, x1 = x0 + g.w, y1 = y0 + g.h;
      const float u0 = g.x, v0 = g.y, u1 = g.x + g.w, v1 = g.y + g.h;
      const float quad[6][4] = {{x0, y0, u0, v0}, {x1, y0, u1, v0}, {x1, y1, u1, v1},
                                {x0, y0, u0, v0}, {x1, y1, u1, v1}, {x0, y1, u0, v1}};
      for (const auto& q : quad)
        out.insert(out.end(), {q[0], q[1], q[2], q[3], c(0), c(1), c(2), c(3)});
      pen += g.advance;
    }
  }

  float textWidth(Font& font, const std::string& text) {
    float w = 0;
    for (char32_t ch : decodeUtf8(text)) w += font.face->glyph(ch).advance;
    return w;
  }

  void addRect(std::vector<float>& out, float x0, float y0, float x1, float y1, const Rgba& c) {
    const float quad[6][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}};
    for (const auto& q : quad) out.insert(out.end(), {q[0], q[1], 0, 0, c(0), c(1), c(2), c(3)});
  }

  MeshHandle upload(const MeshData& m) {
    GpuMesh g{m.triangles.rows(), 0, 0, 0};
    std::vector<float> v;
    for (Eigen::Index k = 0; k < m.vertices.rows(); ++k) {
      for (int a = 0; a < 3; ++a) v.push_back(static_cast<float>(m.vertices(k, a)));
      for (int a = 0; a < 3; ++a)
        v.push_back(static_cast<float>(k < m.normals.rows() ? m.normals(k, a) : 0.0));
    }
    std::vector<unsigned> idx;
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      for (int c = 0; c < 3; ++c) idx.push_back(static_cast<unsigned>(m.triangles(t, c)));
    }
    g.vao = vertexArray();
    g.vbo = buffer(GL_ARRAY_BUFFER, v.size() * sizeof(float), v.data());
    attributes(kMeshVertex);
    g.ibo = buffer(GL_ELEMENT_ARRAY_BUFFER, idx.size() * sizeof(unsigned), idx.data());
    meshes.emplace(++lastHandle, g);
    return {lastHandle};
  }

  void release(const GpuMesh& g) {
    gl.DeleteVertexArrays(1, &g.vao);
    gl.DeleteBuffers(1, &g.vbo);
    gl.DeleteBuffers(1, &g.ibo);
  }

  void drawMeshes(const std::vector<MeshItem>& items, const Eigen::Matrix4f& vp,
                  const Eigen::Vector3f& eye, const Eigen::Vector3f& light) {
    if (items.empty()) return;
    gl.UseProgram(meshProg);
    gl.UniformMatrix4fv(gl.GetUniformLocation(meshProg, "uViewProj"), 1, GL_FALSE, vp.data());
    gl.Uniform3fv(gl.GetUniformLocation(meshProg, "uEye"), 1, eye.data());
    gl.Uniform3fv(gl.GetUniformLocation(meshProg, "uLight"), 1, light.data());
    // Meshes from files may wind either way: draw both sides, lit from the viewer's side.
    gl.Disable(GL_CULL_FACE);
    for (const MeshItem& item : items) {
      const auto it = meshes.find(item.mesh.id);
      if (it == meshes.end()) continue;
      const GpuMesh& g = it->second;
      const Eigen::Matrix4f model = item.transform.cast<float>();
      const Eigen::Matrix3f normal = model.topLeftCorner<3, 3>().inverse().transpose();
      gl.UniformMatrix4fv(gl.GetUniformLocation(meshProg, "uModel"), 1, GL_FALSE, model.data());
      gl.UniformMatrix3fv(gl.GetUniformLocation(meshProg, "uNormal"), 1, GL_FALSE, normal.data());
      gl.Uniform4fv(gl.GetUniformLocation(meshProg, "uColour"), 1, item.colour.data());
      gl.BindVertexArray(g.vao);
      gl.DrawElementsInstanced(GL_TRIANGLES, static_cast<GLsizei>(3 * g.triangles), GL_UNSIGNED_INT,
                               nullptr, 1);
    }
    gl.Enable(GL_CULL_FACE);
  }

  void drawText(const std::vector<float>& quads, Font* font) {
    if (quads.empty()) return;
    Font& f = font ? *font : small;
    upload(f);
    gl.UseProgram(textProg);
    gl.Uniform2f(gl.GetUniformLocation(textProg, "uViewport"), width, height);
    gl.Uniform2f(gl.GetUniformLocation(textProg, "uAtlasSize"), f.face->atlasWidth(),
                 f.face->atlasHeight());
    gl.Uniform1i(gl.GetUniformLocation(textProg, "uSolid"), font == nullptr ? 1 : 0);
    gl.Uniform1i(gl.GetUniformLocation(textProg, "uAtlas"), 0);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, f.texture);
    gl.BindVertexArray(textVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, textVbo);
    gl.BufferData(GL_ARRAY_BUFFER, quads.size() * sizeof(float), quads.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size() / 8));
  }

  // The lines that are (onTop) or are not drawn over everything: two triangles per segment,
  // widened in screen space by the vertex shader.
  void drawLines(const std::vector<LineItem>& lines, bool onTop, const Eigen::Matrix4f& vp,
                 float scale) {
    std::vector<float> lv;
    for (const LineItem& l : lines) {
      if (l.onTop != onTop) continue;
      const float fadeStep = l.fade ? l.colour(3) / std::max<size_t>(1, l.points.size() - 1) : 0.0f;
      for (size_t k = 1; k < l.points.size(); ++k) {
        const Eigen::Vector3f& a = l.points[k - 1];
        const Eigen::Vector3f& b = l.points[k];
        const float alpha[2] = {l.fade ? fadeStep * (k - 1) : l.colour(3),
                                l.fade ? fadeStep * k : l.colour(3)};
        const float corners[6][2] = {{0, -1}, {1, -1}, {1, 1}, {0, -1}, {1, 1}, {0, 1}};
        for (const auto& c : corners) {
          lv.insert(lv.end(), {a(0), a(1), a(2), b(0), b(1), b(2), c[0], c[1], l.colour(0),
                               l.colour(1), l.colour(2), alpha[c[0] > 0.5f], l.width * scale});
        }
      }
    }
    if (lv.empty()) return;
    gl.Disable(GL_CULL_FACE);
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl.UseProgram(lineProg);
    gl.UniformMatrix4fv(gl.GetUniformLocation(lineProg, "uViewProj"), 1, GL_FALSE, vp.data());
    gl.Uniform2f(gl.GetUniformLocation(lineProg, "uViewport"), width, height);
    gl.BindVertexArray(lineVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, lineVbo);
    gl.BufferData(GL_ARRAY_BUFFER, lv.size() * sizeof(float), lv.data(), GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(lv.size() / 13));
    gl.Enable(GL_CULL_FACE);
  }

  // Spheres as impostors (one triangle each, see kImpostorVs), exact at any size; an icosphere
  // of 1280 triangles only where the eye is within two radii of the centre, too near for an
  // impostor. pass: 0 opaque; 1 and 2 the inner and outer faces of translucent spheres. A
  // translucent sphere under 6 pixels of radius shows its outer face only, without writing its
  // depth, so that llvmpipe tests depth before the shader (a swarm's 10,000 targets); these are
  // drawn before the larger ones, as the far before the near.
  void drawSpheres(const std::vector<const SphereItem*>& items, const Eigen::Matrix4f& vp,
                   const CameraView& cam, int pass) {
    if (items.empty()) return;
    const double pixelsPerUnitAtOne = pixelsPerUnit(cam, height, 1.0);
    enum { kSmall, kMesh, kLarge };
    constexpr int kMeshLevel = 2;  // lodStart's: 1280 triangles
    std::array<std::vector<float>, 3> inst;
    for (const SphereItem* s : items) {
      const double dist = std::max(1e-9, (s->center - cam.eye).norm());
      const double px = s->radius * pixelsPerUnitAtOne / dist;
      auto& out = inst[dist > 2.0 * s->radius ? (px < 6.0 && pass != 0 ? kSmall : kLarge) : kMesh];
      out.insert(out.end(), {static_cast<float>(s->center(0)), static_cast<float>(s->center(1)),
                             static_cast<float>(s->center(2)), static_cast<float>(s->radius),
                             s->colour(0), s->colour(1), s->colour(2), s->colour(3)});
    }
    gl.UseProgram(sphereProg);
    gl.UniformMatrix4fv(gl.GetUniformLocation(sphereProg, "uViewProj"), 1, GL_FALSE, vp.data());
    gl.BindVertexArray(sphereVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, instanceVbo);
    if (!inst[kMesh].empty()) {
      gl.BufferData(GL_ARRAY_BUFFER, inst[kMesh].size() * sizeof(float), inst[kMesh].data(),
                    GL_STREAM_DRAW);
      gl.DrawElementsInstanced(GL_TRIANGLES, lodStart[kMeshLevel + 1] - lodStart[kMeshLevel],
                               GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(
                                   static_cast<size_t>(lodStart[kMeshLevel]) * sizeof(unsigned)),
                               static_cast<GLsizei>(inst[kMesh].size() / 8));
    }
    gl.Disable(GL_CULL_FACE);
    gl.BindVertexArray(impostorVao);
    gl.BindBuffer(GL_ARRAY_BUFFER, instanceVbo);
    for (int kind : {kSmall, kLarge}) {
      if (inst[kind].empty() || (kind == kSmall && pass == 1)) continue;
      const GLuint prog = kind == kLarge ? impostorProg : translucentImpostorProg;
      gl.UseProgram(prog);  // uEye and uLight: set by draw()
      gl.UniformMatrix4fv(gl.GetUniformLocation(prog, "uViewProj"), 1, GL_FALSE, vp.data());
      gl.Uniform1i(gl.GetUniformLocation(prog, "uFront"), kind == kSmall ? 1 : 0);
      if (kind == kLarge) gl.Uniform1i(gl.GetUniformLocation(prog, "uInner"), pass == 1 ? 1 : 0);
      gl.BufferData(GL_ARRAY_BUFFER, inst[kind].size() * sizeof(float), inst[kind].data(),
                    GL_STREAM_DRAW);
      gl.DrawElementsInstanced(GL_TRIANGLES, 3, GL_UNSIGNED_INT, nullptr,
                               static_cast<GLsizei>(inst[kind].size() / 8));
    }
    gl.Enable(GL_CULL_FACE);
    gl.UseProgram(sphereProg);
  }
};

Renderer::Renderer(const ProcLoader& proc, int width, int height, const std::string& fontFile)
    : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                      " out of range (16 to 8192 each)");
  }
  r.width = width;
  r.height = height;
  Gl& gl = r.gl;
#define FINDPATH_GL_LOAD(name, NAME)                               \
  gl.name = reinterpret_cast<PFNGL##NAME##PROC>(proc("gl" #name)); \
  if (gl.name == nullptr) throw RenderError("the GL context lacks gl" #name);
  FINDPATH_GL_FUNCTIONS(FINDPATH_GL_LOAD)
#undef FINDPATH_GL_LOAD
  const auto* name = reinterpret_cast<const char*>(gl.GetString(GL_RENDERER));
  r.rendererName = name ? name : "unknown";
  // What this GL can hold, asked before anything is allocated.
  GLint maxRenderbuffer = 0, maxSamples = 0;
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxRenderbuffer);
  gl.GetIntegerv(GL_MAX_SAMPLES, &maxSamples);
  if (width > maxRenderbuffer || height > maxRenderbuffer) {
    throw RenderError("this OpenGL (" + r.rendererName + ") draws at most " +
                      std::to_string(maxRenderbuffer) + " pixels a side, asked for " +
                      std::to_string(width) + "x" + std::to_string(height));
  }
  if (maxSamples < kSamples) {
    throw RenderError("this OpenGL (" + r.rendererName + ") has no " + std::to_string(kSamples) +
                      "x multisampling");
  }
  r.makeFramebuffers();
  const std::string impostorVs = vertexShader({&kImpostorVertex, &kSphereInstance}, kImpostorVs);
  r.sphereProg = r.program(vertexShader({&kSphereVertex, &kSphereInstance}, kSphereVs), kSphereFs);
  r.lineProg = r.program(vertexShader({&kLineVertex}, kLineVs), kFlatFs);
  r.textProg = r.program(vertexShader({&kTextVertex}, kTextVs), kTextFs);
  r.meshProg = r.program(vertexShader({&kMeshVertex}, kMeshVs), kSphereFs);
  r.impostorProg = r.program(impostorVs, kImpostorFs);
  r.translucentImpostorProg = r.program(impostorVs, kImpostorTranslucentFs);

  std::vector<float> verts;
  std::vector<unsigned> idx;
  icosphere(verts, idx, r.lodStart);
  r.sphereVao = r.vertexArray();
  r.sphereVbo = r.buffer(GL_ARRAY_BUFFER, verts.size() * sizeof(float), verts.data());
  r.attributes(kSphereVertex);
  r.sphereIbo = r.buffer(GL_ELEMENT_ARRAY_BUFFER, idx.size() * sizeof(unsigned), idx.data());
  r.instanceVbo = r.buffer(GL_ARRAY_BUFFER);
  r.attributes(kSphereInstance);

  // The triangle around the unit circle: its corners 2 from the centre.
  const float corners[] = {0.0f, 2.0f, -1.7320508f, -1.0f, 1.7320508f, -1.0f};
  const unsigned triangle[] = {0, 1, 2};
  r.impostorVao = r.vertexArray();
  r.impostorVbo = r.buffer(GL_ARRAY_BUFFER, sizeof(corners), corners);
  r.attributes(kImpostorVertex);
  r.impostorIbo = r.buffer(GL_ELEMENT_ARRAY_BUFFER, sizeof(triangle), triangle);
  gl.BindBuffer(GL_ARRAY_BUFFER, r.instanceVbo);
  r.attributes(kSphereInstance);

  r.lineVao = r.vertexArray();
  r.lineVbo = r.buffer(GL_ARRAY_BUFFER);
  r.attributes(kLineVertex);

  r.textVao = r.vertexArray();
  r.textVbo = r.buffer(GL_ARRAY_BUFFER);
  r.attributes(kTextVertex);

  if (FT_Init_FreeType(&r.freetype)) throw RenderError("FreeType cannot start");
  const std::string file = fontFile.empty() ? defaultFontFile() : fontFile;
  const double scale = height / 720.0;
  r.small.face = std::make_unique<FontFace>(r.freetype, file,
                                            std::max(9, static_cast<int>(std::lround(17 * scale))));
  r.large.face = std::make_unique<FontFace>(
      r.freetype, file, std::max(12, static_cast<int>(std::lround(30 * scale))));
  r.image = {width, height, std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 3)};
}

Renderer::~Renderer() {
  Gl& gl = impl_->gl;
  if (gl.DeleteProgram == nullptr) return;
  for (GLuint p : {impl_->sphereProg, impl_->lineProg, impl_->textProg, impl_->meshProg,
                   impl_->impostorProg, impl_->translucentImpostorProg})
    gl.DeleteProgram(p);
  for (const auto& [handle, m] : impl_->meshes) impl_->release(m);
  GLuint buffers[] = {impl_->sphereVbo, impl_->sphereIbo,   impl_->instanceVbo, impl_->lineVbo,
                      impl_->textVbo,   impl_->impostorVbo, impl_->impostorIbo};
  gl.DeleteBuffers(7, buffers);
  GLuint vaos[] = {impl_->sphereVao, impl_->lineVao, impl_->textVao, impl_->impostorVao};
  gl.DeleteVertexArrays(4, vaos);
  GLuint textures[] = {impl_->small.texture, impl_->large.texture};
  gl.DeleteTextures(2, textures);
  GLuint rbs[] = {impl_->msColour, impl_->msDepth, impl_->colour, impl_->depth};
  gl.DeleteRenderbuffers(4, rbs);
  GLuint fbos[] = {impl_->msFbo, impl_->fbo};
  gl.DeleteFramebuffers(2, fbos);
}

MeshHandle Renderer::createMesh(const MeshData& mesh) {
  if (mesh.empty()) return {};
  return impl_->upload(mesh);
}

void Renderer::destroyMesh(MeshHandle handle) {
  const auto it = impl_->meshes.find(handle.id);
  if (it == impl_->meshes.end()) return;
  impl_->release(it->second);
  impl_->meshes.erase(it);
}

int Renderer::width() const {
  return impl_->width;
}
int Renderer::height() const {
  return impl_->height;
}
std::string Renderer::glRenderer() const {
  return impl_->rendererName;
}

void Renderer::draw(const SceneView& view) {
  Impl& r = *impl_;
  Gl& gl = r.gl;
  const Eigen::Matrix4f vp = viewProjection(view.camera, r.width, r.height).cast<float>();
  const float scale = r.height / 720.0f;
  const bool multisampled = view.spheres.size() <= kMultisampledSpheres;
  gl.BindFramebuffer(GL_FRAMEBUFFER, multisampled ? r.msFbo : r.fbo);
  gl.Viewport(0, 0, r.width, r.height);
  gl.ClearColor(view.background(0), view.background(1), view.background(2), 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_BLEND);
  gl.Enable(GL_CULL_FACE);
  gl.CullFace(GL_BACK);

  // A light above the camera's right shoulder, so the lit side faces the viewer.
  const Eigen::Vector3d fwd = (view.camera.target - view.camera.eye).normalized();
  const Eigen::Vector3d right = fwd.cross(view.camera.up).normalized();
  const Eigen::Vector3d up = right.cross(fwd);
  const Eigen::Vector3f light = (-fwd + 0.6 * up + 0.5 * right).normalized().cast<float>();
  const Eigen::Vector3f eye = view.camera.eye.cast<float>();
  for (GLuint prog : {r.impostorProg, r.translucentImpostorProg, r.sphereProg}) {
    gl.UseProgram(prog);
    gl.Uniform3fv(gl.GetUniformLocation(prog, "uEye"), 1, eye.data());
    gl.Uniform3fv(gl.GetUniformLocation(prog, "uLight"), 1, light.data());
  }

  std::vector<const SphereItem*> opaque, translucent;
  for (const SphereItem& s : view.spheres)
    (s.colour(3) < 1.0f ? translucent : opaque).push_back(&s);
  r.drawSpheres(opaque, vp, view.camera, 0);
  r.drawMeshes(view.meshes, vp, eye, light);

  r.drawLines(view.lines, false, vp, scale);

  // Translucent spheres far to near, inner (back) faces before outer ones, not writing depth.
  if (!translucent.empty()) {
    std::sort(translucent.begin(), translucent.end(),
              [&](const SphereItem* a, const SphereItem* b) {
                return (a->center - view.camera.eye).squaredNorm() >
                       (b->center - view.camera.eye).squaredNorm();
              });
    gl.Enable(GL_BLEND);
    gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl.DepthMask(GL_FALSE);
    gl.UseProgram(r.sphereProg);
    for (int pass : {1, 2}) {
      gl.CullFace(pass == 1 ? GL_FRONT : GL_BACK);
      r.drawSpheres(translucent, vp, view.camera, pass);
    }
    gl.CullFace(GL_BACK);
    gl.DepthMask(GL_TRUE);
  }

  gl.Disable(GL_DEPTH_TEST);
  r.drawLines(view.lines, true, vp, scale);
  // Text on top of everything: labels beside their anchors, the overlay, the alert.
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  std::vector<float> boxes, text, big;
  const float pad = 8 * scale, lineHeight = r.small.face->lineHeight();
  // The corners' panels, which labels keep out of.
  std::vector<Eigen::Vector4f> placed;  // x0, y0, x1, y1
  auto panel = [&](float x0, float y0, float x1, float y1, const Rgba& colour) {
    r.addRect(boxes, x0, y0, x1, y1, colour);
    placed.emplace_back(x0, y0, x1, y1);
  };
  if (!view.overlay.empty()) {
    float w = 0;
    for (const std::string& line : view.overlay) w = std::max(w, r.textWidth(r.small, line));
    panel(pad, pad, 3 * pad + w, 3 * pad + view.overlay.size() * lineHeight, Rgba(1, 1, 1, 0.75f));
    for (size_t k = 0; k < view.overlay.size(); ++k) {
      r.addText(text, r.small, view.overlay[k], 2 * pad, 2 * pad + k * lineHeight,
                view.overlayColour);
    }
  }
  // The colour bar bottom left: its title, its steps, its ends' labels beneath.
  if (!view.colourBar.colours.empty()) {
    const ColourBar& bar = view.colourBar;
    const float w = 220 * scale, h = 12 * scale, x = 2 * pad;
    const float y = r.height - 2 * pad - 2 * lineHeight - h;
    panel(pad, y - lineHeight - pad, x + w + pad, r.height - pad, Rgba(1, 1, 1, 0.75f));
    r.addText(text, r.small, bar.title, x, y - lineHeight, view.overlayColour);
    const float step = w / bar.colours.size();
    for (size_t k = 0; k < bar.colours.size(); ++k)
      r.addRect(boxes, x + k * step, y, x + (k + 1) * step, y + h, bar.colours[k]);
    r.addText(text, r.small, bar.low, x, y + h + 2 * scale, view.overlayColour);
    r.addText(text, r.small, bar.high, x + w - r.textWidth(r.small, bar.high), y + h + 2 * scale,
              view.overlayColour);
  }
  // The scale bar bottom right, as long as its length shows at the depth of the camera's target.
  if (view.scaleBar > 0) {
    const double distance = (view.camera.target - view.camera.eye).norm();
    const float w =
        static_cast<float>(view.scaleBar * pixelsPerUnit(view.camera, r.height, distance));
    const std::string label = formatNumber(view.scaleBar) + " units (at the centre)";
    const float tw = r.textWidth(r.small, label), x1 = r.width - 2 * pad;
    const float y = r.height - 2 * pad - lineHeight;
    panel(x1 - std::max(w, tw) - pad, y - 3 * pad, r.width - pad, r.height - pad,
          Rgba(1, 1, 1, 0.75f));
    r.addRect(boxes, x1 - w, y - 2 * pad, x1, y - 2 * pad + 3 * scale, view.overlayColour);
    r.addText(text, r.small, label, x1 - tw, y, view.overlayColour);
  }
  if (!view.alert.empty()) {
    const float w = r.textWidth(r.large, view.alert);
    panel(r.width - w - 3 * pad, pad, r.width - pad, 3 * pad + r.large.face->lineHeight(),
          Rgba(1, 0.92f, 0.92f, 0.9f));
    r.addText(big, r.large, view.alert, r.width - w - 2 * pad, 2 * pad,
              Rgba(0.8f, 0.05f, 0.05f, 1));
  }
  // Labels by priority, each kept inside the image, and left out where it would overlap one
  // already placed or a corner's panel: tick values never pile up, a name is never cut at the
  // edge nor written over the overlay.
  std::vector<const LabelItem*> order;
  for (const LabelItem& l : view.labels) order.push_back(&l);
  std::stable_sort(order.begin(), order.end(), [](const LabelItem* a, const LabelItem* b) {
    return a->priority > b->priority;
  });
  for (const LabelItem* l : order) {
    double ax, ay;
    if (!project(view.camera, r.width, r.height, l->anchor, ax, ay)) continue;
    const float w = r.textWidth(r.small, l->text);
    float x = static_cast<float>(ax) + l->dx * scale;
    float y = static_cast<float>(ay) + l->dy * scale - r.small.face->ascent() * 0.5f;
    if (x + w < 0 || y + lineHeight < 0 || x > r.width || y > r.height) continue;  // far off: none
    x = std::clamp(x, 0.0f, std::max(0.0f, r.width - w));
    y = std::clamp(y, 0.0f, std::max(0.0f, r.height - lineHeight));
    const Eigen::Vector4f box(x - 2, y, x + w + 2, y + lineHeight);
    const bool overlaps = std::any_of(placed.begin(), placed.end(), [&](const Eigen::Vector4f& p) {
      return box(0) < p(2) && p(0) < box(2) && box(1) < p(3) && p(1) < box(3);
    });
    if (overlaps) continue;
    placed.push_back(box);
    if (l->boxed) r.addRect(boxes, box(0), box(1), box(2), box(3), Rgba(1, 1, 1, 0.8f));
    r.addText(text, r.small, l->text, x, y, l->colour);
  }
  r.drawText(boxes, nullptr);
  r.drawText(text, &r.small);
  r.drawText(big, &r.large);

  if (multisampled) {
    gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.msFbo);
    gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, r.fbo);
    gl.BlitFramebuffer(0, 0, r.width, r.height, 0, 0, r.width, r.height, GL_COLOR_BUFFER_BIT,
                       GL_NEAREST);
  }
}

void Renderer::present(int fbWidth, int fbHeight, int sceneWidth) {
  Impl& r = *impl_;
  const int w = sceneWidth > 0 ? std::min(sceneWidth, fbWidth) : fbWidth;
  r.gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  if (w < fbWidth) {
    r.gl.Viewport(0, 0, fbWidth, fbHeight);
    r.gl.ClearColor(1.0f, 1.0f, 1.0f, 1.0f);
    r.gl.Clear(GL_COLOR_BUFFER_BIT);
  }
  r.gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r.fbo);
  r.gl.BlitFramebuffer(0, 0, r.width, r.height, 0, 0, w, fbHeight, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  r.gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  r.gl.Viewport(0, 0, fbWidth, fbHeight);
}

const Image& Renderer::readBack() {
  impl_->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
  return read(impl_->width, impl_->height);
}

const Image& Renderer::readWindow(int fbWidth, int fbHeight) {
  impl_->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  return read(fbWidth, fbHeight);
}

const Image& Renderer::read(int w, int h) {
  Impl& r = *impl_;
  r.gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  r.image.width = w;
  r.image.height = h;
  r.image.rgb.resize(static_cast<size_t>(w) * h * 3);
  std::vector<std::uint8_t> rows(r.image.rgb.size());
  r.gl.ReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  // GL's rows run bottom to top.
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int y = 0; y < h; ++y) {
    std::memcpy(r.image.rgb.data() + y * stride, rows.data() + (h - 1 - y) * stride, stride);
  }
  return r.image;
}

}  // namespace findpath
