// Bad input: every file of tests/bad_scenes/ must be refused with an
// InputError whose message names the file, the place and the reason listed in
// tests/bad_scenes/expected.json; plus the limits that are too big to keep as files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>
#include "core/errors.hpp"
#include "core/mesh_io.hpp"
#include "core/scene.hpp"
#include "core/scene_json.hpp"

namespace glp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kBadDir = fs::path(GLP_TEST_DIR) / "bad_scenes";

json expectedList() {
  std::ifstream in(kBadDir / "expected.json");
  EXPECT_TRUE(in.good()) << "cannot open " << (kBadDir / "expected.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());
}

/// The InputError that `f` throws; fails the test when it throws nothing or anything else.
template <class F> InputError catchInputError(F&& f, const std::string& what) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw something other than InputError: " << e.what();
    return InputError("", "", "");
  }
  ADD_FAILURE() << what << ": was accepted";
  return InputError("", "", "");
}

/// A scratch directory, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("glp_bad_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return (path / name).string();
  }
};

TEST(BadInput, EveryCorpusFileIsRefusedWithItsMessage) {
  const json list = expectedList();
  ASSERT_TRUE(list.contains("files"));
  size_t checked = 0;
  for (const json& e : list["files"]) {
    const std::string file = e.at("file").get<std::string>();
    SCOPED_TRACE(file);
    EXPECT_EQ(e.at("exit").get<int>(), 2);  // InputError is exit code 2
    const InputError err = catchInputError([&] { loadSceneFile((kBadDir / file).string()); }, file);
    const std::string msg = err.what();
    for (const json& c : e.at("contains")) {
      EXPECT_NE(msg.find(c.get<std::string>()), std::string::npos)
          << "message: " << msg << "\nlacks: " << c.get<std::string>();
    }
    // The structured fields agree with the message.
    EXPECT_FALSE(err.file.empty());
    EXPECT_FALSE(err.reason.empty());
    EXPECT_EQ(msg.rfind(err.file, 0), 0u) << msg;
    EXPECT_NE(msg.find(err.reason), std::string::npos);
    ++checked;
  }
  EXPECT_GE(checked, 45u);
}

TEST(BadInput, CorpusIsComplete) {
  const json list = expectedList();
  std::set<std::string> listed, meshes_used;
  for (const json& e : list["files"]) {
    listed.insert(e.at("file").get<std::string>());
    if (e.contains("mesh")) meshes_used.insert(fs::path(e["mesh"].get<std::string>()).lexically_normal().string());
  }
  for (const auto& de : fs::directory_iterator(kBadDir)) {
    const std::string name = de.path().filename().string();
    if (de.is_regular_file() && name != "expected.json" && name != "README.md") {
      EXPECT_TRUE(listed.count(name)) << name << " is not in expected.json";
    }
  }
  for (const auto& de : fs::directory_iterator(kBadDir / "meshes")) {
    const std::string rel = (fs::path("meshes") / de.path().filename()).string();
    EXPECT_TRUE(meshes_used.count(rel)) << rel << " is used by no scene of expected.json";
  }
  for (const std::string& f : listed) EXPECT_TRUE(fs::is_regular_file(kBadDir / f)) << f << " is listed but missing";
}

TEST(BadInput, EveryBadMeshFileIsRefusedByTheLoaderItself) {
  for (const auto& de : fs::directory_iterator(kBadDir / "meshes")) {
    const std::string path = de.path().string();
    SCOPED_TRACE(path);
    const InputError err = catchInputError([&] { loadMeshFile(path); }, path);
    EXPECT_EQ(err.file, path);
    EXPECT_FALSE(err.reason.empty());
  }
}

TEST(BadInput, MissingFileDirectoryAndSpecialFiles) {
  TempDir tmp;
  const std::string missing = (tmp.path / "nope.json").string();
  InputError e = catchInputError([&] { loadSceneFile(missing); }, "missing");
  EXPECT_EQ(e.file, missing);
  EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();

  e = catchInputError([&] { loadSceneFile(tmp.path.string()); }, "directory");
  EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();

  // A device must be refused at once (reading /dev/zero would never end).
  if (fs::exists("/dev/zero")) {
    e = catchInputError([&] { loadSceneFile("/dev/zero"); }, "/dev/zero");
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    e = catchInputError([&] { loadMeshFile("/dev/zero.obj"); }, "/dev/zero.obj");
  }
}

