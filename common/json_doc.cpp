#include "common/json_doc.h"

#include "common/atomic_file.h"
#include "common/spelling.h"

#include <cmath>
#include <memory>
#include <regex>
#include <sstream>

namespace vkh {

Result<JsonDoc> JsonDoc::load(const std::string& path) {
    auto text = readFileText(path);
    if (!text)
        return text.error();
    return parse(std::move(*text), path);
}

Result<JsonDoc> JsonDoc::parse(std::string text, std::string fileName) {
    JsonDoc doc;
    doc.m_file = std::move(fileName);
    doc.m_text = std::move(text);
    Json::CharReaderBuilder builder;
    Json::CharReaderBuilder::strictMode(&builder.settings_);
    builder["allowComments"] = true; // recipes are hand-written; comments help
    builder["stackLimit"] = kJsonMaxDepth;
    std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
    std::string errs;
    const char* b = doc.m_text.data();
    bool parsed = false;
    try {
        parsed = reader->parse(b, b + doc.m_text.size(), &doc.m_root, &errs);
    } catch (const std::exception&) {
        // jsoncpp throws when the nesting passes stackLimit.
        return makeError(doc.m_file, ": invalid JSON: nested more than ", kJsonMaxDepth,
                         " levels deep");
    }
    if (!parsed) {
        // jsoncpp formats "* Line L, Column C\n  Message"; keep only the first
        // error and restate it in the file:line:col form used everywhere else.
        std::smatch m;
        static const std::regex re(R"(\* Line (\d+), Column (\d+)\s*\n\s*([^\n]*))");
        if (std::regex_search(errs, m, re)) {
            return makeError(doc.m_file, ":", m[1].str(), ":", m[2].str(),
                             ": invalid JSON: ", m[3].str());
        }
        return makeError(doc.m_file, ": invalid JSON: ", errs);
    }
    return doc;
}

std::string JsonDoc::whereOffset(ptrdiff_t off) const {
    if (off < 0)
        off = 0;
    if (static_cast<size_t>(off) > m_text.size())
        off = static_cast<ptrdiff_t>(m_text.size());
    int line = 1;
    ptrdiff_t lineStart = 0;
    for (ptrdiff_t i = 0; i < off; ++i) {
        if (m_text[static_cast<size_t>(i)] == '\n') {
            ++line;
            lineStart = i + 1;
        }
    }
    return m_file + ":" + std::to_string(line) + ":" + std::to_string(off - lineStart + 1);
}

std::string JsonDoc::where(const Json::Value& v) const {
    return whereOffset(v.getOffsetStart());
}

JsonFields::JsonFields(const JsonDoc& doc, const Json::Value& obj, std::string path)
    : m_doc(doc), m_obj(obj), m_path(std::move(path)) {
}

Status JsonFields::isObject() const {
    if (!m_obj.isObject()) {
        return error(m_obj, m_path.empty() ? std::string("expected a JSON object")
                                           : "field '" + m_path + "': expected an object");
    }
    return {};
}

bool JsonFields::has(const char* key) const {
    return m_obj.isObject() && m_obj.isMember(key);
}

const Json::Value* JsonFields::get(const char* key) {
    m_known.insert(key);
    if (!m_obj.isObject())
        return nullptr;
    return m_obj.find(key, key + std::char_traits<char>::length(key));
}

std::string JsonFields::fieldName(const char* key) const {
    return m_path.empty() ? std::string(key) : m_path + "." + key;
}

Error JsonFields::error(const Json::Value& at, const std::string& what) const {
    return makeError(m_doc.where(at), ": ", what);
}

static const char* typeName(const Json::Value& v) {
    switch (v.type()) {
    case Json::nullValue:
        return "null";
    case Json::intValue:
    case Json::uintValue:
    case Json::realValue:
        return "a number";
    case Json::stringValue:
        return "a string";
    case Json::booleanValue:
        return "a boolean";
    case Json::arrayValue:
        return "an array";
    case Json::objectValue:
        return "an object";
    }
    return "?";
}

Result<double> jsonFiniteNumber(const JsonDoc& doc, const Json::Value& v,
                                const std::string& field) {
    if (!v.isNumeric()) {
        return makeError(doc.where(v), ": field '", field, "': expected a number, got ",
                         typeName(v));
    }
    double d = v.asDouble();
    if (!std::isfinite(d)) {
        return makeError(doc.where(v), ": field '", field, "': must be finite, got ", d);
    }
    return d;
}

Status JsonFields::number(const char* key, double& out, NumberRange range) {
    const Json::Value* v = get(key);
    if (!v)
        return {};
    auto d = jsonFiniteNumber(m_doc, *v, fieldName(key));
    if (!d)
        return d.error();
    bool low = range.loOpen ? !(*d > range.lo) : !(*d >= range.lo);
    if (low || *d > range.hi) {
        std::string rule;
        if (range.hi >= 1e300)
            rule =
                std::string(range.loOpen ? "must be > " : "must be >= ") + formatNumber(range.lo);
        else
            rule = std::string("must be in ") + (range.loOpen ? "(" : "[") +
                   formatNumber(range.lo) + ", " + formatNumber(range.hi) + "]";
        return error(*v, "field '" + fieldName(key) + "': " + rule + ", got " + formatNumber(*d));
    }
    out = *d;
    return {};
}

Status JsonFields::integer(const char* key, int64_t& out, int64_t lo, int64_t hi) {
    const Json::Value* v = get(key);
    if (!v)
        return {};
    if (!v->isNumeric() || !v->isIntegral()) {
        return error(*v, "field '" + fieldName(key) + "': expected an integer, got " +
                             (v->isNumeric() ? formatNumber(v->asDouble()) : typeName(*v)));
    }
    if (!v->isInt64()) // integral, but past the 64-bit range
        return error(*v, "field '" + fieldName(key) + "': must be in [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "], got " + formatNumber(v->asDouble()));
    int64_t i = v->asInt64();
    if (i < lo || i > hi) {
        return error(*v, "field '" + fieldName(key) + "': must be in [" + std::to_string(lo) +
                             ", " + std::to_string(hi) + "], got " + std::to_string(i));
    }
    out = i;
    return {};
}

Status JsonFields::string(const char* key, std::string& out) {
    const Json::Value* v = get(key);
    if (!v)
        return {};
    if (!v->isString())
        return error(*v, "field '" + fieldName(key) + "': expected a string, got " + typeName(*v));
    out = v->asString();
    return {};
}

Status JsonFields::boolean(const char* key, bool& out) {
    const Json::Value* v = get(key);
    if (!v)
        return {};
    if (!v->isBool())
        return error(*v,
                     "field '" + fieldName(key) + "': expected true or false, got " + typeName(*v));
    out = v->asBool();
    return {};
}

Status JsonFields::rejectUnknown() const {
    if (!m_obj.isObject())
        return {};
    for (auto it = m_obj.begin(); it != m_obj.end(); ++it) {
        std::string name = it.name();
        if (!m_known.count(name)) {
            const std::string guess =
                nearestName(name, std::vector<std::string>(m_known.begin(), m_known.end()));
            if (!guess.empty())
                return error(*it, "unknown field '" + fieldName(name.c_str()) +
                                      "' (did you mean '" + guess + "'?)");
            std::string known;
            for (const auto& k : m_known)
                known += (known.empty() ? "" : ", ") + k;
            return error(*it, "unknown field '" + fieldName(name.c_str()) +
                                  "' (expected one of: " + known + ")");
        }
    }
    return {};
}

std::string jsonToCompactString(const Json::Value& v) {
    Json::StreamWriterBuilder b;
    b["indentation"] = "";
    b["precision"] = 15;
    return Json::writeString(b, v);
}

std::string jsonToPrettyString(const Json::Value& v) {
    Json::StreamWriterBuilder b;
    b["indentation"] = "  ";
    b["precision"] = 15;
    return Json::writeString(b, v);
}

} // namespace vkh
