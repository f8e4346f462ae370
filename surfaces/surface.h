#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mfstudy::surfaces {

/// Closest point C on a surface to a query point Q, with the outward unit
/// normal there and the signed distance (> 0 outside, < 0 inside the material).
struct SurfaceProjection {
  Eigen::Vector3d p_WC{Eigen::Vector3d::Zero()};
  Eigen::Vector3d n_W{Eigen::Vector3d::UnitZ()};
  double signed_distance_m{};
};

struct TriangleMesh;

/// A surface a physics engine holds as one of its own shapes (MuJoCo's
/// native contact): the material is below the plane, inside the sphere or
/// the cylinder, or below a height map z = h(x, y).
struct SurfacePrimitive {
  enum class Kind { kPlane, kSphere, kCylinder, kHeightMap };
  Kind kind{Kind::kPlane};
  /// Plane: a point on it; sphere: the centre; cylinder: a point on the axis;
  /// height map: its box's lowest corner (x, y, z minima).
  Eigen::Vector3d point_W{Eigen::Vector3d::Zero()};
  /// Plane: the outward unit normal; cylinder: the unit axis; height map:
  /// its box's highest corner.
  Eigen::Vector3d axis_W{Eigen::Vector3d::UnitZ()};
  double radius_m{};  ///< sphere and cylinder
};

/// A mesh that is a height map z = h(x, y) over its x-y bounding rectangle,
/// its material below: an open surface whose every face faces up (+z) and
/// whose faces' x-y shadows tile the rectangle once (their areas sum to its
/// area). Its box as a kHeightMap primitive; nullopt for any other mesh.
std::optional<SurfacePrimitive> FindHeightMap(const TriangleMesh& mesh);

/// What figures and 3-D frames draw of a surface: triangles with a unit normal
/// per vertex.
struct DisplayMesh;

/// An immutable rigid surface in the world frame W. Implementations: the
/// plane, the cylinder (the paper's arc) and triangle meshes, one file each.
class Surface {
 public:
  virtual ~Surface() = default;

  /// Closest point, outward normal and signed distance for the point p_WQ.
  virtual SurfaceProjection Project(const Eigen::Vector3d& p_WQ) const = 0;

  /// The part of the surface a 3-D frame shows of a motion within
  /// `region_W` (a plane: the region's footprint on it with a margin; a
  /// bounded surface: all of it); `planar`: the arm moves in the x-y plane,
  /// so the surface is shown as its cross-section there.
  virtual DisplayMesh MakeDisplayMesh(const Eigen::AlignedBox3d& region_W,
                                      bool planar) const = 0;

  /// The surface's trace in the x-y plane across a planar arm's reach, as a
  /// polyline (empty where the surface has no simple trace).
  virtual std::vector<Eigen::Vector3d> MakePlanarTrace() const = 0;

  /// The surface as a primitive shape; nullopt where it is none (a mesh).
  virtual std::optional<SurfacePrimitive> GetPrimitive() const = 0;

  /// Tool frame S_t at the closest point to p_WQ: rows are x_t, y_t, z_t in W,
  /// with z_t the outward normal and x_t the projection of `x_hint_W` (world x
  /// by default) onto the tangent plane; S_t v_W gives tool components.
  Eigen::Matrix3d CalcToolFrame(
      const Eigen::Vector3d& p_WQ,
      const Eigen::Vector3d& x_hint_W = Eigen::Vector3d::UnitX()) const;
};

/// How deep a capsule (segment a–b, radius r) reaches into the material:
/// the largest r − signed distance over the segment where that is positive;
/// a value ≤ 0 (not the clearance itself) when the capsule is clear.
/// Found by branch and bound on the 1-Lipschitz signed distance, to within
/// `resolution_m`, with at most `max_queries` projections (then a lower
/// bound).
double CalcCapsuleDepth(const Surface& surface, const Eigen::Vector3d& a_W,
                        const Eigen::Vector3d& b_W, double radius_m,
                        double resolution_m = 1e-4, int max_queries = 64);

/// v / |v| computed without overflow or underflow (v scaled by its largest
/// component first, so [0, 1e308, 1e308] and [0, 1e-160, 0] are directions
/// too); the zero vector where v is zero or not finite.
Eigen::Vector3d CalcUnitVector(const Eigen::Vector3d& v);

/// Infinite plane through `point_W` with outward normal `normal_W`.
struct PlaneSpec {
  Eigen::Vector3d point_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal_W{Eigen::Vector3d::UnitY()};
};

/// @throws std::invalid_argument if the normal is zero or not finite.
std::unique_ptr<Surface> MakePlaneSurface(const PlaneSpec& spec);

/// Infinite circular cylinder (the paper's arc surface in the plane normal to
/// its axis): the material is inside, the outward normal points away from the
/// axis.
struct CylinderSpec {
  Eigen::Vector3d center_W{Eigen::Vector3d::Zero()};  ///< a point on the axis
  Eigen::Vector3d axis_W{Eigen::Vector3d::UnitZ()};
  double radius_m{0.1};
};

/// @throws std::invalid_argument on a zero axis or a radius ≤ 0.
std::unique_ptr<Surface> MakeCylinderSurface(const CylinderSpec& spec);

/// A sphere: the material is inside, the outward normal points away from the
/// centre.
struct SphereSpec {
  Eigen::Vector3d center_W{Eigen::Vector3d::Zero()};
  double radius_m{0.1};
};

/// @throws std::invalid_argument on a centre not finite or a radius ≤ 0.
std::unique_ptr<Surface> MakeSphereSurface(const SphereSpec& spec);

/// A triangle mesh: vertices [m] and faces (vertex indices, counter-clockwise
/// seen from outside). An AABB tree is built once; a query returns the closest
/// point, the vertex normals interpolated there (unit, outward) and the signed
/// distance. Closed meshes: the sign comes from CGAL's inside test; open
/// meshes (a plate): from the side of the interpolated normal.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
};

struct DisplayMesh {
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> normals;
};

/// @param source names the mesh in error messages (e.g. its file).
/// @throws std::invalid_argument for an empty mesh, bad indices, a mesh that
///         is not a manifold surface, or (require_closed) an open one.
std::unique_ptr<Surface> MakeMeshSurface(const TriangleMesh& mesh,
                                         const std::string& source,
                                         bool require_closed = false);

/// Reads OFF, OBJ, STL or PLY with CGAL's IO (by extension) into a MeshSurface.
/// @throws std::invalid_argument naming the file and the rule it breaks.
std::unique_ptr<Surface> LoadMeshSurface(const std::string& path,
                                         bool require_closed = false);

/// Reads the triangles of an OFF, OBJ, STL or PLY file (CGAL's IO).
/// @throws std::invalid_argument naming the file and the rule it breaks.
TriangleMesh LoadTriangleMesh(const std::string& path);

/// Unit vertex normals of a manifold mesh (CGAL's Polygon Mesh Processing),
/// one per vertex, e.g. for smooth rendering.
std::vector<Eigen::Vector3d> CalcVertexNormals(const TriangleMesh& mesh);

/// Writes a mesh as OFF (for generated workpieces). @throws std::runtime_error.
void WriteMeshOff(const TriangleMesh& mesh, const std::string& path);

}  // namespace mfstudy::surfaces
