#include "render/renderer.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "render/context.hpp"
#include "render/coverage_bound.hpp"
#include "render/draw_shapes.hpp"
#include "render/meshes.hpp"
#include "render/texture_upload.hpp"

namespace mite::render {

namespace {

// GL objects of the process context. Only touched while a ContextLease is held.
struct GlResources {
  UnitMeshes meshes = compile_unit_meshes();
  struct CachedTexture {
    const Image* image = nullptr;
    std::weak_ptr<const Image> alive;  // an expired entry's GL name is reused for a new image
    GLuint name = 0;
  };
  std::vector<CachedTexture> textures;
  std::vector<GLuint> scene_texture_names;  // per Scene::textures index, for the current frame
  std::vector<float> depth_rows;            // glReadPixels depth, bottom row first
};

GlResources& gl_resources() {
  static GlResources resources;
  return resources;
}

GLuint texture_name_for(GlResources& resources, const std::shared_ptr<const Image>& image) {
  GlResources::CachedTexture* reusable = nullptr;
  for (auto& entry : resources.textures) {
    const bool expired = entry.alive.expired();
    if (!expired && entry.image == image.get()) return entry.name;
    if (expired && reusable == nullptr) reusable = &entry;
  }
  if (reusable == nullptr) {
    resources.textures.push_back({});
    reusable = &resources.textures.back();
    glGenTextures(1, &reusable->name);
  }
  reusable->image = image.get();
  reusable->alive = image;
  upload_texture(reusable->name, *image);
  return reusable->name;
}

enum class Pass { shaded, labels };


void bind_surface(const GlResources& resources, const Primitive& primitive) {
  const Material& material = primitive.material;
  glColor3f(material.colour.x(), material.colour.y(), material.colour.z());
  if (material.texture < 0) {
    glDisable(GL_TEXTURE_2D);
    return;
  }
  glEnable(GL_TEXTURE_2D);
  glBindTexture(GL_TEXTURE_2D, resources.scene_texture_names[material.texture]);
  // A card shows its image once; clamping keeps the opposite edge from bleeding into its border.
  const GLint wrap = primitive.shape == Shape::card ? GL_CLAMP_TO_EDGE : GL_REPEAT;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
}

void set_common_state(const CameraParams& camera, const Eigen::Isometry3d& world_from_camera) {
  glViewport(0, 0, camera.intrinsics.width, camera.intrinsics.height);
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_NORMALIZE);  // cylinders are scaled non-uniformly
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixd(gl_projection(camera).data());
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(gl_view(world_from_camera).data());
}

void set_shading_state(const Scene& scene) {
  const Lighting& lighting = scene.lighting;
  const Eigen::Vector3d to_light = lighting.direction_to_light.normalized();
  const GLfloat ambient[] = {static_cast<GLfloat>(lighting.ambient),
                             static_cast<GLfloat>(lighting.ambient),
                             static_cast<GLfloat>(lighting.ambient), 1.0f};
  const GLfloat diffuse[] = {static_cast<GLfloat>(lighting.diffuse),
                             static_cast<GLfloat>(lighting.diffuse),
                             static_cast<GLfloat>(lighting.diffuse), 1.0f};
  const GLfloat none[] = {0.0f, 0.0f, 0.0f, 1.0f};
  // Directional (w = 0), given while the modelview holds the view, so it is fixed in the world.
  const GLfloat position[] = {static_cast<GLfloat>(to_light.x()),
                              static_cast<GLfloat>(to_light.y()),
                              static_cast<GLfloat>(to_light.z()), 0.0f};
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // the back of a card is lit like its front
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  glLightfv(GL_LIGHT0, GL_POSITION, position);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, none);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, none);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_COLOR_MATERIAL);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  glClearColor(scene.background.x(), scene.background.y(), scene.background.z(), 1.0f);
}

