// The scene format's state fields, each described once: where it sits in a scene file,
// its type, default and valid values, the GL call it becomes, the simplest value a
// reducer tries, and how to read and set it in the scene model. The reader, the writer,
// the validation messages (with their nearest-name suggestions), the scene comparison,
// `glparity fields` and the tables of docs/scene-format.md all come from this table.
//
// The table covers the lighting state and the vertex-input switches: every field whose
// value is one boolean, number, colour, vector or choice. The structured parts (mesh,
// transform, camera, image, light_space / light_modelview, variants) keep readers of
// their own (scene_mesh.cpp, scene.cpp).
#pragma once
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "core/scene.hpp"

namespace glp {

/// The scene file object a field belongs to.
enum class FieldGroup {
  TopLevel,       // the scene object itself: "/normalize"
  Light,          // each object of "/lights": "/lights/<i>/position"
  Material,       // "/material", "/front_material", "/back_material": "/material/shininess"
  LightModel,     // "/light_model/local_viewer"
  ColorMaterial,  // "/color_material/mode"
};

enum class FieldType { Boolean, Number, Color, Vec3, Vec4, Choice };

/// A field's value in the scene model: a boolean, a number, 3 or 4 numbers (a colour is
/// a dvec4), or the name of a choice.
using FieldValue = std::variant<bool, double, glm::dvec3, glm::dvec4, std::string>;

/// Whether the writer always writes the field or leaves it to the reader's default.
enum class FieldWrite { Always, UnlessDefault };

struct SceneField {
  FieldGroup group;
  std::string_view key;
  FieldType type;
  /// The GL call the field becomes (docs/scene-format.md's "GL call" column).
  std::string_view gl_call;
  /// The default as the documentation says it; "" derives it from the default value.
  std::string_view default_text;
  /// The valid values, as the documentation says them.
  std::string_view valid_text;
  FieldWrite write = FieldWrite::UnlessDefault;
  /// Number fields: whether GL takes the value (nullptr: any finite float), and the rule
  /// the refusal quotes.
  bool (*valid)(double) = nullptr;
  std::string_view rule;
  /// Choice fields: the names, in the documentation's order.
  std::vector<std::string_view> choices;
  /// The simpler values a reducer tries in its place, in order (a JSON array; null: none,
  /// the field is part of what the case is about or is simplified together with others).
  nlohmann::json simplest;
  /// The field's value in `scene` (`index`: the light, or the face 0 front / 1 back).
  FieldValue (*get)(const Scene& scene, int index);
  /// Sets it; `value` has the field's type and has passed its validation.
  void (*set)(Scene& scene, int index, const FieldValue& value);
};

/// Every field of the table, in reading order within each group (and in the order a
/// reducer tries their simpler values).
const std::vector<SceneField>& sceneFields();

/// The fields of one group, in reading order.
std::vector<const SceneField*> fieldsOf(FieldGroup g);

/// The field `key` of group `g`, or nullptr.
const SceneField* findField(FieldGroup g, std::string_view key);

/// The JSON pointer of a field, with `*` for a light's index or the material's object
/// ("/lights/*/spot_cutoff", "/material/shininess", "/light_model/two_side").
std::string fieldPointer(const SceneField& f);

/// The field's value as the scene file spells it.
nlohmann::json fieldJson(const SceneField& f, const FieldValue& v);

/// Whether two values are the same bit for bit (the writer's "unless default").
bool sameFieldValue(const FieldValue& a, const FieldValue& b);

/// The scene model of a scene file that gives no state field: GL's initial state.
const Scene& defaultFieldScene();

/// The table as the documentation's Markdown table of one group (header included).
std::string fieldsMarkdown(FieldGroup g);

/// `doc` (a Markdown file) with each generated region rewritten from the table: the text
/// between a line `<!-- fields:GROUP -->` (GROUP: top_level, light, material, light_model,
/// color_material) and the next line `<!-- /fields -->`. Throws std::invalid_argument for
/// an unknown group or a region left open.
std::string withFieldTables(const std::string& doc);

/// The group's name in JSON and in the documentation's markers ("light_model").
std::string_view groupName(FieldGroup g);

/// The whole table as JSON: one object per field (pointer, type, default, valid values,
/// GL call, choices, the number rule, the simplest value).
nlohmann::json fieldsJson();

}  // namespace glp
