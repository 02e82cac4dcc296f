// libFuzzer custom mutator for scenes (fuzz_scene, fuzz_export). Most byte
// mutants of a scene die in the JSON syntax (about 80%), so the drape, grow
// and strands rules behind it are rarely reached. This mutator works on the
// parsed document instead: it changes one to three values (a number to a
// boundary of the kind counts and sizes have, a string or key to another from
// the same document, an array grown or cut, a member dropped, renamed or
// copied from elsewhere) and writes valid JSON back. One mutation in four
// goes to libFuzzer's byte mutator (all of them with VKHAIR_FUZZ_BYTES_ONLY
// set, to compare), and so does half of those of inputs that do not parse;
// the other half mutate the last document that did.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <json/json.h>
#include <memory>
#include <random>
#include <string>
#include <vector>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t maxSize);

namespace {

bool parseJson(const uint8_t* data, size_t size, Json::Value& out) {
    Json::CharReaderBuilder b;
    b["allowComments"] = true;
    b["stackLimit"] = 64;
    std::unique_ptr<Json::CharReader> r(b.newCharReader());
    const char* begin = reinterpret_cast<const char*>(data);
    try {
        return r->parse(begin, begin + size, &out, nullptr);
    } catch (const std::exception&) {
        return false;
    }
}

// Every value in the document, depth first, and every string and key in it.
void collect(Json::Value& v, std::vector<Json::Value*>& values, std::vector<std::string>& words) {
    values.push_back(&v);
    if (v.isString())
        words.push_back(v.asString());
    if (v.isObject())
        for (const std::string& key : v.getMemberNames()) {
            words.push_back(key);
            collect(v[key], values, words);
        }
    else if (v.isArray())
        for (Json::Value& e : v)
            collect(e, values, words);
}

// Where counts, sizes and casts break: zero, one either side of powers of
// two, the ends of 32 and 64 bits, denormal and huge magnitudes.
const double kBoundaries[] = {0,
                              -0.0,
                              1,
                              -1,
                              0.5,
                              2,
                              3,
                              7,
                              8,
                              255,
                              256,
                              257,
                              4095,
                              4096,
                              4097,
                              65535,
                              65536,
                              1e6,
                              1e6 + 1,
                              1e9,
                              2147483647,
                              2147483648,
                              4294967295,
                              4294967296,
                              9.2233720368547758e18,
                              1.8446744073709552e19,
                              1e-300,
                              -1e-300,
                              1e300,
                              -1e300,
                              1e-6,
                              1e-4,
                              0.999999,
                              1.000001};

void mutateValue(Json::Value& v, std::mt19937& rng, const std::vector<std::string>& words,
                 const std::vector<Json::Value*>& values) {
    auto pick = [&](size_t n) { return size_t(rng() % n); };
    if (v.isNumeric()) {
        const double x = v.asDouble();
        switch (pick(4)) {
        case 0:
            v = kBoundaries[pick(std::size(kBoundaries))];
            return;
        case 1:
            v = x * (pick(2) ? 10.0 : 0.1);
            return;
        case 2:
            v = x + (pick(2) ? 1.0 : -1.0);
            return;
        default:
            v = -x;
            return;
        }
    }
    if (v.isString() && !words.empty()) {
        v = pick(8) ? words[pick(words.size())] : std::string(pick(2) ? "" : "../../../x.glb");
        return;
    }
    if (v.isArray() && v.size() > 0) {
        switch (pick(3)) {
        case 0:
            v.append(v[Json::ArrayIndex(pick(v.size()))]);
            return;
        case 1: {
            Json::Value removed;
            v.removeIndex(Json::ArrayIndex(pick(v.size())), &removed);
            return;
        }
        default:
            v = Json::Value(Json::arrayValue);
            return;
        }
    }
    if (v.isObject() && v.size() > 0) {
        const std::vector<std::string> keys = v.getMemberNames();
        switch (pick(3)) {
        case 0:
            v.removeMember(keys[pick(keys.size())]);
            return;
        case 1: // a key the format knows (from this document) with another value
            if (!words.empty()) {
                const Json::Value copy = *values[pick(values.size())];
                v[words[pick(words.size())]] = copy;
            }
            return;
        default: { // rename a member to another word
            const std::string from = keys[pick(keys.size())];
            if (!words.empty()) {
                const Json::Value moved = v[from];
                v.removeMember(from);
                v[words[pick(words.size())]] = moved;
            }
            return;
        }
        }
    }
    // Anything else (or an empty container): another type altogether.
    switch (pick(5)) {
    case 0:
        v = Json::Value(Json::nullValue);
        break;
    case 1:
        v = pick(2) != 0;
        break;
    case 2:
        v = kBoundaries[pick(std::size(kBoundaries))];
        break;
    case 3:
        v = Json::Value(Json::objectValue);
        break;
    default:
        v = Json::Value(Json::arrayValue);
        break;
    }
}

} // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t maxSize,
                                          unsigned int seed) {
    std::mt19937 rng(seed);
    Json::Value doc;
    // VKHAIR_FUZZ_BYTES_ONLY: libFuzzer's byte mutator alone, to compare.
    static const bool bytesOnly = std::getenv("VKHAIR_FUZZ_BYTES_ONLY") != nullptr;
    if (bytesOnly || rng() % 4 == 0)
        return LLVMFuzzerMutate(data, size, maxSize);
    // The corpus fills with byte mutants that are not JSON (each new parser
    // error path is coverage); half the time one of those is replaced by the
    // last document that parsed, so most mutants stay documents.
    static std::string lastGood;
    if (parseJson(data, size, doc)) {
        lastGood.assign(reinterpret_cast<const char*>(data), size);
    } else if (lastGood.empty() || rng() % 2 == 0 ||
               !parseJson(reinterpret_cast<const uint8_t*>(lastGood.data()), lastGood.size(),
                          doc)) {
        return LLVMFuzzerMutate(data, size, maxSize);
    }
    std::vector<Json::Value*> values;
    std::vector<std::string> words;
    collect(doc, values, words);
    const int edits = 1 + int(rng() % 3);
    for (int e = 0; e < edits; ++e) {
        values.clear();
        words.clear();
        collect(doc, values, words);
        mutateValue(*values[rng() % values.size()], rng, words, values);
    }
    Json::StreamWriterBuilder w;
    w["indentation"] = rng() % 2 ? "" : " ";
    const std::string out = Json::writeString(w, doc);
    if (out.size() > maxSize)
        return LLVMFuzzerMutate(data, size, maxSize);
    std::memcpy(data, out.data(), out.size());
    return out.size();
}
