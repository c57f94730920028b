#pragma once
// Errors raised for bad input. Every message names the file (or "<scene>"/"<memory>"),
// the field and what was expected, so hosts can show it verbatim.
#include <stdexcept>
#include <string>

namespace mvr {

class InputError : public std::runtime_error {
public:
    InputError(std::string file, std::string field, std::string expected, std::string found = {});

    const std::string& file() const noexcept { return file_; }
    const std::string& field() const noexcept { return field_; }
    const std::string& expected() const noexcept { return expected_; }
    const std::string& found() const noexcept { return found_; }

private:
    std::string file_, field_, expected_, found_;
};

} // namespace mvr
