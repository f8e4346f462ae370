#pragma once

// Closed meshes of known shape that the mesh tests compare with the
// analytic sphere and cylinder.

#include <Eigen/Core>
#include <cmath>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {

/// A closed UV sphere, n_lat bands × n_lon sectors.
inline TriangleMesh MakeUvSphere(const Eigen::Vector3d& center, double radius,
                                 int n_lat, int n_lon) {
  TriangleMesh m;
  m.vertices.push_back(center + Eigen::Vector3d(0, 0, radius));
  for (int i = 1; i < n_lat; ++i) {
    const double th = M_PI * i / n_lat;
    for (int j = 0; j < n_lon; ++j) {
      const double ph = 2 * M_PI * j / n_lon;
      m.vertices.push_back(center +
                           radius * Eigen::Vector3d(std::sin(th) * std::cos(ph),
                                                    std::sin(th) * std::sin(ph),
                                                    std::cos(th)));
    }
  }
  m.vertices.push_back(center - Eigen::Vector3d(0, 0, radius));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * n_lon + (j % n_lon); };
  for (int j = 0; j < n_lon; ++j)
    m.faces.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i < n_lat - 1; ++i)
    for (int j = 0; j < n_lon; ++j) {
      m.faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < n_lon; ++j)
    m.faces.push_back({south, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)});
  return m;
}

/// A closed, capped cylinder along z from z0 to z1 with n sectors.
inline TriangleMesh MakeClosedCylinder(const Eigen::Vector2d& c, double r,
                                       double z0, double z1, int n) {
  TriangleMesh m;
  for (double z : {z0, z1})
    for (int j = 0; j < n; ++j) {
      const double ph = 2 * M_PI * j / n;
      m.vertices.emplace_back(c.x() + r * std::cos(ph),
                              c.y() + r * std::sin(ph), z);
    }
  const int bottom = 2 * n, top = 2 * n + 1;
  m.vertices.emplace_back(c.x(), c.y(), z0);
  m.vertices.emplace_back(c.x(), c.y(), z1);
  for (int j = 0; j < n; ++j) {
    const int a = j, b = (j + 1) % n;
    m.faces.push_back({a, b, n + b});
    m.faces.push_back({a, n + b, n + a});
    m.faces.push_back({bottom, b, a});
    m.faces.push_back({top, n + a, n + b});
  }
  return m;
}

}  // namespace mfstudy::surfaces
