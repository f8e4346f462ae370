#include "surfaces/mesh_generators.h"

#include <cmath>

namespace mfstudy::surfaces {

TriangleMesh MakeHeightFieldPlate(
    const Eigen::Vector2d& origin, const Eigen::Vector2d& size, int nx, int ny,
    const std::function<double(double, double)>& height) {
  TriangleMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = origin.x() + size.x() * i / nx,
                   y = origin.y() + size.y() * j / ny;
      m.vertices.emplace_back(x, y, height(x, y));
    }
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

TriangleMesh MakeBumpyPlate(int cells_per_side) {
  // Under the iiwa's circle (Sec. VI-B): 0.4 m × 0.4 m around [0.56, −0.168],
  // at z ≈ 0.046 m, 3 mm bumps of 0.2 m wavelength on a dish of 2 mm depth at
  // the corners.
  const double xc = 0.56, yc = -0.168;
  return MakeHeightFieldPlate(
      Eigen::Vector2d(xc - 0.2, yc - 0.2), Eigen::Vector2d(0.4, 0.4),
      cells_per_side, cells_per_side, [=](double x, double y) {
        const double k = 2 * M_PI / 0.2;
        return 0.046 + 0.003 * std::sin(k * (x - xc)) * std::sin(k * (y - yc)) +
               0.05 * ((x - xc) * (x - xc) + (y - yc) * (y - yc));
      });
}

TriangleMesh MakeUvSphere(const Eigen::Vector3d& center, double radius,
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

TriangleMesh MakeClosedCylinder(const Eigen::Vector2d& c, double r, double z0,
                                double z1, int n) {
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
