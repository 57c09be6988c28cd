#include "render/gl_renderer.h"

#include <algorithm>
#include <cmath>
#include <string>

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include "render/render_error.h"

namespace ihm::render {
namespace {

constexpr int kShadowMapSize = 1024;

constexpr const char* kLitVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec4 a_tint;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform mat4 u_view_projection;
uniform mat4 u_light_view_projection;
out vec3 v_position_W;
out vec3 v_normal_W;
out vec2 v_uv;
out vec4 v_tint;
out vec4 v_light_clip;
void main() {
  vec4 p_W = u_model * vec4(a_position, 1.0);
  v_position_W = p_W.xyz;
  v_normal_W = u_normal_matrix * a_normal;
  v_uv = a_uv;
  v_tint = a_tint;
  v_light_clip = u_light_view_projection * p_W;
  gl_Position = u_view_projection * p_W;
}
)";

constexpr const char* kLitFragmentShader = R"(#version 330 core
in vec3 v_position_W;
in vec3 v_normal_W;
in vec2 v_uv;
in vec4 v_tint;
in vec4 v_light_clip;
uniform vec4 u_colour;
uniform int u_shading;  // 0 lit, 1 checker floor, 2 flat overlay
uniform bool u_textured;
uniform sampler2D u_texture;
uniform sampler2DShadow u_shadow_map;
uniform vec3 u_light_dir_W;  // towards the light
uniform vec3 u_eye_W;
uniform float u_shadow_texel;
out vec4 frag_colour;

// 2x2 percentage-closer filtering of the light's depth map; 1 = lit.
float Lit() {
  vec3 p = v_light_clip.xyz / v_light_clip.w * 0.5 + 0.5;
  if (any(lessThan(p, vec3(0.0))) || any(greaterThan(p, vec3(1.0)))) return 1.0;
  float lit = 0.0;
  for (int i = -1; i <= 1; i += 2) {
    for (int j = -1; j <= 1; j += 2) {
      lit += texture(u_shadow_map, vec3(p.xy + vec2(i, j) * 0.5 * u_shadow_texel, p.z - 0.0005));
    }
  }
  return 0.25 * lit;
}

void main() {
  if (u_shading == 2) {
    frag_colour = u_colour;
    return;
  }
  vec3 albedo = u_textured ? texture(u_texture, v_uv).rgb : u_colour.rgb;
  if (u_shading == 1) {
    vec2 cell = floor(v_position_W.xy / 0.05);
    albedo *= mix(0.8, 1.0, mod(cell.x + cell.y, 2.0));
  }
  albedo = mix(albedo, v_tint.rgb, v_tint.a);
  vec3 n = normalize(v_normal_W);
  vec3 to_eye = normalize(u_eye_W - v_position_W);
  if (dot(n, to_eye) < 0.0) n = -n;  // two-sided: scans and thin parts show their back faces
  float lit = Lit();
  float diffuse = max(dot(n, u_light_dir_W), 0.0) * lit;
  float fill = 0.2 * max(dot(n, normalize(vec3(-0.6, 0.5, 0.4))), 0.0);
  float specular = 0.12 * pow(max(dot(n, normalize(u_light_dir_W + to_eye)), 0.0), 32.0) * lit;
  frag_colour = vec4(albedo * (0.32 + fill + 0.6 * diffuse) + vec3(specular), u_colour.a);
}
)";

constexpr const char* kShadowVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_model;
uniform mat4 u_light_view_projection;
void main() { gl_Position = u_light_view_projection * u_model * vec4(a_position, 1.0); }
)";

constexpr const char* kShadowFragmentShader = R"(#version 330 core
void main() {}
)";

unsigned Compile(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw RenderError(std::string("GL shader does not compile: ") + log);
  }
  return shader;
}

unsigned Link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = Compile(GL_VERTEX_SHADER, vertex), fs = Compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw RenderError(std::string("GL program does not link: ") + log);
  }
  return program;
}

Eigen::Matrix4f LookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target,
                       const Eigen::Vector3f& up) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f s = f.cross(up);
  if (s.norm() < 1e-6f)
    s = f.cross(Eigen::Vector3f::UnitY());  // looking along up: any side will do
  s.normalize();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4f Perspective(float fov_y_rad, float aspect, float near, float far) {
  const float t = 1.0f / std::tan(fov_y_rad / 2);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2 * far * near / (near - far);
  m(3, 2) = -1;
  return m;
}

