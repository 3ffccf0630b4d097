// Scene files, the good path: GL's defaults, 0-255 colours, float rounding, every
// field, variants, mesh files and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <glm/gtc/matrix_transform.hpp>
#include "core/errors.hpp"
#include "core/mesh_io.hpp"
#include "core/scene.hpp"
#include "core/scene_json.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;

double f(double x) { return double(float(x)); }  // what GL receives
glm::dvec4 f4(double r, double g, double b, double a) { return {f(r), f(g), f(b), f(a)}; }

Scene one(const std::string& text, const std::string& path = "scene.json") {
  const std::vector<Scene> v = parseScene(text, path);
  EXPECT_EQ(v.size(), 1u);
  return v.empty() ? Scene{} : v[0];
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("glp_parse_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    fs::create_directories((path / name).parent_path());
    std::ofstream(path / name, std::ios::binary) << text;
    return (path / name).string();
  }
};

const char* kSphere = R"({"mesh": {"type": "sphere", "level": 2}})";

TEST(SceneParse, DefaultsAreGLsInitialState) {
  const Scene s = one(kSphere);
  EXPECT_EQ(s.width, 256);
  EXPECT_EQ(s.height, 256);
  EXPECT_EQ(s.name, "scene");
  EXPECT_EQ(s.source_path, "scene.json");
  const LightingState& st = s.state;
  // GL 2.1 tables 6.9-6.11: every light disabled; LIGHT0 diffuse/specular white.
  for (int i = 0; i < kMaxLights; ++i) {
    SCOPED_TRACE(i);
    const Light& l = st.lights[size_t(i)];
    EXPECT_FALSE(l.enabled);
    EXPECT_EQ(l.ambient, glm::dvec4(0, 0, 0, 1));
    EXPECT_EQ(l.diffuse, i == 0 ? glm::dvec4(1) : glm::dvec4(0, 0, 0, 1));
    EXPECT_EQ(l.specular, i == 0 ? glm::dvec4(1) : glm::dvec4(0, 0, 0, 1));
    EXPECT_EQ(l.position, glm::dvec4(0, 0, 1, 0));
    EXPECT_EQ(l.spot_direction, glm::dvec3(0, 0, -1));
    EXPECT_EQ(l.spot_exponent, 0);
    EXPECT_EQ(l.spot_cutoff, 180);
    EXPECT_EQ(l.constant_attenuation, 1);
    EXPECT_EQ(l.linear_attenuation, 0);
    EXPECT_EQ(l.quadratic_attenuation, 0);
  }
  for (const Material* m : {&st.front, &st.back}) {
    EXPECT_EQ(m->ambient, glm::dvec4(0.2, 0.2, 0.2, 1));
    EXPECT_EQ(m->diffuse, glm::dvec4(0.8, 0.8, 0.8, 1));
    EXPECT_EQ(m->specular, glm::dvec4(0, 0, 0, 1));
    EXPECT_EQ(m->emission, glm::dvec4(0, 0, 0, 1));
    EXPECT_EQ(m->shininess, 0);
  }
  EXPECT_EQ(st.model.ambient, glm::dvec4(0.2, 0.2, 0.2, 1));
  EXPECT_FALSE(st.model.local_viewer);
  EXPECT_FALSE(st.model.two_side);
  EXPECT_FALSE(st.model.separate_specular);
  EXPECT_FALSE(st.color_material.enabled);
  EXPECT_EQ(st.color_material.face, Face::FrontAndBack);
  EXPECT_EQ(st.color_material.mode, ColorMaterialMode::AmbientAndDiffuse);
  EXPECT_FALSE(st.normalize);
  EXPECT_FALSE(st.rescale_normal);
  EXPECT_TRUE(st.clamp_color);
  EXPECT_EQ(st.specular_model, SpecularModel::Blinn);
  // The default camera looks down -z at the mesh: the modelview is a pure translation.
  EXPECT_EQ(s.eyeFromObject[0], glm::dvec4(1, 0, 0, 0));
  EXPECT_EQ(s.eyeFromObject[1], glm::dvec4(0, 1, 0, 0));
  EXPECT_EQ(s.eyeFromObject[2], glm::dvec4(0, 0, 1, 0));
  EXPECT_LT(s.eyeFromObject[3].z, -1);
  // Lights are specified under the camera's world-to-eye matrix by default.
  EXPECT_EQ(st.eyeFromLight, s.eyeFromObject);
  EXPECT_EQ(s.mesh.positions.size(), size_t(5 * 9));
}

