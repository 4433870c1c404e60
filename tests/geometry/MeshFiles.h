#pragma once
// Test meshes (box, UV ellipsoid) and writers for the mesh formats the importer reads. Written
// here, independently of geometry/, so that the importer is checked against files it did not make.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace hfdib::test {

struct MeshData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

/// Box with full sides (a, b, c), centred at the origin, 12 outward triangles.
inline MeshData boxMesh(double a, double b, double c) {
  MeshData m;
  for (int n = 0; n < 8; ++n)
    m.vertices.emplace_back((n & 1 ? 0.5 : -0.5) * a, (n & 2 ? 0.5 : -0.5) * b,
                            (n & 4 ? 0.5 : -0.5) * c);
  // Quads (outward, counter-clockwise) by vertex bits: -x, +x, -y, +y, -z, +z.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

/// UV ellipsoid: rings x segments, poles as single vertices; outward orientation by construction
/// (checked per triangle against the position vector).
inline MeshData ellipsoidMesh(const Eigen::Vector3d& axes, int rings, int segments) {
  MeshData m;
  const double pi = std::numbers::pi;
  m.vertices.emplace_back(0, 0, axes.z());
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = pi * i / rings, phi = 2 * pi * j / segments;
      m.vertices.emplace_back(axes.x() * std::sin(theta) * std::cos(phi),
                              axes.y() * std::sin(theta) * std::sin(phi),
                              axes.z() * std::cos(theta));
    }
  m.vertices.emplace_back(0, 0, -axes.z());
  const int south = int(m.vertices.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  auto add = [&](int a, int b, int c) {
    const Eigen::Vector3d n = (m.vertices[b] - m.vertices[a]).cross(m.vertices[c] - m.vertices[a]);
    if (n.dot(m.vertices[a] + m.vertices[b] + m.vertices[c]) > 0)
      m.triangles.push_back({a, b, c});
    else
      m.triangles.push_back({a, c, b});
  };
  for (int j = 0; j < segments; ++j) {
    add(0, at(1, j), at(1, j + 1));
    add(south, at(rings - 1, j + 1), at(rings - 1, j));
    for (int i = 1; i + 1 < rings; ++i) {
      add(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      add(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  }
  return m;
}

inline MeshData transformed(MeshData m, const Eigen::Matrix3d& rotation,
                            const Eigen::Vector3d& shift) {
  for (auto& v : m.vertices) v = rotation * v + shift;
  return m;
}

inline Eigen::Vector3d faceNormal(const MeshData& m, const std::array<int, 3>& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]])
      .cross(m.vertices[t[2]] - m.vertices[t[0]])
      .normalized();
}

inline void writeOff(const MeshData& m, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "OFF\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& v : m.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

inline void writeObj(const MeshData& m, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  for (const auto& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

inline void writePly(const MeshData& m, const std::string& path) {
  std::ofstream out(path);
  out.precision(17);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
      << "\nproperty double x\nproperty double y\nproperty double z\nelement face "
      << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices) out << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

inline void writeAsciiStl(const MeshData& m, const std::string& path) {
  std::ofstream out(path);
  out.precision(9);
  out << "solid test\n";
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n = faceNormal(m, t);
    out << " facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto& v = m.vertices[t[k]];
      out << "   vertex " << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
}

/// Binary STL: 80-byte header, uint32 count, per facet 12 float32 and a uint16 (little endian).
inline void writeBinaryStl(const MeshData& m, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = "binary stl written by hfdib tests";
  out.write(header, 80);
  const std::uint32_t count = std::uint32_t(m.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : m.triangles) {
    float data[12];
    const Eigen::Vector3d n = faceNormal(m, t);
    for (int a = 0; a < 3; ++a) data[a] = float(n[a]);
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) data[3 + 3 * k + a] = float(m.vertices[t[k]][a]);
    out.write(reinterpret_cast<const char*>(data), sizeof data);
    const std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
}

}  // namespace hfdib::test