Eigen::Matrix4f Orthographic(float half, float near, float far) {
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m(0, 0) = 1 / half;
  m(1, 1) = 1 / half;
  m(2, 2) = -2 / (far - near);
  m(2, 3) = -(far + near) / (far - near);
  return m;
}

void AddTriangle(MeshData* m, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                 const Eigen::Vector3f& c, const Eigen::Vector3f& na, const Eigen::Vector3f& nb,
                 const Eigen::Vector3f& nc) {
  m->positions.insert(m->positions.end(), {a, b, c});
  m->normals.insert(m->normals.end(), {na, nb, nc});
}

void AddQuad(MeshData* m, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
             const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
  const Eigen::Vector3f n = (b - a).cross(c - a).normalized();
  AddTriangle(m, a, b, c, n, n, n);
  AddTriangle(m, a, c, d, n, n, n);
}

}  // namespace

MeshData UnitCube() {
  MeshData m;
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      Eigen::Vector3f u = Eigen::Vector3f::Zero(), v = Eigen::Vector3f::Zero();
      u[(axis + 1) % 3] = 0.5f;
      v[(axis + 2) % 3] = 0.5f;
      if (sign < 0) std::swap(u, v);  // keep the winding outward
      const Eigen::Vector3f c = 0.5f * n;
      AddQuad(&m, c - u - v, c + u - v, c + u + v, c - u + v);
    }
  }
  return m;
}

MeshData UnitCylinder(int segments) {
  MeshData m;
  const Eigen::Vector3f top(0, 0, 0.5f), bottom(0, 0, -0.5f);
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2 * float(M_PI) * i / segments, a1 = 2 * float(M_PI) * (i + 1) / segments;
    const Eigen::Vector3f r0(std::cos(a0), std::sin(a0), 0), r1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f p0 = 0.5f * r0, p1 = 0.5f * r1;
    AddTriangle(&m, p0 + bottom, p1 + bottom, p1 + top, r0, r1, r1);
    AddTriangle(&m, p0 + bottom, p1 + top, p0 + top, r0, r1, r0);
    const Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
    AddTriangle(&m, top, p0 + top, p1 + top, up, up, up);
    AddTriangle(&m, bottom, p1 + bottom, p0 + bottom, -up, -up, -up);
  }
  return m;
}

MeshData UnitSphere(int rings, int segments) {
  MeshData m;
  auto point = [&](int ring, int segment) {
    const float theta = float(M_PI) * ring / rings, phi = 2 * float(M_PI) * segment / segments;
    return Eigen::Vector3f(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                           std::cos(theta));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const Eigen::Vector3f a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1),
                            d = point(r, s + 1);
      AddTriangle(&m, 0.5f * a, 0.5f * b, 0.5f * c, a, b, c);
      AddTriangle(&m, 0.5f * a, 0.5f * c, 0.5f * d, a, c, d);
    }
  }
  return m;
}

MeshData UnitCone(int segments) {
  MeshData m;
  const Eigen::Vector3f apex(0, 0, 1);
  for (int i = 0; i < segments; ++i) {
    const float a0 = 2 * float(M_PI) * i / segments, a1 = 2 * float(M_PI) * (i + 1) / segments;
    const Eigen::Vector3f p0(0.5f * std::cos(a0), 0.5f * std::sin(a0), 0),
        p1(0.5f * std::cos(a1), 0.5f * std::sin(a1), 0);
    const Eigen::Vector3f n0 = Eigen::Vector3f(p0.x(), p0.y(), 0.25f).normalized();
    const Eigen::Vector3f n1 = Eigen::Vector3f(p1.x(), p1.y(), 0.25f).normalized();
    AddTriangle(&m, p0, p1, apex, n0, n1, (n0 + n1).normalized());
    const Eigen::Vector3f down = -Eigen::Vector3f::UnitZ();
    AddTriangle(&m, Eigen::Vector3f::Zero(), p1, p0, down, down, down);
  }
  return m;
}

