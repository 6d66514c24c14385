// OSMesa (llvmpipe) reference renderer: GL 3.3 core, VBO + IBO per mesh, per-vertex lighting in
// GLSL. The camera mapping is derived in osmesa_ref.h.
#include "osmesa/osmesa_ref.h"

#include <GL/osmesa.h>
// After osmesa.h (which includes GL/gl.h): the function pointer types of GL ≥ 1.2.
#include <GL/glext.h>

#include <array>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <utility>

namespace tessera::peers {

namespace {

// GL ≥ 1.2 entry points, loaded through OSMesaGetProcAddress (there is no loader library);
// GL 1.1 functions come straight from libOSMesa.
#define TESSERA_OSMESA_GL_FUNCTIONS(X)                         \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                           \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                     \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                           \
  X(PFNGLBUFFERDATAPROC, BufferData)                           \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)           \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                 \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray) \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)         \
  X(PFNGLCREATESHADERPROC, CreateShader)                       \
  X(PFNGLDELETESHADERPROC, DeleteShader)                       \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                       \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                     \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                         \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)               \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                     \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                     \
  X(PFNGLATTACHSHADERPROC, AttachShader)                       \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation)           \
  X(PFNGLBINDFRAGDATALOCATIONPROC, BindFragDataLocation)       \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                         \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)             \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)           \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                             \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                             \
  X(PFNGLUNIFORM3FPROC, Uniform3f)                             \
  X(PFNGLUNIFORM4FPROC, Uniform4f)                             \
  X(PFNGLUNIFORM3FVPROC, Uniform3fv)                           \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv)                           \
  X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)               \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)               \
  X(PFNGLGENQUERIESPROC, GenQueries)                           \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries)                     \
  X(PFNGLBEGINQUERYPROC, BeginQuery)                           \
  X(PFNGLENDQUERYPROC, EndQuery)                               \
  X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v)         \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                 \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                 \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)   \
  X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)               \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)               \
  X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)

struct Gl {
#define TESSERA_OSMESA_DECLARE(type, name) type name = nullptr;
  TESSERA_OSMESA_GL_FUNCTIONS(TESSERA_OSMESA_DECLARE)
#undef TESSERA_OSMESA_DECLARE