TEST(SceneParse, AListedLightIsOnAndKeepsItsGLDefaults) {
  const Scene s = one(R"({"mesh": {"type": "sphere"}, "lights": [{}, {"position": [1, 2, 3, 1]}, {"index": 5, "enabled": false}]})");
  EXPECT_TRUE(s.state.lights[0].enabled);
  EXPECT_EQ(s.state.lights[0].diffuse, glm::dvec4(1));  // LIGHT0's white
  EXPECT_TRUE(s.state.lights[1].enabled);
  EXPECT_EQ(s.state.lights[1].diffuse, glm::dvec4(0, 0, 0, 1));  // LIGHT1's black
  EXPECT_EQ(s.state.lights[1].position, glm::dvec4(1, 2, 3, 1));
  EXPECT_FALSE(s.state.lights[2].enabled);
  EXPECT_FALSE(s.state.lights[5].enabled);
}

TEST(SceneParse, NumbersAreRoundedToFloatOnce) {
  const Scene s = one(R"({"mesh": {"type": "sphere"}, "material": {"diffuse": [0.1, 0.2, 0.3], "shininess": 12.3},
                          "lights": [{"position": [0.7, 0.11, 1.3, 0], "linear_attenuation": 0.01}]})");
  EXPECT_EQ(s.state.front.diffuse, f4(0.1, 0.2, 0.3, 1));
  EXPECT_EQ(s.state.front.shininess, f(12.3));
  EXPECT_EQ(s.state.lights[0].position, f4(0.7, 0.11, 1.3, 0));
  EXPECT_EQ(s.state.lights[0].linear_attenuation, f(0.01));
  EXPECT_EQ(s.state.back.diffuse, s.state.front.diffuse);  // "material" sets both faces
}

TEST(SceneParse, EightBitColoursDivideBy255ThenRound) {
  const Scene s = one(R"({"mesh": {"type": "sphere"}, "colors_8bit": true,
                          "material": {"ambient": [255, 128, 0], "diffuse": [20, 101, 171, 51], "shininess": 23},
                          "light_model": {"ambient": [51, 102, 153]},
                          "lights": [{"ambient": [31, 31, 31]}]})");
  EXPECT_EQ(s.state.front.ambient, f4(1, 128 / 255.0, 0, 1));
  EXPECT_EQ(s.state.front.diffuse, f4(20 / 255.0, 101 / 255.0, 171 / 255.0, 51 / 255.0));
  EXPECT_EQ(s.state.front.shininess, 23);  // not a colour: not divided
  EXPECT_EQ(s.state.model.ambient, f4(0.2, 0.4, 0.6, 1));
  EXPECT_EQ(s.state.lights[0].ambient, f4(31 / 255.0, 31 / 255.0, 31 / 255.0, 1));
  // Colours outside [0,1] (or [0,255]) are legal GL values and kept.
  const Scene u = one(R"({"mesh": {"type": "sphere"}, "material": {"diffuse": [2, -1, 0.5, 1.5]}})");
  EXPECT_EQ(u.state.front.diffuse, glm::dvec4(2, -1, 0.5, 1.5));
}

