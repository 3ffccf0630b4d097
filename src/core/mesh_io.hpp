// Mesh files.
#pragma once
#include <string>
#include "reference/mesh.hpp"

namespace glp {

/// Loads a mesh file: .json ({"positions": [[x,y,z]...], "cells": [[i,j,k]...]},
/// the npm `bunny` layout, optional "normals" and "colors") or .obj. Validates
/// indices, counts and finiteness. Throws InputError naming the file and place.
Mesh loadMeshFile(const std::string& path);

}  // namespace glp