  Status load() {
#define TESSERA_OSMESA_LOAD(type, name)                            \
  name = reinterpret_cast<type>(OSMesaGetProcAddress("gl" #name)); \
  if (!name) return Status::error("OSMesaGetProcAddress(\"gl" #name "\") failed");
    TESSERA_OSMESA_GL_FUNCTIONS(TESSERA_OSMESA_LOAD)
#undef TESSERA_OSMESA_LOAD
    return {};
  }
};

// Per-vertex lighting, the formula of RasterMaterial (osmesa_ref.h), in world space, generated
// for one set of lights (their types, in order) and projection kind and unrolled, as an
// application would specialise its shaders; the per-light values are uniforms.
std::string vertexShader(const std::string& key) {
  const bool orthographic = key[0] == 'O';
  std::string s = R"(#version 330 core
in vec3 a_position;
in vec3 a_normal;
uniform mat4 u_clip_from_model;
uniform mat4 u_world_from_model;
uniform mat3 u_normal_from_model;
uniform vec3 u_eye;
uniform vec3 u_view_direction;
uniform vec3 u_ambient;
uniform vec4 u_base_color;
uniform vec3 u_specular;
uniform float u_shininess;
uniform bool u_use_specular;
uniform vec4 u_light[8];  // xyz: direction of travel (directional) or position (point)
uniform vec3 u_light_color[8];
out vec4 v_color;
void main() {
  vec3 p = (u_world_from_model * vec4(a_position, 1.0)).xyz;
  vec3 n = u_normal_from_model * a_normal;
  float len = length(n);
  n = len > 0.0 ? n / len : n;
)";
  s += orthographic ? "  vec3 v = -u_view_direction;\n" : "  vec3 v = normalize(u_eye - p);\n";
  s += "  vec3 c = u_ambient * u_base_color.rgb;\n  vec3 l, h;\n  float nl;\n  vec3 term;\n";
  for (size_t i = 1; i < key.size(); ++i) {
    std::string k = std::to_string(i - 1);
    s += key[i] == 'D' ? "  l = -u_light[" + k + "].xyz;\n"
                       : "  l = normalize(u_light[" + k + "].xyz - p);\n";
    s += "  nl = dot(n, l);\n"
         "  if (nl > 0.0) {\n"
         "    term = nl * u_base_color.rgb;\n"
         "    if (u_use_specular) {\n"
         "      h = normalize(l + v);\n"
         "      term += pow(max(dot(n, h), 0.0), u_shininess) * u_specular;\n"
         "    }\n"
         "    c += u_light_color[" +
         k +
         "] * term;\n"
         "  }\n";
  }
  s += "  v_color = vec4(c, u_base_color.a);\n"
       "  gl_Position = u_clip_from_model * vec4(a_position, 1.0);\n"
       "}\n";
  return s;
}

// Alpha 1 marks coverage (the buffer is cleared to alpha 0).
constexpr const char* kFragmentShader = R"(#version 330 core
in vec4 v_color;
out vec4 o_color;
void main() { o_color = vec4(clamp(v_color.rgb, 0.0, 1.0), 1.0); }
)";

// Row-major 4×4 in double: the matrices are composed here and rounded to float once.
using Mat4d = std::array<std::array<double, 4>, 4>;

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
  Mat4d r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

// diag(1, 1, −1, 1) · [Rᵀ −RᵀE; 0 1]: GL eye coordinates (x, y, −z) of a world point.
Mat4d glEyeFromWorld(const Camera& c) {
  const Vec3f& e = c.eye();
  Mat4d m{};
  const Vec3f axes[3] = {c.left(), c.up(), c.direction()};
  for (int i = 0; i < 3; ++i) {
    double sign = i == 2 ? -1.0 : 1.0;
    const Vec3f& a = axes[i];
    m[i] = {sign * a.x, sign * a.y, sign * a.z,
            -sign * (double(a.x) * e.x + double(a.y) * e.y + double(a.z) * e.z)};
  }
  m[3] = {0, 0, 0, 1};
  return m;
}

// glFrustum(l, r, b, t, n, f) or glOrtho(l, r, b, t, n, f), as the GL 2.1 reference pages
// define them.
Mat4d glProjection(const Camera& c) {
  double l = c.viewportLeft(), r = c.viewportRight(), b = c.viewportBottom(), t = c.viewportTop(),
         n = c.nearDistance(), f = c.farDistance();
  Mat4d p{};
  if (c.projection() == ProjectionKind::kPerspective) {
    p[0] = {2 * n / (r - l), 0, (r + l) / (r - l), 0};
    p[1] = {0, 2 * n / (t - b), (t + b) / (t - b), 0};
    p[2] = {0, 0, -(f + n) / (f - n), -2 * f * n / (f - n)};
    p[3] = {0, 0, -1, 0};
  } else {
    p[0] = {2 / (r - l), 0, 0, -(r + l) / (r - l)};
    p[1] = {0, 2 / (t - b), 0, -(t + b) / (t - b)};
    p[2] = {0, 0, -2 / (f - n), -(f + n) / (f - n)};
    p[3] = {0, 0, 0, 1};
  }
  return p;
}

Mat4d worldFromModel(const Transform& t) {
  Mat4d m{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = double(t.scale) * t.rotation[i][j];
    m[i][3] = t.translation[i];
  }
  m[3][3] = 1;
  return m;
}

// Row-major float copy; uploaded with transpose = GL_TRUE.
std::array<float, 16> toFloat(const Mat4d& m) {
  std::array<float, 16> r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[size_t(i) * 4 + j] = float(m[i][j]);
  return r;
}

const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default:
      return "unknown GL error";
  }
}

Status checkGl(const char* where) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) return {};
  while (glGetError() != GL_NO_ERROR) {
  }
  return Status::errorf("OSMesa: {}: {} (0x{:x})", where, glErrorName(e), unsigned(e));
}

