#include "core/Error.h"

namespace mvr {

namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& expected,
                    const std::string& found) {
    std::string msg = file.empty() ? std::string("<input>") : file;
    if (!field.empty()) msg += ": field '" + field + "'";
    msg += ": expected " + expected;
    if (!found.empty()) msg += ", found " + found;
    return msg;
}
} // namespace

InputError::InputError(std::string file, std::string field, std::string expected, std::string found)
    : std::runtime_error(compose(file, field, expected, found)), file_(std::move(file)), field_(std::move(field)),
      expected_(std::move(expected)), found_(std::move(found)) {}

} // namespace mvr