TEST(BadInput, EnormousSceneFileHitsTheMemoryCap) {
  TempDir tmp;
  // Valid JSON, just too long: a 17 MiB description.
  std::string text = "{\"mesh\": {\"type\": \"sphere\"}, \"description\": \"";
  text.append(scene_detail::kMaxSceneFileBytes + 1024, 'x');
  text += "\"}";
  const std::string path = tmp.write("big.json", text);
  InputError e = catchInputError([&] { loadSceneFile(path); }, "big file");
  EXPECT_EQ(e.file, path);
  EXPECT_NE(std::string(e.what()).find("memory cap"), std::string::npos) << e.what();
  e = catchInputError([&] { parseScene(text, "big.json"); }, "big text");
  EXPECT_NE(std::string(e.what()).find("memory cap"), std::string::npos) << e.what();
}

TEST(BadInput, EnormousMeshFileHitsTheMemoryCap) {
  TempDir tmp;
  // A sparse file: one byte over the cap costs no disk and no time.
  const std::string path = tmp.write("big.obj", "v 0 0 0\n");
  fs::resize_file(path, scene_detail::kMaxMeshFileBytes + 1);
  const InputError e = catchInputError([&] { loadMeshFile(path); }, "big mesh");
  EXPECT_NE(std::string(e.what()).find("memory cap"), std::string::npos) << e.what();
}

TEST(BadInput, VeryDeepNestingStopsEarlyWithoutRecursion) {
  // A million levels: must neither overflow the stack nor build the tree.
  const size_t depth = 1000000;
  std::string text = "{\"mesh\": {\"type\": \"sphere\"}, \"description\": ";
  text.append(depth, '[');
  text.append(depth, ']');
  text += "}";
  const InputError e = catchInputError([&] { parseScene(text, "deep.json"); }, "deep");
  EXPECT_EQ(e.where, "line 1, column " + std::to_string(45 + scene_detail::kMaxJsonDepth - 1)) << e.what();
  EXPECT_NE(e.reason.find("nested deeper than"), std::string::npos) << e.what();

  // Objects too, and a truncated deep file (no closing brackets at all).
  std::string objs;
  for (int i = 0; i < 100000; ++i) objs += "{\"a\":";
  const InputError e2 = catchInputError([&] { parseScene(objs, "deep2.json"); }, "deep objects");
  EXPECT_NE(e2.reason.find("nested deeper than"), std::string::npos) << e2.what();
}

TEST(BadInput, HugeArraysAndManyVariantsAreCapped) {
  // 1025 variants.
  std::string text = "{\"mesh\": {\"type\": \"sphere\", \"level\": 1}, \"variants\": [";
  for (size_t k = 0; k <= scene_detail::kMaxVariants; ++k) text += (k ? ",{\"name\":\"v" : "{\"name\":\"v") + std::to_string(k) + "\"}";
  text += "]}";
  const InputError e = catchInputError([&] { parseScene(text, "many.json"); }, "variants");
  EXPECT_EQ(e.where, "/variants");
  EXPECT_NE(e.reason.find("at most 1024 variants"), std::string::npos) << e.what();

  // A long lights array is refused by its count, before any element is read.
  std::string lights = "{\"mesh\": {\"type\": \"sphere\"}, \"lights\": [";
  for (int k = 0; k < 100000; ++k) lights += k ? ",{}" : "{}";
  lights += "]}";
  const InputError e2 = catchInputError([&] { parseScene(lights, "lights.json"); }, "lights");
  EXPECT_EQ(e2.where, "/lights");
  EXPECT_NE(e2.reason.find("GL_MAX_LIGHTS"), std::string::npos);
}

TEST(BadInput, UserTextInMessagesIsMadePrintableAndShort) {
  // A key with control characters and a NUL (legal JSON escapes), and a 100 kB key.
  InputError e = catchInputError(
      [&] { parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"a\\u0000b\\u001b[31m\": 1}", "ctl.json"); }, "ctl");
  const std::string msg = e.what();
  EXPECT_EQ(msg.find('\0'), std::string::npos);
  EXPECT_EQ(msg.find('\x1b'), std::string::npos);
  EXPECT_NE(msg.find("a\\x00b\\x1B[31m"), std::string::npos) << msg;

  const std::string long_key(100000, 'k');
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"" + long_key + "\": 1}", "long.json"); },
                      "long key");
  EXPECT_LT(std::string(e.what()).size(), 3000u);

  // An OBJ statement of binary bytes (no NUL) is quoted, not copied raw.
  TempDir tmp;
  const std::string obj = tmp.write("bytes.obj", "v 0 0 0\n\xff\xfe\x01 1 2\n");
  e = catchInputError([&] { loadMeshFile(obj); }, "bytes.obj");
  EXPECT_NE(std::string(e.what()).find("\\xFF\\xFE\\x01"), std::string::npos) << e.what();
  EXPECT_EQ(e.where, "line 2, column 1");
}

