#include "render/draw_shapes.hpp"

#include <GL/gl.h>

#include <numbers>

namespace mite::render {

void set_texture_repeat(double s_repeats, double t_repeats) {
  glMatrixMode(GL_TEXTURE);
  glLoadIdentity();
  glScaled(s_repeats, t_repeats, 1.0);
  glMatrixMode(GL_MODELVIEW);
}

namespace {

// Texture repeats across a surface `length` metres long (one copy when no period is given).
double repeats(const Material& material, double length) {
  return material.texture_period_m > 0.0 ? length / material.texture_period_m : 1.0;
}

// Each face as (outward normal, image-right, image-up) axes with right x up = normal, so a
// texture reads unmirrored from outside; side faces are upright along +z, the top and bottom
// faces have their image-up along +y.
struct BoxFace {
  int normal_axis;
  double normal_sign;
  int right_axis;
  double right_sign;
  int up_axis;
};
constexpr BoxFace kBoxFaces[] = {
    {0, +1, 1, +1, 2}, {0, -1, 1, -1, 2}, {1, +1, 0, -1, 2},
    {1, -1, 0, +1, 2}, {2, +1, 0, +1, 1}, {2, -1, 0, -1, 1},
};

void draw_box(const Eigen::Vector3d& edges, const Material& material) {
  const Eigen::Vector3d half = 0.5 * edges;
  glBegin(GL_QUADS);
  for (const BoxFace& face : kBoxFaces) {
    const double s_max = repeats(material, edges[face.right_axis]);
    const double t_max = repeats(material, edges[face.up_axis]);
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal[face.normal_axis] = face.normal_sign;
    glNormal3d(normal.x(), normal.y(), normal.z());
    // Counter-clockwise seen from outside: (-right, -up), (+right, -up), (+right, +up), ...
    constexpr double kCorners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& corner : kCorners) {
      Eigen::Vector3d vertex;
      vertex[face.normal_axis] = face.normal_sign * half[face.normal_axis];
      vertex[face.right_axis] = face.right_sign * corner[0] * half[face.right_axis];
      vertex[face.up_axis] = corner[1] * half[face.up_axis];
      glTexCoord2d(0.5 * (corner[0] + 1.0) * s_max, 0.5 * (1.0 - corner[1]) * t_max);
      glVertex3d(vertex.x(), vertex.y(), vertex.z());
    }
  }
  glEnd();
}

void draw_card(double width, double height) {
  const double hw = 0.5 * width;
  const double hh = 0.5 * height;
  glBegin(GL_QUADS);
  glNormal3d(1.0, 0.0, 0.0);
  glTexCoord2d(0.0, 1.0);
  glVertex3d(0.0, -hw, -hh);
  glTexCoord2d(1.0, 1.0);
  glVertex3d(0.0, hw, -hh);
  glTexCoord2d(1.0, 0.0);
  glVertex3d(0.0, hw, hh);
  glTexCoord2d(0.0, 0.0);
  glVertex3d(0.0, -hw, hh);
  glEnd();
}

void draw_plane(double extent_x, double extent_y, const Material& material) {
  const double hx = 0.5 * extent_x;
  const double hy = 0.5 * extent_y;
  const double s = repeats(material, extent_x);
  const double t = repeats(material, extent_y);
  glBegin(GL_QUADS);
  glNormal3d(0.0, 0.0, 1.0);
  glTexCoord2d(0.0, t);
  glVertex3d(-hx, -hy, 0.0);
  glTexCoord2d(s, t);
  glVertex3d(hx, -hy, 0.0);
  glTexCoord2d(s, 0.0);
  glVertex3d(hx, hy, 0.0);
  glTexCoord2d(0.0, 0.0);
  glVertex3d(-hx, hy, 0.0);
  glEnd();
}

void draw_cylinder(const UnitMeshLevel& meshes, double radius, double length,
                   const Material& material, bool with_caps) {
  const double circumference = 2.0 * std::numbers::pi * radius;
  set_texture_repeat(repeats(material, circumference), repeats(material, length));
  glPushMatrix();
  glScaled(radius, radius, length);
  glCallList(meshes.cylinder_side);
  glPopMatrix();
  if (!with_caps) return;
  set_texture_repeat(repeats(material, 2.0 * radius), repeats(material, 2.0 * radius));
  for (double sign : {1.0, -1.0}) {
    glPushMatrix();
    glTranslated(0.0, 0.0, sign * 0.5 * length);
    if (sign < 0) glRotated(180.0, 1.0, 0.0, 0.0);
    glScaled(radius, radius, 1.0);
    glCallList(meshes.disc);
    glPopMatrix();
  }
}

void draw_capsule(const UnitMeshLevel& meshes, double radius, double straight_length,
                  const Material& material) {
  if (straight_length > 0.0) draw_cylinder(meshes, radius, straight_length, material, false);
  const double circumference = 2.0 * std::numbers::pi * radius;
  set_texture_repeat(repeats(material, circumference), repeats(material, 0.25 * circumference));
  for (double sign : {1.0, -1.0}) {
    glPushMatrix();
    glTranslated(0.0, 0.0, sign * 0.5 * straight_length);
    if (sign < 0) glRotated(180.0, 1.0, 0.0, 0.0);
    glScaled(radius, radius, radius);
    glCallList(meshes.hemisphere);
    glPopMatrix();
  }
}

void draw_sphere(const UnitMeshLevel& meshes, double radius, const Material& material) {
  const double circumference = 2.0 * std::numbers::pi * radius;
  set_texture_repeat(repeats(material, circumference), repeats(material, 0.5 * circumference));
  glPushMatrix();
  glScaled(radius, radius, radius);
  glCallList(meshes.sphere);
  glPopMatrix();
}

}  // namespace

void draw_shape(const UnitMeshLevel& meshes, const Primitive& primitive) {
  const Eigen::Vector3d& d = primitive.dimensions;
  const Material& material = primitive.material;
  switch (primitive.shape) {
    case Shape::box: return draw_box(d, material);
    case Shape::sphere: return draw_sphere(meshes, d.x(), material);
    case Shape::cylinder: return draw_cylinder(meshes, d.x(), d.z(), material, true);
    case Shape::capsule: return draw_capsule(meshes, d.x(), d.z(), material);
    case Shape::card: return draw_card(d.y(), d.z());
    case Shape::plane: return draw_plane(d.x(), d.y(), material);
  }
}

}  // namespace mite::render