GlRenderer::GlRenderer(int width, int height) : width_(width), height_(height) {
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glGenRenderbuffers(1, &colour_buffer_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_buffer_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_buffer_);
  glGenRenderbuffers(1, &depth_buffer_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_buffer_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer_);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("GL framebuffer of " + std::to_string(width) + "x" + std::to_string(height) +
                      " is incomplete");
  }

  glGenTextures(1, &shadow_map_);
  glBindTexture(GL_TEXTURE_2D, shadow_map_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0,
               GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &shadow_framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_map_, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("GL shadow-map framebuffer is incomplete");
  }

  lit_program_ = Link(kLitVertexShader, kLitFragmentShader);
  shadow_program_ = Link(kShadowVertexShader, kShadowFragmentShader);
  readback_.resize(static_cast<std::size_t>(width) * height * 3);
}

GlRenderer::~GlRenderer() {
  for (GpuMesh& m : meshes_) {
    glDeleteBuffers(4, m.buffers);
    glDeleteVertexArrays(1, &m.vao);
  }
  if (!textures_.empty())
    glDeleteTextures(static_cast<GLsizei>(textures_.size()), textures_.data());
  glDeleteProgram(lit_program_);
  glDeleteProgram(shadow_program_);
  glDeleteTextures(1, &shadow_map_);
  glDeleteFramebuffers(1, &shadow_framebuffer_);
  glDeleteRenderbuffers(1, &colour_buffer_);
  glDeleteRenderbuffers(1, &depth_buffer_);
  glDeleteFramebuffers(1, &framebuffer_);
}

int GlRenderer::AddMesh(const MeshData& mesh) {
  GpuMesh g;
  g.corners = static_cast<int>(mesh.positions.size());
  glGenVertexArrays(1, &g.vao);
  glBindVertexArray(g.vao);
  glGenBuffers(4, g.buffers);
  auto upload = [&](int slot, const float* data, std::size_t floats, int components) {
    if (floats == 0) return;
    glBindBuffer(GL_ARRAY_BUFFER, g.buffers[slot]);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(floats * sizeof(float)), data,
                 GL_STATIC_DRAW);
    glVertexAttribPointer(slot, components, GL_FLOAT, GL_FALSE, 0, nullptr);
    glEnableVertexAttribArray(slot);
  };
  upload(0, mesh.positions.data()->data(), mesh.positions.size() * 3, 3);
  upload(1, mesh.normals.data()->data(), mesh.normals.size() * 3, 3);
  if (!mesh.uv.empty()) upload(2, mesh.uv.data()->data(), mesh.uv.size() * 2, 2);
  if (!mesh.tint.empty()) upload(3, mesh.tint.data()->data(), mesh.tint.size() * 4, 4);
  glBindVertexArray(0);
  meshes_.push_back(g);
  return static_cast<int>(meshes_.size()) - 1;
}

int GlRenderer::AddTexture(const RgbImage& image) {
  // GL's first row is the bottom one, where texture coordinate v = 0 is; a PNG starts at the top.
  std::vector<std::uint8_t> flipped(image.rgb.size());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    std::copy_n(image.rgb.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                flipped.begin() + static_cast<std::ptrdiff_t>((image.height - 1 - y) * row));
  }
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               flipped.data());
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  textures_.push_back(texture);
  return static_cast<int>(textures_.size()) - 1;
}

void GlRenderer::DrawMeshes(const std::vector<const DrawCall*>& draws, bool shadow_pass) {
  const GLuint program = shadow_pass ? shadow_program_ : lit_program_;
  const GLint model = glGetUniformLocation(program, "u_model");
  const GLint normal_matrix = glGetUniformLocation(program, "u_normal_matrix");
  const GLint colour = glGetUniformLocation(program, "u_colour");
  const GLint shading = glGetUniformLocation(program, "u_shading");
  const GLint textured = glGetUniformLocation(program, "u_textured");
  for (const DrawCall* d : draws) {
    const GpuMesh& m = meshes_.at(static_cast<std::size_t>(d->mesh));
    glUniformMatrix4fv(model, 1, GL_FALSE, d->X_WM.matrix().data());
    if (!shadow_pass) {
      const Eigen::Matrix3f n = d->X_WM.linear().inverse().transpose();
      glUniformMatrix3fv(normal_matrix, 1, GL_FALSE, n.data());
      glUniform4fv(colour, 1, d->colour.data());
      glUniform1i(shading, d->shading == Shading::kLit       ? 0
                           : d->shading == Shading::kChecker ? 1
                                                             : 2);
      glUniform1i(textured, d->texture >= 0);
      if (d->texture >= 0) {
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, textures_.at(static_cast<std::size_t>(d->texture)));
      }
      // Attributes a mesh does not have read these constants.
      glVertexAttrib2f(2, 0, 0);
      glVertexAttrib4f(3, 0, 0, 0, 0);
    }
    glBindVertexArray(m.vao);
    glDrawArrays(GL_TRIANGLES, 0, m.corners);
  }
  glBindVertexArray(0);
}

