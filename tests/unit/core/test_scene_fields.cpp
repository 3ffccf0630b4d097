// The scene-field table (core/scene_fields.hpp): every field reads, writes back and
// compares through the table; GL's rules and the nearest-name suggestions come from it;
// the documentation's tables are the table's own text.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "core/scene_fields.hpp"
#include "core/scene_write.hpp"

using namespace glp;
using nlohmann::json;

namespace {

const char* kMesh = R"({"type": "sphere", "level": 2})";

Scene parseOne(const json& j) { return parseScene(j.dump(), "t.json").at(0); }

/// A value of the field's type that GL takes and that differs from its default.
FieldValue otherValue(const SceneField& f, const FieldValue& dflt) {
  switch (f.type) {
    case FieldType::Boolean: return !std::get<bool>(dflt);
    case FieldType::Number:
      for (double x : {45.0, 7.0, 0.5, 2.0})
        if ((f.valid == nullptr || f.valid(x)) && x != std::get<double>(dflt)) return x;
      break;
    case FieldType::Color: return glm::dvec4(0.25, 0.5, 0.75, 0.5);
    case FieldType::Vec3: return glm::dvec3(0.0, 1.0, -1.0);
    case FieldType::Vec4: return glm::dvec4(1.0, 2.0, 3.0, 1.0);
    case FieldType::Choice:
      for (auto it = f.choices.rbegin(); it != f.choices.rend(); ++it)
        if (*it != std::get<std::string>(dflt)) return std::string(*it);
      break;
  }
  ADD_FAILURE() << "no other value for " << fieldPointer(f);
  return dflt;
}

std::string readFile(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST(SceneFields, EveryFieldIsReadWrittenAndComparedThroughTheTable) {
  const Scene base = parseOne(json::parse(std::string(R"({"mesh": )") + kMesh + R"(, "lights": [{}]})"));
  ASSERT_FALSE(sceneFields().empty());
  for (const SceneField& f : sceneFields()) {
    SCOPED_TRACE(fieldPointer(f));
    // Light 2 (not listed in `base`), the back face: an index the reader must place right.
    const int index = f.group == FieldGroup::Light ? 2 : f.group == FieldGroup::Material ? 1 : 0;
    Scene changed = base;
    const FieldValue v = otherValue(f, f.get(base, index));
    f.set(changed, index, v);
    EXPECT_TRUE(sameFieldValue(f.get(changed, index), v));
    EXPECT_FALSE(sameFieldValue(f.get(changed, index), f.get(base, index)));
    EXPECT_NE(sceneDifference(changed, base), "") << "the comparison sees the field";
    // Written by the writer, read back by the reader: the same scene model.
    const json written = sceneToJson(changed, json::parse(kMesh), "");
    const Scene back = parseOne(written);
    EXPECT_TRUE(sameFieldValue(f.get(back, index), v)) << written.dump();
    EXPECT_EQ(sceneDifference(changed, back), "") << written.dump();
  }
}

TEST(SceneFields, TheReaderRefusesWhatGlRefusesWithTheTablesRule) {
  struct Bad {
    const char* json;
    const char* where;
    const char* says;
  };
  const Bad bad[] = {
      {R"("material": {"shininess": 129})", "/material/shininess", "GL_SHININESS must be in [0,128]"},
      {R"("lights": [{"spot_cutoff": 91}])", "/lights/0/spot_cutoff", "GL_SPOT_CUTOFF must be in [0,90] or be 180"},
      {R"("lights": [{"linear_attenuation": -1}])", "/lights/0/linear_attenuation", "GL_LINEAR_ATTENUATION must be >= 0"},
      {R"("light_model": {"local_veiwer": true})", "/light_model/local_veiwer", "did you mean 'local_viewer'?"},
      {R"("front_face": "cww")", "/front_face", "did you mean 'ccw'?"},
      {R"("color_material": {"mode": 3})", "/color_material/mode", "expected a string"},
      {R"("normalise": true)", "/normalise", "did you mean 'normalize'?"},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.json);
    try {
      parseScene(std::string(R"({"mesh": )") + kMesh + ", " + b.json + "}", "bad.json");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, "bad.json");
      EXPECT_EQ(e.where, b.where) << e.what();
      EXPECT_NE(e.reason.find(b.says), std::string::npos) << e.what();
    }
  }
}

TEST(SceneFields, PointersAndKeysAreUniqueAndEveryFieldIsDocumented) {
  std::set<std::string> pointers;
  for (const SceneField& f : sceneFields()) {
    EXPECT_TRUE(pointers.insert(fieldPointer(f)).second) << fieldPointer(f) << " twice";
    EXPECT_EQ(findField(f.group, f.key), &f);
    EXPECT_FALSE(f.gl_call.empty()) << fieldPointer(f);
    EXPECT_TRUE(!f.valid_text.empty() || !f.choices.empty()) << fieldPointer(f);
    EXPECT_EQ(f.type == FieldType::Choice, !f.choices.empty()) << fieldPointer(f);
    if (!f.simplest.is_null()) {
      EXPECT_TRUE(f.simplest.is_array() && !f.simplest.empty()) << fieldPointer(f);
    }
  }
  const json all = fieldsJson();
  ASSERT_EQ(all.size(), sceneFields().size());
  EXPECT_EQ(all[0].at("pointer"), fieldPointer(sceneFields()[0]));
  for (const json& j : all) EXPECT_TRUE(j.contains("default") && j.contains("type") && j.contains("gl_call")) << j.dump();
}

TEST(SceneFields, TheDocumentationsTablesAreTheTables) {
  const std::filesystem::path doc = std::filesystem::path(GLP_SOURCE_DIR) / "docs" / "scene-format.md";
  const std::string text = readFile(doc);
  ASSERT_FALSE(text.empty()) << doc;
  for (FieldGroup g : {FieldGroup::TopLevel, FieldGroup::Light, FieldGroup::Material, FieldGroup::LightModel,
                       FieldGroup::ColorMaterial})
    EXPECT_NE(text.find("<!-- fields:" + std::string(groupName(g)) + " -->\n"), std::string::npos)
        << "docs/scene-format.md has no generated table of " << groupName(g);
  EXPECT_EQ(withFieldTables(text), text)
      << "docs/scene-format.md's field tables drifted from the table in src/core/scene_fields.cpp; rewrite them with "
         "`glparity fields --update-docs docs/scene-format.md`";
}

TEST(SceneFields, GeneratedRegionsAreRewrittenAndBadMarkersRefused) {
  const std::string doc = "# x\n<!-- fields:light_model -->\nold text\n<!-- /fields -->\ntail\n";
  const std::string out = withFieldTables(doc);
  EXPECT_EQ(out, "# x\n<!-- fields:light_model -->\n" + fieldsMarkdown(FieldGroup::LightModel) + "<!-- /fields -->\ntail\n");
  EXPECT_EQ(withFieldTables(out), out);
  EXPECT_THROW(withFieldTables("<!-- fields:lights -->\n<!-- /fields -->\n"), std::invalid_argument);
  EXPECT_THROW(withFieldTables("<!-- fields:light -->\nno end\n"), std::invalid_argument);
}