TEST(SceneParse, GLBoundaryValuesAreAccepted) {
  for (const char* v : {"0", "128", "0.0", "127.99"}) {
    const Scene s = one(std::string(R"({"mesh": {"type": "sphere"}, "material": {"shininess": )") + v +
                        R"(}, "lights": [{"spot_exponent": )" + v + R"(, "spot_cutoff": 45}]})");
    EXPECT_EQ(s.state.front.shininess, f(std::stod(v)));
    EXPECT_EQ(s.state.lights[0].spot_exponent, f(std::stod(v)));
  }
  for (double c : {0.0, 0.5, 90.0, 180.0}) {
    const Scene s = one(R"({"mesh": {"type": "sphere"}, "lights": [{"spot_cutoff": )" + std::to_string(c) + "}]}");
    EXPECT_EQ(s.state.lights[0].spot_cutoff, c);
  }
  const Scene a = one(R"({"mesh": {"type": "sphere"}, "lights": [{"position": [0, 0, 5, 1],
      "constant_attenuation": 0, "linear_attenuation": 0, "quadratic_attenuation": 0.5}]})");
  EXPECT_EQ(a.state.lights[0].constant_attenuation, 0);
  EXPECT_EQ(a.state.lights[0].quadratic_attenuation, 0.5);
  // A directional light may have all attenuations 0 (GL ignores them there).
  const Scene d = one(R"({"mesh": {"type": "sphere"}, "lights": [{"constant_attenuation": 0}]})");
  EXPECT_EQ(d.state.lights[0].constant_attenuation, 0);
  // Nine entries are too many, but eight (GL_MAX_LIGHTS) are fine.
  std::string eight = R"({"mesh": {"type": "sphere"}, "lights": [)";
  for (int i = 0; i < 8; ++i) eight += i ? ",{}" : "{}";
  const Scene e = one(eight + "]}");
  for (const Light& l : e.state.lights) EXPECT_TRUE(l.enabled);
}