void set_label_state() {
  glShadeModel(GL_FLAT);
  glDisable(GL_LIGHTING);
  glDisable(GL_COLOR_MATERIAL);
  glDisable(GL_TEXTURE_2D);
  glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
}

void check_inputs(const Scene& scene, const CameraParams& camera) {
  sim::throw_if_any(camera.validate(), "render: camera");
  sim::throw_if_any(scene.validate(), "render: scene");
  if (scene.primitives.size() >= (1u << 24))
    throw std::invalid_argument("render: scene: more than 2^24 - 1 primitives");
}

// The tessellation for a round primitive: by its radius in pixels at the nearest distance its
// surface can have from the camera.
const UnitMeshLevel& mesh_level(const UnitMeshes& meshes, const Primitive& primitive,
                                const CameraParams& camera, const Eigen::Vector3d& eye) {
  const double radius = primitive.dimensions.x();
  const double distance = (primitive.world_from_object.translation() - eye).norm() - radius;
  const double focal = std::max(camera.intrinsics.fx, camera.intrinsics.fy);
  const double radius_px = focal * radius / std::max(distance, camera.near_m);
  return meshes.levels[mesh_level_for_radius(radius_px)];
}

// `within`, when given, limits drawing to those pixels (the rest stays background).
void draw_scene(GlResources& resources, const Scene& scene, const CameraParams& camera,
                const Eigen::Isometry3d& world_from_camera, Pass pass, const PixelBox* within = nullptr) {
  const Eigen::Vector3d eye = world_from_camera.translation();
  const Eigen::Matrix4d clip_from_world = gl_projection(camera) * gl_view(world_from_camera);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (within != nullptr) {
    // After the clear, so the rest of the buffer reads as background. GL rows count from the bottom.
    glEnable(GL_SCISSOR_TEST);
    glScissor(within->x0, camera.intrinsics.height - 1 - within->y1, std::max(0, within->x1 - within->x0 + 1),
              std::max(0, within->y1 - within->y0 + 1));
  }
  for (std::size_t i = 0; i < scene.primitives.size(); ++i) {
    const Primitive& primitive = scene.primitives[i];
    // Each primitive sets all the state it draws with, so skipping one changes nothing else.
    if (!may_reach_view(primitive, clip_from_world * primitive.world_from_object.matrix())) continue;
    if (pass == Pass::shaded) {
      bind_surface(resources, primitive);
    } else {
      // Primitive index + 1 as 24-bit RGB; 8-bit colours pass through the pipeline exactly.
      const std::uint32_t code = static_cast<std::uint32_t>(i) + 1;
      glColor3ub(code & 0xFF, (code >> 8) & 0xFF, (code >> 16) & 0xFF);
    }
    // Round shapes scale the texture matrix; every primitive starts from the identity so no
    // frame depends on what the previous primitive or frame left behind.
    set_texture_repeat(1.0, 1.0);
    glPushMatrix();
    glMultMatrixd(primitive.world_from_object.matrix().data());
    draw_shape(mesh_level(resources.meshes, primitive, camera, eye), primitive);
    glPopMatrix();
  }
  glFinish();
  glDisable(GL_SCISSOR_TEST);
}

}  // namespace