// LP_NUM_THREADS as it was when the process's first context (and so llvmpipe's screen) was
// made; llvmpipe never reads it again.
bool g_screen_created = false;
std::string g_screen_threads;

}  // namespace

struct OsmesaRenderer::Impl {
  struct Mesh {
    GLuint vao = 0, vbo = 0, ibo = 0;
    GLsizei index_count = 0;
  };
  struct Program {
    GLuint id = 0;
    GLint clip_from_model, world_from_model, normal_from_model, eye, view_direction, ambient,
        base_color, specular, shininess, use_specular, light, light_color;
  };

  int width = 0, height = 0;
  OSMesaContext context = nullptr;
  // OSMesa's own (window-system) buffer, 4×4 and unused: frames go to the FBO (osmesa_ref.h).
  std::vector<uint8_t> buffer = std::vector<uint8_t>(4 * 4 * 4);
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
  std::vector<uint8_t> scratch_color;
  std::vector<float> scratch_depth;
  Gl gl;
  std::map<std::string, Program> programs;  // by key (see program())
  GLuint query = 0;
  std::vector<Mesh> meshes;
  std::string description;

  ~Impl() {
    if (!context) return;
    if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(context);  // frees the buffers, VAOs and programs with it
  }

  Status makeCurrent() {
    if (OSMesaGetCurrentContext() == context) return {};
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, 4, 4))
      return Status::error("OSMesaMakeCurrent failed");
    return {};
  }

  Status makeFramebuffer() {
    gl.GenRenderbuffers(1, &color_rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, color_rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.GenRenderbuffers(1, &depth_rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, depth_rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.GenFramebuffers(1, &fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, fbo);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
    GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      return Status::errorf("OSMesa: the {}×{} RGBA8 + DEPTH24 framebuffer is incomplete (0x{:x})",
                            width, height, unsigned(status));
    gl.GenQueries(1, &query);
    return checkGl("making the framebuffer");
  }

  Expected<GLuint> compile(GLenum type, const char* source) {
    GLuint s = gl.CreateShader(type);
    gl.ShaderSource(s, 1, &source, nullptr);
    gl.CompileShader(s);
    GLint ok = 0;
    gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl.DeleteShader(s);
      return Status::errorf("OSMesa: {} shader does not compile: {}",
                            type == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
    }
    return s;
  }

  // The program for a key: 'P' or 'O' (projection), then 'D' or 'P' per light.
  Expected<const Program*> program(const std::string& key) {
    if (auto it = programs.find(key); it != programs.end()) return &it->second;
    const std::string vs_source = vertexShader(key);
    Expected<GLuint> vs = compile(GL_VERTEX_SHADER, vs_source.c_str());
    if (!vs) return vs.status();
    Expected<GLuint> fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
    if (!fs) return fs.status();
    Program p;
    p.id = gl.CreateProgram();
    gl.AttachShader(p.id, *vs);
    gl.AttachShader(p.id, *fs);
    gl.BindAttribLocation(p.id, 0, "a_position");
    gl.BindAttribLocation(p.id, 1, "a_normal");
    gl.BindFragDataLocation(p.id, 0, "o_color");
    gl.LinkProgram(p.id);
    gl.DeleteShader(*vs);
    gl.DeleteShader(*fs);
    GLint ok = 0;
    gl.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl.GetProgramInfoLog(p.id, sizeof log, nullptr, log);
      return Status::errorf("OSMesa: the shader program does not link: {}", log);
    }
    auto loc = [&](const char* name) { return gl.GetUniformLocation(p.id, name); };
    p.clip_from_model = loc("u_clip_from_model");
    p.world_from_model = loc("u_world_from_model");
    p.normal_from_model = loc("u_normal_from_model");
    p.eye = loc("u_eye");
    p.view_direction = loc("u_view_direction");
    p.ambient = loc("u_ambient");
    p.base_color = loc("u_base_color");
    p.specular = loc("u_specular");
    p.shininess = loc("u_shininess");
    p.use_specular = loc("u_use_specular");
    p.light = loc("u_light");
    p.light_color = loc("u_light_color");
    TESSERA_TRY(checkGl("building a shader program"));
    return &programs.emplace(key, p).first->second;
  }
};