TEST(SceneParse, EveryTopLevelField) {
  const Scene s = one(R"({
    "description": "all of it",
    "mesh": {"type": "plane", "level": 3},
    "image": {"width": 40, "height": 30},
    "transform": {"scale": [2, 3, 4], "rotate_deg": [0, 1, 0, 30], "translate": [1, 2, 3]},
    "camera": {"eye": [1, 2, 20], "target": [1, 2, 3], "up": [0, 1, 0], "fovy_deg": 40, "near": 2, "far": 50},
    "light_space": "eye",
    "lights": [
      {"index": 3, "ambient": [0.1, 0.2, 0.3, 0.4], "diffuse": [0.5, 0.6, 0.7], "specular": [0.8, 0.9, 1.0],
       "position": [1, 2, 3, 1], "spot_direction": [0, -1, -1], "spot_exponent": 5, "spot_cutoff": 60,
       "constant_attenuation": 0.5, "linear_attenuation": 0.25, "quadratic_attenuation": 0.125}
    ],
    "front_material": {"ambient": [0.1, 0.1, 0.1], "diffuse": [0.2, 0.3, 0.4], "specular": [0.5, 0.5, 0.5],
                       "emission": [0.01, 0.02, 0.03], "shininess": 64},
    "back_material": {"diffuse": [0.9, 0.1, 0.1], "shininess": 7},
    "light_model": {"ambient": [0.05, 0.05, 0.05, 1], "local_viewer": true, "two_side": true, "separate_specular": true},
    "color_material": {"face": "back", "mode": "specular"},
    "normalize": true,
    "rescale_normal": true,
    "specular_model": "phong",
    "clamp_color": false
  })");
  EXPECT_EQ(s.width, 40);
  EXPECT_EQ(s.height, 30);
  EXPECT_EQ(s.mesh.positions.size(), 16u);
  const glm::dmat4 world = glm::translate(glm::dmat4(1), glm::dvec3(1, 2, 3)) *
                           glm::rotate(glm::dmat4(1), glm::radians(30.0), glm::dvec3(0, 1, 0)) *
                           glm::scale(glm::dmat4(1), glm::dvec3(2, 3, 4));
  const glm::dmat4 eye = glm::lookAt(glm::dvec3(1, 2, 20), glm::dvec3(1, 2, 3), glm::dvec3(0, 1, 0));
  EXPECT_EQ(s.eyeFromObject, scene_detail::toFloat(eye * world));
  EXPECT_EQ(s.clipFromEye, scene_detail::toFloat(glm::perspective(glm::radians(40.0), 40.0 / 30.0, 2.0, 50.0)));
  EXPECT_EQ(s.state.eyeFromLight, glm::dmat4(1));  // light_space "eye"
  const Light& l = s.state.lights[3];
  EXPECT_TRUE(l.enabled);
  EXPECT_FALSE(s.state.lights[0].enabled);
  EXPECT_EQ(l.ambient, f4(0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(l.diffuse, f4(0.5, 0.6, 0.7, 1));
  EXPECT_EQ(l.specular, f4(0.8, 0.9, 1.0, 1));
  EXPECT_EQ(l.position, glm::dvec4(1, 2, 3, 1));
  EXPECT_EQ(l.spot_direction, glm::dvec3(0, -1, -1));
  EXPECT_EQ(l.spot_exponent, 5);
  EXPECT_EQ(l.spot_cutoff, 60);
  EXPECT_EQ(l.constant_attenuation, 0.5);
  EXPECT_EQ(l.linear_attenuation, 0.25);
  EXPECT_EQ(l.quadratic_attenuation, 0.125);
  EXPECT_EQ(s.state.front.emission, f4(0.01, 0.02, 0.03, 1));
  EXPECT_EQ(s.state.front.shininess, 64);
  EXPECT_EQ(s.state.back.diffuse, f4(0.9, 0.1, 0.1, 1));
  EXPECT_EQ(s.state.back.ambient, glm::dvec4(0.2, 0.2, 0.2, 1));  // untouched: GL default
  EXPECT_EQ(s.state.back.shininess, 7);
  EXPECT_EQ(s.state.model.ambient, f4(0.05, 0.05, 0.05, 1));
  EXPECT_TRUE(s.state.model.local_viewer);
  EXPECT_TRUE(s.state.model.two_side);
  EXPECT_TRUE(s.state.model.separate_specular);
  EXPECT_TRUE(s.state.color_material.enabled);
  EXPECT_EQ(s.state.color_material.face, Face::Back);
  EXPECT_EQ(s.state.color_material.mode, ColorMaterialMode::Specular);
  EXPECT_TRUE(s.state.normalize);
  EXPECT_TRUE(s.state.rescale_normal);
  EXPECT_EQ(s.state.specular_model, SpecularModel::Phong);
  EXPECT_FALSE(s.state.clamp_color);
}

TEST(SceneParse, LightSpacesAndExplicitMatrices) {
  const std::string base = R"({"mesh": {"type": "sphere"}, "transform": {"translate": [0, 1, 0]},
      "camera": {"eye": [0, 0, 10], "target": [0, 0, 0]}, )";
  const glm::dmat4 eye = scene_detail::toFloat(glm::lookAt(glm::dvec3(0, 0, 10), glm::dvec3(0), glm::dvec3(0, 1, 0)));
  const glm::dmat4 world = glm::translate(glm::dmat4(1), glm::dvec3(0, 1, 0));
  EXPECT_EQ(one(base + R"("light_space": "world"})").state.eyeFromLight, eye);
  EXPECT_EQ(one(base + R"("light_space": "eye"})").state.eyeFromLight, glm::dmat4(1));
  EXPECT_EQ(one(base + R"("light_space": "object"})").state.eyeFromLight, scene_detail::toFloat(eye * world));
  const Scene m = one(base + R"("light_modelview": [2,0,0,0, 0,2,0,0, 0,0,2,0, 1,2,3,1]})");
  EXPECT_EQ(m.state.eyeFromLight[3], glm::dvec4(1, 2, 3, 1));
  EXPECT_EQ(m.state.eyeFromLight[0][0], 2);

  const Scene c = one(R"({"mesh": {"type": "sphere"}, "camera": {
      "modelview": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,-5,1],
      "projection": [1,0,0,0, 0,1,0,0, 0,0,-1.2,-1, 0,0,-2.2,0]}})");
  EXPECT_EQ(c.eyeFromObject[3], glm::dvec4(0, 0, -5, 1));
  EXPECT_EQ(c.clipFromEye[2], f4(0, 0, -1.2, -1));
  EXPECT_EQ(c.clipFromEye[3], f4(0, 0, -2.2, 0));
}

