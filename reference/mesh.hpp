// Triangle meshes in object space.
#pragma once
#include <string>
#include <vector>
#include <glm/glm.hpp>

namespace glp {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   // one per position (unit length unless scaled on purpose)
  std::vector<glm::vec4> colors;    // one per position (glColor; used by colour material)
  std::vector<glm::uvec3> triangles;// counter-clockwise = front in object space
  /// > 0: the mesh is drawn as GL_POINTS of this size (its vertices, in order), not as
  /// its triangles (scene "mesh": {"type": "points"}; docs/vertex-inputs.md).
  int point_size = 0;
};

/// Built-in UV sphere of radius 1 with analytic normals. `level` >= 1; the sphere has
/// (4*level) slices and (2*level) stacks.
Mesh makeSphere(int level);
/// Built-in plane z = 0, [-1,1]^2, normal +z, `level` x `level` quads.
Mesh makePlane(int level);
/// Area-weighted vertex normals, normalized (for meshes without normals).
void computeVertexNormals(Mesh& mesh);

}  // namespace glp
