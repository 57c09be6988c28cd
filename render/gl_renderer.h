#pragma once
// Draws lit, shadowed triangle meshes into an offscreen framebuffer and reads the pixels back.
// Needs a current GL 3.3 core context (EglContext); knows nothing of logs or tasks.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/image.h"

namespace ihm::render {

// Triangles without an index buffer: three corners per triangle, one entry per corner.
struct MeshData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<Eigen::Vector2f> uv;  // empty, or one per corner
  std::vector<Eigen::Vector4f>
      tint;  // empty, or one per corner: rgb and how much of it replaces the albedo
};

// Unit solids for shapes: a cube of side 1, a cylinder of diameter 1 and length 1 along z, a
// sphere of diameter 1, a cone of base diameter 1 from z = 0 to z = 1, all centred on the origin
// except the cone. Scale them with the draw's transform.
MeshData UnitCube();
MeshData UnitCylinder(int segments = 24);
MeshData UnitSphere(int rings = 12, int segments = 24);
MeshData UnitCone(int segments = 24);

enum class Shading {
  kLit,      // diffuse + ambient + shadows
  kChecker,  // lit, albedo a 5 cm checkerboard in world x, y (the floor)
  kOverlay,  // flat colour, drawn last without depth test (contact arrows)
};

struct DrawCall {
  int mesh = -1;
  Eigen::Affine3f X_WM = Eigen::Affine3f::Identity();  // may scale
  Eigen::Vector4f colour{0.7f, 0.7f, 0.7f, 1.0f};      // alpha < 1: translucent, drawn after opaque
  int texture = -1;                                    // replaces colour.rgb where set
  Shading shading = Shading::kLit;
};

struct View {
  Eigen::Vector3f eye_W{0.6f, -0.6f, 0.5f};
  Eigen::Vector3f target_W{0.0f, 0.0f, 0.0f};
  Eigen::Vector3f up_W{0.0f, 0.0f, 1.0f};
  float fov_y_deg = 40.0f;
  // The directional light's shadow covers a cube of this half-size around shadow_centre_W.
  Eigen::Vector3f shadow_centre_W{0.0f, 0.0f, 0.0f};
  float shadow_half_size_m = 0.6f;
};

class GlRenderer {
 public:
  // Throws RenderError when the framebuffer or the shaders cannot be made.
  GlRenderer(int width, int height);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  int AddMesh(const MeshData& mesh);
  int AddTexture(const RgbImage& image);

  RgbImage Render(const View& view, const std::vector<DrawCall>& draws);
  // The same into `out`, reusing its storage (a video's frames).
  void Render(const View& view, const std::vector<DrawCall>& draws, RgbImage* out);

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct GpuMesh {
    unsigned vao = 0;
    unsigned buffers[4] = {0, 0, 0, 0};
    int corners = 0;
  };
  void DrawMeshes(const std::vector<const DrawCall*>& draws, bool shadow_pass);

  int width_;
  int height_;
  unsigned framebuffer_ = 0, colour_buffer_ = 0, depth_buffer_ = 0;
  unsigned shadow_framebuffer_ = 0, shadow_map_ = 0;
  unsigned lit_program_ = 0, shadow_program_ = 0;
  std::vector<GpuMesh> meshes_;
  std::vector<unsigned> textures_;
  std::vector<std::uint8_t> readback_;
};

}  // namespace ihm::render