TEST(SceneParse, MeshOptions) {
  const Scene w = one(R"({"mesh": {"type": "sphere", "level": 2, "colors": [0.5, 0.25, 1]}})");
  for (const glm::vec4& c : w.mesh.colors) EXPECT_EQ(c, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  const Scene b = one(R"({"mesh": {"type": "sphere", "level": 2, "colors": [128, 0, 255], "color_scale": 2,
                                   "color_offset": [0, 0, 0, -0.5]}, "colors_8bit": true})");
  // c * scale + offset; the offset is a colour, so 8-bit too; the scale is not.
  EXPECT_EQ(b.mesh.colors[0], glm::vec4(float(f(128 / 255.0) * 2), 0.0f, 2.0f, float(2 + f(-0.5 / 255))));
  const Scene n = one(R"({"mesh": {"type": "sphere", "level": 2, "colors": "normal", "normal_length": 2.5}})");
  for (size_t i = 0; i < n.mesh.normals.size(); ++i) EXPECT_NEAR(glm::length(glm::dvec3(n.mesh.normals[i])), 2.5, 1e-5);
  EXPECT_NEAR(n.mesh.colors[0].y, 1.0f, 1e-6);  // north pole: n = +y
  const Scene p = one(R"({"mesh": {"type": "plane", "level": 2, "colors": "position"}})");
  EXPECT_EQ(p.mesh.colors.front(), glm::vec4(0, 0, 0.5f, 1));
  EXPECT_EQ(p.mesh.colors.back(), glm::vec4(1, 1, 0.5f, 1));
  const Scene cut = one(R"({"mesh": {"type": "sphere", "level": 4, "cut_above_z": 0}})");
  const Scene full = one(R"({"mesh": {"type": "sphere", "level": 4}})");
  EXPECT_LT(cut.mesh.triangles.size(), full.mesh.triangles.size());
  EXPECT_GT(cut.mesh.triangles.size(), 0u);
}

TEST(SceneParse, MeshFilesObjAndJson) {
  TempDir tmp;
  tmp.write("m/quad.obj",
            "# quad with normals\r\nv 0 0 0\nv 1 0 0\nv 1 1 0 \nv 0 1 0\nvn 0 0 1\nvt 0 0\ns off\ng a\n"
            "f 1//1 2//1 3//1 4//1\n");
  tmp.write("m/tri_colors.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf -3 -2 -1\n");
  tmp.write("m/tetra.json", R"({"positions": [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],
      "cells": [[0,2,1],[0,1,3],[0,3,2],[1,2,3]], "colors": [[1,0,0],[0,1,0],[0,0,1],[1,1,1,0.5]]})");
  tmp.write("m/normals.json", R"({"positions": [[0,0,0],[1,0,0],[0,1,0]], "cells": [[0,1,2]],
      "normals": [[0,0,1],[0,0,2],[0,1,1]]})");
  const std::string scene = (tmp.path / "s.json").string();
  const Scene q = one(R"({"mesh": {"type": "file", "path": "m/quad.obj"}})", scene);
  EXPECT_EQ(q.mesh.positions.size(), 4u);
  EXPECT_EQ(q.mesh.triangles.size(), 2u);
  for (const glm::vec3& nn : q.mesh.normals) EXPECT_EQ(nn, glm::vec3(0, 0, 1));
  const Scene t = one(R"({"mesh": {"type": "file", "path": "m/tri_colors.obj"}})", scene);
  EXPECT_EQ(t.mesh.colors[1], glm::vec4(0, 1, 0, 1));
  EXPECT_EQ(t.mesh.triangles[0], glm::uvec3(0, 1, 2));
  for (const glm::vec3& nn : t.mesh.normals) EXPECT_EQ(nn, glm::vec3(0, 0, 1));  // computed
  const Scene j = one(R"({"mesh": {"type": "file", "path": "m/tetra.json"}})", scene);
  EXPECT_EQ(j.mesh.colors[3], glm::vec4(1, 1, 1, 0.5f));
  EXPECT_EQ(j.mesh.triangles.size(), 4u);
  const Scene nj = one(R"({"mesh": {"type": "file", "path": "m/normals.json"}})", scene);
  EXPECT_EQ(nj.mesh.normals[1], glm::vec3(0, 0, 2));  // given normals are kept as they are
  // Absolute paths work too.
  const Scene abs = one(R"({"mesh": {"type": "file", "path": ")" + (tmp.path / "m/quad.obj").string() + R"("}})", "x.json");
  EXPECT_EQ(abs.mesh.positions, q.mesh.positions);
}

