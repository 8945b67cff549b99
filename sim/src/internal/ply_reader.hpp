#pragma once
/// @file
/// PLY files (Greg Turk's polygon format: ascii, binary_little_endian, binary_big_endian) read
/// without assimp. Debian 12's assimp 5.2 cannot be given a PLY file from an untrusted catalog
/// (all found by fuzzing, docs/reliability.md): a header without an end_header line, or with
/// other bytes after it, makes it read forever; a face list of 4000000000 indices, or a vertex
/// count of 400000000 in a file of three lines, makes it allocate that much (tens of GB) before
/// it looks at what follows; and it misreads a valid binary file whose data begins with a line
/// feed or carriage return byte (a first x of 1.0000012, little endian). This reader never sizes
/// anything by a count in the file: what it keeps grows with what the file holds. Private to
/// graspd_sim.

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace graspd::sim::internal {

/// The vertices and polygons of a PLY file, as it lists them.
struct PlyMesh {
  std::vector<Eigen::Vector3f> vertices;  ///< the x, y, z properties of element "vertex"
  /// The "vertex_indices" (or "vertex_index") lists of element "face", one after the other; those
  /// of fewer than three indices are dropped. Indices are not checked against the vertices.
  std::vector<std::int64_t> face_indices;
  /// Where each kept face's indices end in face_indices (face f is [face_ends[f-1], face_ends[f])).
  std::vector<std::size_t> face_ends;
  /// Which face of the file each kept face is (its index among all faces, for messages).
  std::vector<std::uint64_t> face_numbers;
};

/// Whether `head` (the file's first bytes) begins as a PLY file does: "ply", in any case (the
/// magic assimp's reader accepts too).
bool begins_as_ply(std::string_view head);

/// The mesh of the PLY file whose bytes are `file`. Other elements and properties (normals,
/// colours, tristrips, ...) are read past and dropped. Throws std::runtime_error saying what is
/// wrong and where (header line, body line or byte): a header that does not end, an unknown
/// keyword or type, a value that is not a number of its property's type, a negative list count,
/// a file that ends before its elements do, a vertex coordinate that is not finite, a vertex
/// element without x, y and z.
PlyMesh read_ply(std::string_view file);

}  // namespace graspd::sim::internal