OsmesaRenderer::OsmesaRenderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
OsmesaRenderer::OsmesaRenderer(OsmesaRenderer&&) noexcept = default;
OsmesaRenderer& OsmesaRenderer::operator=(OsmesaRenderer&&) noexcept = default;
OsmesaRenderer::~OsmesaRenderer() = default;

Expected<OsmesaRenderer> OsmesaRenderer::create(int width, int height, int threads) {
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
    return Status::errorf("OsmesaRenderer: image size {}×{} is not in 1..{}", width, height,
                          kMaxImageSide);
  if (threads > 0) {
    std::string want = std::to_string(threads);
    if (g_screen_created && g_screen_threads != want)
      return Status::errorf(
          "OsmesaRenderer: LP_NUM_THREADS={} asked for, but llvmpipe already runs with "
          "LP_NUM_THREADS='{}' (it is read once, at the process's first context)",
          want, g_screen_threads);
    setenv("LP_NUM_THREADS", want.c_str(), 1);
  }
  auto impl = std::make_unique<Impl>();
  impl->width = width;
  impl->height = height;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  impl->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!g_screen_created) {
    const char* env = std::getenv("LP_NUM_THREADS");
    g_screen_threads = env ? env : "";
    g_screen_created = true;
  }
  if (!impl->context)
    return Status::error("OSMesaCreateContextAttribs failed (GL 3.3 core profile, RGBA8)");
  TESSERA_TRY(impl->makeCurrent());
  TESSERA_TRY(impl->gl.load());
  auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  impl->description = str(GL_RENDERER) + "; " + str(GL_VERSION);
  TESSERA_TRY(impl->makeFramebuffer());
  return OsmesaRenderer(std::move(impl));
}

const std::string& OsmesaRenderer::description() const {
  return impl_->description;
}
int OsmesaRenderer::width() const {
  return impl_->width;
}
int OsmesaRenderer::height() const {
  return impl_->height;
}

Expected<uint32_t> OsmesaRenderer::upload(const TriangleMesh& mesh) {
  Impl& m = *impl_;
  TESSERA_TRY(m.makeCurrent());
  size_t nv = mesh.positions.size();
  if (mesh.indices.size() % 3 != 0)
    return Status::errorf("OsmesaRenderer::upload: {} indices is not a multiple of 3",
                          mesh.indices.size());
  for (size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= nv)
      return Status::errorf("OsmesaRenderer::upload: index {} is {} but the mesh has {} vertices",
                            i, mesh.indices[i], nv);
  // Interleaved position + normal.
  std::vector<float> vertices;
  std::vector<uint32_t> indices;
  bool smooth = mesh.normals.size() == nv;
  if (smooth) {
    vertices.resize(nv * 6);
    for (size_t v = 0; v < nv; ++v) {
      const Vec3f& p = mesh.positions[v];
      const Vec3f& n = mesh.normals[v];
      float* o = &vertices[v * 6];
      o[0] = p.x, o[1] = p.y, o[2] = p.z, o[3] = n.x, o[4] = n.y, o[5] = n.z;
    }
    indices = mesh.indices;
  } else {
    // Face normals on un-shared vertices.
    size_t nt = mesh.triangleCount();
    vertices.resize(nt * 18);
    indices.resize(nt * 3);
    for (size_t t = 0; t < nt; ++t) {
      const Vec3f& a = mesh.positions[mesh.indices[3 * t]];
      const Vec3f& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Vec3f& c = mesh.positions[mesh.indices[3 * t + 2]];
      Vec3f n = cross(b - a, c - a);
      float len = length(n);
      if (len > 0) n = n / len;
      for (int k = 0; k < 3; ++k) {
        const Vec3f& p = mesh.positions[mesh.indices[3 * t + k]];
        float* o = &vertices[(3 * t + k) * 6];
        o[0] = p.x, o[1] = p.y, o[2] = p.z, o[3] = n.x, o[4] = n.y, o[5] = n.z;
        indices[3 * t + k] = uint32_t(3 * t + k);
      }
    }
  }
  Impl::Mesh g;
  g.index_count = GLsizei(indices.size());
  m.gl.GenVertexArrays(1, &g.vao);
  m.gl.BindVertexArray(g.vao);
  m.gl.GenBuffers(1, &g.vbo);
  m.gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  m.gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
                  GL_STATIC_DRAW);
  m.gl.GenBuffers(1, &g.ibo);
  m.gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  m.gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)),
                  indices.data(), GL_STATIC_DRAW);
  m.gl.EnableVertexAttribArray(0);
  m.gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  m.gl.EnableVertexAttribArray(1);
  m.gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                           reinterpret_cast<const void*>(3 * sizeof(float)));
  m.gl.BindVertexArray(0);
  m.meshes.push_back(g);
  TESSERA_TRY(checkGl("uploading a mesh"));
  return uint32_t(m.meshes.size() - 1);
}