TEST(SceneParse, ShippedScenesAndBunnyLoad) {
  const std::vector<Scene> d = loadSceneFile(std::string(GLP_SOURCE_DIR) + "/scenes/default.json");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].name, "default/phong-23");
  EXPECT_EQ(d[0].state.specular_model, SpecularModel::Phong);
  EXPECT_EQ(d[1].state.front.shininess, f(6.94));
  EXPECT_EQ(d[0].mesh.positions.size(), 1839u);
  for (const auto& de : fs::directory_iterator(fs::path(GLP_TEST_DIR) / "scenes")) {
    if (de.path().extension() != ".json") continue;
    SCOPED_TRACE(de.path().string());
    {
      std::ifstream in(de.path());
      std::stringstream ss;
      ss << in.rdbuf();
      if (ss.str().find("\"mesh\"") == std::string::npos) continue;  // not a scene (e.g. a list of deviations)
    }
    try {
      EXPECT_FALSE(loadSceneFile(de.path().string()).empty());
    } catch (const InputError& e) {
      // The shipped scenes must load; a missing mesh is the only excuse (other engineers' files).
      const std::string what = e.what();
      EXPECT_NE(what.find("not found"), std::string::npos) << what;
    }
  }
}

TEST(SceneParse, VariantsAreMergePatches) {
  const std::vector<Scene> v = parseScene(R"({
    "mesh": {"type": "sphere", "level": 2},
    "material": {"diffuse": [0.5, 0.5, 0.5], "shininess": 10},
    "lights": [{"diffuse": [1, 0, 0]}, {"diffuse": [0, 1, 0]}],
    "variants": [
      {"name": "a"},
      {"name": "b", "material": {"shininess": 100}},
      {"name": "c", "lights": [{"diffuse": [0, 0, 1]}], "material": {"diffuse": null}},
      {"name": "d", "mesh": {"type": "plane", "level": null}, "image": {"width": 10}}
    ]})", "dir/v.json");
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].name, "v/a");
  EXPECT_EQ(v[3].name, "v/d");
  EXPECT_EQ(v[0].state.front.shininess, 10);
  EXPECT_EQ(v[1].state.front.shininess, 100);
  EXPECT_EQ(v[1].state.front.diffuse, glm::dvec4(0.5, 0.5, 0.5, 1));  // objects merge
  EXPECT_TRUE(v[1].state.lights[1].enabled);
  EXPECT_FALSE(v[2].state.lights[1].enabled);  // arrays replace
  EXPECT_EQ(v[2].state.lights[0].diffuse, glm::dvec4(0, 0, 1, 1));
  EXPECT_EQ(v[2].state.front.diffuse, glm::dvec4(0.8, 0.8, 0.8, 1));  // null deletes: GL default
  EXPECT_EQ(v[3].mesh.positions.size(), 81u);  // plane, default level 8
  EXPECT_EQ(v[3].width, 10);
  EXPECT_EQ(v[3].height, 256);
  for (const Scene& s : v) EXPECT_EQ(s.source_path, "dir/v.json");
}

