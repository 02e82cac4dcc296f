#pragma once
// A parsed JSON file that remembers where every value came from, so that
// errors about a field name file:line:column (jsoncpp keeps byte offsets; we
// turn them into lines and columns).
//
//   auto doc = JsonDoc::load("recipe.json");
//   if (!doc) return doc.error();
//   JsonFields f(*doc, doc->root(), "");           // the top-level object
//   double tension = 0.5;
//   VKH_TRY(f.number("tension", tension, {-1.0, 1.0}));
//   VKH_TRY(f.rejectUnknown());                    // typos become errors
#include "common/result.h"

#include <json/json.h>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace vkh {

class JsonDoc {
  public:
    static Result<JsonDoc> load(const std::string& path);
    static Result<JsonDoc> parse(std::string text, std::string fileName);

    const Json::Value& root() const { return m_root; }
    const std::string& fileName() const { return m_file; }
    // "file:line:col" of a value inside this document.
    std::string where(const Json::Value& v) const;
    std::string whereOffset(ptrdiff_t byteOffset) const;

  private:
    std::string m_file;
    std::string m_text;
    Json::Value m_root;
};

// Runs `parse` (which walks a JsonDoc's values) so that no exception from
// jsoncpp — a value used as a type it is not — escapes: it becomes an Error
// naming the file. Every reader's entry point goes through it.
//
//   return guardJson(path, [&]() -> Result<Scene> { return parseSceneValues(doc); });
template <class F> auto guardJson(const std::string& file, F&& parse) -> decltype(parse()) {
    try {
        return parse();
    } catch (const std::exception& e) {
        return makeError(file, ": malformed input (", e.what(), ")");
    }
}

// How deeply JSON arrays and objects may nest (deeper is an error, not a
// stack overflow); vkhair's own files need fewer than 10 levels.
constexpr int kJsonMaxDepth = 256;

struct NumberRange {
    double lo = -1e300;
    double hi = 1e300;
    bool loOpen = false; // true: value must be > lo
};

// Typed, range-checked access to the members of one JSON object. Each getter
// leaves `out` unchanged when the key is absent (so it holds the default) and
// records the key as known for rejectUnknown().
class JsonFields {
  public:
    // path is the dotted name of this object ("" for the root, "roots", ...).
    JsonFields(const JsonDoc& doc, const Json::Value& obj, std::string path);

    Status isObject() const;
    bool has(const char* key) const;
    const Json::Value* get(const char* key);
    std::string fieldName(const char* key) const;
    std::string where(const Json::Value& v) const { return m_doc.where(v); }
    const JsonDoc& doc() const { return m_doc; }

    Status number(const char* key, double& out, NumberRange range = {});
    Status integer(const char* key, int64_t& out, int64_t lo, int64_t hi);
    Status string(const char* key, std::string& out);
    Status boolean(const char* key, bool& out);
    // Fails on any key no getter asked for, naming it and its position.
    Status rejectUnknown() const;

    Error error(const Json::Value& at, const std::string& what) const;

  private:
    const JsonDoc& m_doc;
    const Json::Value& m_obj;
    std::string m_path;
    std::set<std::string> m_known;
};

// Reads a finite JSON number at `v`; names `field` in the error.
Result<double> jsonFiniteNumber(const JsonDoc& doc, const Json::Value& v, const std::string& field);

// Compact, deterministic serialisation (keys sorted, no trailing newline).
std::string jsonToCompactString(const Json::Value& v);
std::string jsonToPrettyString(const Json::Value& v);

} // namespace vkh
