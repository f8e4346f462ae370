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

}  // namespace mfstudy::surfaces
