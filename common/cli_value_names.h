#pragma once
// Help that names what a flag's value is: CLI11 prints every string option as
// TEXT ("--size TEXT=512x512", "-o,--output TEXT REQUIRED"); this formatter
// prints what to type instead — FILE, WxH, X,Y,Z, R,G,B — and a choice as its
// set alone ("--shadows {on,off}=on"). Header-only, for the tools' mains
// (CLI11 is header-only too). Set it before adding subcommands, which copy
// their parent's formatter.
//
//   CLI::App app{"vkhair: ..."};
//   app.formatter(std::make_shared<vkh::ValueNames>());
#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <utility>

namespace vkh {

class ValueNames : public CLI::Formatter {
  public:
    std::string make_option_opts(const CLI::Option* opt) const override {
        std::string text = CLI::Formatter::make_option_opts(opt);
        // Every string value is a file, unless it is one of these.
        static const std::map<std::string, std::string> kNamed = {
            {"size", "WxH"},
            {"resize-to", "WxH"},
            {"target", "X,Y,Z"},
            {"eye", "X,Y,Z"},
            {"up", "X,Y,Z"},
            {"lock-near", "X,Y,Z"},
            {"hair-color", "R,G,B"},
            {"background", "R,G,B,A|transparent"},
            {"light", "dir:X,Y,Z[:R,G,B]"},
            {"device", "INDEX|NAME"},
            {"lock-strands", "FIRST:COUNT"},
            {"resolution", "N|NXxNYxNZ"},
        };
        const std::string name = opt->get_lnames().empty() ? opt->get_name() : opt->get_lnames()[0];
        const auto named = kNamed.find(name);
        for (const char* text_type : {" TEXT:FILE", " TEXT"})
            if (text.rfind(text_type, 0) == 0) {
                const std::string rest = text.substr(std::string(text_type).size());
                if (rest.rfind(":{", 0) == 0) // a choice: its set says it
                    return " " + rest.substr(1);
                return " " + (named != kNamed.end() ? named->second : std::string("FILE")) + rest;
            }
        // "FLOAT:FLOAT in [0 - 1]" (the type, then the range validator's
        // description) as "FLOAT in [0, 1]".
        const size_t colon = text.find(':');
        if (text.size() > 1 && colon != std::string::npos) {
            const std::string type = text.substr(1, colon - 1);
            if (text.compare(colon + 1, type.size() + 4, type + " in ") == 0) {
                text = " " + type + text.substr(colon + 1 + type.size());
                const size_t open = text.find('['), dash = text.find(" - ", open);
                if (open != std::string::npos && dash != std::string::npos &&
                    dash < text.find(']', open))
                    text.replace(dash, 3, ", ");
            }
        }
        for (const auto& [from, to] :
             {std::pair<const char*, const char*>{":NONNEGATIVE", " ≥ 0"}, {":POSITIVE", " > 0"}})
            if (const size_t at = text.find(from); at != std::string::npos)
                text.replace(at, std::string(from).size(), to);
        return text;
    }
};

} // namespace vkh