Status OsmesaRenderer::draw(const Camera& camera, std::span<const OsmesaDraw> draws,
                            std::span<const RasterLight> lights, const OsmesaOptions& options,
                            OsmesaFrameStats* stats) {
  Impl& m = *impl_;
  if (camera.imageWidth() != m.width || camera.imageHeight() != m.height)
    return Status::errorf("OsmesaRenderer::draw: camera image {}×{} but the renderer is {}×{}",
                          camera.imageWidth(), camera.imageHeight(), m.width, m.height);
  if (lights.size() > size_t(kOsmesaMaxLights))
    return Status::errorf("OsmesaRenderer::draw: {} lights, at most {}", lights.size(),
                          kOsmesaMaxLights);
  for (const OsmesaDraw& d : draws)
    if (d.mesh >= m.meshes.size())
      return Status::errorf("OsmesaRenderer::draw: mesh id {} but {} meshes are uploaded", d.mesh,
                            m.meshes.size());
  TESSERA_TRY(m.makeCurrent());
  const Gl& gl = m.gl;
  std::string key(1, camera.projection() == ProjectionKind::kOrthographic ? 'O' : 'P');
  for (const RasterLight& l : lights) key += l.type == LightType::kPoint ? 'P' : 'D';
  Expected<const Impl::Program*> program = m.program(key);
  if (!program) return program.status();
  const Impl::Program& p = **program;

  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  bool reversed = camera.depthRange() == DepthRange::kReversed;
  glViewport(0, 0, m.width, m.height);
  glDepthRange(reversed ? 1.0 : 0.0, reversed ? 0.0 : 1.0);
  glDepthFunc(reversed ? GL_GREATER : GL_LESS);
  glClearDepth(reversed ? 0.0 : 1.0);
  glClearColor(options.background.x, options.background.y, options.background.z, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glFrontFace(camera.frontFaceWinding() == ImageWinding::kCounterClockwise ? GL_CCW : GL_CW);

  gl.UseProgram(p.id);
  const Vec3f& e = camera.eye();
  const Vec3f& dir = camera.direction();
  gl.Uniform3f(p.eye, e.x, e.y, e.z);
  gl.Uniform3f(p.view_direction, dir.x, dir.y, dir.z);
  gl.Uniform3f(p.ambient, options.ambient.x, options.ambient.y, options.ambient.z);
  std::array<float, 4 * kOsmesaMaxLights> light{};
  std::array<float, 3 * kOsmesaMaxLights> light_color{};
  for (size_t i = 0; i < lights.size(); ++i) {
    const RasterLight& l = lights[i];
    const Vec3f& v = l.type == LightType::kPoint ? l.position : l.direction;
    light[4 * i] = v.x, light[4 * i + 1] = v.y, light[4 * i + 2] = v.z;
    light_color[3 * i] = l.color.x, light_color[3 * i + 1] = l.color.y;
    light_color[3 * i + 2] = l.color.z;
  }
  gl.Uniform4fv(p.light, kOsmesaMaxLights, light.data());
  gl.Uniform3fv(p.light_color, kOsmesaMaxLights, light_color.data());

  const Mat4d clip_from_world = multiply(glProjection(camera), glEyeFromWorld(camera));
  if (options.count_samples) gl.BeginQuery(GL_SAMPLES_PASSED, m.query);
  GLuint bound = 0;
  uint64_t triangles = 0;
  for (const OsmesaDraw& d : draws) {
    const Impl::Mesh& mesh = m.meshes[d.mesh];
    if (d.cull == CullMode::kNone) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);
      glCullFace(d.cull == CullMode::kBack ? GL_BACK : GL_FRONT);
    }
    if (d.depth_test)
      glEnable(GL_DEPTH_TEST);
    else
      glDisable(GL_DEPTH_TEST);
    const Mat4d world = worldFromModel(d.world);
    const std::array<float, 16> clip = toFloat(multiply(clip_from_world, world));
    const std::array<float, 16> w = toFloat(world);
    std::array<float, 9> normal;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) normal[size_t(i) * 3 + j] = d.world.rotation[i][j];
    gl.UniformMatrix4fv(p.clip_from_model, 1, GL_TRUE, clip.data());
    gl.UniformMatrix4fv(p.world_from_model, 1, GL_TRUE, w.data());
    gl.UniformMatrix3fv(p.normal_from_model, 1, GL_TRUE, normal.data());
    const RasterMaterial& mat = d.material;
    gl.Uniform4f(p.base_color, mat.base_color.x, mat.base_color.y, mat.base_color.z,
                 mat.base_color.w);
    gl.Uniform3f(p.specular, mat.specular.x, mat.specular.y, mat.specular.z);
    gl.Uniform1f(p.shininess, mat.shininess);
    // As RasterMaterial: no specular term without a positive exponent and colour.
    gl.Uniform1i(p.use_specular, mat.shininess > 0 && (mat.specular.x > 0 || mat.specular.y > 0 ||
                                                       mat.specular.z > 0));
    if (mesh.vao != bound) gl.BindVertexArray(bound = mesh.vao);
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
    triangles += uint64_t(mesh.index_count / 3);
  }
  if (options.count_samples) gl.EndQuery(GL_SAMPLES_PASSED);
  glFinish();
  if (stats) {
    stats->triangles_submitted = triangles;
    stats->samples_passed = 0;
    if (options.count_samples) {
      GLuint64 samples = 0;
      gl.GetQueryObjectui64v(m.query, GL_QUERY_RESULT, &samples);
      stats->samples_passed = samples;
    }
  }
  return checkGl("drawing");
}