ExposureCounts render_image(const Scene& scene, const CameraParams& camera,
                            const Eigen::Isometry3d& world_from_camera, PixelFormat format,
                            Image& out) {
  check_inputs(scene, camera);
  const int width = camera.intrinsics.width;
  const int height = camera.intrinsics.height;
  const ContextLease lease(width, height);
  GlResources& resources = gl_resources();
  resources.scene_texture_names.resize(scene.textures.size());
  for (std::size_t i = 0; i < scene.textures.size(); ++i)
    resources.scene_texture_names[i] = texture_name_for(resources, scene.textures[i]);

  set_common_state(camera, world_from_camera);
  set_shading_state(scene);
  draw_scene(resources, scene, camera, world_from_camera, Pass::shaded);

  const std::size_t pixel_count = static_cast<std::size_t>(width) * height;
  const std::uint8_t* rgba = lease.rgba();
  out.width = width;
  out.height = height;
  if (format == PixelFormat::grey8) {
    out.channels = 1;
    out.pixels.resize(pixel_count);
    for (std::size_t i = 0; i < pixel_count; ++i) {
      const std::uint8_t* p = rgba + 4 * i;
      out.pixels[i] = static_cast<std::uint8_t>((77u * p[0] + 150u * p[1] + 29u * p[2] + 128u) >> 8);
    }
  } else {
    out.channels = 3;
    out.pixels.resize(pixel_count * 3);
    for (std::size_t i = 0; i < pixel_count; ++i)
      for (int c = 0; c < 3; ++c) out.pixels[3 * i + c] = rgba[4 * i + c];
  }
  return ExposureCounts{pixel_count};
}

void render_labels(const Scene& scene, const CameraParams& camera,
                   const Eigen::Isometry3d& world_from_camera, bool with_depth, LabelImage& out,
                   const PixelBox* within) {
  check_inputs(scene, camera);
  const int width = camera.intrinsics.width;
  const int height = camera.intrinsics.height;
  const ContextLease lease(width, height);
  GlResources& resources = gl_resources();

  set_common_state(camera, world_from_camera);
  set_label_state();
  draw_scene(resources, scene, camera, world_from_camera, Pass::labels, within);

  const std::size_t pixel_count = static_cast<std::size_t>(width) * height;
  const std::uint8_t* rgba = lease.rgba();
  out.width = width;
  out.height = height;
  out.object_id.assign(pixel_count, 0);
  out.class_id.assign(pixel_count, 0);
  // Outside `within` the buffer holds the clear colour, code 0: only the drawn pixels are decoded.
  const PixelBox whole{0, 0, width - 1, height - 1};
  const PixelBox drawn = within == nullptr ? whole
      : PixelBox{std::max(within->x0, 0), std::max(within->y0, 0), std::min(within->x1, width - 1), std::min(within->y1, height - 1)};
  // Neighbouring pixels mostly show the same primitive: decode a code once per run of equal codes.
  std::uint32_t run_code = 0;
  std::uint32_t run_object = 0;
  std::uint32_t run_class = 0;
  for (int y = drawn.y0; y <= drawn.y1; ++y)
    for (int x = drawn.x0; x <= drawn.x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      const std::uint8_t* p = rgba + 4 * i;
      const std::uint32_t code = p[0] | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16);
      if (code != run_code) {
        if (code > scene.primitives.size())
          throw std::logic_error("render_labels: the label buffer holds an id no primitive has");
        run_code = code;
        run_object = code == 0 ? 0 : scene.primitives[code - 1].object_id;
        run_class = code == 0 ? 0 : scene.primitives[code - 1].class_id;
      }
      out.object_id[i] = run_object;
      out.class_id[i] = run_class;
    }

  if (!with_depth) {
    out.depth_m.clear();
    return;
  }
  resources.depth_rows.resize(pixel_count);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, resources.depth_rows.data());
  out.depth_m.resize(pixel_count);
  const double n = camera.near_m;
  const double f = camera.far_m;
  for (int row = 0; row < height; ++row) {
    // GL rows count from the bottom; image rows from the top.
    const float* gl_row = resources.depth_rows.data() + static_cast<std::size_t>(height - 1 - row) * width;
    for (int col = 0; col < width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * width + col;
      const double z_ndc = 2.0 * gl_row[col] - 1.0;
      // The clear value 1 is never written by a fragment (GL_LESS), so it marks the background.
      out.depth_m[i] = gl_row[col] >= 1.0f ? std::numeric_limits<float>::infinity()
                           : static_cast<float>(2.0 * f * n / (f + n - z_ndc * (f - n)));
    }
  }
}

}  // namespace mite::render