RgbImage GlRenderer::Render(const View& view, const std::vector<DrawCall>& draws) {
  RgbImage out;
  Render(view, draws, &out);
  return out;
}

void GlRenderer::Render(const View& view, const std::vector<DrawCall>& draws, RgbImage* out) {
  std::vector<const DrawCall*> opaque, translucent, overlay;
  for (const DrawCall& d : draws) {
    if (d.shading == Shading::kOverlay) {
      overlay.push_back(&d);
    } else if (d.colour.w() < 1.0f) {
      translucent.push_back(&d);
    } else {
      opaque.push_back(&d);
    }
  }

  // The light: from above, in front and to the side, so shadows fall on the floor and fixtures.
  const Eigen::Vector3f light_dir = Eigen::Vector3f(0.35f, -0.45f, 1.0f).normalized();
  const float half = view.shadow_half_size_m;
  const Eigen::Matrix4f light_view_projection =
      Orthographic(half, 0.0f, 4 * half) *
      LookAt(view.shadow_centre_W + 2 * half * light_dir, view.shadow_centre_W,
             std::abs(light_dir.z()) > 0.99f ? Eigen::Vector3f::UnitY() : Eigen::Vector3f::UnitZ());

  glEnable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  // 1. The shadow map: depth of what the opaque solids hide from the light.
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_framebuffer_);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glClear(GL_DEPTH_BUFFER_BIT);
  glUseProgram(shadow_program_);
  glUniformMatrix4fv(glGetUniformLocation(shadow_program_, "u_light_view_projection"), 1, GL_FALSE,
                     light_view_projection.data());
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);
  std::vector<const DrawCall*> casters;
  for (const DrawCall* d : opaque) {
    if (d->shading == Shading::kLit) casters.push_back(d);
  }
  DrawMeshes(casters, true);
  glDisable(GL_POLYGON_OFFSET_FILL);

  // 2. The frame.
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_, height_);
  glClearColor(0.86f, 0.89f, 0.93f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const float distance = (view.target_W - view.eye_W).norm();
  const Eigen::Matrix4f view_projection =
      Perspective(view.fov_y_deg * float(M_PI) / 180.0f, float(width_) / float(height_),
                  std::max(0.005f, distance / 100), distance * 20 + 10) *
      LookAt(view.eye_W, view.target_W, view.up_W);
  glUseProgram(lit_program_);
  glUniformMatrix4fv(glGetUniformLocation(lit_program_, "u_view_projection"), 1, GL_FALSE,
                     view_projection.data());
  glUniformMatrix4fv(glGetUniformLocation(lit_program_, "u_light_view_projection"), 1, GL_FALSE,
                     light_view_projection.data());
  glUniform3fv(glGetUniformLocation(lit_program_, "u_light_dir_W"), 1, light_dir.data());
  glUniform3fv(glGetUniformLocation(lit_program_, "u_eye_W"), 1, view.eye_W.data());
  glUniform1f(glGetUniformLocation(lit_program_, "u_shadow_texel"), 1.0f / kShadowMapSize);
  glUniform1i(glGetUniformLocation(lit_program_, "u_texture"), 0);
  glUniform1i(glGetUniformLocation(lit_program_, "u_shadow_map"), 1);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, shadow_map_);
  DrawMeshes(opaque, false);

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  DrawMeshes(translucent, false);
  glDisable(GL_DEPTH_TEST);
  DrawMeshes(overlay, false);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);

  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, readback_.data());
  if (out->width != width_ || out->height != height_) *out = RgbImage(width_, height_);
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y) {
    std::copy_n(readback_.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                out->rgb.begin() + static_cast<std::ptrdiff_t>((height_ - 1 - y) * row));
  }
}

}  // namespace ihm::render