Status OsmesaRenderer::readBack(Image& color, std::vector<float>* depth,
                                std::vector<uint8_t>* coverage) {
  Impl& m = *impl_;
  TESSERA_TRY(m.makeCurrent());
  m.gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  const size_t w = size_t(m.width), h = size_t(m.height);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  m.scratch_color.resize(w * h * 4);
  glReadPixels(0, 0, m.width, m.height, GL_RGBA, GL_UNSIGNED_BYTE, m.scratch_color.data());
  if (color.width != m.width || color.height != m.height || color.channels != 4)
    color = Image(m.width, m.height, 4);
  // GL row k (bottom first) is image row h − 1 − k.
  for (size_t k = 0; k < h; ++k)
    std::memcpy(color.at(0, int(h - 1 - k)), &m.scratch_color[k * w * 4], w * 4);
  if (coverage) {
    coverage->resize(w * h);
    for (size_t i = 0; i < w * h; ++i) (*coverage)[i] = color.pixels[4 * i + 3] != 0;
  }
  if (depth) {
    m.scratch_depth.resize(w * h);
    glReadPixels(0, 0, m.width, m.height, GL_DEPTH_COMPONENT, GL_FLOAT, m.scratch_depth.data());
    depth->resize(w * h);
    for (size_t k = 0; k < h; ++k)
      std::memcpy(&(*depth)[(h - 1 - k) * w], &m.scratch_depth[k * w], w * sizeof(float));
  }
  return checkGl("reading back the frame");
}

}  // namespace tessera::peers
