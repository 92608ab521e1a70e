#include "ibd/json.hpp"

#include <cmath>
#include <cstdio>

namespace ibd {

std::string json_quote(const std::string& s) {
    std::string out = "\"";
    for (char ch : s) {
        if (ch == '"' || ch == '\\') out += '\\';
        if (ch == '\n') { out += "\\n"; continue; }
        out += ch;
    }
    return out + "\"";
}

std::string json_number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

JsonObject& JsonObject::add(const std::string& key, double value) {
    items_.emplace_back(key, json_number(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, long value) {
    items_.emplace_back(key, std::to_string(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
    items_.emplace_back(key, json_quote(value));
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
    items_.emplace_back(key, value ? "true" : "false");
    return *this;
}
JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
    items_.emplace_back(key, json);
    return *this;
}

std::string JsonObject::str() const {
    std::string out = "{";
    for (std::size_t i = 0; i < items_.size(); ++i) {
        if (i) out += ", ";
        out += json_quote(items_[i].first) + ": " + items_[i].second;
    }
    return out + "}";
}

}  // namespace ibd
