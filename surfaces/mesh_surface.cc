// Triangle-mesh surfaces: CGAL's Surface_mesh, AABB tree, Polygon Mesh
// Processing normals and locate, Side_of_triangle_mesh. CGAL stays in this
// file.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/OFF/File_scanner_OFF.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/locate.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "surfaces/surface.h"

namespace mfstudy::surfaces {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vector = K::Vector_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
using VertexNormals = Mesh::Property_map<Mesh::Vertex_index, Vector>;

Eigen::Vector3d ToEigen(const Point& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d ToEigen(const Vector& v) { return {v.x(), v.y(), v.z()}; }

constexpr double kMaxCoordinate_m = 1e3;

[[noreturn]] void Fail(const std::string& source, const std::string& rule) {
  throw std::invalid_argument(source + ": " + rule);
}

}  // namespace

std::optional<SurfacePrimitive> FindHeightMap(const TriangleMesh& mesh) {
  if (mesh.vertices.empty() || mesh.faces.empty()) return std::nullopt;
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(v);
  double shadows = 0;
  for (const auto& f : mesh.faces) {
    for (int i : f)
      if (i < 0 || i >= static_cast<int>(mesh.vertices.size()))
        return std::nullopt;
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d n =
        (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
    if (!(n.z() > 1e-12 * n.norm())) return std::nullopt;  // not facing up
    shadows += 0.5 * n.z();
  }
  const double area = box.sizes().x() * box.sizes().y();
  if (!(area > 0) || std::abs(shadows - area) > 1e-9 * area)
    return std::nullopt;  // a hole, or faces over one another
  SurfacePrimitive out;
  out.kind = SurfacePrimitive::Kind::kHeightMap;
  out.point_W = box.min();
  out.axis_W = box.max();
  return out;
}

namespace {

class MeshSurface final : public Surface {
 public:
  MeshSurface(const TriangleMesh& in, const std::string& source,
              bool require_closed) {
    if (in.vertices.empty() || in.faces.empty())
      Fail(source, "the mesh is empty");
    std::vector<Point> points;
    points.reserve(in.vertices.size());
    for (const Eigen::Vector3d& v : in.vertices) {
      // Beyond this, CGAL's exact fallback overflows (GMP traps on inf).
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxCoordinate_m)
        Fail(source, "a vertex is not finite or is beyond 1e3 m");
      points.emplace_back(v.x(), v.y(), v.z());
    }
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(in.faces.size());
    for (const auto& f : in.faces) {
      for (int i : f)
        if (i < 0 || i >= static_cast<int>(points.size()))
          Fail(source, "a face index is out of range");
      polygons.push_back(
          {std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
    }
    if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
      Fail(source,
           "not a manifold surface (an edge is shared by more than two faces, "
           "a vertex is non-manifold, or faces are inconsistently oriented)");
    }
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh_);
    closed_ = CGAL::is_closed(mesh_);
    height_map_ = FindHeightMap(in);
    if (require_closed && !closed_)
      Fail(source, "the mesh is open; a closed mesh is required");
    normals_ = mesh_
                   .add_property_map<Mesh::Vertex_index, Vector>(
                       "v:normal", CGAL::NULL_VECTOR)
                   .first;
    PMP::compute_vertex_normals(mesh_, normals_);
    tree_ =
        std::make_unique<Tree>(faces(mesh_).first, faces(mesh_).second, mesh_);
    tree_->accelerate_distance_queries();
    if (closed_)
      side_ = std::make_unique<CGAL::Side_of_triangle_mesh<Mesh, K>>(*tree_);
  }

  SurfaceProjection Project(const Eigen::Vector3d& p_WQ) const override {
    const Point q(p_WQ.x(), p_WQ.y(), p_WQ.z());
    const auto location = PMP::locate_with_AABB_tree(q, *tree_, mesh_);
    const Point c = PMP::construct_point(location, mesh_);
    // Vertex normals interpolated at the closest point: continuous across
    // edges.
    Vector n = CGAL::NULL_VECTOR;
    const auto h = halfedge(location.first, mesh_);
    const Mesh::Vertex_index v[3] = {source(h, mesh_), target(h, mesh_),
                                     target(next(h, mesh_), mesh_)};
    for (int i = 0; i < 3; ++i) n = n + location.second[i] * normals_[v[i]];
    SurfaceProjection out;
    out.p_WC = ToEigen(c);
    out.n_W = ToEigen(n).normalized();
    const double d = (p_WQ - out.p_WC).norm();
    bool inside;
    if (closed_) {
      inside = (*side_)(q) == CGAL::ON_BOUNDED_SIDE;
    } else {
      inside = (p_WQ - out.p_WC).dot(out.n_W) < 0;
    }
    out.signed_distance_m = inside ? -d : d;
    return out;
  }

  // The whole mesh, with the vertex normals the queries interpolate.
  DisplayMesh MakeDisplayMesh(const Eigen::AlignedBox3d&, bool) const override {
    DisplayMesh m;
    for (Mesh::Vertex_index v : mesh_.vertices()) {
      m.mesh.vertices.push_back(ToEigen(mesh_.point(v)));
      m.normals.push_back(ToEigen(normals_[v]));
    }
    for (Mesh::Face_index f : mesh_.faces()) {
      std::array<int, 3> tri;
      int i = 0;
      for (Mesh::Vertex_index v :
           vertices_around_face(halfedge(f, mesh_), mesh_))
        tri[i++] = static_cast<int>(v);
      m.mesh.faces.push_back(tri);
    }
    return m;
  }

  std::vector<Eigen::Vector3d> MakePlanarTrace() const override { return {}; }

  std::optional<SurfacePrimitive> GetPrimitive() const override {
    return height_map_;
  }

 private:
  Mesh mesh_;
  std::optional<SurfacePrimitive> height_map_;
  VertexNormals normals_;
  bool closed_{false};
  std::unique_ptr<Tree> tree_;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<Mesh, K>> side_;
};

}  // namespace

std::unique_ptr<Surface> MakeMeshSurface(const TriangleMesh& mesh,
                                         const std::string& source,
                                         bool require_closed) {
  return std::make_unique<MeshSurface>(mesh, source, require_closed);
}

namespace {

using Soup = std::vector<std::vector<std::size_t>>;

// CGAL's read_OFF sizes its arrays from the header's counts and each face's
// count before reading them, so a few malformed bytes can ask for gigabytes
// (mesh_fuzz found a 19 GB request). OFF files are therefore read here with
// CGAL's scanner, every declared size bounded first: each vertex and face
// takes at least two bytes of the file, and a face has three vertices.
// CGAL 5.5's OFF header reader doubles the declared edge count in an int
// before checking it (signed overflow on a large negative count, found by
// mesh_fuzz) and reads binary OFF counts unchecked. The header's tokens are
// therefore checked first: binary OFF is refused, and every count must be a
// non-negative integer no larger than the file.
void CheckOffHeader(const std::string& path, std::uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  auto next_token = [&in]() {
    std::string token;
    while (in >> token) {
      if (token[0] != '#') return token;
      std::string rest;
      std::getline(in, rest);
    }
    return std::string();
  };
  // The keyword as a word of its own, and plain OFF only: CGAL reads a
  // keyword up to its last letter (so "OFF" glued to other bytes passes it),
  // and its scanners of the texture variant (STOFF) read outside their
  // arrays (both found by mesh_fuzz). A triangle surface needs neither.
  const std::string keyword = next_token();
  if (keyword.find("OFF") == std::string::npos) return;  // CGAL refuses it
  if (keyword != "OFF")
    Fail(path,
         "only plain ASCII OFF is read: the first word must be OFF, "
         "not \"" +
             keyword.substr(0, 20) +
             "\" (no colour, normal, "
             "texture or binary variants)");
  std::string token = next_token();
  if (token.rfind("BINARY", 0) == 0)
    Fail(path,
         "binary OFF is not supported: write the mesh as ASCII OFF, "
         "STL or PLY");
  for (int k = 0; k < 3; ++k, token = next_token()) {
    const bool digits = !token.empty() && token.size() <= 18 &&
                        std::all_of(token.begin(), token.end(), [](char c) {
                          return c >= '0' && c <= '9';
                        });
    if (!digits || std::stoull(token) > bytes)
      Fail(path,
           "the OFF header's counts must be non-negative integers no "
           "larger than the file (" +
               std::to_string(bytes) + " bytes); found \"" +
               token.substr(0, 20) + "\"");
  }
}

bool ReadOffTriangles(const std::string& path, std::vector<Point>& points,
                      Soup& polygons) {
  const std::uintmax_t bytes = std::filesystem::file_size(path);
  CheckOffHeader(path, bytes);
  std::ifstream in(path, std::ios::binary);
  CGAL::File_scanner_OFF scanner(in);
  if (!in) return false;
  const std::size_t n_vertices = scanner.size_of_vertices();
  const std::size_t n_faces = scanner.size_of_facets();
  if (n_vertices > bytes / 2 || n_faces > bytes / 2 ||
      n_vertices + n_faces > bytes / 2) {
    Fail(path, "header declares " + std::to_string(n_vertices) +
                   " vertices and " + std::to_string(n_faces) +
                   " faces, more than a file of " + std::to_string(bytes) +
                   " bytes holds");
  }
  points.reserve(n_vertices);
  for (std::size_t i = 0; i < n_vertices; ++i) {
    double x = 0, y = 0, z = 0, w = 1;
    scanner.scan_vertex(x, y, z, w);
    if (!in || !(w != 0)) return false;
    points.emplace_back(x / w, y / w, z / w);
  }
  polygons.reserve(n_faces);
  for (std::size_t i = 0; i < n_faces; ++i) {
    std::size_t corners = 0;
    scanner.scan_facet(corners, i);
    if (!in && !in.eof()) return false;
    if (corners != 3) Fail(path, "faces must be triangles");
    std::vector<std::size_t> face(3);
    for (std::size_t j = 0; j < 3; ++j) {
      scanner.scan_facet_vertex_index(face[j], j + 1, i);
      if (!in) return false;
    }
    if (scanner.has_fcolors()) {
      unsigned char r, g, b;
      scanner.scan_color(r, g, b);
    }
    polygons.push_back(std::move(face));
  }
  return !in.fail();
}

// CGAL's PLY reader sizes each list (a face's vertex indices) from a count
// read from the file: with a count type wider than 8 bits one face can ask for
// gigabytes, so only 8-bit counts (the usual `list uchar int`) are read.
void CheckPlyListCounts(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
    std::istringstream words(line);
    std::string keyword, kind, count_type;
    words >> keyword >> kind >> count_type;
    if (keyword == "property" && kind == "list" && count_type != "uchar" &&
        count_type != "uint8" && count_type != "char" && count_type != "int8") {
      Fail(path, "PLY list count type '" + count_type.substr(0, 16) +
                     "' is wider than 8 bits (use list uchar)");
    }
  }
}

}  // namespace

