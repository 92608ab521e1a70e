// A minimal ordered JSON object writer (flat: numbers, integers, strings, booleans).
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace ibd {

class JsonObject {
public:
    JsonObject& add(const std::string& key, double value);  // non-finite -> null
    JsonObject& add(const std::string& key, long value);
    JsonObject& add(const std::string& key, int value) { return add(key, static_cast<long>(value)); }
    JsonObject& add(const std::string& key, const std::string& value);
    JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    JsonObject& add(const std::string& key, bool value);
    // Insert pre-rendered JSON (an array or object).
    JsonObject& add_raw(const std::string& key, const std::string& json);
    std::string str() const;

private:
    std::vector<std::pair<std::string, std::string>> items_;
};

std::string json_quote(const std::string& s);
std::string json_number(double v);

}  // namespace ibd
