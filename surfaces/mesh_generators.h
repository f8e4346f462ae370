#pragma once

#include <Eigen/Core>
#include <functional>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {

/// An open height-field plate z = z0 + height(x, y) over [x0, x0 + size_x] ×
/// [y0, y0 + size_y], nx × ny cells of two triangles each, normals up.
TriangleMesh MakeHeightFieldPlate(
    const Eigen::Vector2d& origin, const Eigen::Vector2d& size, int nx, int ny,
    const std::function<double(double, double)>& height);

/// The workpiece of data/studies/surfaces.json: a doubly curved, bumpy plate,
/// z = a·sin(2πx/λ)·sin(2πy/λ) + b·((x − xc)² + (y − yc)²) (docs/surfaces.md).
TriangleMesh MakeBumpyPlate(int cells_per_side);

}  // namespace mfstudy::surfaces