TEST(BadInput, MeshPathOddities) {
  TempDir tmp;
  InputError e = catchInputError(
      [&] { parseScene("{\"mesh\": {\"type\": \"file\", \"path\": \"a\\u0000.obj\"}}", (tmp.path / "s.json").string()); },
      "NUL path");
  EXPECT_EQ(e.where, "/mesh/path");
  EXPECT_NE(e.reason.find("NUL"), std::string::npos);
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"file\", \"path\": \"\"}}", (tmp.path / "s.json").string()); },
                      "empty path");
  EXPECT_EQ(e.where, "/mesh/path");
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"file\"}}", (tmp.path / "s.json").string()); }, "no path");
  EXPECT_NE(e.reason.find("missing field 'path'"), std::string::npos);
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"sphere\", \"path\": \"x.obj\"}}", "s.json"); }, "path on sphere");
  EXPECT_EQ(e.where, "/mesh/path");
}

TEST(BadInput, NumbersThatOverflowFloatOrInteger) {
  InputError e = catchInputError(
      [&] { parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"image\": {\"width\": 18446744073709551616}}", "w.json"); },
      "width 2^64");
  EXPECT_EQ(e.where, "/image/width");
  e = catchInputError(
      [&] { parseScene("{\"mesh\": {\"type\": \"sphere\", \"level\": 99999999999999999999}}", "l.json"); }, "level");
  EXPECT_EQ(e.where, "/mesh/level");
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"lights\": [{\"index\": -9223372036854775808}]}", "i.json"); },
                      "index");
  EXPECT_EQ(e.where, "/lights/0/index");
  // Products that leave float range: a huge translate pushes the modelview out.
  e = catchInputError([&] {
    parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"transform\": {\"scale\": 1e38, \"translate\": [3e38, 0, 0]},"
               " \"camera\": {\"eye\": [0, 0, 5], \"target\": [0, 0, 0], \"near\": 1, \"far\": 10}}", "t.json");
  }, "huge transform");
  EXPECT_EQ(e.where, "/transform");
  // A vertex colour times color_scale out of float range.
  e = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"sphere\", \"color_scale\": 3e38, \"color_offset\": 3e38}}", "c.json"); },
                      "colour overflow");
  EXPECT_NE(e.reason.find("out of float range"), std::string::npos) << e.what();
}

TEST(BadInput, VariantErrorsNameTheVariant) {
  // A bad value in the base is reported at its own path, tagged with the variant.
  const InputError e = catchInputError([&] {
    parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"material\": {\"shininess\": 500},"
               " \"variants\": [{\"name\": \"x\"}]}", "v.json");
  }, "base value");
  EXPECT_EQ(e.where, "/material/shininess (variant 'x')");
  // A variant deleting the mesh (merge-patch null).
  const InputError e2 = catchInputError([&] {
    parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"variants\": [{\"name\": \"x\", \"mesh\": null}]}", "v.json");
  }, "null mesh");
  EXPECT_NE(e2.reason.find("missing field 'mesh'"), std::string::npos);
  const InputError e3 = catchInputError([&] { parseScene("{\"mesh\": {\"type\": \"sphere\"}, \"variants\": [3]}", "v.json"); },
                                        "non-object variant");
  EXPECT_EQ(e3.where, "/variants/0");
}

TEST(BadInput, BinaryGarbageOfEveryByteIsRefusedNotCrashed) {
  // Each single byte, and a few deterministic pseudo-random buffers.
  for (int b = 0; b < 256; ++b) {
    const std::string text(1, char(b));
    EXPECT_THROW(parseScene(text, "b.json"), InputError) << "byte " << b;
    EXPECT_THROW(scene_detail::parseMeshText(text, "b.obj"), InputError) << "byte " << b;
    EXPECT_THROW(scene_detail::parseMeshText(text, "b.json"), InputError) << "byte " << b;
  }
  uint32_t x = 12345;
  for (int k = 0; k < 200; ++k) {
    std::string text(size_t(k * 7 + 1), '\0');
    for (char& c : text) {
      x = x * 1664525u + 1013904223u;
      c = char(x >> 24);
    }
    EXPECT_THROW(parseScene(text, "r.json"), InputError);
    EXPECT_THROW(scene_detail::parseMeshText(text, "r.obj"), InputError);
  }
}

}  // namespace
}  // namespace glp