bool sameBits(const void* a, const void* b, size_t n) { return std::memcmp(a, b, n) == 0; }
template <class T> bool sameVec(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || sameBits(a.data(), b.data(), a.size() * sizeof(T)));
}

TEST(SceneParse, SameSceneGivesIdenticalResults) {
  for (const std::string& path : {std::string(GLP_SOURCE_DIR) + "/scenes/default.json",
                                  std::string(GLP_TEST_DIR) + "/scenes/eight_lights.json"}) {
    if (!fs::exists(path)) continue;
    SCOPED_TRACE(path);
    const std::vector<Scene> a = loadSceneFile(path), b = loadSceneFile(path);
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].name, b[k].name);
      EXPECT_TRUE(sameVec(a[k].mesh.positions, b[k].mesh.positions));
      EXPECT_TRUE(sameVec(a[k].mesh.normals, b[k].mesh.normals));
      EXPECT_TRUE(sameVec(a[k].mesh.colors, b[k].mesh.colors));
      EXPECT_TRUE(sameVec(a[k].mesh.triangles, b[k].mesh.triangles));
      EXPECT_TRUE(sameBits(&a[k].eyeFromObject, &b[k].eyeFromObject, sizeof(glm::dmat4)));
      EXPECT_TRUE(sameBits(&a[k].clipFromEye, &b[k].clipFromEye, sizeof(glm::dmat4)));
      EXPECT_TRUE(sameBits(&a[k].state.eyeFromLight, &b[k].state.eyeFromLight, sizeof(glm::dmat4)));
      for (int i = 0; i < kMaxLights; ++i)
        EXPECT_TRUE(sameBits(&a[k].state.lights[size_t(i)].position, &b[k].state.lights[size_t(i)].position, sizeof(glm::dvec4)));
    }
  }
}

TEST(SceneParse, JsonHelpers) {
  using namespace scene_detail;
  EXPECT_EQ(child("/a", "b/c~d"), "/a/b~1c~0d");
  EXPECT_EQ(child("", size_t(3)), "/3");
  EXPECT_EQ(nearestName("shinyness", {"shininess", "specular"}), "shininess");
  EXPECT_EQ(nearestName("qqqqqqqq", {"shininess", "specular"}), "");
  // kitten -> sitten -> sittin -> sitting; every character of the other inserted; none.
  EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(editDistance("", "spec"), 4u);
  EXPECT_EQ(editDistance("spec", ""), 4u);
  EXPECT_EQ(editDistance("piglit", "piglit"), 0u);
  EXPECT_EQ(printable("ok \xc3\xa9\x01\xff"), "ok \xc3\xa9\\x01\\xFF");
  EXPECT_EQ(printable(std::string(10, 'a'), 4), "aaaa...");
  EXPECT_EQ(toFloat(0.1), double(0.1f));
  EXPECT_TRUE(std::isinf(toFloat(1e39)));
  EXPECT_TRUE(std::isinf(toFloat(-1e300)));
  EXPECT_EQ(toFloat(3.4028234e38), double(3.4028234e38f));
  EXPECT_EQ(formatFloat(0.1), "0.1");
  EXPECT_EQ(formatFloat(179.9), "179.9");
  // A UTF-8 BOM is allowed; a duplicate key in a nested object is located exactly.
  EXPECT_NO_THROW(parseJsonText("\xEF\xBB\xBF{}", "bom.json"));
  try {
    parseJsonText("{\"a\": {\"b\": 1,\n \"b\": 2}, \"b\": 3}", "d.json");
    ADD_FAILURE() << "duplicate accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where, "line 2, column 2");
  }
  EXPECT_NO_THROW(parseJsonText("{\"a\": {\"b\": 1}, \"b\": {\"b\": 2}}", "nd.json"));  // same key, other objects
}

}  // namespace
}  // namespace glp