TriangleMesh LoadTriangleMesh(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    Fail(path, "is a folder, not a mesh file");
  if (!std::ifstream(path).good()) Fail(path, "cannot open mesh file");
  std::vector<Point> points;
  Soup polygons;
  bool read = false;
  try {
    const std::filesystem::path extension =
        std::filesystem::path(path).extension();
    if (extension == ".ply") CheckPlyListCounts(path);
    read = extension == ".off"
               ? ReadOffTriangles(path, points, polygons)
               : CGAL::IO::read_polygon_soup(path, points, polygons);
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    // CGAL's readers throw on some malformed files (a negative count
    // becomes a vector::resize beyond max_size): a bad input, not a failure.
    Fail(path, std::string("not a readable mesh: ") + e.what());
  }
  if (!read || points.empty()) {
    Fail(path, "not a readable OFF, OBJ, STL or PLY mesh, or empty");
  }
  TriangleMesh mesh;
  for (const Point& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  for (const auto& poly : polygons) {
    if (poly.size() != 3) Fail(path, "faces must be triangles");
    mesh.faces.push_back({int(poly[0]), int(poly[1]), int(poly[2])});
  }
  return mesh;
}

std::unique_ptr<Surface> LoadMeshSurface(const std::string& path,
                                         bool require_closed) {
  return MakeMeshSurface(LoadTriangleMesh(path), path, require_closed);
}

std::vector<Eigen::Vector3d> CalcVertexNormals(const TriangleMesh& in) {
  std::vector<Point> points;
  for (const Eigen::Vector3d& v : in.vertices)
    points.emplace_back(v.x(), v.y(), v.z());
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& f : in.faces)
    polygons.push_back(
        {std::size_t(f[0]), std::size_t(f[1]), std::size_t(f[2])});
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  auto normals = mesh.add_property_map<Mesh::Vertex_index, Vector>(
                         "v:normal", CGAL::NULL_VECTOR)
                     .first;
  PMP::compute_vertex_normals(mesh, normals);
  std::vector<Eigen::Vector3d> out;
  for (Mesh::Vertex_index v : mesh.vertices())
    out.push_back(ToEigen(normals[v]));
  return out;
}

void WriteMeshOff(const TriangleMesh& mesh, const std::string& path) {
  // Written beside the target and renamed over it once complete: a failed
  // write leaves no truncated mesh (and an earlier file as it was).
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  std::ofstream out(tmp);
  out.precision(17);
  out << "OFF\n" << mesh.vertices.size() << " " << mesh.faces.size() << " 0\n";
  for (const Eigen::Vector3d& v : mesh.vertices)
    out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : mesh.faces)
    out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  out.close();
  if (!out || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write (disk full?)");
  }
}

}  // namespace mfstudy::surfaces
